// BeamBond (laws/beam_bond.hpp), a law with bending and twisting moments,
// added without an engine edit:
//  * one bond: the moments of pure bending and pure twist are k_b theta and
//    k_t theta, k_b = E I / L0, k_t = G J / L0; the bond breaks at the
//    analytic rotation (to 1e-9); a rigid turn of the pair carries the
//    bending strain and bends nothing; a swap of the ends turns it round;
//  * through Simulation: a bonded pair given a relative spin twists (and
//    bends) at omega = sqrt(k / I_reduced), with angular momentum kept to
//    round-off and the leapfrog's energy fluctuation, no drift; it breaks
//    in the step its twist passes the analytic rotation;
//  * every executor and vector width gives the same bits with moments.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/bdem.hpp>
#include <bdem/laws/beam_bond.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace bdem;
using Vec = Vec3<double>;
using Beam = BeamBond<double>;

static_assert(MomentBondLaw<Beam> && DirectionalState<Beam::State>);

namespace {

bool close(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

// Section and stiffnesses of a bond of radius R and length L0.
struct Section {
  double R, L0;
  double I() const { return std::numbers::pi * R * R * R * R / 4; }
  double J() const { return 2 * I(); }
  // The moment on j from the law's outer-fibre stresses (laws/concepts.hpp).
  Vec moment_on_j(const BondStressWithMoments<double>& s, const Vec& n) const {
    return -(I() / R) * s.bending - (J() / R) * s.twist * n;
  }
  // A rotation theta of j relative to i about `axis`, as the engine passes it.
  BondRotation<double> turn(const Vec& n, const Vec& axis, double theta) const {
    const Vec t = theta * axis;
    BondRotation<double> r;
    r.normal = n;
    r.bending = (R / L0) * (t - t.dot(n) * n);
    r.twist = (R / L0) * t.dot(n);
    return r;
  }
};

void single_bond() {
  Beam::Params p;
  p.young = 30e9;
  p.kratio = 2.5;
  p.tensile_strength = 4e6;
  p.cohesion = 6e6;
  const Section sec{1e-3, 2.5e-3};
  const Vec n(1, 0, 0);
  const double kb = p.young * sec.I() / sec.L0, kt = p.G() * sec.J() / sec.L0;

  // Pure bending about z, in 10 steps: M = -k_b theta about z, nothing else.
  {
    Beam::State s;
    BondStrain<double> e;
    BondStressWithMoments<double> out;
    const double theta = 1e-5;
    for (int k = 0; k < 10; ++k) out = Beam::respond(p, s, e, sec.turn(n, Vec(0, 0, 1), theta / 10));
    const Vec m = sec.moment_on_j(out, n);
    CHECK(out.failure == BondFailure::none && out.normal == 0 && out.shear.norm() == 0);
    CHECK(close(m.z(), -kb * theta, 1e-12) && m.x() == 0 && m.y() == 0);
    // energy M theta / 2 in the bond's volume A L0
    const double area = std::numbers::pi * sec.R * sec.R;
    CHECK(close(Beam::stored_energy_density(p, s, e) * area * sec.L0, 0.5 * kb * theta * theta, 1e-12));
  }
  // Pure twist about n: M = -k_t theta n.
  {
    Beam::State s;
    BondStrain<double> e;
    const double theta = 2e-5;
    const auto out = Beam::respond(p, s, e, sec.turn(n, n, theta));
    const Vec m = sec.moment_on_j(out, n);
    CHECK(close(m.x(), -kt * theta, 1e-12) && m.y() == 0 && m.z() == 0 && out.bending.norm() == 0);
    const double area = std::numbers::pi * sec.R * sec.R;
    CHECK(close(Beam::stored_energy_density(p, s, e) * area * sec.L0, 0.5 * kt * theta * theta, 1e-12));
  }
  // Breakage at the analytic rotation: bending, sigma_t L0 / (E R) (less the
  // normal stress's share under tension); twist, c L0 / (G R).
  auto breaks = [&](const Vec& axis, double theta, double eps_n) {
    Beam::State s;
    BondStrain<double> e{eps_n, Vec::Zero()};
    return Beam::respond(p, s, e, sec.turn(n, axis, theta)).failure;
  };
  const double bend_break = p.tensile_strength * sec.L0 / (p.young * sec.R);
  const double twist_break = p.cohesion * sec.L0 / (p.G() * sec.R);
  const double eps_n = 0.5 * p.tensile_strength / p.young;
  const double bend_break_pulled = (p.tensile_strength - p.young * eps_n) * sec.L0 / (p.young * sec.R);
  for (double f : {1 - 1e-9, 1 + 1e-9}) {
    const bool past = f > 1;
    CHECK(breaks(Vec(0, 1, 0), f * bend_break, 0) == (past ? BondFailure::tension : BondFailure::none));
    CHECK(breaks(n, f * twist_break, 0) == (past ? BondFailure::shear : BondFailure::none));
    CHECK(breaks(Vec(0, 0, 1), f * bend_break_pulled, eps_n) ==
          (past ? BondFailure::tension : BondFailure::none));
  }
  {  // a broken bond carries nothing, and stores nothing
    Beam::State s;
    BondStrain<double> e;
    const auto out = Beam::respond(p, s, e, sec.turn(n, n, 2 * twist_break));
    CHECK(s.broken && out.damage == 1 && out.twist == 0 && out.bending.norm() == 0);
    CHECK(Beam::stored_energy_density(p, s, e) == 0 && Beam::damage(s) == 1);
  }
  // A rigid turn of the pair by 90 degrees about z in 1000 steps: a
  // bending strain about y turns to about -x, one about z stays, both at
  // their length (to round-off: each is the one direction of its kind in
  // the plane normal to n). A strain with both parts turns as the shear
  // displacement does, off by at most 1 - cos of the step's angle per step.
  auto rigid_turn = [&](const Vec& axis) {
    Beam::State s;
    BondStrain<double> e;
    Beam::respond(p, s, e, sec.turn(n, axis, 1e-5));
    const int steps = 1000;
    for (int k = 1; k <= steps; ++k) {
      const double a = 0.5 * std::numbers::pi * k / steps;
      BondRotation<double> r;
      r.normal = Vec(std::cos(a), std::sin(a), 0);  // (about z: no turn about n)
      if (Beam::respond(p, s, e, r).failure != BondFailure::none) return Vec(Vec::Constant(1e300));
    }
    const Vec before = (sec.R / sec.L0) * 1e-5 * (axis - axis.dot(n) * n);
    const Vec turned(-before.y(), before.x(), before.z());
    std::printf("rigid turn of the bending strain about (%g %g %g): error %.3g\n", axis.x(), axis.y(),
                axis.z(), (Vec(s.bending[0], s.bending[1], s.bending[2]) - turned).norm() / before.norm());
    return Vec((Vec(s.bending[0], s.bending[1], s.bending[2]) - turned) / before.norm());
  };
  CHECK(rigid_turn(Vec(0, 1, 0)).norm() < 1e-13);
  CHECK(rigid_turn(Vec(0, 0, 1)).norm() < 1e-15);
  const double step_angle = 0.5 * std::numbers::pi / 1000;
  CHECK(rigid_turn(Vec(0, 1, 2).normalized()).norm() < 0.5 * 1000 * step_angle * step_angle);
  // A swap of the ends: the moment on the new j (the old i) is the
  // opposite of the moment on the old j.
  {
    Beam::State s;
    BondStrain<double> e;
    const auto out = Beam::respond(p, s, e, sec.turn(n, Vec(0.3, 0.5, -0.2), 1e-5));
    s.reverse_direction();
    const auto swapped = Beam::respond(p, s, e, BondRotation<double>{-n});
    const Vec m = sec.moment_on_j(out, n), m_swapped = sec.moment_on_j(swapped, -n);
    CHECK((m + m_swapped).norm() <= 1e-15 * m.norm());
  }
  // The three-argument respond: no rotation over the step, the moments held.
  {
    Beam::State s;
    BondStrain<double> e;
    Beam::respond(p, s, e, sec.turn(n, n, 0.5 * twist_break));
    const BondStress<double> out = Beam::respond(p, s, e);
    CHECK(out.failure == BondFailure::none && s.twist == (sec.R / sec.L0) * 0.5 * twist_break);
  }
  Beam::Params bad;
  bad.kratio = -1;
  CHECK_THROWS_WITH(bad.validate("bond 0-0"), "bond 0-0: kratio");
}

struct BeamModel {
  using Scalar = double;
  using BondLaw = Beam;
  using ContactLaw = LinearContact<double>;
  using NeighbourSearch = BruteForceSearch<double>;
  using Integrator = Leapfrog<double>;
};
using BeamTable = PhaseTable<Beam::Params, LinearContact<double>::Params>;

BeamTable beam_table(double young, double strength) {
  BeamTable table({"mortar"});
  Beam::Params b;
  b.young = young;
  b.kratio = 2.5;
  b.tensile_strength = strength;
  b.cohesion = strength;
  table.set_bond(0, 0, b);
  table.set_contact_all({young, 0.5, 0.5});
  return table;
}

// Period of a signal from its upward zero crossings (linear interpolation).
double measured_period(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (y[k - 1] < 0 && y[k] >= 0) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-y[k - 1]) / (y[k] - y[k - 1]));
  if (crossings.size() < 3) return -1;
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

// Two spheres on x, one spun about `axis` (x: twist; the pair also turns
// as a whole) or both in opposite senses (z: bending; with equal radii the
// contact point then stays put). Either way the pair only turns. The
// leapfrog keeps E_kinetic + (1 - (omega dt)^2 / 4) E_stored of a linear
// oscillator to round-off, and its energy with mid-step velocities swings
// by (omega dt)^2 / 4 of the oscillation's.
void pair_oscillation(const Vec& axis) {
  const bool twist = axis.x() != 0;
  const double r = 1e-3, rho = 2400, young = 2e9, spin = 1.0;
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho, inertia = 0.4 * m * r * r;
  ParticleStore<double> p;
  p.add_with_mass({0, 0, 0}, r, m, inertia, 0);
  p.add_with_mass({2 * r, 0, 0}, r, m, inertia, 0);
  p.spin[0] = twist ? Vec::Zero() : Vec(-0.5 * spin * axis);
  p.spin[1] = twist ? Vec(spin * axis) : Vec(0.5 * spin * axis);
  // (the energy of the common turn, constant)
  const double common = 0.25 * inertia * (p.spin[0] + p.spin[1]).squaredNorm();
  Simulation<BeamModel> sim(p, beam_table(young, 1e12));
  CHECK(sim.create_bonds({0.05, 1.0}) == 1);
  const Section sec{r, 2 * r};
  const double k = twist ? young / 2.5 * sec.J() / sec.L0 : young * sec.I() / sec.L0;
  const double omega = std::sqrt(k / (0.5 * inertia));
  const double period = 2 * std::numbers::pi / omega, dt = period / 400;
  sim.set_time_step(dt);
  auto angular_momentum = [&] {
    const auto& q = sim.particles();
    Vec l = Vec::Zero();
    for (std::size_t a = 0; a < q.size(); ++a)
      l += q.mass[a] * q.position[a].cross(q.velocity[a]) + q.inertia[a] * q.spin[a];
    return l;
  };
  const Vec l0 = angular_momentum();
  const double l_scale = inertia * spin;
  const double shadow = 1 - omega * dt * omega * dt / 4;
  std::vector<double> t, y;
  double worst_l = 0, lo = 1e300, hi = -1e300, h0 = 0, worst_h = 0, moved = 0;
  const int steps = 400 * 20;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const auto& q = sim.particles();
    t.push_back(sim.time());
    y.push_back((q.spin[1] - q.spin[0]).dot(axis));
    const double e = sim.energy().kinetic - common + sim.energy().bond_stored;
    const double h = sim.energy().kinetic - common + shadow * sim.energy().bond_stored;
    if (s == 0) h0 = h;
    worst_h = std::max(worst_h, std::abs(h - h0) / h0);
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    worst_l = std::max(worst_l, (angular_momentum() - l0).norm() / l_scale);
    moved = std::max({moved, q.position[0].norm(), (q.position[1] - Vec(2 * r, 0, 0)).norm()});
  }
  const double measured = measured_period(t, y);
  // The leapfrog's own period for this omega: sin(Omega dt / 2) = omega dt / 2.
  const double leapfrog = 2 * std::numbers::pi / (2 / dt * std::asin(omega * dt / 2));
  const double swing = (hi - lo) / lo, expected_swing = omega * dt * omega * dt / 4;
  std::printf("%s: period %.10g s (analytic %.10g, leapfrog %.10g), energy swing %.4g (expected %.4g), "
              "shadow energy error %.3g, angular momentum error %.3g, largest move %.3g m\n",
              twist ? "twist" : "bending", measured, period, leapfrog, swing, expected_swing, worst_h,
              worst_l, moved);
  CHECK(close(measured, period, 2e-5));
  CHECK(close(measured, leapfrog, 1e-7));
  CHECK(close(swing, expected_swing, 0.01));
  CHECK(worst_h < 1e-12);
  CHECK(worst_l < 1e-14);
  CHECK(moved == 0);  // (a pure turn: no force)
  CHECK(sim.bonds().size() == 1);
}

// The pair twisted past its strength breaks in the step whose rotation
// passes theta* = c L0 / (G R) (inertia huge: the spins stay as given).
void pair_breakage() {
  const double r = 1e-3, young = 2e9, strength = 1e6, spin = 1.234e3;
  const double m = 1e-5, inertia = 1e20;
  ParticleStore<double> p;
  p.add_with_mass({0, 0, 0}, r, m, inertia, 0);
  p.add_with_mass({2 * r, 0, 0}, r, m, inertia, 0);
  p.spin[0] = Vec(-spin, 0, 0);
  p.spin[1] = Vec(spin, 0, 0);
  Simulation<BeamModel> sim(p, beam_table(young, strength));
  CHECK(sim.create_bonds({0.05, 1.0}) == 1);
  const double dt = 1e-9;
  sim.set_time_step(dt);
  const double theta_break = strength * 2 * r / (young / 2.5 * r);
  const double per_step = 2 * spin * dt;
  const auto expected = std::uint64_t(std::ceil(theta_break / per_step));
  std::uint64_t broke = 0;
  for (std::uint64_t s = 1; s <= 2 * expected && !broke; ++s) {
    sim.step();
    if (!sim.bonds().broken.empty()) broke = s;
  }
  std::printf("twist to breakage: broke in step %llu, analytic %.6f steps\n", (unsigned long long)broke,
              theta_break / per_step);
  CHECK(broke == expected);
  CHECK(sim.bonds().broken.size() == 1 && sim.bonds().broken[0].mode == BondFailure::shear);
}

// A jittered lattice cluster, spun and shaken (a few per cent of its bonds
// break), on every executor and vector width: the same bits (the moments
// go through each delivery of the pass).
using fixtures::set_threads;

ParticleStore<double> run_cluster(int threads, ForceScheme scheme, unsigned width) {
  set_threads(threads);
  const double r = 1e-3;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.05 * r, 0.05 * r), unit(-1, 1);
  ParticleStore<double> p;
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 10; ++b)
      for (int c = 0; c < 10; ++c)
        p.add(Vec(2 * r * a + jitter(rng), 2 * r * b + jitter(rng), 2 * r * c + jitter(rng)), r, 2400, 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] = 1e-2 * Vec(unit(rng), unit(rng), unit(rng));
    p.spin[k] = 30.0 * Vec(unit(rng), unit(rng), unit(rng));
  }
  SimulationSettings<double> ss;
  ss.force_scheme = scheme;
  ss.vector_width = width;
  Simulation<BeamModel> sim(p, beam_table(1e9, 2e4), ss);
  sim.create_bonds({0.5, 1.0});
  sim.set_time_step(0.2 * sim.critical_time_step());
  sim.run(300);
  if (threads == 1 && width == 1)
    std::printf("cluster: %zu particles, %zu bonds left of %zu\n", p.size(), sim.bonds().size(),
                sim.bonds().created());
  return sim.particles();
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void executors_agree() {
  const ParticleStore<double> ref = run_cluster(1, ForceScheme::direct, 1);
  struct Case {
    int threads;
    ForceScheme scheme;
    unsigned width;
    const char* name;
  };
  for (const Case c : {Case{1, ForceScheme::direct, 0, "scatter, widest lanes"},
                       Case{1, ForceScheme::gather, 0, "gather, 1 thread"},
                       Case{2, ForceScheme::gather, 0, "gather, 2 threads"},
                       Case{2, ForceScheme::owned, 0, "owned, 2 threads"},
                       Case{2, ForceScheme::owned, 1, "owned, 2 threads, scalar"}}) {
    const ParticleStore<double> q = run_cluster(c.threads, c.scheme, c.width);
    const bool same = same_bits(q.position, ref.position) && same_bits(q.velocity, ref.velocity) &&
                      same_bits(q.spin, ref.spin);
    std::printf("  %s: %s\n", c.name, same ? "same bits" : "DIFFERENT");
    CHECK(same);
  }
}

}  // namespace

int main() {
  single_bond();
  pair_oscillation(Vec(1, 0, 0));
  pair_oscillation(Vec(0, 0, 1));
  pair_breakage();
  executors_agree();
  return check::report("beam_bond");
}
