#pragma once
// bench_step --force-breaks: breakage on demand, for timing the step that
// breaks bonds at any sample size (a large sample takes hours to load past
// its peak). ForcedBreaks::prime picks intact bonds at random (a fixed
// seed: the same picks for the same store) and puts each one's history
// where the next evaluation of CyclicDamageBond breaks it; the step then
// runs the engine's own breakage path (the crack record, the crack face or
// the removal, the compaction, the teams' rebuilds). The law is unchanged.
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/simulation.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

namespace bench {

// The store as it stands: with dead rows (engines that mask removed bonds'
// rows until a compaction, whose const bonds() compacts them), or bonds().
template <class Sim>
const typename Sim::Bonds& stored_bonds(const Sim& sim) {
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
  return sim.stored_bonds();
#else
  return sim.bonds();
#endif
}
template <class Bonds>
bool dead_row(const Bonds& B, std::size_t b) {
#if defined(BDEM_SIMULATION_HAS_DEAD_BOND_ROWS)
  return B.is_dead(b);
#else
  return (void)B, (void)b, false;
#endif
}

// A bond's cohesion spent in shear: its largest cohesive shear strain past
// full softening (linear: one softening scale past gamma_0; exponential:
// 800 scales, where exp(-x) is 0 in double), so D_s = 1 and
// xi = (1 - C_t)(1 - D_s) = 0 <= break_tolerance, and the next evaluation
// breaks the bond (mode shear; with crack faces its pair goes on as a crack
// face from that step). Shear, not tension: a tensile history past full
// softening also sets the residual opening ep_t (tension_residual_opening)
// far beyond the bond's strain, and its crack face would start deep in
// compression. Returns whether the next evaluation breaks the bond.
template <class S>
bool exhaust_shear_cohesion(const typename bdem::CyclicDamageBond<S>::Params& p,
                            typename bdem::CyclicDamageBond<S>::State& s) {
  using Law = bdem::CyclicDamageBond<S>;
  if (s.faces != S(0)) return false;  // (already broken: a crack face)
  const S past = p.softening == bdem::SofteningShape::linear ? S(1) : S(800);
  s.kappa_s = std::max(s.kappa_s, p.gamma_0() + past * p.shear_softening);
  s.D_s = std::max(s.D_s, S(1) - Law::cohesion_fraction(p, s.kappa_s));
  return (S(1) - s.C_t) * (S(1) - s.D_s) <= p.break_tolerance;
}

template <class Sim>
class ForcedBreaks {
public:
  using S = typename Sim::Scalar;
  using Bonds = typename Sim::Bonds;

  explicit ForcedBreaks(std::uint64_t seed) : rng_(seed) {}

  // Primes `count` intact bonds of `sim` to break in its next step and
  // returns their ids (BondStore::id). The store is edited in place as it
  // stands (stored_bonds(): the dead rows of removed bonds stay, and are
  // not picked): the mutable bonds() tells the executors that rows
  // changed, and the const one compacts dead rows, so a team would rebuild
  // its incidence or routes in the next step (O(bonds), on one thread),
  // work that a bond breaking in its law does not cause. Only law histories change here, and every executor
  // reads them from the store in the next step, but for the owned team's
  // ghosts (its threads' copies of bonds with a particle another thread
  // owns, renewed with the routes): so only bonds no thread ghosts under
  // the current split are picked.
  std::vector<bdem::Index> prime(Sim& sim, std::size_t count, int threads) {
    auto& B = const_cast<Bonds&>(stored_bonds(sim));
    const std::size_t nb = B.size();
    const std::vector<std::size_t> split = owned_split(sim, threads, nb);
    std::vector<bdem::Index> ids;
    std::unordered_set<std::size_t> picked;
    std::uniform_int_distribution<std::size_t> row(0, nb == 0 ? 0 : nb - 1);
    for (std::size_t tries = 0; ids.size() < count; ++tries) {
      if (nb == 0 || tries > 1000 * (count + 10))
        throw std::runtime_error("--force-breaks: too few intact bonds to pick from");
      const std::size_t b = row(rng_);
      if (picked.count(b) || dead_row(B, b) || std::as_const(B).state[b].faces != S(0) || ghosted(B, split, b))
        continue;
      const auto& p = sim.table().bond(B.pair[b]);
      if (!bdem::with_state(B.state, b, [&](auto& s) { return exhaust_shear_cohesion<S>(p, s); }))
        throw std::runtime_error("--force-breaks: a primed bond would not break");
      picked.insert(b);
      ids.push_back(B.id[b]);
    }
    return ids;
  }

private:
  // The owned team's split (bond blocks per thread) when it fits the
  // store; empty otherwise (one thread, or rows changed since: the next
  // owned step rebuilds its routes, ghosts included, from the store).
  static std::vector<std::size_t> owned_split(const Sim& sim, int threads, std::size_t nb) {
    if (threads <= 1) return {};
    const auto& q = sim.owned_split();
    if (q.size() != std::size_t(threads) + 1 || q.back() != bdem::block_count(nb)) return {};
    return q;
  }
  // Whether another thread evaluates bond b as a ghost: thread t owns the
  // bonds of its blocks [q[t], q[t + 1]) and the particles from the i of
  // its first bond to the i of the next thread's first (OwnedRoutes).
  static bool ghosted(const Bonds& B, const std::vector<std::size_t>& q, std::size_t b) {
    if (q.empty()) return false;
    const std::size_t T = q.size() - 1;
    auto first_i = [&](std::size_t t) { return std::size_t(B.i[q[t] * bdem::reduction_block]); };
    auto owner_of = [&](std::size_t p) {
      std::size_t t = 0;
      while (t + 1 < T && p >= first_i(t + 1)) ++t;
      return t;
    };
    std::size_t t = 0;
    while (t + 1 < T && b >= q[t + 1] * bdem::reduction_block) ++t;
    return owner_of(B.i[b]) != t || owner_of(B.j[b]) != t;
  }

  std::mt19937_64 rng_;
};

}  // namespace bench
