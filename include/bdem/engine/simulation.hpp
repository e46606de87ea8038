#pragma once
// Simulation<Model>: the one generic time loop (DESIGN.md, Shape). It knows
// no physics and no threads; it owns the stores and the parts of a step
// and runs them in order (step()):
//     search      contact candidates within the Verlet skin (engine/candidates.hpp),
//                 the time step (engine/time_step_control.hpp);
//     forces      the bond pass (engine/bond_pass.hpp), breakage
//                 (engine/breakage.hpp) and the contact pass (engine/contact_pass.hpp),
//     boundaries  Boundary::apply, in the order added,
//     integration Model::Integrator,
//                 these three by the force-pass executor the settings
//                 choose (parallel/force_pass.hpp: one-thread scatter,
//                 two-pass gather or owned team, the same bits);
//     observers   the books of the step (engine/ledger.hpp), then every observer due.
// The policies are bundled in Model:
//     struct Model {
//       using Scalar = double;
//       using BondLaw = bdem::LinearElasticBond<double>;
//       using ContactLaw = bdem::LinearContact<double>;
//       using NeighbourSearch = bdem::CellGridSearch<double>;
//       using Integrator = bdem::Leapfrog<double>;
//     };
// What each part is and where it lives: docs/ENGINE.md.
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/engine/reorder.hpp>
#include <bdem/engine/bond_pass.hpp>
#include <bdem/engine/breakage.hpp>
#include <bdem/engine/candidates.hpp>
#include <bdem/engine/checkpoint.hpp>
#include <bdem/engine/contact_pass.hpp>
#include <bdem/engine/guards.hpp>
#include <bdem/engine/ledger.hpp>
#include <bdem/engine/phase_timer.hpp>
#include <bdem/engine/settings.hpp>
#include <bdem/engine/time_step_control.hpp>
#include <bdem/integrate/time_step.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/parallel/force_pass.hpp>
#include <bdem/parallel/team_region.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace bdem {

template <SimulationModel Model>
class Simulation {
public:
  using Scalar = typename Model::Scalar;
  using S = Scalar;
  using BondLawType = typename Model::BondLaw;
  using ContactLawType = typename Model::ContactLaw;
  using SearchType = typename Model::NeighbourSearch;
  using IntegratorType = typename Model::Integrator;
  using Table = PhaseTable<typename BondLawType::Params, typename ContactLawType::Params>;
  using Bonds = BondStore<S, typename BondLawType::State>;
  using Contacts = ContactStore<S>;

  // A boundary adds forces after bonds and contacts, before the
  // integration; it may also add the stiffness it imposes on particles, for
  // the time-step estimate, and follow a particle reordering (new index k =
  // old order[k]); one that keeps particle indices and has no `reorder`
  // forbids reordering.
  struct Boundary {
    std::function<void(Simulation&)> apply;
    std::function<void(const Simulation&, std::vector<S>&)> add_stiffness = {};
    std::function<void(Simulation&, const std::vector<Index>&)> reorder = {};
    // Optional, for a boundary that acts particle by particle: that work in
    // runs of particles. prepare_runs(sim, runs) once, then apply_run(sim,
    // run, k0, k1) for runs [k0, k1) that ascend with `run` and cover the
    // particles (in any order, or at once), each once the forces on its
    // particles are complete; then apply(sim), which completes the step
    // from the runs' results. Any cut must give the same bits (the engine
    // cuts as it likes: one run, or one per thread of a team).
    std::function<void(Simulation&, std::size_t)> prepare_runs = {};
    std::function<void(Simulation&, std::size_t, std::size_t, std::size_t)> apply_run = {};
    // With runs: apply() then reads and writes no particle (it sums the
    // runs and moves the boundary), so it may run after the integration.
    bool sums_only = false;
  };

  // The team executors' knobs (parallel/), for tests and experiments: what
  // automatic chose for the steps a team could run (gather, owned or
  // direct: one thread; automatic while a trial runs), the split of the
  // owned pass (parallel/owned_routes.hpp; the results do not depend on it).
  ForceScheme team_scheme_chosen() const { return forces_.team_scheme_chosen(); }
  void set_owned_split(std::vector<std::size_t> split) { forces_.owned().set_split(std::move(split)); }
  const std::vector<std::size_t>& owned_split() const { return forces_.owned().split(); }
  static constexpr std::uint32_t owned_rebalance_interval = OwnedRoutes<S, Bonds>::rebalance_interval;
  static constexpr std::uint32_t scheme_trial_round = SchemeTrial::round,
                                 scheme_trial_rounds = SchemeTrial::rounds,
                                 scheme_retrial_interval = SchemeTrial::retrial_interval;
  // Lanes of the bond kernel in use (settings.vector_width resolved).
  unsigned vector_width() const { return bond_pass_.vector_width(); }

  Simulation(ParticleStore<S> particles, Table table, SimulationSettings<S> settings = {})
      : particles_(std::move(particles)), table_(std::move(table)), settings_(settings) {
    settings_.validate();
    table_.validate();
    for (std::size_t p = 0; p < particles_.size(); ++p) table_.check(particles_.phase[p]);
    if (settings_.mass_scaling != S(1))
      for (std::size_t p = 0; p < particles_.size(); ++p) {
        particles_.mass[p] *= settings_.mass_scaling;
        particles_.inertia[p] *= settings_.mass_scaling;
      }
    bond_pass_ = BondPass<BondLawType>(table_.bond_columns(), settings_.vector_width);
    contact_pass_ = ContactPass<ContactLawType>(table_.contact_columns());
    forces_ = ForcePass<Model>(settings_.force_scheme, settings_.team_rebalance);
    if (settings_.verlet_skin == S(0) && !particles_.empty())
      settings_.verlet_skin =
          S(0.1) * *std::min_element(particles_.radius.begin(), particles_.radius.end());
    particle_id_.resize(particles_.size());
    std::iota(particle_id_.begin(), particle_id_.end(), Index(0));
  }

  // Bonds by Eq. 1 (MODEL.md 2.1), once, before the first step.
  template <NeighbourSearch Search = SearchType>
  std::size_t create_bonds(const BondingRule<S>& rule, Search search = {}) {
    require(step_ == 0, "create_bonds at step", step_, "bonds are created once, before loading");
    const std::size_t n = bdem::create_bonds(particles_, table_, rule, search, bonds_);
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      require(bonds_.length0[b] > S(0), detail::concat("bond ", b, " length"), bonds_.length0[b],
              "particles at the same position cannot be bonded");
    candidates_.invalidate();
    ++bond_rows_;
    return n;
  }

  void add_boundary(Boundary boundary) {
    require(settings_.reorder_distance == S(0) || bool(boundary.reorder),
            "boundary reorder handler", 0,
            "settings.reorder_distance > 0 needs boundaries that follow a reordering");
    require(bool(boundary.prepare_runs) == bool(boundary.apply_run), "boundary runs", 0,
            "prepare_runs and apply_run come together (or neither)");
    boundaries_.push_back(std::move(boundary));
  }
  void add_boundary(std::function<void(Simulation&)> apply) {
    add_boundary(Boundary{std::move(apply), {}, [](Simulation&, const std::vector<Index>&) {}});
  }
  // The boundaries, in the order added.
  const std::vector<Boundary>& boundaries() const { return boundaries_; }
  // Called after every `every`-th step (and never more often).
  void add_observer(std::uint64_t every, std::function<void(const Simulation&)> observer) {
    require(every > 0, "observer interval", every, "must be >= 1");
    observers_.push_back({every, std::move(observer)});
  }

  // Critical time step estimate (integrate/time_step.hpp) with the bonds,
  // the current contacts and the boundaries (and, with
  // settings.adaptive_time_step, the candidates that may touch).
  S critical_time_step() const {
    std::vector<S> kt, kr;
    stiffness(kt, kr);
    return bdem::critical_time_step(particles_, kt, kr);
  }
  // Translational and rotational stiffness on each particle (time step).
  void stiffness(std::vector<S>& kt, std::vector<S>& kr) const {
    interaction_stiffness<BondLawType, ContactLawType>(
        particles_, bonds_, bond_pass_.params(), contacts_, contact_pass_.params(),
        [this](Index a, Index b) { return pair_of(a, b); }, settings_.adaptive_time_step,
        settings_.verlet_skin, kt, kr);
    for (const auto& boundary : boundaries_)
      if (boundary.add_stiffness) boundary.add_stiffness(*this, kt);
  }
  // Mass added by settings.time_step_target, over the sample's mass.
  S added_mass_fraction() const { return time_step_.added_mass_fraction(); }
  // Forces a time step; above the critical estimate it is refused.
  void set_time_step(S dt) {
    require_positive(dt, "time step");
    time_step_.force(dt, critical_time_step());
  }
  // The step in use (chosen as safety x critical at the first step if not forced).
  S time_step() {
    if (!time_step_.chosen()) choose_time_step();
    return time_step_.dt();
  }

  // One step, in the order of the step.
  void step() {
    compact_if_due();
    PhaseClock clock(timing_ ? &times_ : nullptr);
    if (!candidates_.valid() || needs_rebuild()) rebuild_candidates();      // search
    if (!time_step_.chosen()) choose_time_step();
    clock.lap(PhaseTimes::neighbours);
    auto parts = force_parts(forces_.threads(max_team(), interactions()));  // forces, boundaries,
    const StepReport<S> report = forces_.step(parts, clock);               // integration
    finish_step(report, clock);                                              // books, observers
  }

  void run(std::uint64_t steps) {
    if (steps == 0) return;
    std::uint64_t done = 0;
    run_while([&] { return ++done < steps; });
  }

  // Steps until more(), called after every step, returns false. Team steps
  // in a row share one OpenMP region (parallel/team_region.hpp); a step that
  // needs the runtime outside a region (a neighbour rebuild, the first
  // step's time-step choice, another team size) runs between two regions.
  // more() runs on the master thread inside the region: an OpenMP loop it
  // starts runs on one thread, and it may not start a step itself.
  template <class More>
  void run_while(More&& more) {
    for (;;) {
      const int team = region_team(max_team());
      if (team > 1 && !region(team, more)) return;
      step();
      if (!more()) return;
    }
  }

  // Sorts the particles along a space-filling curve (engine/reorder.hpp) and
  // renumbers bonds (re-sorted by particle), contacts (history kept) and
  // the Verlet reference positions; boundaries follow through their
  // `reorder` handler. Returns the order applied (new k = old order[k]).
  // Physics is unchanged; the summation order changes, so results agree
  // with an unordered run up to round-off only.
  std::vector<Index> reorder_particles() { return reorder_particles(settings_.curve); }
  std::vector<Index> reorder_particles(SpaceFillingCurve curve) {
    for (std::size_t k = 0; k < boundaries_.size(); ++k)
      require(bool(boundaries_[k].reorder), detail::concat("boundary ", k, " reorder handler"), 0,
              "this boundary keeps particle indices and cannot follow a reordering; reorder "
              "before adding it");
    std::vector<Index> order = spatial_order(std::span<const Vec3<S>>(particles_.position), curve);
    apply_order(order);
    return order;
  }
  // The particle's index when the Simulation was constructed.
  const std::vector<Index>& particle_ids() const { return particle_id_; }
  // Positions were changed outside the integrator: check the Verlet skin
  // (exactly) at the next step.
  void invalidate_neighbours() { candidates_.moved_outside(); }
  // A bound on how far any particle has moved since motion().epoch began
  // (engine/candidates.hpp): a new epoch begins whenever particles move
  // outside the integrator (invalidate_neighbours, a checkpoint restored);
  // a reordering keeps the positions, and a boundary's reorder hook drops
  // what it keeps by index. Boundaries use it to keep lists of the
  // particles near them (rig/platen.hpp).
  MotionBound<S> motion() const { return candidates_.motion(); }

  void enable_phase_timing(bool on = true) { timing_ = on; }
  const PhaseTimes& phase_times() const { return times_; }

  ParticleStore<S>& particles() { return particles_; }
  const ParticleStore<S>& particles() const { return particles_; }
  // For callers that edit bonds: sums the bond energy first and drops what
  // the executors derived from the rows (an O(bonds) cost at the next
  // step). To read, use the const one (std::as_const(sim).bonds()).
  Bonds& bonds() {
    update_bond_energy();
    compact_bonds();
    ++bond_rows_;
    return bonds_;
  }
  // The bonds, the dead rows of removed ones compacted out first (O(bonds)
  // after a step that removed some; docs/ENGINE.md, "Dead rows").
  // stored_bonds(): the store as it stands, dead rows flagged, for a
  // reader every step.
  const Bonds& bonds() const { return compact_bonds(), bonds_; }
  const Bonds& stored_bonds() const { return bonds_; }
  const Contacts& contacts() const { return contacts_; }
  const Table& table() const { return table_; }
  const SimulationSettings<S>& settings() const { return settings_; }
  const EnergyLedger<S>& energy() const {
    update_bond_energy();
    return energy_;
  }
  void add_boundary_work(S work) { energy_.boundary_work += work; }
  void add_friction_dissipation(S work) { energy_.friction_dissipated += work; }
  void set_boundary_stored_energy(S stored) { energy_.boundary_stored = stored; }
  std::uint64_t step_count() const { return step_; }
  S time() const { return time_; }
  bool time_step_forced() const { return time_step_.forced(); }
  // How many times the time step was estimated (first step, rebuilds, adaptive renewals).
  std::uint64_t time_step_estimates() const { return time_step_.estimates(); }
  PairIndex pair_of(Index a, Index b) const { return table_.pair(particles_.phase[a], particles_.phase[b]); }
  std::size_t active_contacts() const { return contacts_.active(); }
  // What the integrator reported for the last step.
  const StepReport<S>& last_step_report() const { return last_report_; }

  // The numerical guards after a step (engine/guards.hpp, docs/RELIABILITY.md).
  void check_numerics(S max_move_fraction = S(0.5), bool full_scan = true) const {
    guard_.check(GuardView<S, Bonds>{particles_, bonds_, energy_, last_report_, particle_id_, step_,
                                     time_, time_step_.dt(), initial_energy_, settings_.mass_scaling},
                 [this](std::vector<S>& kt, std::vector<S>& kr) { stiffness(kt, kr); },
                 max_move_fraction, full_scan);
  }

  // Checkpoints (io/checkpoint.hpp, engine/checkpoint.hpp): every field a
  // bit-identical continuation needs, in a fixed order; the same code saves
  // and restores. The policies, the table and the boundaries are not
  // stored: build the Simulation as for the original run (same particles,
  // table, settings, bonds created, boundaries added), then load; what does
  // not match is refused. What is derived from the stores is rebuilt at the
  // next step.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar.section("simulation");
    checkpoint_signature<Model>(ar, settings_, particles_.size(), table_.pair_count());
    ar.section("particles");
    ar(particles_); ar(particle_id_);
    ar.section("bonds");
    if constexpr (!Archive::loading) compact_bonds();  // (a store is saved without dead rows)
    ar(bonds_); ar(bond_energy_stale_);
    ar.section("contacts");
    ar(contacts_); ar(candidates_);
    ar.section("clock");
    ar(energy_); ar(time_step_); ar(step_); ar(time_); ar(last_report_); ar(initial_energy_);
    if constexpr (Archive::loading) {
      if (!restored_stores_agree(particles_, particle_id_, bonds_, contacts_, table_.pair_count()) ||
          !candidates_.fits(particles_.size()))
        ar.fail("corrupt: the stored columns of particles, bonds and contacts disagree");
      ++bond_rows_;
      contact_pass_.invalidate();
      guard_.forget();
    }
  }

private:
  // --- search ---------------------------------------------------------------
  bool needs_rebuild() {
    return candidates_.needs_rebuild(particles_, settings_.verlet_skin,
                                     timing_ ? &times_.exact_skin_checks : nullptr);
  }
  void rebuild_candidates() {
    compact_bonds();
    if (timing_) ++times_.rebuilds;
    if (settings_.reorder_distance > S(0) &&
        candidates_.moved_far_since_reorder(particles_, settings_.reorder_distance))
      reorder_particles();
    candidates_.rebuild(particles_, bonds_, contacts_, settings_.verlet_skin);
    contact_pass_.invalidate();
    time_step_.renew_at_rebuild(particles_, settings_, step_, stiffness_of());
  }
  void choose_time_step() { time_step_.choose(particles_, settings_, step_, stiffness_of()); }
  auto stiffness_of() const {
    return [this](std::vector<S>& kt, std::vector<S>& kr) { stiffness(kt, kr); };
  }
  void apply_order(const std::vector<Index>& order) {
    compact_bonds();
    update_bond_energy();
    bool identity = true;
    for (std::size_t k = 0; k < order.size() && identity; ++k) identity = order[k] == k;
    if (identity) {
      candidates_.reordered(particles_, {});
      return;
    }
    particles_.permute(order);
    auto ids = particle_id_;
    for (std::size_t k = 0; k < order.size(); ++k) particle_id_[k] = ids[order[k]];
    bonds_.renumber(order);
    bonds_.sort_by_particles();
    contacts_.renumber(order);
    candidates_.reordered(particles_, order);
    ++bond_rows_;
    contact_pass_.invalidate();
    for (auto& boundary : boundaries_) boundary.reorder(*this, order);
  }

  // --- forces, boundaries, integration (parallel/) ----------------------------
  std::size_t interactions() const { return bonds_.size() + contacts_.size(); }
  // The threads an OpenMP region would get here (1 inside a region).
  static int max_team() {
#ifdef _OPENMP
    return omp_in_parallel() ? 1 : omp_get_max_threads();
#else
    return 1;
#endif
  }
  // The team of the next step if it can run inside a region of
  // `max_threads` (neighbours valid, time step chosen), else 1.
  int region_team(int max_threads) {
    compact_if_due();
    if (max_threads <= 1 || !candidates_.valid() || !time_step_.chosen() || needs_rebuild()) return 1;
    return forces_.threads(max_threads, interactions());
  }
  ForcePassParts<Model> force_parts(int threads) {
    return {particles_,  bonds_,     contacts_,          table_,
            bond_pass_,  contact_pass_, breakage_,       energy_,
            time_step_,  bond_rows_, bond_energy_stale_, BoundaryCalls::of(*this),
            timing_ ? &times_ : nullptr, step_, time_, threads,
            IntegratorSettings<S>{settings_.local_damping, settings_.gravity, bond_pass_.vector_width()}};
  }
  // The steps of run_while in one region of `threads`, while the next step
  // fits it (region_team). Returns false once more() returned false, true
  // when the next step must run outside a region.
  template <class More>
  bool region(int threads, More& more) {
    bool stopped = false;
    std::optional<typename ForcePass<Model>::TeamStep> team;
    std::optional<ForcePassParts<Model>> parts;
    PhaseClock clock;
    team_region(threads, region_barrier_, [&] {
      if (team) {
        const StepReport<S> report = forces_.finish(*team, clock);
        team.reset();
        finish_step(report, clock);
        stopped = !more();
      }
      if (stopped) return false;
      clock = PhaseClock(timing_ ? &times_ : nullptr);
      if (region_team(threads) != threads) return false;
      clock.lap(PhaseTimes::neighbours);
      parts.emplace(force_parts(threads));
      team.emplace(forces_.start(*parts));
      return true;
    }, [&](std::size_t t) { forces_.thread(*team, t); });
    return !stopped;
  }

  // --- the books, observers -----------------------------------------------------
  void finish_step(const StepReport<S>& report, PhaseClock& clock) {
    energy_.kinetic = report.kinetic_energy;
    energy_.damping_dissipated += report.damping_work;
    energy_.gravity_work += report.gravity_work;
    candidates_.moved(report.max_displacement);
    last_report_ = report;
    ++step_;
    // Energy the sample holds before any loading (overlaps of the packing),
    // for the kinetic-energy guard.
    if (step_ == 1) initial_energy_ = energy_.contact_stored + energy_.boundary_stored;
    time_step_.after_step(particles_, settings_, step_, stiffness_of());
    time_ += time_step_.dt();
    clock.lap(PhaseTimes::integrate);
    for (auto& [every, observer] : observers_)
      if (step_ % every == 0) observer(*this);
    clock.lap(PhaseTimes::observers);
    if (timing_) ++times_.steps;
  }
  // The dead rows of removed bonds go: at the neighbour rebuilds, before
  // a reader, and at a step's start past 1/8 of the rows. The books sum
  // the same blocks of live bonds either way (BondPass::power): no bit
  // depends on when.
  void compact_bonds() const {
    if (bonds_.compact_dead() != 0) breakage_.rows_removed = ++bond_rows_;
  }
  void compact_if_due() {
    if (bonds_.dead_rows() > bonds_.size() / 8) compact_bonds();
  }
  // The elastic energy in the bonds, summed when it is asked for (energy(),
  // every output, not every step).
  void update_bond_energy() const {
    if (!bond_energy_stale_) return;
    bond_energy_stale_ = false;
    energy_.bond_stored = bond_pass_.stored_energy(bonds_);
  }

  // The stores.
  ParticleStore<S> particles_;
  Table table_;
  SimulationSettings<S> settings_;
  mutable Bonds bonds_;  // (mutable: the const readers compact its dead rows)
  Contacts contacts_;
  std::vector<Index> particle_id_;
  mutable std::uint64_t bond_rows_ = 0;  // (changes whenever bond rows are added, removed or moved)
  // The parts of a step.
  static constexpr bool integrator_reports_moves = [] {
    if constexpr (requires { IntegratorType::reports_max_displacement; })
      return bool(IntegratorType::reports_max_displacement);
    else
      return false;
  }();
  ContactCandidates<S, SearchType, integrator_reports_moves> candidates_;
  TimeStepControl<S> time_step_;
  BondPass<BondLawType> bond_pass_;
  ContactPass<ContactLawType> contact_pass_;
  mutable Breakage<S> breakage_;
  ForcePass<Model> forces_;
  SpinBarrier region_barrier_;
  std::vector<Boundary> boundaries_;
  std::vector<std::pair<std::uint64_t, std::function<void(const Simulation&)>>> observers_;
  // The books, the clock, the guard.
  mutable EnergyLedger<S> energy_;
  mutable bool bond_energy_stale_ = false;
  std::uint64_t step_ = 0;
  S time_ = S(0);
  StepReport<S> last_report_{};
  S initial_energy_ = S(0);  // held by the sample before any loading
  NumericalGuard<S> guard_;
  bool timing_ = false;
  PhaseTimes times_;
};

}  // namespace bdem
