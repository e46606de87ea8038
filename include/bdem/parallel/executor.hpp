#pragma once
// The force pass as a policy (DESIGN.md, Shape): an executor runs one
// step's forces, boundaries and integration, in that order, on the parts
// the Simulation hands it (ForcePassParts). Three executors:
//   SerialScatter (serial_scatter.hpp)  one thread, each bond adds its force
//                                       straight into the particle arrays;
//   GatherTeam (gather_team.hpp)        bonds and contacts write per-item
//                                       rows, then every particle sums its own;
//   OwnedTeam (owned_team.hpp)          each thread adds every force on the
//                                       particles it owns, in bond order.
// All three make the same additions in the same order, so every result is
// bit-identical for any executor and thread count. ForcePass
// (force_pass.hpp) picks one per step from SimulationSettings::force_scheme.
// The stores, the laws and the boundaries know nothing of threads.
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/engine/bond_pass.hpp>
#include <bdem/engine/breakage.hpp>
#include <bdem/engine/contact_pass.hpp>
#include <bdem/engine/force_rows.hpp>
#include <bdem/engine/ledger.hpp>
#include <bdem/engine/phase_timer.hpp>
#include <bdem/engine/settings.hpp>
#include <bdem/engine/time_step_control.hpp>
#include <bdem/integrate/concepts.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

// The boundaries of a step, called back into the engine (not owned): the
// runs of those that act particle by particle (Simulation::Boundary), then
// every boundary's apply(), in order, on one thread.
struct BoundaryCalls {
  void* engine = nullptr;
  void (*apply)(void* engine) = nullptr;
  void (*prepare_runs)(void* engine, std::size_t runs) = nullptr;
  void (*apply_run)(void* engine, std::size_t run, std::size_t k0, std::size_t k1) = nullptr;
  bool runs = false;       // some boundary acts in runs
  bool sums_only = false;  // every boundary acts in runs, and its apply() then only sums them

  // The calls of sim's boundaries (Sim::boundaries(): its Boundary list, in order).
  template <class Sim>
  static BoundaryCalls of(Sim& sim) {
    BoundaryCalls c{&sim};
    c.apply = [](void* e) {
      Sim& s = *static_cast<Sim*>(e);
      for (auto& b : s.boundaries()) b.apply(s);
    };
    c.prepare_runs = [](void* e, std::size_t runs) {
      Sim& s = *static_cast<Sim*>(e);
      for (auto& b : s.boundaries())
        if (b.apply_run) b.prepare_runs(s, runs);
    };
    c.apply_run = [](void* e, std::size_t run, std::size_t k0, std::size_t k1) {
      Sim& s = *static_cast<Sim*>(e);
      for (auto& b : s.boundaries())
        if (b.apply_run) b.apply_run(s, run, k0, k1);
    };
    const auto& list = sim.boundaries();
    c.runs = std::any_of(list.begin(), list.end(), [](const auto& b) { return bool(b.apply_run); });
    c.sums_only = std::all_of(list.begin(), list.end(), [](const auto& b) { return b.apply_run && b.sums_only; });
    return c;
  }
};

// What an executor works on for one step, and the engine-side operations
// every executor shares (the bond and contact passes, the books, breakage).
template <class Model>
struct ForcePassParts {
  using S = typename Model::Scalar;
  using BondLaw = typename Model::BondLaw;
  using ContactLaw = typename Model::ContactLaw;
  using Integrator = typename Model::Integrator;
  using Bonds = BondStore<S, typename BondLaw::State>;
  using Table = PhaseTable<typename BondLaw::Params, typename ContactLaw::Params>;

  ParticleStore<S>& particles;
  Bonds& bonds;
  ContactStore<S>& contacts;
  const Table& table;
  BondPass<BondLaw>& bond_pass;
  ContactPass<ContactLaw>& contact_pass;
  Breakage<S>& breakage;
  EnergyLedger<S>& energy;
  TimeStepControl<S>& time_step;
  std::uint64_t& bond_rows;  // changes whenever bond rows are added, removed or moved
  bool& bond_energy_stale;
  BoundaryCalls boundaries;
  PhaseTimes* times = nullptr;  // (timing off)
  std::uint64_t step = 0;       // steps done before this one
  S time = S(0);
  int threads = 1;
  IntegratorSettings<S> integ{};

  S dt() const { return time_step.dt(); }

  template <BondDelivery Pass>
  void bond_block(std::size_t b0, std::size_t b1, S* partial, std::vector<PendingBreak<S>>& broken,
                  const BondPassTarget<S>& to = {}, Bonds* store = nullptr) {
    bond_pass.template block<Pass>(particles, store ? *store : bonds, dt(), b0, b1, partial, broken,
                                   to);
  }
  template <bool Direct>
  void contact_block(const Index* list, std::size_t a0, std::size_t a1, const ForceRows<S>& to = {}) {
    contact_pass.template block<Direct>(particles, contacts, dt(), list, a0, a1, to);
  }
  // The active contacts, rebuilt if stale; true when they were.
  bool refresh_contacts() {
    return contact_pass.refresh(contacts, [this](Index a, Index b) {
      return table.pair(particles.phase[a], particles.phase[b]);
    });
  }
  // The books of the bond blocks (their power) and of the contacts.
  void book_bonds(std::size_t blocks) {
    energy.bond_work += bond_pass.power(blocks) * dt();
    bond_energy_stale = true;
  }
  void book_contacts() { contact_pass.sum_energy(energy); }
  // The crack record of the step's breakages, and the contacts they free.
  void record_breakage() {
    // (a freed candidate joins the active list in place: ContactPass::activate)
    breakage.record(bonds, contacts, particles, step, time, [this](std::size_t c) {
      contact_pass.activate(contacts, c, [this](Index a, Index b) {
        return table.pair(particles.phase[a], particles.phase[b]);
      });
    });
  }
  // The rows of the removed bonds die (after record_breakage): masked where
  // they stand, compacted by the Simulation later (no row moves here).
  void compact_breakage() {
    time_step.bonds_broke();
    breakage.remove(bonds);
  }
};

// An executor of the force pass: step() clears and computes the forces of
// the bonds and contacts, records breakage, runs the boundaries and
// advances the particles by one step, and says what the integrator did.
template <class E, class Model>
concept ForcePassExecutor = requires(E& e, ForcePassParts<Model>& parts, PhaseClock& clock) {
  { e.step(parts, clock) } -> std::same_as<StepReport<typename Model::Scalar>>;
};

}  // namespace bdem
