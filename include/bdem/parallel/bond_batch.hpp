#pragma once
// The vector parts of the bond loop, for a batch of up to 16 bonds in
// structure-of-arrays form: the kinematics and strains before the laws, the
// force and torques after them. A law may add a vector path for its common
// case (BondLawLanes below); the bonds it leaves go through the law's
// scalar respond(). Written once on Lanes<W> (parallel/lanes.hpp) and compiled for W = 2
// (SSE2), 4 (AVX) and 8 (AVX-512F); bond_batch_kernels(width) picks them at
// run time. Every width does the scalar code's operations per bond, so all
// give bit-identical results (tests/test_vector_width.cpp).
//
// Why batches: the kinematics of one bond is a chain of dependent square
// roots and divisions; W lanes and several groups per batch give the core
// independent chains to overlap (the cost of a division plus a square root
// at 2, 4 and 8 lanes: docs/PERFORMANCE.md).
#include <bdem/core/error.hpp>
#include <bdem/core/law_state_column.hpp>
#include <bdem/parallel/lanes.hpp>
#include <bdem/parallel/pair_kinematics.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/vector.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace bdem {

struct BondBatch {
  static constexpr std::size_t size = 16;
  // Kinematics (pair_frame of each bond) and strains.
  alignas(64) double normal[3][size];
  alignas(64) double distance[size];
  alignas(64) double arm_i[3][size];
  alignas(64) double arm_j[3][size];
  alignas(64) double relative_velocity[3][size];
  alignas(64) double strain_normal[size];
  alignas(64) double strain_shear[3][size];  // the law may return it (slip)
  alignas(64) double length0[size];
  // Set by the caller from the laws: stress, output damage and -area.
  alignas(64) double stress_normal[size];
  alignas(64) double stress_shear[3][size];
  alignas(64) double damage[size];
  alignas(64) double area[size];
  alignas(64) double minus_area[size];
  // Force on j (-area (sigma_n n + tau)) and the torques arm x force; the
  // outputs: new shear displacement (strain L0), power F_j . v_rel (as
  // Eigen's dot), normal force sigma_n area.
  alignas(64) double force[3][size];
  alignas(64) double torque_i[3][size];
  alignas(64) double torque_j[3][size];
  alignas(64) double shear_displacement[3][size];
  alignas(64) double power[size];
  alignas(64) double normal_force[size];
};

// The bond arrays the kinematics reads.
struct BondBatchInput {
  const Index* i;
  const Index* j;
  const Vec3<double>* x;
  const Vec3<double>* v;
  const Vec3<double>* w;
  const double* branch;
  const double* length0;
  const Vec3<double>* shear;
  double dt;
  const Index* list = nullptr;  // bond k of the batch is list[k] (nullptr: k itself)
  // A particle index from halo_from on is row (index - halo_from) of the
  // halo columns (a team executor's copies of other threads' particles;
  // read by the kinematics_halo kernel only).
  Index halo_from = ~Index(0);
  const Vec3<double>* halo_x = nullptr;
  const Vec3<double>* halo_v = nullptr;
  const Vec3<double>* halo_w = nullptr;
};

#if defined(BDEM_HAS_LANES)

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // (see pair_kinematics_lanes)
// Bonds b .. b + n (1 <= n <= 16; or list[b .. b + n)) into slots 0 .. n;
// lanes past n repeat the last bond (computed, never used). Halo: particle
// indices j (and i, with HaloI) may name halo rows (BondBatchInput::halo_from).
template <class L, bool Halo = false, bool HaloI = true>
inline void bond_batch_kinematics(const BondBatchInput& in, std::size_t b, std::size_t n,
                                  BondBatch& out) {
  constexpr int W = L::width;
  for (std::size_t q = 0; q < n; q += W) {
    PairInput pair[W];
    std::size_t bond_of[W];
    for (int l = 0; l < W; ++l) {
      const std::size_t k = b + std::min(q + std::size_t(l), n - 1);
      const std::size_t c = in.list ? std::size_t(in.list[k]) : k;
      const Index i = in.i[c], j = in.j[c];
      bond_of[l] = c;
      if constexpr (Halo) {
        const bool hi = HaloI && i >= in.halo_from, hj = j >= in.halo_from;
        const std::size_t ri = hi ? i - in.halo_from : i, rj = hj ? j - in.halo_from : j;
        pair[l] = {(hi ? in.halo_x : in.x) + ri, (hj ? in.halo_x : in.x) + rj,
                   (hi ? in.halo_v : in.v) + ri, (hj ? in.halo_v : in.v) + rj,
                   (hi ? in.halo_w : in.w) + ri, (hj ? in.halo_w : in.w) + rj};
      } else {
        pair[l] = {&in.x[i], &in.x[j], &in.v[i], &in.v[j], &in.w[i], &in.w[j]};
      }
    }
    auto bond = [&](int l) { return bond_of[l]; };
    // (W consecutive bonds: vector loads of their rows)
    const bool rows = !in.list && q + W <= n;
    L u[3];
    if (rows) L::load3(in.shear[b + q].data(), u);
    else
      for (int k = 0; k < 3; ++k) u[k] = L::make([&](int l) { return in.shear[bond(l)][k]; });
    const L fraction_i = rows ? L::load(in.branch + b + q)
                              : L::make([&](int l) { return in.branch[bond(l)]; });
    PairFrameLanes<L> f;
    pair_kinematics_lanes<L>(pair, fraction_i, in.dt, u, f);
    const L l0 = rows ? L::load(in.length0 + b + q)
                      : L::make([&](int l) { return in.length0[bond(l)]; });
    f.distance.store(&out.distance[q]);
    l0.store(&out.length0[q]);
    ((f.distance - l0) / l0).store(&out.strain_normal[q]);
    for (int k = 0; k < 3; ++k) {
      f.normal[k].store(&out.normal[k][q]);
      f.arm_i[k].store(&out.arm_i[k][q]);
      f.arm_j[k].store(&out.arm_j[k][q]);
      f.relative_velocity[k].store(&out.relative_velocity[k][q]);
      (u[k] / l0).store(&out.strain_shear[k][q]);
    }
  }
}

// force_j = -area (sigma_n n + tau); torques arm x force_j (as Eigen's cross).
template <class L>
inline void bond_batch_forces(BondBatch& out, std::size_t n) {
  constexpr int W = L::width;
  for (std::size_t q = 0; q < n; q += W) {
    const L minus_area = L::load(&out.minus_area[q]);
    const L sn = L::load(&out.stress_normal[q]);
    L fc[3], aj[3], ai[3];
    for (int k = 0; k < 3; ++k) {
      fc[k] = minus_area * (sn * L::load(&out.normal[k][q]) + L::load(&out.stress_shear[k][q]));
      aj[k] = L::load(&out.arm_j[k][q]);
      ai[k] = L::load(&out.arm_i[k][q]);
      fc[k].store(&out.force[k][q]);
    }
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      (aj[k1] * fc[k2] - aj[k2] * fc[k1]).store(&out.torque_j[k][q]);
      (ai[k1] * fc[k2] - ai[k2] * fc[k1]).store(&out.torque_i[k][q]);
    }
    const L l0 = L::load(&out.length0[q]);
    for (int k = 0; k < 3; ++k) (L::load(&out.strain_shear[k][q]) * l0).store(&out.shear_displacement[k][q]);
    L rv[3];
    for (int k = 0; k < 3; ++k) rv[k] = L::load(&out.relative_velocity[k][q]);
    ((fc[0] * rv[0] + fc[1] * rv[1]) + fc[2] * rv[2]).store(&out.power[q]);
    (sn * L::load(&out.area[q])).store(&out.normal_force[q]);
  }
}

#pragma GCC diagnostic pop

// The kernels of one width, compiled for its instruction set (a target
// attribute takes a literal, hence the macro).
#define BDEM_BOND_BATCH_KERNELS(W, isa)                                                        \
  BDEM_LANES_KERNEL(isa)                                                                       \
  inline void bond_batch_kinematics_##W(const BondBatchInput& in, std::size_t b, std::size_t n, \
                                        BondBatch& out) {                                      \
    bond_batch_kinematics<Lanes<W>>(in, b, n, out);                                            \
  }                                                                                            \
  BDEM_LANES_KERNEL(isa)                                                                       \
  inline void bond_batch_kinematics_halo_##W(const BondBatchInput& in, std::size_t b,           \
                                             std::size_t n, BondBatch& out) {                  \
    bond_batch_kinematics<Lanes<W>, true>(in, b, n, out);                                      \
  }                                                                                            \
  BDEM_LANES_KERNEL(isa)                                                                       \
  inline void bond_batch_kinematics_halo_j_##W(const BondBatchInput& in, std::size_t b,         \
                                               std::size_t n, BondBatch& out) {                \
    bond_batch_kinematics<Lanes<W>, true, false>(in, b, n, out);                               \
  }                                                                                            \
  BDEM_LANES_KERNEL(isa) inline void bond_batch_forces_##W(BondBatch& out, std::size_t n) {    \
    bond_batch_forces<Lanes<W>>(out, n);                                                       \
  }
BDEM_BOND_BATCH_KERNELS(2, "sse2")
#if defined(BDEM_HAS_WIDE_LANES)
BDEM_BOND_BATCH_KERNELS(4, "avx")
BDEM_BOND_BATCH_KERNELS(8, "avx512f")
#endif
#undef BDEM_BOND_BATCH_KERNELS

#endif

// A bond law's optional vector path for the common case of a batch (the
// default: none). A specialisation (e.g. laws/cyclic_damage_bond_lanes.hpp)
// gives a Table of per-pair constants built once from the pair parameters,
// and kernel(width, table): a function that, for slots 0 .. n of a batch of
// bonds b .. b + n (or list[b .. b + n)) with the strains of the
// kinematics, writes stress_normal, stress_shear and damage and the state
// rows of the bonds it evaluates (LaneRow: the hot part of a split state,
// core/law_state_column.hpp), and returns the slots it did not evaluate
// (bit q: slot q), which the caller passes to the scalar respond(). It must do the scalar operations bit for bit;
// nullptr when it cannot serve these parameters or this width. A
// specialisation says `vector_path = true` (laws/concepts.hpp,
// BondLawLanesFor); a law with moments has none (the lanes write no moments).
template <class Law>
struct BondLawLanes {
  static constexpr bool vector_path = false;
  struct Table {};
  using Kernel = unsigned (*)(const Table&, const PairIndex* pair, LaneRow<typename Law::State>* state,
                              const Index* list, std::size_t b, std::size_t n, BondBatch& t);
  template <class Params>
  static Table table(const std::vector<Params>&) {
    return {};
  }
  static Kernel kernel(unsigned, const Table&) { return nullptr; }
};

struct BondBatchKernels {
  void (*kinematics)(const BondBatchInput&, std::size_t, std::size_t, BondBatch&) = nullptr;
  void (*forces)(BondBatch&, std::size_t) = nullptr;
  unsigned width = 1;  // 1: none (the caller's scalar path)
  // (i and j may name halo rows; only j)
  void (*kinematics_halo)(const BondBatchInput&, std::size_t, std::size_t, BondBatch&) = nullptr;
  void (*kinematics_halo_j)(const BondBatchInput&, std::size_t, std::size_t, BondBatch&) = nullptr;
};

// The kernels of `width` lanes (0: the widest this machine runs; 1: none).
inline BondBatchKernels bond_batch_kernels(unsigned width) {
  if (width == 0) width = widest_vector_width();
  require(vector_width_supported(width), "vector_width", width,
          detail::concat("is not run by this machine or build (widest: ", widest_vector_width(),
                         "; 1, 2, 4 or 8 lanes of doubles)"));
#if defined(BDEM_HAS_LANES)
  switch (width) {
    case 2:
      return {&bond_batch_kinematics_2, &bond_batch_forces_2, 2, &bond_batch_kinematics_halo_2,
              &bond_batch_kinematics_halo_j_2};
#if defined(BDEM_HAS_WIDE_LANES)
    case 4:
      return {&bond_batch_kinematics_4, &bond_batch_forces_4, 4, &bond_batch_kinematics_halo_4,
              &bond_batch_kinematics_halo_j_4};
    case 8:
      return {&bond_batch_kinematics_8, &bond_batch_forces_8, 8, &bond_batch_kinematics_halo_8,
              &bond_batch_kinematics_halo_j_8};
#endif
    default: break;
  }
#endif
  return {};
}

}  // namespace bdem
