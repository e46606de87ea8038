#pragma once
// One row of the stress-strain record (curve.csv): the rig's measurements,
// bond counts per phase pair and failure mode, and the energy books
// (MODEL.md 3-4; compression positive).
#include <bdem/laws/concepts.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace bdem {

struct CurveRow {
  std::uint64_t step = 0;
  double time = 0;
  std::size_t segment = 0, cycle = 0;
  double strain = 0, stress = 0, lateral_strain = 0;
  std::size_t intact_bonds = 0;
  std::vector<std::size_t> broken;  // per (pair, mode): index pair * 3 + (mode - 1)
  std::size_t contacts = 0;
  double kinetic = 0;
  double quasi_static = 0;  // kinetic / elastic energy
  double external_work = 0, bond_stored = 0, contact_stored = 0;
  double damage_dissipated = 0, friction_dissipated = 0, damping_dissipated = 0;
  double balance_error = 0;
  // Of damage_dissipated (all that the bonds dissipate): the work on plastic
  // strains and on slip, where the law keeps them (bond_dissipation_split).
  double bond_plastic_dissipated = 0, bond_slip_dissipated = 0;

  // Checkpoints (io/checkpoint.hpp): the rows recorded so far travel with
  // the state, at full precision (cycles.csv is recomputed from them).
  template <class Archive>
  void checkpoint(Archive& a) {
    a(step); a(time); a(segment); a(cycle); a(strain); a(stress); a(lateral_strain);
    a(intact_bonds); a(broken); a(contacts); a(kinetic); a(quasi_static); a(external_work);
    a(bond_stored); a(contact_stored); a(damage_dissipated); a(friction_dissipated);
    a(damping_dissipated); a(balance_error); a(bond_plastic_dissipated); a(bond_slip_dissipated);
  }
};

// Counts broken bonds per (pair, mode) incrementally from the crack record.
class BrokenBondCounter {
public:
  explicit BrokenBondCounter(std::size_t pairs) : counts_(pairs * 3, 0) {}
  template <class Broken>
  const std::vector<std::size_t>& update(const std::vector<Broken>& broken) {
    for (; seen_ < broken.size(); ++seen_) {
      const auto mode = std::size_t(broken[seen_].mode);
      if (mode >= 1 && mode <= 3) ++counts_[broken[seen_].pair * 3 + mode - 1];
    }
    return counts_;
  }
  const std::vector<std::size_t>& counts() const { return counts_; }
  template <class Archive>
  void checkpoint(Archive& a) {
    a(counts_);
    a(seen_);
  }

private:
  std::vector<std::size_t> counts_;
  std::size_t seen_ = 0;
};

// Column names of curve.csv; `pair_names` from the PhaseTable.
inline std::vector<std::string> curve_columns(const std::vector<std::string>& pair_names) {
  std::vector<std::string> c{"step", "time", "segment", "cycle", "strain", "stress",
                             "lateral_strain", "intact_bonds"};
  for (const auto& pair : pair_names)
    for (const char* mode : {"tension", "shear", "mixed"})
      c.push_back("broken_" + pair + "_" + mode);
  for (const char* name : {"contacts", "kinetic_energy", "quasi_static", "external_work",
                           "bond_energy", "contact_energy", "damage_dissipation",
                           "friction_dissipation", "damping_dissipation", "balance_error",
                           "bond_plastic_dissipation", "bond_slip_dissipation"})
    c.push_back(name);
  return c;
}

inline std::vector<double> curve_values(const CurveRow& r) {
  std::vector<double> v{double(r.step), r.time, double(r.segment), double(r.cycle),
                        r.strain, r.stress, r.lateral_strain, double(r.intact_bonds)};
  for (auto n : r.broken) v.push_back(double(n));
  for (double x : {double(r.contacts), r.kinetic, r.quasi_static, r.external_work, r.bond_stored,
                   r.contact_stored, r.damage_dissipated, r.friction_dissipated,
                   r.damping_dissipated, r.balance_error, r.bond_plastic_dissipated,
                   r.bond_slip_dissipated})
    v.push_back(x);
  return v;
}

// The bonds' dissipation on plastic strains and on slip [J], for a law whose
// state books them per unit volume (CyclicDamageBond); zeros otherwise.
// Rows still in the store only: a bond removed at breakage takes its share
// with it (with crack faces, none is removed).
template <class Sim>
std::pair<double, double> bond_dissipation_split(const Sim& sim) {
  using State = typename Sim::Bonds::LawState;
  double plastic = 0, slip = 0;
  if constexpr (requires(const State& s) { s.plastic_work; s.slip_work; }) {
    const auto& B = sim.bonds();
    for (std::size_t b = 0; b < B.size(); ++b) {
      const State s = B.state[b];
      const double volume = double(B.area[b] * B.length0[b]);
      plastic += volume * double(s.plastic_work);
      slip += volume * double(s.slip_work);
    }
  }
  return {plastic, slip};
}

template <class Sim>
CurveRow sample_curve(const Sim& sim, const CompressionRig<Sim>& rig, BrokenBondCounter& counter) {
  const auto& e = sim.energy();
  CurveRow r;
  r.step = sim.step_count();
  r.time = double(sim.time());
  r.segment = rig.segment();
  r.cycle = rig.cycle();
  r.strain = double(rig.strain());
  r.stress = double(rig.stress());
  r.lateral_strain = double(rig.lateral_strain());
  r.intact_bonds = sim.bonds().intact();
  r.broken = counter.update(sim.bonds().broken);
  r.contacts = sim.active_contacts();
  r.kinetic = double(e.kinetic);
  const double elastic = double(e.bond_stored + e.contact_stored + e.boundary_stored);
  r.quasi_static = elastic > 0 ? r.kinetic / elastic : 0.0;
  r.external_work = double(e.boundary_work + e.gravity_work);
  r.bond_stored = double(e.bond_stored);
  r.contact_stored = double(e.contact_stored + e.boundary_stored);
  r.damage_dissipated = double(e.bond_dissipated());
  r.friction_dissipated = double(e.friction_dissipated);
  r.damping_dissipated = double(e.damping_dissipated);
  r.balance_error = double(e.balance_error());
  std::tie(r.bond_plastic_dissipated, r.bond_slip_dissipated) = bond_dissipation_split(sim);
  return r;
}

}  // namespace bdem
