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
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/pair_kinematics.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/integrate/concepts.hpp>
#include <bdem/integrate/time_step.hpp>
#include <bdem/laws/concepts.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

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

template <class S>
struct SimulationSettings {
  S local_damping = S(0);             // Cundall alpha_d in [0, 1)
  Vec3<S> gravity = Vec3<S>::Zero();
  S verlet_skin = S(0);               // 0: 0.1 x the smallest radius
  S time_step_safety = S(0.3);        // dt = safety x critical estimate
  S mass_scaling = S(1);              // density (mass and inertia) factor

  void validate() const {
    require(std::isfinite(local_damping) && local_damping >= S(0) && local_damping < S(1),
            "local_damping", local_damping, "must lie in [0, 1)");
    for (int k = 0; k < 3; ++k) require_finite(gravity[k], "gravity");
    require_non_negative(verlet_skin, "verlet_skin");
    require(std::isfinite(time_step_safety) && time_step_safety > S(0) && time_step_safety <= S(1),
            "time_step_safety", time_step_safety, "must lie in (0, 1]");
    require_positive(mass_scaling, "mass_scaling");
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
  // stiffness it imposes on particles, for the time-step estimate.
  struct Boundary {
    std::function<void(Simulation&)> apply;
    std::function<void(const Simulation&, std::vector<S>&)> add_stiffness;
  };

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
    if (settings_.verlet_skin == S(0) && !particles_.empty())
      settings_.verlet_skin =
          S(0.1) * *std::min_element(particles_.radius.begin(), particles_.radius.end());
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
    return n;
  }

  void add_boundary(Boundary boundary) { boundaries_.push_back(std::move(boundary)); }
  void add_boundary(std::function<void(Simulation&)> apply) { boundaries_.push_back({std::move(apply), {}}); }
  // Called after every `every`-th step (and never more often).
  void add_observer(std::uint64_t every, std::function<void(const Simulation&)> observer) {
    require(every > 0, "observer interval", every, "must be >= 1");
    observers_.push_back({every, std::move(observer)});
  }

  // Critical time step estimate (integrate/time_step.hpp) with the bonds,
  // the current contacts and the boundaries.
  S critical_time_step() const {
    std::vector<S> kt(particles_.size(), S(0)), kr(particles_.size(), S(0));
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
      if (!contacts_.touching[c]) continue;
      const Index a = contacts_.i[c], b = contacts_.j[c];
      const auto g = contact_geometry(a, b);
      const S kn = ContactLawType::normal_stiffness(contact_params_[pair_of(a, b)], g);
      kt[a] += kn;
      kt[b] += kn;
      kr[a] += kn * particles_.radius[a] * particles_.radius[a];
      kr[b] += kn * particles_.radius[b] * particles_.radius[b];
    }
    for (const auto& boundary : boundaries_)
      if (boundary.add_stiffness) boundary.add_stiffness(*this, kt);
    return bdem::critical_time_step(particles_, kt, kr);
  }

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
    if (!candidates_valid_ || needs_rebuild()) rebuild_candidates();
    if (dt_ <= S(0)) choose_time_step();
    particles_.clear_forces();
    bond_forces();
    contact_forces();
    for (auto& boundary : boundaries_) boundary.apply(*this);
    IntegratorSettings<S> integ{settings_.local_damping, settings_.gravity};
    const StepReport<S> report = IntegratorType::advance(particles_, dt_, integ);
    energy_.kinetic = report.kinetic_energy;
    energy_.damping_dissipated += report.damping_work;
    energy_.gravity_work += report.gravity_work;
    ++step_;
    time_ += dt_;
    for (auto& [every, observer] : observers_)
      if (step_ % every == 0) observer(*this);
  }

  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  // Accessors.
  ParticleStore<S>& particles() { return particles_; }
  const ParticleStore<S>& particles() const { return particles_; }
  Bonds& bonds() { return bonds_; }
  const Bonds& bonds() const { return bonds_; }
  const Contacts& contacts() const { return contacts_; }
  const Table& table() const { return table_; }
  const SimulationSettings<S>& settings() const { return settings_; }
  const EnergyLedger<S>& energy() const { return energy_; }
  void add_boundary_work(S work) { energy_.boundary_work += work; }
  void add_friction_dissipation(S work) { energy_.friction_dissipated += work; }
  void set_boundary_stored_energy(S stored) { energy_.boundary_stored = stored; }
  std::uint64_t step_count() const { return step_; }
  S time() const { return time_; }
  bool time_step_forced() const { return dt_forced_; }
  PairIndex pair_of(Index a, Index b) const {
    return table_.pair(particles_.phase[a], particles_.phase[b]);
  }
  std::size_t active_contacts() const { return contacts_.active(); }

private:
  void choose_time_step() {
    const S critical = critical_time_step();
    require(std::isfinite(critical), "critical time step", critical,
            "no stiffness acts on any particle: force a time step with set_time_step");
    dt_ = settings_.time_step_safety * critical;
  }

  bool needs_rebuild() const {
    const S limit2 = S(0.25) * settings_.verlet_skin * settings_.verlet_skin;
    for (std::size_t p = 0; p < particles_.size(); ++p)
      if ((particles_.position[p] - built_at_[p]).squaredNorm() > limit2) return true;
    return false;
  }

  void rebuild_candidates() {
    search_.find_pairs(std::span<const Vec3<S>>(particles_.position),
                       std::span<const S>(particles_.radius), S(1), settings_.verlet_skin, pairs_);
    bond_keys_.resize(bonds_.size());
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      bond_keys_[b] = Contacts::pair_key(bonds_.i[b], bonds_.j[b]);
    std::sort(bond_keys_.begin(), bond_keys_.end());
    contacts_.rebuild(pairs_, bond_keys_);
    built_at_ = particles_.position;
    candidates_valid_ = true;
    if (!dt_forced_ && dt_ > S(0)) choose_time_step();
  }

  ContactGeometry<S> contact_geometry(Index a, Index b) const {
    const S ra = particles_.radius[a], rb = particles_.radius[b];
    const S dist = (particles_.position[b] - particles_.position[a]).norm();
    const S ma = particles_.mass[a], mb = particles_.mass[b];
    return {ra + rb - dist, ra * rb / (ra + rb), S(0), ma * mb / (ma + mb)};
  }

  void bond_forces() {
    auto& P = particles_;
    auto& B = bonds_;
    S stored = 0, work = 0;
    bool any_broken = false;
    remove_.assign(B.size(), 0);
    for (std::size_t b = 0; b < B.size(); ++b) {
      const Index i = B.i[b], j = B.j[b];
      const PairFrame<S> f = pair_frame(P.position[i], P.position[j], P.velocity[i],
                                        P.velocity[j], P.spin[i], P.spin[j], B.branch_i[b]);
      advance_shear_displacement(B.shear_displacement[b], f, P.spin[i], P.spin[j], dt_);
      const S l0 = B.length0[b];
      BondStrain<S> e{(f.distance - l0) / l0, B.shear_displacement[b] / l0};
      const auto& params = bond_params_[B.pair[b]];
      const BondStress<S> s = BondLawType::respond(params, B.state[b], e);
      B.shear_displacement[b] = e.shear * l0;
      const S area = B.area[b];
      const Vec3<S> force_j = -area * (s.normal * f.normal + s.shear);
      P.force[j] += force_j;
      P.force[i] -= force_j;
      P.torque[j] += f.arm_j.cross(force_j);
      P.torque[i] -= f.arm_i.cross(force_j);
      // Power into the bond: -F_j . (v_j - v_i) at the contact point.
      work -= force_j.dot(f.relative_velocity);
      B.normal_force[b] = s.normal * area;
      B.damage[b] = s.damage;
      stored += BondLawType::stored_energy_density(params, B.state[b], e) * area * l0;
      if (s.failure != BondFailure::none) {
        remove_[b] = 1;
        any_broken = true;
        B.broken.push_back({B.id[b], i, j, B.pair[b], s.failure, step_, time_,
                            P.position[i] + f.arm_i, e.normal, e.shear.norm()});
      }
    }
    energy_.bond_stored = stored;
    energy_.bond_work += work * dt_;
    if (any_broken) {
      for (std::size_t b = 0; b < B.size(); ++b)
        if (remove_[b]) contacts_.release_bond(B.i[b], B.j[b]);
      B.compact(remove_);
    }
  }

  void contact_forces() {
    auto& P = particles_;
    auto& C = contacts_;
    S stored = 0, slip = 0;
    for (std::size_t c = 0; c < C.size(); ++c) {
      const Index i = C.i[c], j = C.j[c];
      const S ri = P.radius[i], rj = P.radius[j];
      const Vec3<S> d = P.position[j] - P.position[i];
      const S reach = ri + rj;
      if (C.bonded[c] || d.squaredNorm() >= reach * reach) {
        if (C.touching[c]) {
          C.touching[c] = 0;
          C.shear_displacement[c].setZero();
          C.normal_force[c] = S(0);
        }
        continue;
      }
      const S dist = d.norm();
      const S overlap = reach - dist;
      // Contact point in the middle of the overlap.
      const S fraction_i = (ri - S(0.5) * overlap) / dist;
      const PairFrame<S> f = pair_frame(P.position[i], P.position[j], P.velocity[i],
                                        P.velocity[j], P.spin[i], P.spin[j], fraction_i);
      Vec3<S>& u_s = C.shear_displacement[c];
      advance_shear_displacement(u_s, f, P.spin[i], P.spin[j], dt_);
      const S mi = P.mass[i], mj = P.mass[j];
      const ContactGeometry<S> g{overlap, ri * rj / reach, -f.relative_velocity.dot(f.normal),
                                 mi * mj / (mi + mj)};
      const ContactForce<S> cf =
          ContactLawType::respond(contact_params_[pair_of(i, j)], g, u_s);
      const Vec3<S> force_j = cf.normal * f.normal + cf.tangential;
      P.force[j] += force_j;
      P.force[i] -= force_j;
      P.torque[j] += f.arm_j.cross(force_j);
      P.torque[i] -= f.arm_i.cross(force_j);
      C.touching[c] = 1;
      C.normal_force[c] = cf.normal;
      stored += cf.stored_energy;
      slip += cf.slip_work;
    }
    energy_.contact_stored = stored;
    energy_.friction_dissipated += slip;
  }

  ParticleStore<S> particles_;
  Table table_;
  SimulationSettings<S> settings_;
  std::vector<typename BondLawType::Params> bond_params_;
  std::vector<typename ContactLawType::Params> contact_params_;
  Bonds bonds_;
  Contacts contacts_;
  SearchType search_;
  PairList pairs_;
  std::vector<std::uint64_t> bond_keys_;
  Vec3Column<S> built_at_;
  std::vector<std::uint8_t> remove_;
  std::vector<Boundary> boundaries_;
  std::vector<std::pair<std::uint64_t, std::function<void(const Simulation&)>>> observers_;
  EnergyLedger<S> energy_;
  S dt_ = S(0);
  bool dt_forced_ = false;
  bool candidates_valid_ = false;
  std::uint64_t step_ = 0;
  S time_ = S(0);
};

}  // namespace bdem
