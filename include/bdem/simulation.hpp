#pragma once
// Simulation<Model>: the one generic time loop (DESIGN.md, Shape). It knows
// no physics: each step runs
//     neighbour update -> bond forces -> contact forces -> boundary forces
//     -> integrate -> observers,
// with the policies bundled in Model:
//     struct Model {
//       using Scalar = double;
//       using BondLaw = bdem::LinearElasticBond<double>;
//       using ContactLaw = bdem::LinearContact<double>;
//       using NeighbourSearch = bdem::CellGridSearch<double>;
//       using Integrator = bdem::Leapfrog<double>;
//     };
//
// Performance (docs/PERFORMANCE.md):
//  * Forces without data races and independent of the thread count. On one
//    thread each bond adds its force straight into the particle arrays
//    (bond order). On a team, pass 1 (bond-centric) writes each bond's
//    force and the two torques into per-bond arrays, pass 2
//    (particle-centric) lets every particle sum its own contributions
//    through an incidence list kept in bond order: the same additions in the
//    same order as the one-thread scatter, so forces, positions and every
//    output are bit-identical for any thread count. Contacts do the same
//    after the bonds. Energies are summed over fixed blocks
//    (core/parallel.hpp).
//  * The contact loop visits only candidates without an intact bond (in a
//    bonded sample nearly every candidate is bonded).
//  * Verlet skin: the lists are rebuilt when some particle moved more than
//    half the skin since the last build. With an integrator that reports
//    its largest move (Leapfrog), the sum of those moves bounds every
//    particle's displacement, and the exact scan over all particles runs
//    only once that bound reaches half the skin. A boundary or a user that
//    moves particles directly must call invalidate_neighbours().
//  * Locality: reorder_particles() sorts the particles along a Hilbert (or
//    Morton) curve and renumbers bonds and contacts to match; with
//    settings.reorder_distance > 0 it runs again at a rebuild once some
//    particle has moved that far since the last reorder.
#include <bdem/core/bond_batch.hpp>
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/pair_kinematics.hpp>
#include <bdem/core/parallel.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/prefetch.hpp>
#include <bdem/core/reorder.hpp>
#include <bdem/integrate/concepts.hpp>
#include <bdem/integrate/time_step.hpp>
#include <bdem/laws/concepts.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

// Feature macros for code that must also build against older engines
// (benchmarks comparing against a baseline).
#define BDEM_SIMULATION_HAS_REORDER 1
#define BDEM_SIMULATION_HAS_PHASE_TIMES 1
#define BDEM_SIMULATION_HAS_VECTOR_WIDTH 1
#define BDEM_SIMULATION_HAS_REBALANCE 1

#if defined(__GNUC__)
#define BDEM_FLATTEN [[gnu::flatten]]
#else
#define BDEM_FLATTEN
#endif

namespace bdem {

template <class M>
concept SimulationModel =
    requires {
      typename M::Scalar;
      typename M::BondLaw;
      typename M::ContactLaw;
      typename M::NeighbourSearch;
      typename M::Integrator;
    } &&
    BondLaw<typename M::BondLaw> && ContactLaw<typename M::ContactLaw> &&
    NeighbourSearch<typename M::NeighbourSearch> && Integrator<typename M::Integrator> &&
    std::same_as<typename M::Scalar, typename M::BondLaw::Scalar> &&
    std::same_as<typename M::Scalar, typename M::ContactLaw::Scalar> &&
    std::same_as<typename M::Scalar, typename M::NeighbourSearch::Scalar> &&
    std::same_as<typename M::Scalar, typename M::Integrator::Scalar>;

// How bond and contact forces reach the particles.
enum class ForceScheme : std::uint8_t {
  automatic = 0,  // direct on one thread; on a team gather or owned, whichever runs faster
  direct = 1,     // always one thread, scatter into the particle arrays
  gather = 2,     // two-pass (per-interaction arrays, per-particle sums), any thread count
  owned = 3,      // each thread scatters into the particles it owns; bonds across owners
                  // are evaluated first and handed over (a team; one thread: direct)
};

template <class S>
struct SimulationSettings {
  S local_damping = S(0);             // Cundall alpha_d in [0, 1)
  Vec3<S> gravity = Vec3<S>::Zero();
  S verlet_skin = S(0);               // 0: 0.1 x the smallest radius
  S time_step_safety = S(0.3);        // dt = safety x critical estimate
  S mass_scaling = S(1);              // density (mass and inertia) factor
  // Reorder the particles along `curve` at a neighbour rebuild once some
  // particle moved more than this since the last reorder (0: never; every
  // boundary must then handle reordering, see Simulation::Boundary).
  S reorder_distance = S(0);
  SpaceFillingCurve curve = SpaceFillingCurve::hilbert;
  ForceScheme force_scheme = ForceScheme::automatic;
  // The owned pass of a team moves its split of the bonds between threads
  // towards equal times, from the threads' measured times (a slower core,
  // the ghost bonds); the split changes no result. false: the split by
  // particle blocks only (docs/PERFORMANCE.md, section 2.12).
  bool team_rebalance = true;
  // Quasi-static tools (docs/PERFORMANCE.md, "Fewer steps"):
  // time_step_target > 0: per-particle mass scaling ("density scaling") at
  // the first time-step choice: every particle whose own critical step
  // (with the stiffness of its bonds, contacts and boundaries then) is
  // below time_step_target / time_step_safety gets its mass and inertia
  // multiplied so that it reaches it; the others keep theirs. Fewer steps
  // than uniform mass_scaling for the same dt, with less added inertia
  // (added_mass_fraction() says how much).
  S time_step_target = S(0);
  // adaptive_time_step: the estimate also counts every unbonded candidate
  // within the skin as a contact (so contacts that form before the next
  // rebuild are covered), and it is renewed after steps that break bonds
  // (at most every time_step_interval steps) as well as at rebuilds.
  bool adaptive_time_step = false;
  std::uint64_t time_step_interval = 100;
  // Doubles per vector lane set in the bond kernel (core/bond_batch.hpp):
  // 0 the widest this machine runs, 1 scalar, 2 SSE2, 4 AVX, 8 AVX-512F.
  // Results do not depend on it (bit for bit).
  unsigned vector_width = 0;

  void validate() const {
    require(std::isfinite(local_damping) && local_damping >= S(0) && local_damping < S(1),
            "local_damping", local_damping, "must lie in [0, 1)");
    for (int k = 0; k < 3; ++k) require_finite(gravity[k], "gravity");
    require_non_negative(verlet_skin, "verlet_skin");
    require(std::isfinite(time_step_safety) && time_step_safety > S(0) && time_step_safety <= S(1),
            "time_step_safety", time_step_safety, "must lie in (0, 1]");
    require_positive(mass_scaling, "mass_scaling");
    require_non_negative(reorder_distance, "reorder_distance");
    require(curve == SpaceFillingCurve::morton || curve == SpaceFillingCurve::hilbert, "curve",
            int(curve), "must be morton (0) or hilbert (1)");
    require_non_negative(time_step_target, "time_step_target");
    require(time_step_interval > 0, "time_step_interval", time_step_interval, "must be >= 1");
    require(vector_width == 0 || vector_width == 1 || vector_width == 2 || vector_width == 4 ||
                vector_width == 8,
            "vector_width", vector_width, "must be 0 (widest), 1, 2, 4 or 8");
    require(force_scheme == ForceScheme::automatic || force_scheme == ForceScheme::direct ||
                force_scheme == ForceScheme::gather || force_scheme == ForceScheme::owned,
            "force_scheme", int(force_scheme),
            "must be automatic (0), direct (1), gather (2) or owned (3)");
  }
};

// Energies of the last step (stored) and since the start (cumulative).
template <class S>
struct EnergyLedger {
  S bond_stored = S(0);
  S contact_stored = S(0);
  S kinetic = S(0);
  S damping_dissipated = S(0);
  S friction_dissipated = S(0);
  S gravity_work = S(0);
  S boundary_work = S(0);   // work of the boundaries on the sample (platens)
  S bond_work = S(0);       // work done on the bonds (intact and broken)
  S boundary_stored = S(0); // elastic energy in boundary contacts, set by boundaries

  // Energy dissipated by bond damage: work on the bonds not stored in them.
  S bond_dissipated() const { return bond_work - bond_stored; }
  // External work minus everything it went into; ~0 when the books close.
  S balance_error() const {
    return boundary_work + gravity_work -
           (kinetic + bond_work + contact_stored + boundary_stored + damping_dissipated +
            friction_dissipated);
  }
};

// Wall time per phase of the step, when enabled (enable_phase_timing).
struct PhaseTimes {
  enum Phase : std::size_t { neighbours, bonds, contacts, boundaries, integrate, observers, count };
  std::array<const char*, count> names{"neighbours", "bonds", "contacts+gather", "boundaries",
                                       "integrate", "observers"};
  std::array<double, count> seconds{};
  std::uint64_t steps = 0, rebuilds = 0, exact_skin_checks = 0;
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
};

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

  // A boundary adds forces after bonds and contacts; it may also add the
  // stiffness it imposes on particles, for the time-step estimate, and
  // follow a particle reordering (new index k = old order[k]); one that
  // keeps particle indices and has no `reorder` forbids reordering.
  struct Boundary {
    std::function<void(Simulation&)> apply;
    std::function<void(const Simulation&, std::vector<S>&)> add_stiffness = {};
    std::function<void(Simulation&, const std::vector<Index>&)> reorder = {};
    // Optional, for a team step: prepare_parts(sim, parts) on one thread
    // before the step's region, then apply_part(sim, t, k0, k1) by each
    // thread t for the particles it integrates (ascending runs), after
    // their forces are complete, then apply(sim), which then only sums the
    // parts. The boundary's per-particle work then runs on the thread that
    // owns the particles, not in the step's one-thread section (its cost:
    // docs/PERFORMANCE.md). During apply_part the position, velocity and spin
    // columns may hold rows past sim.particles().size() (the team's halo):
    // count the particles with size().
    std::function<void(Simulation&, std::size_t)> prepare_parts = {};
    std::function<void(Simulation&, std::size_t, std::size_t, std::size_t)> apply_part = {};
    // With parts: apply() after them reads and writes no particle (it sums
    // the parts and moves the boundary). A team step whose boundaries all
    // say so integrates without waiting for them and runs them after the
    // integration, two synchronisations fewer per step (the same bits).
    bool sums_only = false;
  };

  // The team scheme settings.force_scheme = automatic chose (gather or
  // owned; automatic while a trial runs: over the first team steps, and
  // again every scheme_retrial_interval team steps, see team_scheme).
  ForceScheme team_scheme_chosen() const { return team_choice_; }

  // The bond-block boundaries of the owned pass (threads + 1 entries,
  // ascending from 0 to the number of bond blocks, block_count(bonds)):
  // thread t evaluates blocks [split[t], split[t + 1]) as their owner and
  // owns the particles from the i of its first bond on. Empty (or one
  // that does not fit the bonds): the next owned step starts from the
  // split by particle blocks, which owned_split() then returns. The team
  // moves it unless settings().team_rebalance is false. For tests and
  // experiments (the results do not depend on it).
  void set_owned_split(std::vector<std::size_t> split) {
    owned_split_ = std::move(split);
    team_routes_valid_ = false;
  }
  const std::vector<std::size_t>& owned_split() const { return owned_split_; }
  // How often (in owned steps) the team measures its threads and moves the
  // split, and by how much the slowest may exceed the mean before it does,
  // in bond blocks of its own time: moving one block off the slowest
  // thread changes its excess by about one block, so a move helps when the
  // excess is over half a block (a fixed 4 % left 3.4 % imbalances in
  // place, docs/PERFORMANCE.md 2.16).
  static constexpr std::uint32_t owned_rebalance_interval = 128;
  static constexpr double owned_rebalance_threshold = 0.75;
  // The automatic scheme's trial (team_scheme): rounds of steps, and the
  // team steps from one trial's end to the next trial.
  static constexpr std::uint32_t scheme_trial_round = 16, scheme_trial_rounds = 6;
  static constexpr std::uint32_t scheme_retrial_interval = 16384;

  // Lanes of the bond kernel in use (settings.vector_width resolved).
  unsigned vector_width() const { return batch_kernels_.width; }

  // Below this many bonds + contacts per thread the forces run on one thread.
  static constexpr std::size_t parallel_min_interactions = 2048;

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
    bond_params_ = table_.bond_columns();
    contact_params_ = table_.contact_columns();
    if constexpr (std::is_same_v<S, double>) {
      batch_kernels_ = bond_batch_kernels(settings_.vector_width);
      if (batch_kernels_.kinematics) {
        law_lanes_table_ = LawLanes::table(bond_params_);
        law_lanes_ = LawLanes::kernel(batch_kernels_.width, law_lanes_table_);
      }
    } else
      require(settings_.vector_width <= 1, "vector_width", settings_.vector_width,
              "the vector bond kernel is for double precision; use 0 or 1");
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
    candidates_valid_ = false;
    bond_incidence_valid_ = team_routes_valid_ = false;
    return n;
  }

  void add_boundary(Boundary boundary) {
    require(settings_.reorder_distance == S(0) || bool(boundary.reorder),
            "boundary reorder handler", 0,
            "settings.reorder_distance > 0 needs boundaries that follow a reordering");
    require(bool(boundary.prepare_parts) == bool(boundary.apply_part), "boundary parts", 0,
            "prepare_parts and apply_part come together (or neither)");
    boundaries_.push_back(std::move(boundary));
  }
  void add_boundary(std::function<void(Simulation&)> apply) {
    add_boundary(Boundary{std::move(apply), {}, [](Simulation&, const std::vector<Index>&) {}});
  }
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
    kt.assign(particles_.size(), S(0));
    kr.assign(particles_.size(), S(0));
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
      const auto& p = bond_params_[bonds_.pair[b]];
      const S scale = bonds_.area[b] / bonds_.length0[b];
      const S kn = BondLawType::normal_modulus(p) * scale, ks = BondLawType::shear_modulus(p) * scale;
      const S li = bonds_.branch_i[b] * bonds_.length0[b], lj = bonds_.length0[b] - li;
      kt[bonds_.i[b]] += std::max(kn, ks);
      kt[bonds_.j[b]] += std::max(kn, ks);
      kr[bonds_.i[b]] += ks * li * li;
      kr[bonds_.j[b]] += ks * lj * lj;
    }
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      const bool potential = settings_.adaptive_time_step && !contacts_.bonded[c];
      if (!contacts_.touching[c] && !potential) continue;
      const Index a = contacts_.i[c], b = contacts_.j[c];
      auto g = contact_geometry(a, b);
      if (!contacts_.touching[c]) g.overlap = std::max(g.overlap, settings_.verlet_skin);
      const S kn = ContactLawType::normal_stiffness(contact_params_[pair_of(a, b)], g);
      kt[a] += kn;
      kt[b] += kn;
      kr[a] += kn * particles_.radius[a] * particles_.radius[a];
      kr[b] += kn * particles_.radius[b] * particles_.radius[b];
    }
    for (const auto& boundary : boundaries_)
      if (boundary.add_stiffness) boundary.add_stiffness(*this, kt);
  }

  // Mass added by settings.time_step_target, over the sample's mass.
  S added_mass_fraction() const { return added_mass_fraction_; }

  // Forces a time step; above the critical estimate it is refused.
  void set_time_step(S dt) {
    require_positive(dt, "time step");
    const S critical = critical_time_step();
    require(dt <= critical, "time step", dt,
            detail::concat("is above the critical estimate ", critical,
                           " s (stiffest particle); reduce it or use mass scaling"));
    dt_ = dt;
    dt_forced_ = true;
  }
  // The step in use (chosen as safety x critical at the first step if not forced).
  S time_step() {
    if (dt_ <= S(0)) choose_time_step();
    return dt_;
  }

  void step() {
    Clock clock(timing_ ? &times_ : nullptr);
    if (!candidates_valid_ || needs_rebuild()) rebuild_candidates();
    if (dt_ <= S(0)) choose_time_step();
    clock.lap(PhaseTimes::neighbours);
    const int threads = step_threads(max_team());
    StepReport<S> report;
    if (threads > 1 || settings_.force_scheme == ForceScheme::gather) {
      TeamStep team = team_start(threads);
      if (threads > 1) {
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
        team_thread(team, std::size_t(omp_get_thread_num()));
#endif
      } else {
        team_alone(team);
      }
      report = team_finish(team, clock);
    } else {
      direct_forces(clock);
      for (auto& boundary : boundaries_) boundary.apply(*this);
      clock.lap(PhaseTimes::boundaries);
      report = IntegratorType::advance(particles_, dt_, integrator_settings());
    }
    finish_step(report, clock);
  }

  void run(std::uint64_t steps) {
    if (steps == 0) return;
    std::uint64_t done = 0;
    run_while([&] { return ++done < steps; });
  }

  // Steps until more(), called after every step, returns false. Team
  // steps in a row share one OpenMP region: between two of them the team
  // waits on a barrier while the master thread ends the step, calls more()
  // and starts the next one. That saves the region's fork and join, which
  // cost more than the two waits (docs/PERFORMANCE.md, section 2.16). A step that needs the runtime
  // outside a region (a neighbour rebuild, the first step's time-step
  // choice, another team size) runs between two regions. more() runs on
  // the master thread inside the region: an OpenMP loop it starts runs on
  // one thread, and it may not start a step itself.
  template <class More>
  void run_while(More&& more) {
    for (;;) {
      const int team = region_team(max_team());
      if (team > 1 && !team_region(team, more)) return;
      step();
      if (!more()) return;
    }
  }

  // Sorts the particles along a space-filling curve (core/reorder.hpp) and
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
    std::vector<Index> order =
        spatial_order(std::span<const Vec3<S>>(particles_.position), curve);
    apply_order(order);
    return order;
  }
  // The particle's index when the Simulation was constructed.
  const std::vector<Index>& particle_ids() const { return particle_id_; }

  // Positions were changed outside the integrator: check the Verlet skin
  // (exactly) at the next step.
  void invalidate_neighbours() {
    moved_bound_ = std::numeric_limits<S>::infinity();
    motion_ = {S(0), motion_.epoch + 1};
  }

  // A bound on how far any particle has moved since motion().epoch began:
  // the sum of the steps' largest moves (infinite with an integrator that
  // does not report them). A new epoch begins whenever particles move
  // outside the integrator (invalidate_neighbours, a checkpoint restored);
  // a reordering keeps the positions, and a boundary's reorder hook drops
  // what it keeps by index. Boundaries use it to keep lists of the
  // particles near them (rig/platen.hpp).
  MotionBound<S> motion() const {
    return integrator_reports_moves ? motion_
                                    : MotionBound<S>{std::numeric_limits<S>::infinity(), motion_.epoch};
  }

  void enable_phase_timing(bool on = true) { timing_ = on; }
  const PhaseTimes& phase_times() const { return times_; }

  // Accessors.
  ParticleStore<S>& particles() { return particles_; }
  const ParticleStore<S>& particles() const { return particles_; }
  // For callers that edit bonds: sums the bond energy first and drops the
  // cached incidence and team routes (an O(bonds) cost at the next step).
  // To read, use the const one (std::as_const(sim).bonds()).
  Bonds& bonds() {
    update_bond_energy();
    bond_incidence_valid_ = team_routes_valid_ = false;  // the caller may add or reorder bonds
    return bonds_;
  }
  const Bonds& bonds() const { return bonds_; }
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
  bool time_step_forced() const { return dt_forced_; }
  // How many times the time step was estimated (first step, rebuilds, adaptive renewals).
  std::uint64_t time_step_estimates() const { return estimates_; }
  PairIndex pair_of(Index a, Index b) const {
    return table_.pair(particles_.phase[a], particles_.phase[b]);
  }
  std::size_t active_contacts() const { return contacts_.active(); }
  // What the integrator reported for the last step.
  const StepReport<S>& last_step_report() const { return last_report_; }

  // --- numerical guards (docs/RELIABILITY.md) ---------------------------------
  // Throws bdem::Error naming the step, the particle (or bond) and the
  // likely cause when the last step blew up:
  //  * kinetic energy not finite (every call, one comparison),
  //  * some particle moved more than max_move_fraction x its radius in the
  //    step (every call: the integrator's largest move against the smallest
  //    radius; the particles are scanned only when that bound is exceeded),
  //  * with full_scan (every output interval): a position, velocity or
  //    spin, or a bond force, that is not finite; kinetic energy above the
  //    external work done plus the energy the packing held at the start.
  // Reads the state only: a run is the same with or without the guard.
  void check_numerics(S max_move_fraction = S(0.5), bool full_scan = true) const {
    const auto& P = particles_;
    if (step_ == 0 || P.empty()) return;
    if (!std::isfinite(energy_.kinetic)) {
      std::size_t worst = 0;
      for (std::size_t p = 0; p < P.size(); ++p)
        if (!P.velocity[p].allFinite() || !P.position[p].allFinite()) {
          worst = p;
          break;
        }
      blow_up(worst, detail::concat("the kinetic energy is ", energy_.kinetic));
    }
    if (max_move_fraction > S(0)) {
      if (min_radius_ <= S(0)) min_radius_ = *std::min_element(P.radius.begin(), P.radius.end());
      if (!(last_report_.max_displacement <= max_move_fraction * min_radius_))
        for (std::size_t p = 0; p < P.size(); ++p) {
          // Leapfrog: x(t+dt) - x(t) = dt v(t+dt/2).
          const S move = P.velocity[p].norm() * dt_;
          if (!(move <= max_move_fraction * P.radius[p]))
            blow_up(p, detail::concat("it moved ", move, " m in one step, more than ",
                                      max_move_fraction, " x its radius ", P.radius[p], " m"));
        }
    }
    if (!full_scan) return;
    for (std::size_t p = 0; p < P.size(); ++p)
      if (!P.position[p].allFinite() || !P.velocity[p].allFinite() || !P.spin[p].allFinite())
        blow_up(p, "its position, velocity or spin is not finite");
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      if (!std::isfinite(bonds_.normal_force[b]))
        blow_up(bonds_.i[b], detail::concat("bond ", bonds_.id[b], " (particles ", bonds_.i[b], "-",
                                            bonds_.j[b], ") has the normal force ",
                                            bonds_.normal_force[b]));
    const S external = energy_.boundary_work + energy_.gravity_work;
    const S allowed = S(1.1) * (std::max(external, S(0)) + initial_energy_);
    if (energy_.kinetic > allowed && energy_.kinetic > S(0)) {
      std::size_t worst = 0;
      S most = -1;
      for (std::size_t p = 0; p < P.size(); ++p) {
        const S k = P.mass[p] * P.velocity[p].squaredNorm();
        if (k > most) {
          most = k;
          worst = p;
        }
      }
      blow_up(worst, detail::concat("the kinetic energy ", energy_.kinetic,
                                    " J exceeds the external work done ", external,
                                    " J (plus the initial stored energy ", initial_energy_,
                                    " J); this particle is the fastest"));
    }
  }

  // --- checkpoints (io/checkpoint.hpp) -------------------------------------------
  // Every field a bit-identical continuation needs, in a fixed order; the
  // same code saves (Archive::loading false) and restores. The policies,
  // the table and the boundaries are not stored: build the Simulation as
  // for the original run (same particles, table, settings, bonds created,
  // boundaries added), then load; what does not match is refused. Caches
  // derived from the stores are rebuilt at the next step.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar.section("simulation");
    ar.expect(std::string(typeid(Model).name()), "model type");
    ar.expect(std::uint32_t(sizeof(S)), "scalar size in bytes");
    ar.expect(std::uint32_t(sizeof(typename BondLawType::State)), "bond law state size in bytes");
    ar.expect(std::uint64_t(particles_.size()), "particle count");
    ar.expect(std::uint64_t(table_.pair_count()), "phase pair count");
    ar.expect(settings_.local_damping, "local_damping");
    ar.expect(settings_.time_step_safety, "time_step_safety");
    ar.expect(settings_.mass_scaling, "mass_scaling");
    ar.expect(settings_.time_step_target, "time_step_target");
    ar.expect(settings_.adaptive_time_step, "adaptive_time_step");
    ar(settings_.verlet_skin);
    ar.section("particles");
    auto& P = particles_;
    ar(P.position); ar(P.velocity); ar(P.spin); ar(P.force); ar(P.torque);
    ar(P.radius); ar(P.mass); ar(P.inertia); ar(P.phase);
    ar(particle_id_);
    ar.section("bonds");
    auto& B = bonds_;
    ar(B.id); ar(B.i); ar(B.j); ar(B.pair); ar(B.length0); ar(B.area); ar(B.branch_i);
    ar(B.shear_displacement); ar(B.state); ar(B.normal_force); ar(B.damage);
    ar(B.broken);
    std::uint64_t created = B.created();
    ar(created);
    ar(strain_normal_);
    ar(bond_energy_stale_);
    ar.section("contacts");
    auto& C = contacts_;
    ar(C.i); ar(C.j); ar(C.shear_displacement); ar(C.touching); ar(C.bonded); ar(C.normal_force);
    ar(C.reference_overlap);
    ar(built_at_); ar(reordered_at_); ar(moved_bound_); ar(candidates_valid_);
    ar.section("clock");
    ar(energy_);
    ar(dt_); ar(dt_forced_); ar(density_scaled_); ar(bonds_broke_); ar(renew_time_step_);
    ar(added_mass_fraction_); ar(last_estimate_); ar(estimates_); ar(step_); ar(time_);
    ar(last_report_); ar(initial_energy_);
    if constexpr (Archive::loading) {
      const std::size_t n = P.size(), nb = B.i.size(), nc = C.i.size();
      bool ok = P.position.size() == n && P.velocity.size() == n && P.spin.size() == n &&
                P.force.size() == n && P.torque.size() == n && P.mass.size() == n &&
                P.inertia.size() == n && P.phase.size() == n && particle_id_.size() == n;
      ok = ok && B.id.size() == nb && B.j.size() == nb && B.pair.size() == nb &&
           B.length0.size() == nb && B.area.size() == nb && B.branch_i.size() == nb &&
           B.shear_displacement.size() == nb && B.state.size() == nb &&
           B.normal_force.size() == nb && B.damage.size() == nb &&
           created + B.crack_faces() >= nb + B.broken.size();
      ok = ok && C.j.size() == nc && C.shear_displacement.size() == nc && C.touching.size() == nc &&
           C.bonded.size() == nc && C.normal_force.size() == nc;
      ok = ok && (built_at_.empty() || built_at_.size() == n);
      for (std::size_t b = 0; ok && b < nb; ++b)
        ok = B.i[b] < n && B.j[b] < n && B.pair[b] < table_.pair_count();
      for (std::size_t c = 0; ok && c < nc; ++c) ok = C.i[c] < n && C.j[c] < n;
      if (!ok) ar.fail("corrupt: the stored columns of particles, bonds and contacts disagree");
      B.set_created(std::size_t(created));
      bond_incidence_valid_ = team_routes_valid_ = false;
      contact_lists_valid_ = false;
      contact_incidence_valid_ = false;
      min_radius_ = S(0);
      motion_ = {S(0), motion_.epoch + 1};
    }
  }

private:
  // The guard's error: the step, the particle and the likely cause.
  [[noreturn]] void blow_up(std::size_t p, const std::string& what) const {
    const auto& P = particles_;
    std::string cause;
    if (p < P.size()) {
      std::vector<S> kt, kr;
      stiffness(kt, kr);
      S own = std::numeric_limits<S>::infinity();
      if (kt[p] > S(0)) own = std::min(own, std::sqrt(P.mass[p] / kt[p]));
      if (kr[p] > S(0)) own = std::min(own, std::sqrt(P.inertia[p] / kr[p]));
      if (!(dt_ <= own))
        cause = detail::concat("the time step ", dt_, " s exceeds this particle's critical estimate ",
                               own, " s (stiffness ", kt[p], " N/m on mass ", P.mass[p],
                               " kg): time step too large, stiffness too high or mass scaling (",
                               settings_.mass_scaling, ") too small");
      else
        cause = detail::concat("a force too large for one step while the time step ", dt_,
                               " s is below this particle's critical estimate ", own,
                               " s: stiffness too high for contacts that formed since the estimate "
                               "(try adaptive_time_step or a smaller time_step_safety), mass "
                               "scaling too small, or overlapping particles at the start");
    }
    throw Error(detail::concat("numerical blow-up at step ", step_, " (t = ", time_, " s): particle ",
                               p, p < particle_id_.size() ? detail::concat(" (number ", particle_id_[p], " at the start)") : std::string(),
                               ": ", what, "; likely cause: ", cause));
  }

  // What a breaking bond leaves for the crack record (filled in the loop,
  // recorded in bond order afterwards).
  struct Breakage {
    std::size_t bond;
    BondFailure mode;
    Vec3<S> position;
    S normal_strain, shear_strain;
    bool crack_face;  // the row stays: its pair is a crack face (MODEL.md 2.4)
  };

  class Clock {
  public:
    explicit Clock(PhaseTimes* t) : times_(t) {
      if (times_) last_ = std::chrono::steady_clock::now();
    }
    void lap(std::size_t phase) {
      if (!times_) return;
      const auto now = std::chrono::steady_clock::now();
      times_->seconds[phase] += std::chrono::duration<double>(now - last_).count();
      last_ = now;
    }
    bool on() const { return times_ != nullptr; }
    // Splits the time since the last lap at `mid` between two phases.
    void split(std::size_t first, std::chrono::steady_clock::time_point mid, std::size_t second) {
      if (!times_) return;
      const auto now = std::chrono::steady_clock::now();
      times_->seconds[first] += std::chrono::duration<double>(mid - last_).count();
      times_->seconds[second] += std::chrono::duration<double>(now - mid).count();
      last_ = now;
    }

  private:
    PhaseTimes* times_;
    std::chrono::steady_clock::time_point last_{};
  };

  void choose_time_step() {
    if (settings_.time_step_target > S(0) && !density_scaled_) scale_densities();
    const S critical = critical_time_step();
    require(std::isfinite(critical), "critical time step", critical,
            "no stiffness acts on any particle: force a time step with set_time_step");
    dt_ = settings_.time_step_safety * critical;
    last_estimate_ = step_;
    ++estimates_;
  }

  // Per-particle mass scaling to settings.time_step_target (once).
  void scale_densities() {
    density_scaled_ = true;
    std::vector<S> kt, kr;
    stiffness(kt, kr);
    const S wanted = settings_.time_step_target / settings_.time_step_safety;
    S total = 0, added = 0;
    auto& P = particles_;
    for (std::size_t p = 0; p < P.size(); ++p) {
      total += P.mass[p];
      S own = std::numeric_limits<S>::infinity();
      if (kt[p] > S(0)) own = std::min(own, std::sqrt(P.mass[p] / kt[p]));
      if (kr[p] > S(0)) own = std::min(own, std::sqrt(P.inertia[p] / kr[p]));
      if (!(own < wanted)) continue;
      const S factor = (wanted / own) * (wanted / own);
      added += P.mass[p] * (factor - S(1));
      P.mass[p] *= factor;
      P.inertia[p] *= factor;
    }
    added_mass_fraction_ = total > S(0) ? added / total : S(0);
  }

  // --- Verlet lists --------------------------------------------------------

  static constexpr bool integrator_reports_moves = [] {
    if constexpr (requires { IntegratorType::reports_max_displacement; })
      return bool(IntegratorType::reports_max_displacement);
    else
      return false;
  }();

  bool needs_rebuild() {
    const S half = S(0.5) * settings_.verlet_skin;
    // The bound sums the largest move of each step: no particle moved more.
    // The 1 % margin covers the round-off of the sum and of the positions.
    if (integrator_reports_moves && moved_bound_ < S(0.99) * half) return false;
    if (timing_) ++times_.exact_skin_checks;
    const S limit2 = half * half;
    S worst = 0;
    for (std::size_t p = 0; p < particles_.size(); ++p) {
      const S d2 = (particles_.position[p] - built_at_[p]).squaredNorm();
      if (d2 > limit2) return true;
      worst = std::max(worst, d2);
    }
    moved_bound_ = std::sqrt(worst);
    return false;
  }

  void rebuild_candidates() {
    if (timing_) ++times_.rebuilds;
    if (settings_.reorder_distance > S(0) && moved_far_since_reorder()) reorder_particles();
    search_.find_pairs(std::span<const Vec3<S>>(particles_.position),
                       std::span<const S>(particles_.radius), S(1), settings_.verlet_skin, pairs_);
    bond_keys_.resize(bonds_.size());
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      bond_keys_[b] = Contacts::pair_key(bonds_.i[b], bonds_.j[b]);
    std::sort(bond_keys_.begin(), bond_keys_.end());
    contacts_.rebuild(pairs_, bond_keys_);
    built_at_ = particles_.position;
    moved_bound_ = S(0);
    candidates_valid_ = true;
    contact_lists_valid_ = false;
    if (!dt_forced_ && dt_ > S(0)) choose_time_step();
  }

  bool moved_far_since_reorder() {
    if (reordered_at_.size() != particles_.size()) {
      reordered_at_ = particles_.position;
      return false;
    }
    const S limit2 = settings_.reorder_distance * settings_.reorder_distance;
    for (std::size_t p = 0; p < particles_.size(); ++p)
      if ((particles_.position[p] - reordered_at_[p]).squaredNorm() > limit2) return true;
    return false;
  }

  void apply_order(const std::vector<Index>& order) {
    update_bond_energy();
    strain_normal_.clear();
    bool identity = true;
    for (std::size_t k = 0; k < order.size() && identity; ++k) identity = order[k] == k;
    if (!identity) {
      particles_.permute(order);
      auto ids = particle_id_;
      for (std::size_t k = 0; k < order.size(); ++k) particle_id_[k] = ids[order[k]];
      if (built_at_.size() == order.size()) {
        auto copy = built_at_;
        for (std::size_t k = 0; k < order.size(); ++k) built_at_[k] = copy[order[k]];
      }
      bonds_.renumber(order);
      bonds_.sort_by_particles();
      contacts_.renumber(order);
      bond_incidence_valid_ = team_routes_valid_ = false;
      contact_lists_valid_ = false;
      for (auto& boundary : boundaries_) boundary.reorder(*this, order);
    }
    reordered_at_ = particles_.position;
  }

  ContactGeometry<S> contact_geometry(Index a, Index b) const {
    const S ra = particles_.radius[a], rb = particles_.radius[b];
    const S dist = (particles_.position[b] - particles_.position[a]).norm();
    const S ma = particles_.mass[a], mb = particles_.mass[b];
    return {ra + rb - dist, ra * rb / (ra + rb), S(0), ma * mb / (ma + mb)};
  }

  // --- lists for the loops ---------------------------------------------------

  // CSR over particles of (bond << 1 | side), side 1: the particle is j;
  // entries in bond order, so a gather adds exactly as the scatter does.
  void build_incidence(std::size_t particles, const std::vector<Index>& i,
                              const std::vector<Index>& j, const std::vector<Index>* subset,
                              std::vector<Index>& offsets, std::vector<Index>& entries) {
    const std::size_t m = subset ? subset->size() : i.size();
    require(m < (std::size_t(1) << 31), "interaction count", m,
            "must be below 2^31 for the parallel force gather");
    offsets.assign(particles + 1, 0);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t c = subset ? (*subset)[k] : k;
      ++offsets[i[c] + 1];
      ++offsets[j[c] + 1];
    }
    for (std::size_t p = 0; p < particles; ++p) offsets[p + 1] += offsets[p];
    entries.resize(offsets[particles]);
    fill_.assign(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t c = subset ? (*subset)[k] : k;
      entries[fill_[i[c]]++] = Index(c << 1);
      entries[fill_[j[c]]++] = Index(c << 1 | 1);
    }
  }

  void ensure_bond_incidence() {
    if (bond_incidence_valid_) return;
    build_incidence(particles_.size(), bonds_.i, bonds_.j, nullptr, bond_offsets_, bond_entries_);
    bond_incidence_valid_ = true;
  }

  // Candidates without an intact bond, in candidate order, with their
  // phase pair; and their incidence for the gather.
  void ensure_contact_lists(bool incidence) {
    if (!contact_lists_valid_) {
      active_.clear();
      contact_pair_.resize(contacts_.size());
      for (std::size_t c = 0; c < contacts_.size(); ++c) {
        if (contacts_.bonded[c]) continue;
        active_.push_back(Index(c));
        contact_pair_[c] = pair_of(contacts_.i[c], contacts_.j[c]);
      }
      contact_lists_valid_ = true;
      contact_incidence_valid_ = false;
    }
    if (incidence && !contact_incidence_valid_) {
      build_incidence(particles_.size(), contacts_.i, contacts_.j, &active_, contact_offsets_,
                      contact_entries_);
      contact_incidence_valid_ = true;
    }
  }

  // --- bonds -------------------------------------------------------------------

  // How a bond pass delivers forces (docs/PERFORMANCE.md, section 2):
  //  direct: adds every bond's force and torques to its particles (one thread);
  //  arrays: writes them to the per-bond arrays (the two-pass gather);
  //  owned:  evaluates the bonds (their history, outputs, power, breakage)
  //          and adds the sides in [own0, own1);
  //  ghost:  evaluates a thread's copies of other threads' bonds (TeamRoutes)
  //          and adds only the sides in [own0, own1): no outputs, no books.
  enum class BondPass : std::uint8_t { direct, arrays, owned, ghost };
  struct Ownership {
    Index own0 = 0, own1 = 0;
    bool owns(Index p) const { return p >= own0 && p < own1; }
  };

  // Bonds b0 .. b1 (or list[b0 .. b1) when a list is given) of the store
  // (the simulation's bonds unless told). The arithmetic of a bond is the
  // same in every pass (and the same as in the first engine).
  template <BondPass Pass>
  BDEM_FLATTEN void bond_block(std::size_t b0, std::size_t b1, S* partial,
                               std::vector<Breakage>& broken, const Index* list = nullptr,
                               const Ownership& owner = {}, Bonds* store = nullptr) {
    auto& P = particles_;
    auto& B = store ? *store : bonds_;
    const Vec3<S>* const x = P.position.data();
    const Vec3<S>* const v = P.velocity.data();
    const Vec3<S>* const w = P.spin.data();
    Vec3<S>* const force = P.force.data();
    Vec3<S>* const torque = P.torque.data();
    const Index* const bi = B.i.data();
    // (the owned pass reads another thread's j from its halo row: route_halo)
    const Index* const bj = Pass == BondPass::owned ? team_j_.data() : B.j.data();
    const PairIndex* const pair = B.pair.data();
    const S* const length0 = B.length0.data();
    const S* const area_of = B.area.data();
    const S* const branch = B.branch_i.data();
    Vec3<S>* const shear = B.shear_displacement.data();
    auto* const lane_state = lane_rows(B.state);  // (the hot part of a split state)
    S* const normal_force = B.normal_force.data();
    S* const damage = B.damage.data();
    const auto* const params_of = bond_params_.data();
    Vec3<S>* const out_f = bond_force_.data();
    Vec3<S>* const out_ti = bond_torque_i_.data();
    Vec3<S>* const out_tj = bond_torque_j_.data();
    const S dt = dt_;
    S work = 0;
    S* const strain_normal = strain_normal_.data();
    auto bond_at = [list](std::size_t k) { return list ? std::size_t(list[k]) : k; };
    // The particle i of the current run of bonds (sorted by i) keeps its
    // force and torque in registers while the run lasts: the same additions
    // in the same order, without a store-to-load chain through memory from
    // one bond to the next. (A bond of another i ends the run before it
    // adds anything, so no bond's j can be the particle held.)
    constexpr Index none = std::numeric_limits<Index>::max();
    Index run_i = none;
    Vec3<S> run_force, run_torque;
    auto flush_run = [&] {
      if (run_i == none) return;
      force[run_i] = run_force;
      torque[run_i] = run_torque;
      run_i = none;
    };
    // After the law: outputs (computed by the caller: the new shear
    // displacement, the power -F_j . (v_j - v_i) at the contact point, the
    // normal force), forces to the particles (or the per-bond arrays),
    // energy sums and the crack record (made by `breakage` when the bond
    // failed), bond by bond in order.
    auto finish = [&](std::size_t b, const Vec3<S>& shear_displacement, S power, S bond_normal_force,
                      S bond_damage, S bond_strain_normal, BondFailure failure,
                      const Vec3<S>& force_j, const Vec3<S>& torque_j, const Vec3<S>& torque_i,
                      auto&& breakage) {
      const Index i = bi[b], j = bj[b];
      shear[b] = shear_displacement;
      if constexpr (Pass == BondPass::arrays) {
        out_f[b] = force_j;
        out_tj[b] = torque_j;
        out_ti[b] = torque_i;
      } else {
        if (Pass == BondPass::direct || owner.owns(j)) {
          force[j] += force_j;
          torque[j] += torque_j;
        }
        if (Pass == BondPass::direct || owner.owns(i)) {
          if (i != run_i) {
            flush_run();
            run_i = i;
            run_force = force[i];
            run_torque = torque[i];
          }
          run_force -= force_j;
          run_torque -= torque_i;
        }
      }
      if constexpr (Pass == BondPass::ghost) return;  // (its owner keeps the outputs and books)
      work -= power;
      normal_force[b] = bond_normal_force;
      damage[b] = bond_damage;
      strain_normal[b] = bond_strain_normal;
      if (failure != BondFailure::none) [[unlikely]]
        broken.push_back(breakage());
    };
    auto one = [&](std::size_t b) {
      const Index i = bi[b], j = bj[b];
      const PairFrame<S> f = pair_frame(x[i], x[j], v[i], v[j], w[i], w[j], branch[b]);
      Vec3<S> u = shear[b];
      advance_shear_displacement(u, f, w[i], w[j], dt);
      const S l0 = length0[b];
      BondStrain<S> e{(f.distance - l0) / l0, u / l0};
      const BondStress<S> s = with_state(
          B.state, b, [&](auto& state) { return BondLawType::respond(params_of[pair[b]], state, e); });
      const S area = area_of[b];
      const Vec3<S> force_j = -area * (s.normal * f.normal + s.shear);
      finish(b, e.shear * l0, force_j.dot(f.relative_velocity), s.normal * area, s.damage, e.normal,
             s.failure, force_j, f.arm_j.cross(force_j), f.arm_i.cross(force_j), [&] {
               return Breakage{b, s.failure, x[i] + f.arm_i, e.normal, e.shear.norm(), s.crack_face};
             });
    };
    std::size_t k = b0;
    if constexpr (std::is_same_v<S, double>) {
      if (batch_kernels_.kinematics) {
        // In batches of 16 bonds: the kinematics and strains in vector lanes
        // (core/bond_batch.hpp), the laws (their vector path where they have
        // one, BondLawLanes, and bond by bond for the rest), the forces and
        // torques in lanes, then outputs and forces to the particles in bond
        // order. The same operations per bond as one(): bit-identical.
        const BondBatchInput in{bi, bj, x, v, w, branch, length0, shear, dt, list};
        BondBatch t;
        BondFailure failure[BondBatch::size];
        bool crack_face[BondBatch::size];
        const bool prefetch_partners = P.size() >= partner_prefetch_min_particles;
        auto column = [&](const double (&a)[3][BondBatch::size], std::size_t q) {
          return Vec3<S>(a[0][q], a[1][q], a[2][q]);
        };
        while (k < b1) {
          const std::size_t n = std::min(BondBatch::size, b1 - k);
          if (!list) {
            prefetch_bond_rows(B, k + bond_prefetch_distance, Pass);
            if (prefetch_partners) prefetch_bond_partners(B, bj, k + BondBatch::size, Pass);
          }
          batch_kernels_.kinematics(in, k, n, t);
          const unsigned by_law =
              law_lanes_ ? law_lanes_(law_lanes_table_, pair, lane_state, list, k, n, t) : (1u << n) - 1;
          for (std::size_t q = 0; q < n; ++q) {
            failure[q] = BondFailure::none;
            if (!(by_law & (1u << q))) continue;
            const std::size_t c = bond_at(k + q);
            BondStrain<S> e{t.strain_normal[q], column(t.strain_shear, q)};
            const BondStress<S> st = with_state(B.state, c, [&](auto& state) {
              return BondLawType::respond(params_of[pair[c]], state, e);
            });
            t.stress_normal[q] = st.normal;
            t.damage[q] = st.damage;
            failure[q] = st.failure;
            crack_face[q] = st.crack_face;
            for (int d = 0; d < 3; ++d) {
              t.strain_shear[d][q] = e.shear[d];
              t.stress_shear[d][q] = st.shear[d];
            }
          }
          for (std::size_t q = 0; q < n; ++q) {
            t.area[q] = area_of[bond_at(k + q)];
            t.minus_area[q] = -t.area[q];
          }
          batch_kernels_.forces(t, n);
          for (std::size_t q = 0; q < n; ++q) {
            const std::size_t c = bond_at(k + q);
            finish(c, column(t.shear_displacement, q), t.power[q], t.normal_force[q], t.damage[q],
                   t.strain_normal[q], failure[q], column(t.force, q), column(t.torque_j, q),
                   column(t.torque_i, q), [&] {
                     return Breakage{c, failure[q], x[bi[c]] + column(t.arm_i, q), t.strain_normal[q],
                                     column(t.strain_shear, q).norm(), crack_face[q]};
                   });
          }
          k += n;
        }
      }
    }
    for (; k < b1; ++k) one(bond_at(k));
    flush_run();
    partial[0] = S(0);
    partial[1] = work;
  }

  // From this many particles on, the bond pass prefetches its j particles
  // (prefetch_bond_partners). Below, their rows (120 bytes each in the five
  // columns the pass reads) stay in the cache, and the ten hints per bond
  // cost time (docs/PERFORMANCE.md, section 2.11: slower at 1e4 particles,
  // faster at 1e5).
  static constexpr std::size_t partner_prefetch_min_particles = 32768;

  // One batch of the store's rows, `first` on (this block's or the next
  // one's), into the cache: every column the bond pass reads, and for
  // writing those it writes (core/prefetch.hpp). Three batches ahead: the
  // best of the distances measured in docs/PERFORMANCE.md, section 2.9.
  static constexpr std::size_t bond_prefetch_distance = 3 * BondBatch::size;
  void prefetch_bond_rows(const Bonds& B, std::size_t first, BondPass pass) {
    constexpr std::size_t m = BondBatch::size;
    if (first + m > B.size()) return;  // (the store's last rows come without)
    prefetch_rows<m>(B.i.data() + first);
    prefetch_rows<m>(B.j.data() + first);
    prefetch_rows<m>(B.pair.data() + first);
    prefetch_rows<m>(B.length0.data() + first);
    prefetch_rows<m>(B.area.data() + first);
    prefetch_rows<m>(B.branch_i.data() + first);
    prefetch_rows<m, true>(B.shear_displacement.data() + first);
    prefetch_rows<m, true>(lane_rows(B.state) + first);  // (a split state's cold part: rarely read)
    if (pass == BondPass::ghost) return;  // (outputs stay with the owner)
    prefetch_rows<m, true>(B.normal_force.data() + first);
    prefetch_rows<m, true>(B.damage.data() + first);
    prefetch_rows<m, true>(strain_normal_.data() + first);
    if (pass != BondPass::arrays) return;
    prefetch_rows<m, true>(bond_force_.data() + first);
    prefetch_rows<m, true>(bond_torque_i_.data() + first);
    prefetch_rows<m, true>(bond_torque_j_.data() + first);
  }

  // The particles j of the next batch (their i are this batch's, or the
  // next ones in order): positions, velocities and spins, and for writing
  // the force and torque the pass adds to. The j of a bond may lie
  // anywhere ahead of i along the space-filling curve (at 1e6 particles
  // one bond in eight reaches more than 4,096 particles ahead), out of the
  // hardware prefetcher's reach. One batch ahead: the bond rows are
  // already in the cache then (prefetch_bond_rows); 8 to 48 rows gave the
  // same (docs/PERFORMANCE.md, section 2.11).
  void prefetch_bond_partners(const Bonds& B, const Index* j_of, std::size_t first, BondPass pass) {
    constexpr std::size_t m = BondBatch::size;
    if (first + m > B.size()) return;
    const Index* const bj = j_of + first;
    const auto& P = particles_;
    for (std::size_t q = 0; q < m; ++q) {
      const Index j = bj[q];
      prefetch_row(P.position.data() + j);
      prefetch_row(P.velocity.data() + j);
      prefetch_row(P.spin.data() + j);
      if (pass == BondPass::arrays || j >= P.size()) continue;  // (forces: the bond's rows; a halo row has none)
      prefetch_row<true>(P.force.data() + j);
      prefetch_row<true>(P.torque.data() + j);
    }
  }

  // Records the broken bonds (bond order), frees the contact candidates of
  // the removed ones (a crack face keeps its pair out of the contacts). The
  // removed rows are compacted by compact_broken().
  void record_broken() {
    auto& B = bonds_;
    for (const auto& k : breakages_) {
      const std::size_t b = k.bond;
      B.broken.push_back({B.id[b], B.i[b], B.j[b], B.pair[b], k.mode, step_, time_, k.position,
                          k.normal_strain, k.shear_strain, k.crack_face});
    }
    const auto& P = particles_;
    for (const auto& k : breakages_) {
      if (k.crack_face) continue;
      const Index i = B.i[k.bond], j = B.j[k.bond];
      const S overlap = P.radius[i] + P.radius[j] - (P.position[j] - P.position[i]).norm();
      contacts_.release_bond(i, j, overlap);
      contact_lists_valid_ = false;
    }
  }
  void compact_broken() {
    bonds_broke_ = true;
    const bool removes = std::any_of(breakages_.begin(), breakages_.end(),
                                     [](const Breakage& k) { return !k.crack_face; });
    if (!removes) {  // (crack faces only: the rows, routes and lists stand)
      breakages_.clear();
      return;
    }
    remove_.assign(bonds_.size(), 0);
    for (const auto& k : breakages_) remove_[k.bond] = !k.crack_face;
    std::size_t kept = 0;
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      if (!remove_[b]) strain_normal_[kept++] = strain_normal_[b];
    strain_normal_.resize(kept);
    bonds_.compact(remove_);
    bond_incidence_valid_ = team_routes_valid_ = false;
    breakages_.clear();
  }

  void sum_bond_partials(std::size_t blocks) {
    S work = 0;
    for (std::size_t k = 0; k < blocks; ++k) work += bond_partial_[2 * k + 1];
    energy_.bond_work += work * dt_;
    bond_energy_stale_ = true;
  }

  // The elastic energy in the bonds at the last force evaluation, computed
  // when it is asked for (energy(), every output, not every step): from
  // each bond's law state and the strain it saw (normal strain kept per
  // bond, shear strain u_s / L0), in fixed blocks.
  void update_bond_energy() const {
    if (!bond_energy_stale_) return;
    bond_energy_stale_ = false;
    const auto& B = bonds_;
    if (strain_normal_.size() != B.size()) return;  // (rows changed by the caller)
    S stored = 0;
    for (std::size_t k = 0; k < block_count(B.size()); ++k) {
      S block = 0;
      for (std::size_t b = k * reduction_block; b < std::min(B.size(), (k + 1) * reduction_block); ++b) {
        const S l0 = B.length0[b];
        const BondStrain<S> e{strain_normal_[b], B.shear_displacement[b] / l0};
        block += BondLawType::stored_energy_density(bond_params_[B.pair[b]], B.state[b], e) *
                 B.area[b] * l0;
      }
      stored += block;
    }
    energy_.bond_stored = stored;
  }

  // --- contacts ------------------------------------------------------------------

  // Contacts list[a0 .. a1) (candidate indices); each writes its stored
  // energy and slip work to its own slot (summed in list order afterwards).
  template <bool Direct>
  BDEM_FLATTEN void contact_block(const Index* list, std::size_t a0, std::size_t a1) {
    auto& P = particles_;
    auto& C = contacts_;
    const Vec3<S>* const x = P.position.data();
    const Vec3<S>* const v = P.velocity.data();
    const Vec3<S>* const w = P.spin.data();
    const S* const radius = P.radius.data();
    const S* const mass = P.mass.data();
    Vec3<S>* const force = P.force.data();
    Vec3<S>* const torque = P.torque.data();
    const Index* const ci = C.i.data();
    const Index* const cj = C.j.data();
    Vec3<S>* const shear = C.shear_displacement.data();
    std::uint8_t* const touching = C.touching.data();
    S* const normal_force = C.normal_force.data();
    if (C.reference_overlap.size() != C.size()) C.reference_overlap.resize(C.size(), S(0));
    const S* const reference = C.reference_overlap.data();
    const Index* const active = list;
    S* const energy = contact_energy_.data();
    const PairIndex* const pair = contact_pair_.data();
    Vec3<S>* const out_f = contact_force_.data();
    Vec3<S>* const out_ti = contact_torque_i_.data();
    Vec3<S>* const out_tj = contact_torque_j_.data();
    const S dt = dt_;
    for (std::size_t a = a0; a < a1; ++a) {
      const std::size_t c = active[a];
      energy[2 * c] = S(0);
      energy[2 * c + 1] = S(0);
      const Index i = ci[c], j = cj[c];
      const S ri = radius[i], rj = radius[j];
      const Vec3<S> d = x[j] - x[i];
      // A crushed pair pushes only beyond its reference overlap.
      const S reach = ri + rj - reference[c];
      if (d.squaredNorm() >= reach * reach) {
        if (touching[c]) {
          touching[c] = 0;
          shear[c].setZero();
          normal_force[c] = S(0);
        }
        continue;
      }
      const S dist = d.norm();
      const S overlap = reach - dist;
      // Contact point in the middle of the geometric overlap.
      const S fraction_i = (ri - S(0.5) * (ri + rj - dist)) / dist;
      const PairFrame<S> f = pair_frame(x[i], x[j], v[i], v[j], w[i], w[j], fraction_i);
      Vec3<S>& u_s = shear[c];
      advance_shear_displacement(u_s, f, w[i], w[j], dt);
      const S mi = mass[i], mj = mass[j];
      const ContactGeometry<S> g{overlap, ri * rj / (ri + rj), -f.relative_velocity.dot(f.normal),
                                 mi * mj / (mi + mj)};
      const ContactForce<S> cf = ContactLawType::respond(contact_params_[pair[c]], g, u_s);
      const Vec3<S> force_j = cf.normal * f.normal + cf.tangential;
      if constexpr (Direct) {
        force[j] += force_j;
        force[i] -= force_j;
        torque[j] += f.arm_j.cross(force_j);
        torque[i] -= f.arm_i.cross(force_j);
      } else {
        out_f[c] = force_j;
        out_tj[c] = f.arm_j.cross(force_j);
        out_ti[c] = f.arm_i.cross(force_j);
      }
      touching[c] = 1;
      normal_force[c] = cf.normal;
      energy[2 * c] = cf.stored_energy;
      energy[2 * c + 1] = cf.slip_work;
    }
  }

  // Contact energies, summed over the active list in candidate order
  // (however and whenever each contact was evaluated).
  void sum_contact_energy() {
    S stored = 0, slip = 0;
    for (const Index c : active_) {
      stored += contact_energy_[2 * c];
      slip += contact_energy_[2 * c + 1];
    }
    energy_.contact_stored = stored;
    energy_.friction_dissipated += slip;
  }

  // --- one thread: scatter ----------------------------------------------------------

  void direct_forces(Clock& clock) {
    particles_.clear_forces();
    const std::size_t nb = bonds_.size(), bond_blocks = block_count(nb);
    bond_partial_.resize(2 * bond_blocks);
    strain_normal_.resize(nb);
    breakages_.clear();
    for (std::size_t k = 0; k < bond_blocks; ++k)
      bond_block<BondPass::direct>(k * reduction_block, std::min(nb, (k + 1) * reduction_block),
                       &bond_partial_[2 * k], breakages_);
    sum_bond_partials(bond_blocks);
    if (!breakages_.empty()) {
      record_broken();
      compact_broken();
    }
    clock.lap(PhaseTimes::bonds);
    ensure_contact_lists(false);
    contact_energy_.resize(2 * contacts_.size());
    contact_block<true>(active_.data(), 0, active_.size());
    sum_contact_energy();
    clock.lap(PhaseTimes::contacts);
  }

  // --- a team: bond-centric pass, then particle-centric gather ---------------------

  // Each particle's forces from the per-interaction arrays, in interaction
  // order: bonds then contacts (Bonds = false: the contacts only, added to
  // the bond forces the owned pass left in the particle arrays).
  template <bool Bonds>
  BDEM_FLATTEN void gather_block(std::size_t p0, std::size_t p1) {
    Vec3<S>* const force = particles_.force.data();
    Vec3<S>* const torque = particles_.torque.data();
    [[maybe_unused]] const Index* const bo = bond_offsets_.data();
    [[maybe_unused]] const Index* const be = bond_entries_.data();
    const Vec3<S>* const bf = bond_force_.data();
    const Vec3<S>* const bti = bond_torque_i_.data();
    const Vec3<S>* const btj = bond_torque_j_.data();
    const Index* const co = contact_offsets_.data();
    const Index* const ce = contact_entries_.data();
    const Vec3<S>* const cf = contact_force_.data();
    const Vec3<S>* const cti = contact_torque_i_.data();
    const Vec3<S>* const ctj = contact_torque_j_.data();
    const std::uint8_t* const touching = contacts_.touching.data();
    for (std::size_t p = p0; p < p1; ++p) {
      Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
      if constexpr (!Bonds) {
        if (co[p] == co[p + 1]) continue;
        f = force[p];
        t = torque[p];
      }
      if constexpr (Bonds)
        for (Index k = bo[p]; k < bo[p + 1]; ++k) {
          const Index e = be[k], b = e >> 1;
          if (e & 1) {
            f += bf[b];
            t += btj[b];
          } else {
            f -= bf[b];
            t -= bti[b];
          }
        }
      for (Index k = co[p]; k < co[p + 1]; ++k) {
        const Index e = ce[k], c = e >> 1;
        if (!touching[c]) continue;
        if (e & 1) {
          f += cf[c];
          t += ctj[c];
        } else {
          f -= cf[c];
          t -= cti[c];
        }
      }
      force[p] = f;
      torque[p] = t;
    }
  }

  // The blocks each thread of a team works on. Particles are split into
  // contiguous runs of blocks; a thread takes the bond (contact) blocks
  // whose first interaction has its particle i in the thread's run, so the
  // particles a thread integrates are mostly those whose bonds it
  // evaluated and whose forces it gathers (fewer cache lines move between
  // cores each step). Which thread runs a block does not change any result:
  // every block writes its own outputs and partial sums.
  struct TeamShare {
    std::array<std::size_t, 2> particle_blocks{}, bond_blocks{}, contact_blocks{};
    // The particles t gathers, scans and integrates: its particle blocks,
    // or in the owned pass those whose forces it adds (their lines are in
    // its cache, and it reads their positions in the next step's pass).
    std::array<std::size_t, 2> owned_particles{};
    bool operator==(const TeamShare&) const = default;
  };
  bool owned_split_fits(std::size_t threads, std::size_t bond_blocks) const {
    const auto& q = owned_split_;
    if (q.size() != threads + 1 || q.front() != 0 || q.back() != bond_blocks) return false;
    for (std::size_t t = 0; t < threads; ++t)
      if (q[t + 1] <= q[t]) return false;
    return true;
  }
  // Each thread's share of the step (team_share_, rewritten only when it
  // changes: the other threads read it every step).
  void share_blocks(int threads, std::size_t particle_blocks, std::size_t contact_blocks,
                    bool owned_pass) {
    compute_shares(threads, particle_blocks, contact_blocks, owned_pass);
    if (share_scratch_ != team_share_) team_share_ = share_scratch_;
  }
  void compute_shares(int threads, std::size_t particle_blocks, std::size_t contact_blocks,
                      bool owned_pass) {
    const std::size_t T = std::size_t(threads);
    share_scratch_.assign(T, TeamShare{});
    // First block of an interaction list whose first item's particle i is
    // at or past `first_particle`; when the list is not sorted by i (no
    // reordering) and that would leave the threads unequal shares, the even
    // split by count instead.
    auto split = [T](const Index* item_i, std::size_t blocks, std::size_t t,
                     std::size_t first_particle, auto item_at) {
      const std::size_t even = (t + 1) * blocks / T;
      std::size_t k = 0;
      while (k < blocks && item_i[item_at(k * reduction_block)] < first_particle) ++k;
      const std::size_t slack = std::max<std::size_t>(1, blocks / (8 * T));
      return (k + slack < even || k > even + slack) ? even : k;
    };
    const std::size_t bond_blocks = block_count(bonds_.size());
    auto bond_at = [](std::size_t b) { return b; };
    auto contact_at = [this](std::size_t a) { return std::size_t(active_[a]); };
    std::size_t b = 0, c = 0;
    for (std::size_t t = 0; t < T; ++t) {
      TeamShare& share = share_scratch_[t];
      share.particle_blocks = {t * particle_blocks / T, (t + 1) * particle_blocks / T};
      share.bond_blocks[0] = b;
      share.contact_blocks[0] = c;
      if (t + 1 < T) {
        const std::size_t next = share.particle_blocks[1] * reduction_block;
        b = std::max(b, split(bonds_.i.data(), bond_blocks, t, next, bond_at));
        c = std::max(c, split(contacts_.i.data(), contact_blocks, t, next, contact_at));
      } else {
        b = bond_blocks;
        c = contact_blocks;
      }
      share.bond_blocks[1] = b;
      share.contact_blocks[1] = c;
      share.owned_particles = {std::min(particles_.size(), share.particle_blocks[0] * reduction_block),
                               std::min(particles_.size(), share.particle_blocks[1] * reduction_block)};
    }
    if (!owned_pass) return;
    if (!owned_split_fits(T, bond_blocks)) {
      owned_split_.assign(T + 1, 0);
      for (std::size_t t = 0; t < T; ++t) owned_split_[t + 1] = share_scratch_[t].bond_blocks[1];
      if (!owned_split_fits(T, bond_blocks)) {  // (fewer bond blocks than threads)
        owned_split_.clear();
        return;
      }
    }
    // The moved split: t owns the particles from the i of its first bond.
    for (std::size_t t = 0; t < T; ++t) {
      TeamShare& share = share_scratch_[t];
      share.bond_blocks = {owned_split_[t], owned_split_[t + 1]};
      auto first_i = [&](std::size_t block) {
        return block >= bond_blocks ? particles_.size() : std::size_t(bonds_.i[block * reduction_block]);
      };
      share.owned_particles = {t == 0 ? 0 : first_i(owned_split_[t]),
                               t + 1 == T ? particles_.size() : first_i(owned_split_[t + 1])};
    }
  }

  // After an owned step: every owned_rebalance_interval such steps, the
  // split moves so that each thread's share of the rows (its bonds and
  // ghosts) matches its measured speed, when the slowest thread took
  // longer than the mean by owned_rebalance_threshold of a block's time.
  // Ghost counts change with the split; the next rounds correct what this
  // one misjudged.
  void rebalance_owned_split(std::size_t threads) {
    if (!settings_.team_rebalance || ++owned_busy_steps_ < owned_rebalance_interval) return;
    owned_busy_steps_ = 0;
    const std::size_t T = threads, bond_blocks = block_count(bonds_.size());
    std::vector<double> busy(T);
    for (std::size_t t = 0; t < T; ++t) busy[t] = owned_busy_[t].seconds;
    for (auto& b : owned_busy_) b.seconds = 0;
    if (!owned_split_fits(T, bond_blocks) || team_routes_.size() != T) return;
    std::vector<double> rows(T), ghosts(T), speed(T);
    double total = 0, speeds = 0, mean = 0;
    std::size_t slowest = 0;
    for (std::size_t t = 0; t < T; ++t) {
      const TeamRoutes& r = team_routes_[t];
      ghosts[t] = double(r.before.size() + r.after.size());
      rows[t] = double(r.bonds[1] - r.bonds[0]) + ghosts[t];
      speed[t] = rows[t] / std::max(busy[t], 1e-12);
      total += rows[t];
      speeds += speed[t];
      mean += busy[t] / double(T);
      if (busy[t] > busy[slowest]) slowest = t;
    }
    const double block_time = double(reduction_block) / speed[slowest];
    if (!(mean > 0) || busy[slowest] - mean < owned_rebalance_threshold * block_time) return;
    std::vector<std::size_t> split(T + 1, 0);
    double owned_rows = 0;
    for (std::size_t t = 0; t + 1 < T; ++t) {
      owned_rows += std::max(0.0, total * speed[t] / speeds - ghosts[t]);
      const auto block = std::size_t(std::lround(owned_rows / double(reduction_block)));
      split[t + 1] = std::clamp(block, split[t] + 1, bond_blocks - (T - 1 - t));
    }
    split[T] = bond_blocks;
    if (split == owned_split_) return;
    owned_split_ = std::move(split);
    team_routes_valid_ = false;
  }

  // The owned pass (ForceScheme::owned): thread t owns the particles of its
  // run of particle blocks and adds every force on them itself, in bond
  // order, so each particle sees the additions of the one-thread scatter in
  // the same order, without per-bond arrays and without any wait inside the
  // force pass. t evaluates the bonds of its blocks (their history, outputs,
  // power and breakage: it is their owner) and adds the sides it owns. A
  // bond of another thread's blocks with a particle of t's is evaluated by t
  // too, as a ghost: on t's own copy of its geometry, shear displacement and
  // law state (`ghosts_before` / `ghosts_after`, the bonds before and after
  // t's blocks), adding t's sides only. The copy's history stays the
  // owner's bit for bit (the same operations on the same particle states),
  // so no thread reads what another writes in the pass but the particle
  // states of the step before (like the halo of a domain decomposition).
  // The copies are taken when the routes are built and renewed after any
  // step that did not advance them (a gather step of the automatic trial);
  // broken or edited bonds rebuild the routes.
  struct TeamRoutes {
    std::size_t particles[2] = {0, 0};
    std::size_t bonds[2] = {0, 0};  // t's bond rows
    std::vector<Index> before, after;  // rows of other threads' bonds t ghosts, in order
    Bonds ghosts_before, ghosts_after;
    // Per block of t's rows: every bond's two particles are t's, so the
    // block runs as BondPass::direct (the same additions without the owner
    // tests: about 2 % of the pass, docs/PERFORMANCE.md, section 2.15).
    std::vector<std::uint8_t> whole_block;
    // The halo: t copies its particles push_from[k] (position, velocity,
    // spin) to the rows push_to[k] past the particles, where another thread
    // reads them in the pass (its own bonds' j through team_j_, its ghosts'
    // i and j): a line a thread wrote moves to the core that reads it
    // (docs/PERFORMANCE.md, section 2.15), so a thread that read another's
    // particles in place would take their lines from it for the rest of the
    // step. Each thread's halo rows start on a line of their own.
    std::vector<Index> push_from, push_to;
    // The threads whose halo rows t reads, and the first of t's blocks
    // that reads one (none: no_block): t waits for their copies only there
    // (TeamStep::stamp), not for the whole team at the start of the pass.
    static constexpr std::size_t no_block = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> halo_owners;
    std::size_t halo_block = no_block;
    // Empty, in the memory it holds (a rebuild then faults in no fresh
    // pages, which are slow to fault in: docs/PERFORMANCE.md 2.16).
    void reset() {
      particles[0] = particles[1] = bonds[0] = bonds[1] = 0;
      before.clear();
      after.clear();
      whole_block.clear();
      push_from.clear();
      push_to.clear();
      halo_owners.clear();
      halo_block = no_block;
    }
  };
  // Where each thread's halo rows start (the last entry: the rows in all),
  // and the j of every bond with a j of another thread renamed to the
  // halo row that holds its copy for the bond's thread.
  std::vector<std::size_t> halo_rows_;
  std::vector<Index> team_j_;
  std::vector<Index> halo_reads_, halo_row_of_;  // (route_halo's scratch)
  // The terms of thread t's first particles (integrate_run) added to the
  // sums of the block they belong to, after those of the threads before t.
  void append_integrator_tail(std::size_t t) {
    const std::vector<S>& tail = integrator_tails_[t];
    if (tail.empty()) return;
    S* sums = &integrator_partial_[4 * (team_share_[t].owned_particles[0] / reduction_block)];
    for (std::size_t r = 0; r < tail.size(); r += 4) {
      sums[0] += tail[r];
      sums[1] += tail[r + 1];
      sums[2] += tail[r + 2];
      sums[3] = std::max(sums[3], tail[r + 3]);
    }
  }

  void route_bonds(std::size_t threads) {
    const std::size_t nb = bonds_.size();
    bool valid = team_routes_valid_ && team_routes_.size() == threads;
    for (std::size_t t = 0; valid && t < threads; ++t) {
      const TeamShare& share = team_share_[t];
      valid = team_routes_[t].particles[0] == share.owned_particles[0] &&
              team_routes_[t].particles[1] == share.owned_particles[1] &&
              team_routes_[t].bonds[0] == std::min(nb, share.bond_blocks[0] * reduction_block) &&
              team_routes_[t].bonds[1] == std::min(nb, share.bond_blocks[1] * reduction_block);
    }
    if (valid) {
      if (ghosts_current_at_ != step_)
        for (TeamRoutes& r : team_routes_) {
          r.ghosts_before.copy_history(bonds_, r.before);
          r.ghosts_after.copy_history(bonds_, r.after);
        }
      return;
    }
    team_routes_.resize(threads);
    for (TeamRoutes& r : team_routes_) r.reset();
    for (std::size_t t = 0; t < threads; ++t) {
      TeamRoutes& r = team_routes_[t];
      const TeamShare& share = team_share_[t];
      r.particles[0] = share.owned_particles[0];
      r.particles[1] = share.owned_particles[1];
      r.bonds[0] = std::min(nb, share.bond_blocks[0] * reduction_block);
      r.bonds[1] = std::min(nb, share.bond_blocks[1] * reduction_block);
    }
    auto owner_of = [&](Index p) {
      std::size_t t = 0;
      while (t + 1 < threads && p >= team_routes_[t].particles[1]) ++t;
      return t;
    };
    for (std::size_t t = 0; t < threads; ++t)
      for (std::size_t b = team_routes_[t].bonds[0]; b < team_routes_[t].bonds[1]; ++b) {
        auto ghost_for = [&](std::size_t o) {
          if (o == t) return;
          TeamRoutes& r = team_routes_[o];
          (b < r.bonds[0] ? r.before : r.after).push_back(Index(b));
        };
        const std::size_t oi = owner_of(bonds_.i[b]), oj = owner_of(bonds_.j[b]);
        ghost_for(oi);
        if (oj != oi) ghost_for(oj);
        TeamRoutes& r = team_routes_[t];
        const std::size_t k = (b - r.bonds[0]) / reduction_block;
        if (k >= r.whole_block.size()) r.whole_block.push_back(1);
        if (oi != t || oj != t) r.whole_block[k] = 0;
      }
    for (TeamRoutes& r : team_routes_) {
      bonds_.rows_into(r.before, r.ghosts_before);
      bonds_.rows_into(r.after, r.ghosts_after);
    }
    route_halo(threads, owner_of);
    team_routes_valid_ = true;
  }

  // The halo of every thread (TeamRoutes::push_from): the particles of
  // other threads its pass reads, sorted, each given a row past the
  // particles; its bonds' j and its ghosts' i and j renamed to those rows.
  template <class OwnerOf>
  void route_halo(std::size_t threads, const OwnerOf& owner_of) {
    const std::size_t n = particles_.size();
    constexpr std::size_t line_rows = 8;  // (8 rows of 24 bytes: whole lines)
    auto pad = [](std::size_t r) { return (r + line_rows - 1) / line_rows * line_rows + line_rows; };
    halo_rows_.assign(threads + 1, 0);
    team_j_.assign(bonds_.j.begin(), bonds_.j.end());
    std::vector<Index>& reads = halo_reads_;
    std::vector<Index>& row_of = halo_row_of_;
    row_of.resize(n);
    std::size_t row = pad(n);
    for (std::size_t t = 0; t < threads; ++t) {
      TeamRoutes& r = team_routes_[t];
      auto remote = [&](Index p) { return owner_of(p) != t; };
      reads.clear();
      for (std::size_t b = r.bonds[0]; b < r.bonds[1]; ++b)
        if (remote(bonds_.j[b])) {
          reads.push_back(bonds_.j[b]);
          r.halo_block = std::min(r.halo_block, (b - r.bonds[0]) / reduction_block);
        }
      for (const Bonds* g : {&r.ghosts_before, &r.ghosts_after})
        for (std::size_t k = 0; k < g->size(); ++k)
          for (Index p : {g->i[k], g->j[k]})
            if (remote(p)) reads.push_back(p);
      for (Index p : reads) r.halo_owners.push_back(owner_of(p));
      std::sort(r.halo_owners.begin(), r.halo_owners.end());
      r.halo_owners.erase(std::unique(r.halo_owners.begin(), r.halo_owners.end()), r.halo_owners.end());
      std::sort(reads.begin(), reads.end());
      reads.erase(std::unique(reads.begin(), reads.end()), reads.end());
      halo_rows_[t] = row;
      for (Index p : reads) {
        row_of[p] = Index(row);
        TeamRoutes& from = team_routes_[owner_of(p)];
        from.push_from.push_back(p);
        from.push_to.push_back(Index(row++));
      }
      for (std::size_t b = r.bonds[0]; b < r.bonds[1]; ++b)
        if (remote(bonds_.j[b])) team_j_[b] = row_of[bonds_.j[b]];
      for (Bonds* g : {&r.ghosts_before, &r.ghosts_after})
        for (std::size_t k = 0; k < g->size(); ++k) {
          if (remote(g->i[k])) g->i[k] = row_of[g->i[k]];
          if (remote(g->j[k])) g->j[k] = row_of[g->j[k]];
        }
      row = pad(row);
    }
    halo_rows_[threads] = row;
    // (capacity now, so that growing the columns in a step moves no data
    // and keeps the pointers a boundary may hold from prepare_parts; with
    // room for a halo twice this one's, as a moved split changes it)
    for (auto* c : halo_columns())
      if (c->capacity() < row) c->reserve(row + (row - n));
  }
  // The particle columns the pass reads, which hold the halo rows (during
  // the team's region only: outside a step every column has size() rows).
  std::array<Vec3Column<S>*, 3> halo_columns() {
    return {&particles_.position, &particles_.velocity, &particles_.spin};
  }
  void grow_halo_rows() {
    const std::size_t rows = halo_rows_.empty() ? particles_.size() : halo_rows_.back();
    for (auto* c : halo_columns()) c->resize(rows);
  }
  void drop_halo_rows() {
    for (auto* c : halo_columns()) c->resize(particles_.size());
  }
  void push_halo(std::size_t t) {
    const TeamRoutes& r = team_routes_[t];
    // (past the cache: the reader's core holds these rows from the step
    // before, and an ordinary store would fetch each line back from it
    // first; 1-2 % of the default two-thread step, docs/PERFORMANCE.md 2.15)
    for (auto* c : halo_columns()) {
      Vec3<S>* const rows = c->data();
      for (std::size_t k = 0; k < r.push_from.size(); ++k) stream_row(rows[r.push_to[k]], rows[r.push_from[k]]);
    }
    stream_fence();
  }

  // advance_block(..., partial, terms): each particle's terms (integrate_run).
  static constexpr bool integrator_has_terms = requires(
      ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set, std::size_t k, S* terms) {
    IntegratorType::advance_block(p, dt, set, k, k, terms, terms);
  };
  static constexpr bool integrator_has_blocks = requires(
      ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set, std::size_t k, S* partial) {
    IntegratorType::advance_block(p, dt, set, k, k, partial);
    { IntegratorType::reduce(partial, k) } -> std::same_as<StepReport<S>>;
  };

  // One step's forces, boundaries and (with a block-wise integrator) the
  // integration in one parallel region (team_thread): bonds and the
  // contacts of the step's active list run side by side, then (only in a
  // step that broke bonds) one thread records the breakages and evaluates
  // the contacts they free, then every particle gathers its forces, one
  // thread runs the boundaries, and the team integrates. Two waits
  // (SpinBarrier) in a step without breakage, besides the region's own
  // fork and join (or run_while's two waits); one when every boundary runs
  // in parts and then only sums them (Boundary::sums_only): the team then
  // integrates at once, and the sums run after the join. In the owned pass
  // a thread also waits, before its first read of a halo row, for the
  // threads that copy its halo rows (route_halo).
  // The scheme of a team step. automatic: both run (bit-identical results)
  // in alternating rounds, and the one with the shorter median round is
  // kept: which is faster depends on the sample and the machine
  // (docs/PERFORMANCE.md, section 2). A round's first step is not timed
  // (it renews what the other scheme left: the ghost copies, the cache).
  // The trial runs over the first team steps and again every
  // scheme_retrial_interval team steps: the first one sees the owned pass
  // before its split is balanced, and a noisy machine can mislead one
  // trial (a first trial has kept the slower gather: docs/PERFORMANCE.md).
  ForceScheme team_scheme(int threads) {
    if (settings_.force_scheme != ForceScheme::automatic || threads <= 1)
      return settings_.force_scheme == ForceScheme::owned ? ForceScheme::owned : ForceScheme::gather;
    if (team_choice_ != ForceScheme::automatic) {
      if (++steps_since_choice_ < scheme_retrial_interval) return team_choice_;
      team_choice_ = ForceScheme::automatic;
      steps_since_choice_ = 0;
      scheme_trial_step_ = 0;
      for (auto& seconds : scheme_trial_seconds_) seconds.clear();
    }
    const auto now = std::chrono::steady_clock::now();
    const std::uint32_t k = scheme_trial_step_++;
    if (k > 0 && k % scheme_trial_round == 0) {
      const std::uint32_t round = k / scheme_trial_round - 1;
      scheme_trial_seconds_[round % 2].push_back(
          std::chrono::duration<double>(now - scheme_round_start_).count());
      if (round + 1 == scheme_trial_rounds) {
        auto median = [](std::vector<double> v) {
          std::sort(v.begin(), v.end());
          return v[v.size() / 2];
        };
        team_choice_ = median(scheme_trial_seconds_[1]) < median(scheme_trial_seconds_[0])
                           ? ForceScheme::owned
                           : ForceScheme::gather;
        return team_choice_;
      }
    }
    if (k % scheme_trial_round == 1) scheme_round_start_ = now;
    return (k / scheme_trial_round) % 2 ? ForceScheme::owned : ForceScheme::gather;
  }

  // What one team step carries from its start (serial) through the
  // region (every thread) to its finish (serial).
  struct TeamStep {
    int threads = 1;
    bool owned_pass = false, timed = false, late_boundaries = false;
    std::size_t n = 0, nb = 0, bond_blocks = 0, particle_blocks = 0, contact_blocks = 0;
    IntegratorSettings<S> integ{};
    std::chrono::steady_clock::time_point t_bonds{}, t_forces{}, t_boundaries{}, t_gathered{};
    int broke = 0;  // (set inside the region only, atomically)
    std::uint64_t stamp = 0;  // (of the owned pass: its halo copies are ready once halo_ready_[t] has it)
  };

  IntegratorSettings<S> integrator_settings() const {
    return {settings_.local_damping, settings_.gravity, batch_kernels_.width};
  }
  // The threads of a step when `available` are at hand (1: the direct
  // path, or too few interactions to share).
  int step_threads(int available) const {
    if (settings_.force_scheme == ForceScheme::direct) return 1;
    return team_size_of(available, bonds_.size() + contacts_.size(), parallel_min_interactions);
  }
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
    if (max_threads <= 1 || !candidates_valid_ || dt_ <= S(0) || needs_rebuild()) return 1;
    return step_threads(max_threads);
  }

  // After a step: the books, the clock of the step, adaptive time step, observers.
  void finish_step(const StepReport<S>& report, Clock& clock) {
    energy_.kinetic = report.kinetic_energy;
    energy_.damping_dissipated += report.damping_work;
    energy_.gravity_work += report.gravity_work;
    moved_bound_ += report.max_displacement;
    motion_.moved += report.max_displacement;
    last_report_ = report;
    ++step_;
    // Energy the sample holds before any loading (overlaps of the packing),
    // for the kinetic-energy guard.
    if (step_ == 1) initial_energy_ = energy_.contact_stored + energy_.boundary_stored;
    if (settings_.adaptive_time_step && !dt_forced_) {
      if (bonds_broke_) renew_time_step_ = true;
      if (renew_time_step_ && step_ >= last_estimate_ + settings_.time_step_interval) {
        choose_time_step();
        renew_time_step_ = false;
      }
    }
    bonds_broke_ = false;
    time_ += dt_;
    clock.lap(PhaseTimes::integrate);
    for (auto& [every, observer] : observers_)
      if (step_ % every == 0) observer(*this);
    clock.lap(PhaseTimes::observers);
    if (timing_) ++times_.steps;
  }

  // The steps of run_while in one region of `threads`, while the next step
  // fits it (region_team). Returns false once more() returned false, true
  // when the next step must run outside a region.
  template <class More>
  bool team_region(int threads, More& more) {
#ifdef _OPENMP
    bool stopped = false, go = false, started = false;
    std::exception_ptr error;
    TeamStep team;
    Clock clock(nullptr);
#pragma omp parallel num_threads(threads)
    {
      const std::size_t t = std::size_t(omp_get_thread_num());
      // (a smaller team than asked would never pass the barrier: leave)
      const bool whole = omp_get_num_threads() == threads;
      if (!whole && t == 0)
        error = std::make_exception_ptr(Error(detail::concat(
            "the OpenMP runtime gave ", omp_get_num_threads(), " threads for a team of ", threads,
            "; set OMP_DYNAMIC=false or lower OMP_NUM_THREADS")));
      while (whole) {
        if (t == 0) {
          go = false;
          if (!error) {
            try {
              if (started) {
                started = false;
                finish_step(team_finish(team, clock), clock);
                stopped = !more();
              }
              if (!stopped) {
                clock = Clock(timing_ ? &times_ : nullptr);
                if (region_team(threads) == threads) {
                  clock.lap(PhaseTimes::neighbours);
                  team = team_start(threads);
                  started = go = true;
                }
              }
            } catch (...) {
              error = std::current_exception();
            }
          }
        }
        // (the master's writes above are seen by all after the wait)
        team_barrier_.wait(unsigned(threads));
        if (!go) break;
        team_thread(team, t);
        team_barrier_.wait(unsigned(threads));
      }
    }
    if (error) std::rethrow_exception(error);
    return !stopped;
#else
    (void)threads, (void)more;  // (max_team() is 1 without OpenMP: never called)
    return true;
#endif
  }

  TeamStep team_start(int threads) {
    TeamStep f;
    f.threads = threads;
    f.owned_pass = threads > 1 && team_scheme(threads) == ForceScheme::owned;
    f.integ = integrator_settings();
    f.timed = timing_;
    const std::size_t n = f.n = particles_.size();
    if (!f.owned_pass) ensure_bond_incidence();
    ensure_contact_lists(true);
    const std::size_t nb = f.nb = bonds_.size();
    f.bond_blocks = block_count(nb);
    bond_partial_.resize(2 * f.bond_blocks);
    strain_normal_.resize(nb);
    bond_force_.resize(nb);
    bond_torque_i_.resize(nb);
    bond_torque_j_.resize(nb);
    contact_force_.resize(contacts_.size());
    contact_torque_i_.resize(contacts_.size());
    contact_torque_j_.resize(contacts_.size());
    contact_energy_.resize(2 * contacts_.size());
    if (team_broken_.size() < std::size_t(threads)) team_broken_.resize(std::size_t(threads));
    for (auto& list : team_broken_)
      if (!list.empty()) list.clear();  // (not a write to a line another thread reads, when empty)
    f.particle_blocks = block_count(n);
    f.contact_blocks = block_count(active_.size());
    integrator_partial_.resize(4 * f.particle_blocks);
    breakages_.clear();
    if (threads > 1) share_blocks(threads, f.particle_blocks, f.contact_blocks, f.owned_pass);
    if (f.owned_pass) {
      if (owned_busy_.size() < std::size_t(threads)) owned_busy_.resize(std::size_t(threads));
      if (halo_ready_.size() < std::size_t(threads)) halo_ready_.resize(std::size_t(threads));
      route_bonds(std::size_t(threads));
      f.stamp = ++halo_stamp_;
    }
    if (integrator_tails_.size() < std::size_t(threads)) integrator_tails_.resize(std::size_t(threads));
    if (threads > 1) {
      for (auto& boundary : boundaries_)
        if (boundary.apply_part) boundary.prepare_parts(*this, std::size_t(threads));
      f.late_boundaries = std::all_of(boundaries_.begin(), boundaries_.end(), [](const Boundary& b) {
        return b.apply_part && b.sums_only;
      });
      if (f.owned_pass) grow_halo_rows();
    }
    return f;
  }

  void team_bonds(std::size_t k, std::vector<Breakage>& broken, std::size_t nb) {
    bond_block<BondPass::arrays>(k * reduction_block, std::min(nb, (k + 1) * reduction_block),
                                 &bond_partial_[2 * k], broken);
  }
  void team_contacts(std::size_t k) {
    contact_block<false>(active_.data(), k * reduction_block,
                         std::min(active_.size(), (k + 1) * reduction_block));
  }
  // The owned pass of thread t (see TeamRoutes); await_halo() before the
  // first read of a halo row.
  template <class AwaitHalo>
  void owned_bonds_and_contacts(std::size_t t, std::vector<Breakage>& broken, std::size_t nb,
                                AwaitHalo&& await_halo) {
    TeamRoutes& r = team_routes_[t];
    const TeamShare& mine = team_share_[t];
    const Ownership own{Index(r.particles[0]), Index(r.particles[1])};
    for (std::size_t p = r.particles[0]; p < r.particles[1]; ++p) {
      particles_.force[p].setZero();
      particles_.torque[p].setZero();
    }
    S unused[2];
    std::vector<Breakage> none;  // (a ghost records nothing)
    if (!r.ghosts_before.empty()) await_halo();
    bond_block<BondPass::ghost>(0, r.ghosts_before.size(), unused, none, nullptr, own, &r.ghosts_before);
    for (std::size_t k = mine.contact_blocks[0]; k < mine.contact_blocks[1]; ++k) team_contacts(k);
    for (std::size_t k = mine.bond_blocks[0]; k < mine.bond_blocks[1]; ++k) {
      if (k - mine.bond_blocks[0] == r.halo_block) await_halo();
      const std::size_t b0 = k * reduction_block, b1 = std::min(nb, (k + 1) * reduction_block);
      if (r.whole_block[k - mine.bond_blocks[0]])
        bond_block<BondPass::direct>(b0, b1, &bond_partial_[2 * k], broken);
      else
        bond_block<BondPass::owned>(b0, b1, &bond_partial_[2 * k], broken, nullptr, own);
    }
    if (!r.ghosts_after.empty()) await_halo();
    bond_block<BondPass::ghost>(0, r.ghosts_after.size(), unused, none, nullptr, own, &r.ghosts_after);
  }
  // One thread, once every thread is past the bonds and contacts.
  void team_breakage() {
    breakages_.clear();
    for (const auto& list : team_broken_) breakages_.insert(breakages_.end(), list.begin(), list.end());
    previous_active_ = active_;
    record_broken();
    ensure_contact_lists(true);
    freed_.clear();
    std::set_difference(active_.begin(), active_.end(), previous_active_.begin(),
                        previous_active_.end(), std::back_inserter(freed_));
    contact_block<false>(freed_.data(), 0, freed_.size());
  }
  // Particles [p0, p1): the owned pass added their bond forces already.
  void team_gather(const TeamStep& f, std::size_t p0, std::size_t p1) {
    if (f.owned_pass)
      gather_block<false>(p0, p1);
    else
      gather_block<true>(p0, p1);
  }
  void team_boundaries(TeamStep& f) {
    if (f.timed) f.t_forces = std::chrono::steady_clock::now();
    // The books and the bond rows as the one-thread path leaves them
    // before the boundaries run (same sums in the same order).
    sum_bond_partials(f.bond_blocks);
    sum_contact_energy();
    if (!breakages_.empty()) compact_broken();
    for (auto& boundary : boundaries_) boundary.apply(*this);
    if (f.timed) f.t_boundaries = std::chrono::steady_clock::now();
  }
  // Thread t's run [p0, p1) of particles: whole blocks write their sums;
  // a run that begins inside a block (another thread began it) keeps its
  // particles' terms one by one, added to that block's sums in particle
  // order after the team (append_integrator_tail): the one-thread sums.
  void integrate_run(const TeamStep& f, std::size_t t, std::size_t p0, std::size_t p1) {
    if constexpr (integrator_has_blocks) {
      auto& tail = integrator_tails_[t];  // (t's own: resized by t only)
      std::size_t q = p0;
      if (q >= p1 || q % reduction_block == 0) tail.clear();
      if (q < p1 && q % reduction_block != 0) {
        const std::size_t e = std::min(p1, (q / reduction_block + 1) * reduction_block);
        tail.resize(4 * (e - q));
        if constexpr (integrator_has_terms) {
          IntegratorType::advance_block(particles_, dt_, f.integ, q, e, nullptr, tail.data());
        } else {
          for (std::size_t r = q; r < e; ++r)
            IntegratorType::advance_block(particles_, dt_, f.integ, r, r + 1, &tail[4 * (r - q)]);
        }
        q = e;
      }
      while (q < p1) {
        const std::size_t k = q / reduction_block, e = std::min(p1, (k + 1) * reduction_block);
        IntegratorType::advance_block(particles_, dt_, f.integ, q, e, &integrator_partial_[4 * k]);
        q = e;
      }
    } else {
      (void)f, (void)t, (void)p0, (void)p1;
    }
  }

  // A team step of one thread (ForceScheme::gather on one thread).
  void team_alone(TeamStep& f) {
    for (std::size_t k = 0; k < f.bond_blocks; ++k) team_bonds(k, team_broken_[0], f.nb);
    if (f.timed) f.t_bonds = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < f.contact_blocks; ++k) team_contacts(k);
    if (!team_broken_[0].empty()) team_breakage();
    team_gather(f, 0, f.n);
    team_boundaries(f);
    integrate_run(f, 0, 0, f.n);
  }

  // Thread t's part of a team step, inside a region of f.threads.
  void team_thread(TeamStep& f, std::size_t t) {
#ifdef _OPENMP
    const unsigned threads = unsigned(f.threads);
    auto& broken = team_broken_[t];
    const TeamShare& mine = team_share_[t];
    if (f.owned_pass) {
      auto busy_from = std::chrono::steady_clock::now();
      push_halo(t);
      halo_ready_[t].set(f.stamp);
      bool awaited = false;
      auto await_halo = [&] {
        if (awaited) return;
        awaited = true;
        const auto from = std::chrono::steady_clock::now();
        for (std::size_t o : team_routes_[t].halo_owners) halo_ready_[o].wait_for(f.stamp, threads);
        busy_from += std::chrono::steady_clock::now() - from;  // (not the wait)
      };
      owned_bonds_and_contacts(t, broken, f.nb, await_halo);
      owned_busy_[t].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_from).count();
      if (!broken.empty()) {
#pragma omp atomic write
        f.broke = 1;
      }
    } else {
      for (std::size_t k = mine.bond_blocks[0]; k < mine.bond_blocks[1]; ++k) team_bonds(k, broken, f.nb);
      if (!broken.empty()) {
#pragma omp atomic write
        f.broke = 1;
      }
      if (f.timed) {
        team_barrier_.wait(threads);
        if (t == 0) f.t_bonds = std::chrono::steady_clock::now();
      }
      for (std::size_t k = mine.contact_blocks[0]; k < mine.contact_blocks[1]; ++k) team_contacts(k);
    }
    team_barrier_.wait(threads);
    if (f.timed && f.owned_pass && t == 0) f.t_bonds = std::chrono::steady_clock::now();
    int any;
#pragma omp atomic read
    any = f.broke;
    if (any) {
      if (t == 0) team_breakage();
      team_barrier_.wait(threads);
    }
    const std::size_t p0 = mine.owned_particles[0], p1 = mine.owned_particles[1];
    team_gather(f, p0, p1);
    for (auto& boundary : boundaries_)
      if (boundary.apply_part) boundary.apply_part(*this, t, p0, p1);
    if (!f.late_boundaries) {
      team_barrier_.wait(threads);
      if (t == 0) team_boundaries(f);
      team_barrier_.wait(threads);
    } else if (f.timed && t == 0) {
      f.t_gathered = std::chrono::steady_clock::now();
    }
    integrate_run(f, t, p0, p1);
#else
    (void)f, (void)t;
#endif
  }

  StepReport<S> team_finish(TeamStep& f, Clock& clock) {
    const std::size_t threads = std::size_t(f.threads);
    if (threads > 1) {
      if (f.owned_pass) drop_halo_rows();
      if (f.late_boundaries) team_boundaries(f);
    }
    if constexpr (integrator_has_blocks)
      for (std::size_t t = 1; t < threads; ++t) append_integrator_tail(t);
    if (f.owned_pass) {
      ghosts_current_at_ = step_ + 1;  // (the step the ghosts are ready for)
      rebalance_owned_split(threads);
    }
    StepReport<S> report;
    if constexpr (integrator_has_blocks)
      report = IntegratorType::reduce(integrator_partial_.data(), f.particle_blocks);
    else
      report = IntegratorType::advance(particles_, dt_, f.integ);
    if (f.timed) {
      clock.split(PhaseTimes::bonds, f.t_bonds, PhaseTimes::contacts);
      // (split put everything after t_bonds into contacts: move the
      // boundaries and the integration to their own phases.)
      const double boundary_s = std::chrono::duration<double>(f.t_boundaries - f.t_forces).count();
      // (after t_boundaries, or, with the boundaries run last, after the
      // gather and parts of thread 0 less the boundaries)
      const auto now = std::chrono::steady_clock::now();
      const double rest_s =
          f.t_gathered != decltype(f.t_gathered){}
              ? std::chrono::duration<double>(now - f.t_gathered).count() - boundary_s
              : std::chrono::duration<double>(now - f.t_boundaries).count();
      times_.seconds[PhaseTimes::contacts] -= boundary_s + rest_s;
      times_.seconds[PhaseTimes::boundaries] += boundary_s;
      times_.seconds[PhaseTimes::integrate] += rest_s;
    }
    return report;
  }

  ParticleStore<S> particles_;
  Table table_;
  SimulationSettings<S> settings_;
  std::vector<typename BondLawType::Params> bond_params_;
  BondBatchKernels batch_kernels_;
  using LawLanes = BondLawLanes<BondLawType>;
  typename LawLanes::Table law_lanes_table_{};
  typename LawLanes::Kernel law_lanes_ = nullptr;
  std::vector<typename ContactLawType::Params> contact_params_;
  Bonds bonds_;
  Contacts contacts_;
  SearchType search_;
  PairList pairs_;
  std::vector<std::uint64_t> bond_keys_;
  Vec3Column<S> built_at_, reordered_at_;
  S moved_bound_ = S(0);
  MotionBound<S> motion_{};
  std::vector<Index> particle_id_;
  std::vector<std::uint8_t> remove_;
  std::vector<Breakage> breakages_;
  std::vector<std::vector<Breakage>> team_broken_;
  std::vector<TeamShare> team_share_, share_scratch_;
  std::vector<TeamRoutes> team_routes_;
  ForceScheme team_choice_ = ForceScheme::automatic;  // automatic: not chosen yet
  std::uint32_t scheme_trial_step_ = 0, steps_since_choice_ = 0;
  std::vector<double> scheme_trial_seconds_[2];
  std::chrono::steady_clock::time_point scheme_round_start_{};
  std::vector<S> bond_partial_, contact_energy_, integrator_partial_, strain_normal_;
  std::vector<std::vector<S>> integrator_tails_;  // (integrate_run)
  mutable bool bond_energy_stale_ = false;
  std::vector<Index> previous_active_, freed_;
  // Gather path: per-interaction results and incidence lists.
  Vec3Column<S> bond_force_, bond_torque_i_, bond_torque_j_;
  Vec3Column<S> contact_force_, contact_torque_i_, contact_torque_j_;
  std::vector<Index> bond_offsets_, bond_entries_, contact_offsets_, contact_entries_;
  std::vector<Index> active_, fill_;
  std::vector<PairIndex> contact_pair_;
  bool bond_incidence_valid_ = false, contact_lists_valid_ = false, contact_incidence_valid_ = false;
  bool team_routes_valid_ = false;
  SpinBarrier team_barrier_;  // (the team step's waits)
  std::vector<SpinFlag> halo_ready_;  // (thread t's halo copies of the owned step with that stamp are in place)
  std::uint64_t halo_stamp_ = 0;
  std::vector<std::size_t> owned_split_;  // bond-block boundaries of the owned pass
  // Seconds per thread in the owned pass since the last rebalance (a line
  // each: every thread adds to its own every step).
  struct alignas(64) BusyTime {
    double seconds = 0;
  };
  std::vector<BusyTime> owned_busy_;
  std::uint32_t owned_busy_steps_ = 0;
  std::uint64_t ghosts_current_at_ = std::numeric_limits<std::uint64_t>::max();  // (TeamRoutes)
  std::vector<Boundary> boundaries_;
  std::vector<std::pair<std::uint64_t, std::function<void(const Simulation&)>>> observers_;
  mutable EnergyLedger<S> energy_;
  bool timing_ = false;
  PhaseTimes times_;
  S dt_ = S(0);
  bool dt_forced_ = false;
  bool density_scaled_ = false, bonds_broke_ = false, renew_time_step_ = false;
  S added_mass_fraction_ = S(0);
  std::uint64_t last_estimate_ = 0, estimates_ = 0;
  bool candidates_valid_ = false;
  std::uint64_t step_ = 0;
  S time_ = S(0);
  StepReport<S> last_report_{};
  S initial_energy_ = S(0);
  mutable S min_radius_ = S(0);
};

}  // namespace bdem
