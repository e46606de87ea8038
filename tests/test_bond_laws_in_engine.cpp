// The cyclic damage bond law inside the engine (Simulation<Model>):
//  * a bonded bar of four spheres whose middle bond is weaker (an ITZ-like
//    phase pair) is pulled quasi-statically: exactly that bond breaks, in
//    tension, at the strain the law's breakage rule gives, with its phase
//    pair recorded, at the time the pulling speed implies; the peak bar
//    force is the weak bond's strength times its area; the strong bonds
//    stay undamaged;
//  * a three-sphere bar with one bond weaker in compression is compressed
//    past its peak, unloaded to zero force and reloaded: unloading follows
//    the secant of the softened bond in series with the elastic one (or
//    stops at the plastic target with a plastic fraction > 0), reloading
//    retraces it to the unloading point and rejoins the envelope, and the
//    bar never breaks;
//  * a two-sphere bar whose bond keeps crack faces is pulled until the bond
//    breaks in tension, then pushed back: the pair carries nothing while the
//    crack is open, compression once the distance is back at the bond's
//    residual opening (with the bond's stiffness), and friction mu_r times
//    that compression when sheared; the row stays in the store and the pair
//    never enters the contact list.
// The end spheres are driven kinematically (huge mass, prescribed velocity);
// the free spheres are damped (Cundall).
#include "check.hpp"

#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/linear_contact.hpp>
#include <bdem/search/brute_force.hpp>
#include <bdem/integrate/leapfrog.hpp>
#include <bdem/simulation.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

using namespace bdem;

namespace {
struct Model {
  using Scalar = double;
  using BondLaw = CyclicDamageBond<double>;
  using ContactLaw = LinearContact<double>;
  using NeighbourSearch = BruteForceSearch<double>;
  using Integrator = Leapfrog<double>;
};
using Law = Model::BondLaw;
using Table = PhaseTable<Law::Params, Model::ContactLaw::Params>;

constexpr double r = 1e-3, rho = 2400;
const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
const double area = std::numbers::pi * r * r;
const double L0 = 2 * r;

Law::Params strong() {
  Law::Params p;
  p.E_b = 1e9;
  p.alpha = 0.3;
  p.sigma_t = 2e5;
  p.tension_softening = 3e-4;
  p.sigma_c = 2e6;
  p.compression_softening = 2e-3;
  p.rho_c = 0.3;
  p.cohesion = 3e5;
  p.softening = SofteningShape::linear;
  return p;
}

ParticleStore<double> bar(const std::vector<PhaseId>& phases) {
  ParticleStore<double> p;
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const bool end = k == 0 || k + 1 == phases.size();
    const double mk = end ? 1e9 * m : m;  // driven ends: forces cannot move them
    p.add_with_mass({double(k) * L0, 0, 0}, r, mk, 0.4 * mk * r * r, phases[k]);
  }
  return p;
}

Table table(const Law::Params& aa, const Law::Params& ab, const Law::Params& bb) {
  Table t({"A", "B"});
  t.set_bond(0, 0, aa);
  t.set_bond(0, 1, ab);
  t.set_bond(1, 1, bb);
  t.set_contact_all({1e9, 0.5, 0.5});
  return t;
}

double first_true_strain(const Law::Params& p) {
  // Closed form of the linear-softening break strain: (1 - D_t) = tol.
  const double e0 = p.sigma_t / p.E_b, s = p.tension_softening;
  return p.sigma_t * (1 + e0 / s) / (p.break_tolerance * p.E_b + p.sigma_t / s);
}

void pulled_bar() {
  const Law::Params aa = strong();
  Law::Params ab = strong();
  ab.sigma_t = 1e5;  // the weak link
  const Law::Params bb = strong();
  SimulationSettings<double> set;
  set.local_damping = 0.6;
  Simulation<Model> sim(bar({0, 0, 1, 1}), table(aa, ab, bb), set);
  CHECK(sim.create_bonds({0.05, 1.0}) == 3);
  const double V = 2e-4;
  sim.particles().velocity[3] = Vec3<double>(V, 0, 0);
  const PairIndex weak = sim.table().pair(0, 1);
  const double kb = first_true_strain(ab);
  double peak = 0, max_strong_damage = 0;
  std::uint64_t guard = 0;
  while (sim.bonds().broken.empty() && ++guard < 3000000) {
    sim.step();
    const auto& B = sim.bonds();
    for (std::size_t b = 0; b < B.size(); ++b) {
      if (B.pair[b] != weak) max_strong_damage = std::max(max_strong_damage, B.damage[b]);
      else peak = std::max(peak, B.normal_force[b]);
    }
  }
  CHECK(sim.bonds().broken.size() == 1);
  if (sim.bonds().broken.empty()) return;
  const auto& br = sim.bonds().broken.front();
  std::printf("pulled bar: broke bond %u-%u (%s) in %s at eps = %.6e (rule %.6e), t = %.6e s "
              "(expected %.6e), peak force %.6e N (sigma_t A = %.6e)\n",
              br.i, br.j, sim.table().pair_name(br.pair).c_str(), to_string(br.mode), br.normal_strain,
              kb, sim.time(), kb * L0 / V, peak, ab.sigma_t * area);
  CHECK(br.i == 1 && br.j == 2);
  CHECK(br.pair == weak);
  CHECK(br.mode == BondFailure::tension);
  CHECK(br.normal_strain >= kb * (1 - 1e-9));
  CHECK(br.normal_strain <= kb * 1.01);
  CHECK_REL(sim.time(), kb * L0 / V, 0.03);
  CHECK_REL(peak, ab.sigma_t * area, 0.01);
  CHECK(max_strong_damage == 0.0);
  CHECK(sim.bonds().size() == 2);
}

struct LoopPoint {
  double u, force;  // bar shortening (> 0), compressive force magnitude on the weak bond
};

void compression_loop(double beta_p) {
  const Law::Params aa = strong();
  Law::Params ab = strong();
  ab.sigma_c = 1e6;  // weaker in compression: the softening localises here
  ab.compression_plastic_fraction = beta_p;
  SimulationSettings<double> set;
  set.local_damping = 0.6;
  Simulation<Model> sim(bar({0, 0, 1}), table(aa, ab, strong()), set);
  CHECK(sim.create_bonds({0.05, 1.0}) == 2);
  const PairIndex weak = sim.table().pair(0, 1);
  auto& P = sim.particles();
  const double V = 2e-4;
  auto shortening = [&] { return 2 * L0 - (P.position[2] - P.position[0]).norm(); };
  auto weak_bond = [&]() -> std::size_t {
    for (std::size_t b = 0; b < sim.bonds().size(); ++b)
      if (sim.bonds().pair[b] == weak) return b;
    return 0;
  };
  auto weak_force = [&] { return -sim.bonds().normal_force[weak_bond()]; };
  const double u1 = 2.5e-3 * L0;  // weak bond past its peak (eps_c0 = 1e-3)
  const double u2 = 4.0e-3 * L0;
  std::vector<LoopPoint> load, unload, reload;
  // Load to u1.
  P.velocity[2] = Vec3<double>(-V, 0, 0);
  while (shortening() < u1) { sim.step(); load.push_back({shortening(), weak_force()}); }
  const double f_un = weak_force();
  const double kappa = std::as_const(sim).bonds().state[weak_bond()].kappa_c;
  // Unload to (near) zero force.
  P.velocity[2] = Vec3<double>(V, 0, 0);
  while (weak_force() > 1e-3 * f_un) { sim.step(); unload.push_back({shortening(), weak_force()}); }
  const double u_res = shortening();
  // Reload to u2.
  P.velocity[2] = Vec3<double>(-V, 0, 0);
  double f_at_u1 = 0;
  while (shortening() < u2) {
    sim.step();
    reload.push_back({shortening(), weak_force()});
    if (f_at_u1 == 0 && shortening() >= u1) f_at_u1 = weak_force();
  }
  CHECK(sim.bonds().broken.empty());
  CHECK(sim.bonds().size() == 2);
  // Expected unloading line: weak bond secant (to its plastic target) in
  // series with the elastic strong bond.
  // (no hardening: the plastic fraction of the inelastic strain kappa - f/E)
  const double ep = beta_p * (kappa - Law::compression_envelope(ab, kappa) / ab.E_b);
  const double k_weak = Law::compression_envelope(ab, kappa) / (kappa - ep) * area / L0;
  const double k_strong = aa.E_b * area / L0;
  const double k_series = 1 / (1 / k_weak + 1 / k_strong);
  const double u_plastic = ep * L0;
  double worst = 0;
  for (const auto& pt : unload)
    if (pt.force > 0.1 * f_un && pt.force < 0.9 * f_un)
      worst = std::max(worst, std::abs(pt.force - k_series * (pt.u - u_plastic)) / f_un);
  std::printf("compression loop (plastic fraction %.2f): unload from %.6e N at u = %.6e m, residual u = %.6e m "
              "(expected %.6e), unloading-line error %.3g of the force, reload force at u1 %.6e N\n",
              beta_p, f_un, u1, u_res, u_plastic, worst, f_at_u1);
  CHECK(worst < 0.01);
  CHECK_NEAR(u_res, u_plastic, 0.02 * u1);
  CHECK_REL(f_at_u1, f_un, 0.02);
  // Back on the envelope past u1 (quasi-static: the weak bond's stress is
  // its envelope at its current kappa).
  const double kappa2 = std::as_const(sim).bonds().state[weak_bond()].kappa_c;
  CHECK(kappa2 > kappa);
  CHECK_REL(weak_force(), Law::compression_envelope(ab, kappa2) * area, 0.02);
  // The strong bond stayed elastic; the weak one softened but is intact.
  for (std::size_t b = 0; b < sim.bonds().size(); ++b) {
    if (std::as_const(sim).bonds().pair[b] == weak) CHECK(std::as_const(sim).bonds().state[b].D_c > 0.2);
    else CHECK(sim.bonds().damage[b] == 0.0);
  }
}
void crack_face_bar() {
  Law::Params p = strong();
  p.crack_faces = true;
  p.tension_residual_opening = 0.25;
  p.mu_r = 0.6;
  p.mu_b = 0.8;
  SimulationSettings<double> set;
  set.local_damping = 0.6;
  Simulation<Model> sim(bar({0, 0}), table(p, p, p), set);
  CHECK(sim.create_bonds({0.05, 1.0}) == 1);
  // (both spheres are driven: the step of a free sphere of this size)
  sim.set_time_step(0.2 * std::sqrt(m / (p.E_b * area / L0)));
  auto& P = sim.particles();
  auto strain = [&] { return ((P.position[1] - P.position[0]).norm() - L0) / L0; };
  const double V = 2e-4;
  P.velocity[1] = Vec3<double>(V, 0, 0);
  std::uint64_t guard = 0;
  while (sim.bonds().broken.empty() && ++guard < 3000000) sim.step();
  CHECK(sim.bonds().broken.size() == 1);
  if (sim.bonds().broken.empty()) return;
  const auto& br = sim.bonds().broken.front();
  CHECK(br.mode == BondFailure::tension);
  CHECK(br.crack_face);
  CHECK(sim.bonds().size() == 1);   // the row stays ...
  CHECK(sim.bonds().intact() == 0);  // ... as a crack face
  CHECK(sim.bonds().crack_faces() == 1);
  const auto state = [&] { return std::as_const(sim).bonds().state[0]; };
  // The residual opening, in closed form: a quarter of the inelastic
  // opening kappa - f_t(kappa)/E at breakage (linear softening).
  const double kappa = state().kappa_t, e0 = p.sigma_t / p.E_b;
  const double ft = p.sigma_t * std::max(0.0, 1 - (kappa - e0) / p.tension_softening);
  const double open = 0.25 * (kappa - ft / p.E_b);
  CHECK_REL(state().ep_t, open, 1e-12);
  // Back towards the faces: nothing until they meet.
  P.velocity[1] = Vec3<double>(-V, 0, 0);
  double worst_open = 0;
  while (strain() > open + 1e-6) {
    sim.step();
    worst_open = std::max(worst_open, std::abs(sim.bonds().normal_force[0]));
  }
  CHECK(worst_open == 0.0);
  // Closed: the bond's compressive stiffness from the residual opening.
  while (strain() > open - 2e-4) sim.step();
  const double want = p.E_b * area * (strain() - open);
  std::printf("crack-face bar: broke at kappa %.6e, residual opening %.6e, closed force %.6e N "
              "(expected %.6e), force while open %.3g N\n",
              kappa, open, sim.bonds().normal_force[0], want, worst_open);
  CHECK_REL(sim.bonds().normal_force[0], want, 0.02);
  CHECK(sim.active_contacts() == 0);
  // Sheared while closed: friction mu_r times the compression, once sliding.
  P.velocity[1] = Vec3<double>(0, V, 0);
  for (int k = 0; k < 20000; ++k) sim.step();
  const double fn = -sim.bonds().normal_force[0];
  const double tau = std::as_const(sim).bonds().shear_displacement[0].norm() * p.alpha * p.E_b / L0;
  CHECK(fn > 0);
  CHECK_REL(tau * area, p.mu_r * fn, 0.02);
  // Opened again: nothing, and the shear displacement is forgotten.
  P.velocity[1] = Vec3<double>(V, 0, 0);
  while (strain() < open + 1e-4) sim.step();
  sim.step();
  CHECK(sim.bonds().normal_force[0] == 0.0);
  CHECK(std::as_const(sim).bonds().shear_displacement[0].norm() == 0.0);
  CHECK(sim.bonds().broken.size() == 1);  // recorded once
}
}  // namespace

int main() {
  pulled_bar();
  crack_face_bar();
  compression_loop(0.0);
  compression_loop(0.4);
  return check::report("bond_laws_in_engine");
}
