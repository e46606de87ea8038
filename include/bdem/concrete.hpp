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

// Micro-parameters of the concrete model (SI units).
struct ConcreteParameters {
  CyclicDamageBond<double>::Params mortar;   // MM bonds
  CyclicDamageBond<double>::Params itz;      // aggregate-mortar bonds (ITZ)
  LinearContact<double>::Params contact{30e9, 0.3, 0.5};   // particle-particle
  LinearContact<double>::Params platen{30e9, 0.3, 0.1};    // particle-platen
  BondingRule<double> bonding{0.3, 1.0};
  double aggregate_density = 2650;   // [kg/m^3]
  double mortar_density = 2200;      // [kg/m^3]

  void validate() const {
    mortar.validate("mortar bond");
    itz.validate("ITZ bond");
    contact.validate("contact");
    platen.validate("platen contact");
    bonding.validate();
    require_positive(aggregate_density, "aggregate_density");
    require_positive(mortar_density, "mortar_density");
  }
};

// Phase 0 aggregate, phase 1 mortar: the phase order of packing files.
inline ConcreteTable make_concrete_table(const ConcreteParameters& p) {
  p.validate();
  ConcreteTable table({"aggregate", "mortar"});
  table.set_no_bond(0, 0);
  table.set_bond(0, 1, p.itz);
  table.set_bond(1, 1, p.mortar);
  table.set_contact_all(p.contact);
  return table;
}

// Particles of a packing with the density of their phase. The packing's
// phase names must be aggregate and mortar (in any order).
template <class S>
ParticleStore<double> concrete_particles(const Packing<S>& packing, const ConcreteParameters& p) {
  const PhaseId aggregate = packing.phase_id("aggregate"), mortar = packing.phase_id("mortar");
  ParticleStore<double> particles;
  particles.reserve(packing.size());
  for (std::size_t k = 0; k < packing.size(); ++k) {
    const PhaseId ph = packing.phase[k];
    require(ph == aggregate || ph == mortar, detail::concat("packing particle ", k, " phase"), ph,
            "the concrete model has the phases aggregate and mortar only");
    particles.add(packing.position[k].template cast<double>(), double(packing.radius[k]),
                  ph == aggregate ? p.aggregate_density : p.mortar_density,
                  ph == aggregate ? PhaseId(0) : PhaseId(1));
  }
  return particles;
}

}  // namespace bdem
