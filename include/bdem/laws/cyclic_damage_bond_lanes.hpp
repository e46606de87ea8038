#pragma once
// The vector path of CyclicDamageBond<double> for the common case of a
// bond batch (parallel/bond_batch.hpp, BondLawLanes): the bond stays on its
// envelopes' elastic side or unloads, and does not slip or fail. That is
// most bonds in most steps; the kernel evaluates them W at a time, writes
// the kappa that grew (still elastic), and leaves every other bond (damage
// or plastic strain grows, Mohr-Coulomb slip, failure, a crack face) to the
// scalar respond(), which then runs from the untouched state. Plastic
// offsets already reached are read from the state. The
// operations are respond()'s, lane by lane and in its order, so results
// are bit-identical (tests/test_parallel_engine.cpp runs every width
// against the scalar law).
//
// Why: the scalar law branches on the sign of the strain, which is close to
// random from bond to bond (the lateral bonds of a compressed cylinder are
// in tension, the axial ones in compression), and was a quarter of the step.
#include <bdem/parallel/bond_batch.hpp>
#include <bdem/parallel/lanes.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

template <>
struct BondLawLanes<CyclicDamageBond<double>> {
  static constexpr bool vector_path = true;
  using Law = CyclicDamageBond<double>;
  using Hot = Law::State::Hot;  // the part of the state the lanes read (law_state_column.hpp)
  static constexpr std::size_t max_pairs = 8;  // one 8-lane register per constant
  // Per-pair constants as respond() computes them (the same operations, so
  // the same bits), padded to 8 entries.
  struct Table {
    alignas(64) double E[max_pairs] = {}, G[max_pairs] = {}, recovery[max_pairs] = {},
                       cohesion[max_pairs] = {}, mu_r[max_pairs] = {}, mu_span[max_pairs] = {},
                       break_tolerance[max_pairs] = {}, eps_t0[max_pairs] = {},
                       eps_ce[max_pairs] = {};
    bool usable = false;
  };
  using Kernel = unsigned (*)(const Table&, const PairIndex* pair, Hot* state, const Index* list,
                              std::size_t b, std::size_t n, BondBatch& t);

  static Table table(const std::vector<Law::Params>& params) {
    Table t;
    t.usable = !params.empty() && params.size() <= max_pairs;
    if (!t.usable) return t;
    for (std::size_t k = 0; k < params.size(); ++k) {
      const auto& p = params[k];
      t.E[k] = p.E_b;
      t.G[k] = p.alpha * p.E_b;
      t.recovery[k] = 1.0 - p.w_c;
      t.cohesion[k] = p.cohesion;
      t.mu_r[k] = p.mu_r;
      t.mu_span[k] = p.mu_b - p.mu_r;
      t.break_tolerance[k] = p.break_tolerance;
      t.eps_t0[k] = p.eps_t0();
      t.eps_ce[k] = p.eps_ce();
    }
    return t;
  }

  static Kernel kernel(unsigned width, const Table& table);
};

#if defined(BDEM_HAS_LANES)

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // (see pair_kinematics_lanes)
template <class L>
inline unsigned cyclic_damage_bond_lanes(const BondLawLanes<CyclicDamageBond<double>>::Table& tab,
                                         const PairIndex* pair,
                                         CyclicDamageBond<double>::State::Hot* state,
                                         const Index* list, std::size_t b, std::size_t n,
                                         BondBatch& t) {
  using Hot = CyclicDamageBond<double>::State::Hot;
  constexpr int W = L::width;
  unsigned scalar = 0;
  for (std::size_t q = 0; q < n; q += W) {
    std::size_t c[W];
    for (int l = 0; l < W; ++l) {
      const std::size_t k = b + std::min(q + std::size_t(l), n - 1);
      c[l] = list ? std::size_t(list[k]) : k;
    }
    const typename L::Slots pi = !list && q + W <= n
                                     ? L::slots_of(pair + b + q)
                                     : L::slots([&](int l) { return std::int64_t(pair[c[l]]); });
    const unsigned valid = n - q >= std::size_t(W) ? (1u << W) - 1 : (1u << (n - q)) - 1;
    auto field = [&](const double* column) { return L::lookup(column, pi); };
    auto from_state = [&](double Hot::*m) { return L::make([&](int l) { return state[c[l]].*m; }); };
    const L E = field(tab.E), zero = L::broadcast(0.0), one = L::broadcast(1.0);
    const L kappa_t = from_state(&Hot::kappa_t), kappa_c = from_state(&Hot::kappa_c);
    const L D_t = from_state(&Hot::D_t), D_c = from_state(&Hot::D_c), D_s = from_state(&Hot::D_s);
    const L eps = L::load(&t.strain_normal[q]);
    const L ept = from_state(&Hot::ep_t), epc = from_state(&Hot::ep_c), offset = ept - epc;
    const auto tension = less_equal(offset, eps);
    const unsigned tension_bits = unsigned(L::bits(tension));
    const L et = eps + epc, ec = ept - eps;
    const unsigned grow_t = tension_bits & unsigned(L::bits(less(kappa_t, et)));
    const unsigned grow_c = ~tension_bits & unsigned(L::bits(less(kappa_c, ec)));
    unsigned fallback = (grow_t & unsigned(L::bits(less(field(tab.eps_t0), et)))) |
                        (grow_c & unsigned(L::bits(less(field(tab.eps_ce), ec))));
    const L sigma_tension = (one - D_t) * (one - D_c) * E * (eps - offset);
    const L sigma_compression = (one - D_c) * (one - field(tab.recovery) * D_t) * E * (eps - offset);
    const L sigma = select(tension, sigma_tension, sigma_compression);
    // Shear: elastic trial, Mohr-Coulomb limit (slip goes to respond(), and
    // so does a crack face: its xi is at most the breaking tolerance).
    const L G = field(tab.G);
    const L minus_sigma = zero - sigma;  // (a zero sigma gives fr = 0 either way)
    const L fr = select(positive(minus_sigma), minus_sigma, zero);
    const L xi = (one - from_state(&Hot::C_t)) * (one - D_s);
    const L lim = xi * field(tab.cohesion) + (field(tab.mu_r) + field(tab.mu_span) * xi) * fr;
    L g[3];
    for (int k = 0; k < 3; ++k) g[k] = L::load(&t.strain_shear[k][q]);
    const L g2 = (g[0] * g[0] + g[1] * g[1]) + g[2] * g[2];
    fallback |= unsigned(L::bits(less(lim * lim, G * G * g2))) |
                unsigned(L::bits(less_equal(xi, field(tab.break_tolerance))));
    sigma.store(&t.stress_normal[q]);
    for (int k = 0; k < 3; ++k) (G * g[k]).store(&t.stress_shear[k][q]);
    (one - xi * (one - D_c)).store(&t.damage[q]);
    // The kappa of the lanes evaluated here, grown on the elastic side or
    // unchanged (written either way: no branch on a near-random pattern).
    const unsigned mine = valid & ~fallback;
    alignas(64) double kt[W], kc[W];
    select(tension, select(less(kappa_t, et), et, kappa_t), kappa_t).store(kt);
    select(tension, kappa_c, select(less(kappa_c, ec), ec, kappa_c)).store(kc);
    for (int l = 0; l < W; ++l)
      if (mine & (1u << l)) {
        state[c[l]].kappa_t = kt[l];
        state[c[l]].kappa_c = kc[l];
      }
    scalar |= (fallback & valid) << q;
  }
  return scalar;
}
#pragma GCC diagnostic pop

#define BDEM_CYCLIC_DAMAGE_LANES(W, isa)                                                          \
  BDEM_LANES_KERNEL(isa)                                                                          \
  inline unsigned cyclic_damage_bond_lanes_##W(                                                   \
      const BondLawLanes<CyclicDamageBond<double>>::Table& tab, const PairIndex* pair,            \
      CyclicDamageBond<double>::State::Hot* state, const Index* list, std::size_t b,              \
      std::size_t n,                                                                              \
      BondBatch& t) {                                                                             \
    return cyclic_damage_bond_lanes<Lanes<W>>(tab, pair, state, list, b, n, t);                   \
  }
BDEM_CYCLIC_DAMAGE_LANES(2, "sse2")
#if defined(BDEM_HAS_WIDE_LANES)
BDEM_CYCLIC_DAMAGE_LANES(4, "avx")
BDEM_CYCLIC_DAMAGE_LANES(8, "avx512f")
#endif
#undef BDEM_CYCLIC_DAMAGE_LANES

#endif  // BDEM_HAS_LANES

inline BondLawLanes<CyclicDamageBond<double>>::Kernel
BondLawLanes<CyclicDamageBond<double>>::kernel([[maybe_unused]] unsigned width,
                                               const Table& table) {
  if (!table.usable) return nullptr;
#if defined(BDEM_HAS_LANES)
  switch (width) {
    case 2: return &cyclic_damage_bond_lanes_2;
#if defined(BDEM_HAS_WIDE_LANES)
    case 4: return &cyclic_damage_bond_lanes_4;
    case 8: return &cyclic_damage_bond_lanes_8;
#endif
    default: break;
  }
#endif
  return nullptr;
}

}  // namespace bdem
