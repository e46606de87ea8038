#pragma once
// The multi-phase concrete model of Sinaie, Ngo & Nguyen (2018) as one
// instance of the generic engine (MODEL.md 2): phases aggregate and mortar;
// mortar-mortar (MM) and aggregate-mortar (ITZ) bonds with the cyclic
// damage law, aggregate-aggregate pairs in contact only; linear contacts
// with Coulomb friction; the hierarchical cell grid for contacts.
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/integrate/leapfrog.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/linear_contact.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/packing/packing.hpp>
#include <bdem/search/cell_grid.hpp>
#include <bdem/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace bdem {

struct ConcreteModel {
  using Scalar = double;
  using BondLaw = CyclicDamageBond<double>;
  using ContactLaw = LinearContact<double>;
  using NeighbourSearch = CellGridSearch<double>;
  using Integrator = Leapfrog<double>;
};

using ConcreteTable = PhaseTable<ConcreteModel::BondLaw::Params, ConcreteModel::ContactLaw::Params>;
using ConcreteSimulation = Simulation<ConcreteModel>;

// End caps (capped specimen ends, as ASTM C617 prepares them for testing):
// the mortar particles whose centre lies within `depth` of either end face
// of the sample form a third phase, "cap", bonded like mortar (cap-cap,
// cap-mortar) or like the ITZ (cap-aggregate) with the strengths (sigma_t,
// sigma_c, cohesion) times `strength_factor`; stiffness and softening
// unchanged. Why: against a flat platen the packing's end layers are looser
// (wall effect: solid fraction 0.52-0.56 in the outer 5 mm against 0.62-0.66
// inside, docs/RESULTS.md), so without caps every sample fails in the layer
// under a platen. YADE's uniaxial tests clamp the same layers (2.2 radii)
// for the same reason. depth 0: no caps, two phases.
struct EndCaps {
  double depth = 0;              // [m] from each end face; 0: no caps
  double strength_factor = 10;   // cap bond strengths / the strengths of the bonds they replace

  bool enabled() const { return depth > 0; }
  void validate() const {
    require_non_negative(depth, "caps depth");
    require(std::isfinite(strength_factor) && strength_factor >= 1, "caps strength_factor",
            strength_factor, "must be a finite number >= 1 (caps must not be weaker than the sample)");
  }
  // Bond parameters of a cap bond that stands in for a `bulk` bond.
  template <class Params>
  Params cap_bond(Params bulk) const {
    bulk.sigma_t *= strength_factor;
    bulk.sigma_c *= strength_factor;
    bulk.cohesion *= strength_factor;
    return bulk;
  }
};

// Micro-parameters of the concrete model (SI units).
struct ConcreteParameters {
  CyclicDamageBond<double>::Params mortar;   // MM bonds
  CyclicDamageBond<double>::Params itz;      // aggregate-mortar bonds (ITZ)
  LinearContact<double>::Params contact{30e9, 0.3, 0.5};   // particle-particle
  LinearContact<double>::Params platen{30e9, 0.3, 0.1};    // particle-platen
  BondingRule<double> bonding{0.3, 1.0};
  double aggregate_density = 2650;   // [kg/m^3]
  double mortar_density = 2200;      // [kg/m^3]
  EndCaps caps;                      // off by default (depth 0)

  void validate() const {
    mortar.validate("mortar bond");
    itz.validate("ITZ bond");
    contact.validate("contact");
    platen.validate("platen contact");
    bonding.validate();
    require_positive(aggregate_density, "aggregate_density");
    require_positive(mortar_density, "mortar_density");
    caps.validate();
  }
};

// Phase 0 aggregate, phase 1 mortar (the phase order of packing files),
// phase 2 cap when p.caps is enabled.
inline constexpr PhaseId concrete_cap_phase = 2;

inline ConcreteTable make_concrete_table(const ConcreteParameters& p) {
  p.validate();
  ConcreteTable table(p.caps.enabled() ? std::vector<std::string>{"aggregate", "mortar", "cap"}
                                       : std::vector<std::string>{"aggregate", "mortar"});
  table.set_no_bond(0, 0);
  table.set_bond(0, 1, p.itz);
  table.set_bond(1, 1, p.mortar);
  if (p.caps.enabled()) {
    table.set_bond(0, concrete_cap_phase, p.caps.cap_bond(p.itz));
    table.set_bond(1, concrete_cap_phase, p.caps.cap_bond(p.mortar));
    table.set_bond(concrete_cap_phase, concrete_cap_phase, p.caps.cap_bond(p.mortar));
  }
  table.set_contact_all(p.contact);
  return table;
}

// Particles of a packing with the density of their phase; mortar particles
// in the end caps (p.caps) take the cap phase. The packing's phase names
// must be aggregate and mortar (in any order).
template <class S>
ParticleStore<double> concrete_particles(const Packing<S>& packing, const ConcreteParameters& p) {
  p.caps.validate();
  const PhaseId aggregate = packing.phase_id("aggregate"), mortar = packing.phase_id("mortar");
  // End faces: the sample's extent along z (where the platens will touch).
  double z_low = std::numeric_limits<double>::infinity(), z_high = -z_low;
  for (std::size_t k = 0; k < packing.size(); ++k) {
    z_low = std::min(z_low, double(packing.position[k].z() - packing.radius[k]));
    z_high = std::max(z_high, double(packing.position[k].z() + packing.radius[k]));
  }
  if (p.caps.enabled())
    require(2 * p.caps.depth < z_high - z_low, "caps depth", p.caps.depth,
            detail::concat("the two caps must leave a sample between them (height ", z_high - z_low, " m)"));
  ParticleStore<double> particles;
  particles.reserve(packing.size());
  for (std::size_t k = 0; k < packing.size(); ++k) {
    const PhaseId ph = packing.phase[k];
    require(ph == aggregate || ph == mortar, detail::concat("packing particle ", k, " phase"), ph,
            "the concrete model has the phases aggregate and mortar only");
    const double z = double(packing.position[k].z());
    const bool cap = p.caps.enabled() && ph == mortar &&
                     (z - z_low <= p.caps.depth || z_high - z <= p.caps.depth);
    particles.add(packing.position[k].template cast<double>(), double(packing.radius[k]),
                  ph == aggregate ? p.aggregate_density : p.mortar_density,
                  ph == aggregate ? PhaseId(0) : (cap ? concrete_cap_phase : PhaseId(1)));
  }
  return particles;
}

}  // namespace bdem
