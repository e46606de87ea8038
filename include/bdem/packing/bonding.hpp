#pragma once
// Cohesive bonds by the proximity rule of Sinaie et al. (2018), Eq. 1:
//     |d_ij| / (r_i + r_j) <= 1 + gamma,   gamma > 0,
// created once, only for phase pairs the PhaseTable bonds (in the concrete
// table: mortar-mortar and aggregate-mortar, never aggregate-aggregate).
// Geometry (MODEL.md 2.2): L0 = |d_ij|, r_b = lambda_b min(r_i, r_j),
// A = pi r_b^2; the contact point divides d_ij in the ratio r_i : r_j.
#include <bdem/core/bonds.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/search/concepts.hpp>

namespace bdem {

template <class S>
struct BondingRule {
  S gamma = S(0.1);     // interaction range of Eq. 1, > 0
  S lambda_b = S(1);    // bond radius / smaller particle radius, > 0

  void validate() const {
    require_positive(gamma, "bonding gamma");
    require_positive(lambda_b, "bonding lambda_b");
  }
};

// Adds a bond for every pair within Eq. 1 that the table bonds; returns
// the number created. `search` is any NeighbourSearch policy.
template <class S, class State, class BondParams, class ContactParams, NeighbourSearch Search>
std::size_t create_bonds(const ParticleStore<S>& particles,
                         const PhaseTable<BondParams, ContactParams>& table,
                         const BondingRule<S>& rule, Search& search, BondStore<S, State>& bonds) {
  rule.validate();
  for (std::size_t p = 0; p < particles.size(); ++p) table.check(particles.phase[p]);
  PairList pairs;
  search.find_pairs(std::span<const Vec3<S>>(particles.position),
                    std::span<const S>(particles.radius), S(1) + rule.gamma, S(0), pairs);
  std::size_t created = 0;
  for (std::size_t a = 0; a < pairs.rows(); ++a) {
    for (Index k = pairs.offsets[a]; k < pairs.offsets[a + 1]; ++k) {
      const Index b = pairs.neighbours[k];
      const PairIndex pk = table.pair(particles.phase[a], particles.phase[b]);
      if (!table.bonded(pk)) continue;
      const S ra = particles.radius[a], rb = particles.radius[b];
      const S l0 = (particles.position[b] - particles.position[a]).norm();
      const S r_bond = rule.lambda_b * std::min(ra, rb);
      bonds.add(Index(a), b, pk, l0, pi<S> * r_bond * r_bond, ra / (ra + rb));
      ++created;
    }
  }
  return created;
}

}  // namespace bdem
