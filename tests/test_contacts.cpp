// Contacts (MODEL.md 2.4): a contact appears on overlap and disappears on
// separation; the Coulomb limit |F_t| <= mu F_n holds and is reached when
// sliding; a bonded pair has no contact until its bond breaks; Hertz
// normal force and stiffness match the closed form.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <numbers>

using namespace bdem;
using Vec = Vec3<double>;

static fixtures::ElasticTable unbonded(double friction) {
  fixtures::ElasticTable t({"grain"});
  t.set_no_bond(0, 0);
  t.set_contact_all({1e8, 0.5, friction});
  return t;
}

static void appear_and_disappear() {
  const double r = 1e-3;
  ParticleStore<double> p;
  p.add(Vec(0, 0, 0), r, 2400, 0);
  p.add(Vec(2.2 * r, 0, 0), r, 2400, 0);
  p.velocity[0] = Vec(0.05, 0, 0);
  p.velocity[1] = Vec(-0.05, 0, 0);
  Simulation<fixtures::ElasticModel> sim(p, unbonded(0.5));
  sim.set_time_step(1e-7);
  bool touched = false, separated_after = false;
  double max_force = 0;
  for (int s = 0; s < 40000 && !separated_after; ++s) {
    sim.step();
    const double gap = (sim.particles().position[1] - sim.particles().position[0]).norm() - 2 * r;
    const bool touching = sim.active_contacts() == 1;
    const double f = std::abs(sim.particles().force[1].x());
    if (touching) {
      touched = true;
      max_force = std::max(max_force, f);
    }
    // The contact exists exactly while the force evaluation saw an overlap.
    if (!touching) CHECK(f == 0.0);
    if (touched && !touching && gap > 0) separated_after = true;
  }
  std::printf("head-on: contact appeared (peak force %.3g N) and disappeared: %d %d\n", max_force,
              touched, separated_after);
  CHECK(touched);
  CHECK(separated_after);
  CHECK(max_force > 0);
  // Elastic rebound: the particles leave with (nearly) their approach speed.
  CHECK_REL(sim.particles().velocity[1].x(), 0.05, 1e-3);
}

static void friction_limit() {
  const double r = 1e-3, mu = 0.3;
  ParticleStore<double> p;
  // Heavy spheres so that the overlap stays while they slide past each other.
  const double m = 1e3, I = 1e3;
  p.add_with_mass(Vec(0, 0, 0), r, m, I, 0);
  p.add_with_mass(Vec(1.98 * r, 0, 0), r, m, I, 0);
  p.velocity[1] = Vec(0, 1e-2, 0);
  Simulation<fixtures::ElasticModel> sim(p, unbonded(mu));
  sim.set_time_step(1e-6);
  double worst_ratio = 0, last_ratio = 0;
  for (int s = 0; s < 3000; ++s) {
    const auto& q = sim.particles();
    const Vec n = (q.position[1] - q.position[0]).normalized();  // the normal the forces see
    sim.step();
    const Vec f = q.force[1];
    const double fn = f.dot(n), ft = (f - fn * n).norm();
    CHECK(fn > 0);
    last_ratio = ft / fn;
    worst_ratio = std::max(worst_ratio, last_ratio);
  }
  std::printf("sliding: |F_t|/F_n max %.15g, final %.15g, mu %.3g\n", worst_ratio, last_ratio, mu);
  CHECK(worst_ratio <= mu * (1 + 1e-9));
  CHECK_REL(last_ratio, mu, 1e-6);
  CHECK(sim.energy().friction_dissipated > 0);
}

static void bond_excludes_contact() {
  const double r = 1e-3;
  ParticleStore<double> p;
  p.add(Vec(0, 0, 0), r, 2400, 0);
  p.add(Vec(1.9 * r, 0, 0), r, 2400, 0);  // overlapping and bonded
  Simulation<fixtures::ElasticModel> sim(p, fixtures::one_phase_table());
  CHECK(sim.create_bonds({0.1, 1.0}) == 1);
  sim.set_time_step(0.1 * sim.critical_time_step());
  sim.step();
  CHECK(sim.active_contacts() == 0);
  // The bond holds the overlap at its initial length: no force at all.
  CHECK(sim.particles().force[1].norm() == 0.0);
}

// A bond that fails (in shear) once compressed beyond 1e-4: a crushed bond.
struct CrushingBond : LinearElasticBond<double> {
  static BondStress<double> respond(const Params& p, State& st, BondStrain<double>& e) {
    auto out = LinearElasticBond<double>::respond(p, st, e);
    if (e.normal < -1e-4) out = {0, Vec::Zero(), 1, BondFailure::shear};
    return out;
  }
};
struct CrushingModel : fixtures::ElasticModel {
  using BondLaw = CrushingBond;
};

// A bond crushed to an overlap, then broken: the contact that replaces it
// pushes only for further approach (reference overlap), so no force jump
// and no energy from nothing.
static void crushed_bond_becomes_contact() {
  const double r = 1e-3;
  ParticleStore<double> p;
  p.add(Vec(0, 0, 0), r, 2400, 0);
  p.add(Vec(2 * r, 0, 0), r, 2400, 0);
  p.velocity[0] = Vec(0.2, 0, 0);
  p.velocity[1] = Vec(-0.2, 0, 0);
  bdem::PhaseTable<CrushingBond::Params, LinearContact<double>::Params> table({"mortar"});
  table.set_bond(0, 0, {1e9, 0.3});
  table.set_contact_all({1e9, 0.5, 0.5});
  Simulation<CrushingModel> sim(p, table);
  CHECK(sim.create_bonds({0.1, 1.0}) == 1);
  sim.set_time_step(0.05 * sim.critical_time_step());
  double first_force = -1, overlap_at_break = 0;
  for (int s = 0; s < 200000 && sim.bonds().size() == 1; ++s) sim.step();
  CHECK(sim.bonds().size() == 0);
  const auto& q = sim.particles();
  overlap_at_break = 2 * r - (q.position[1] - q.position[0]).norm();
  sim.step();
  first_force = std::abs(sim.particles().force[1].x());
  const double kn = 2 * 1e9 * 0.5 * r;
  std::printf("crushed bond: overlap at break %.3g m; first contact force %.3g N (k delta would be %.3g N)\n",
              overlap_at_break, first_force, kn * overlap_at_break);
  CHECK(overlap_at_break > 1e-4 * r);
  // The force reflects only the approach since the break (one or two steps).
  CHECK(first_force < 0.3 * kn * overlap_at_break);
  const auto& e = sim.energy();
  const double books = e.kinetic + e.bond_work + e.contact_stored + e.damping_dissipated + e.friction_dissipated;
  const double initial = 0.5 * 2 * p.mass[0] * 0.04;
  std::printf("energy: initial kinetic %.6g J, now accounted %.6g J\n", initial, books);
  // Springing the crushed overlap back would add ~10 % of the initial energy.
  CHECK_REL(books, initial, 0.01);
}

static void hertz_closed_form() {
  using H = HertzMindlinContact<double>;
  const H::Params params{70e9, 0.25, 0.4};
  ContactGeometry<double> g{1e-6, 0.5e-3, 0, 1e-3};
  Vec u = Vec::Zero();
  const auto f = H::respond(params, g, u);
  const double e_star = 70e9 / (2 * (1 - 0.0625));
  CHECK_REL(f.normal, 4.0 / 3.0 * e_star * std::sqrt(0.5e-3) * std::pow(1e-6, 1.5), 1e-14);
  // Tangent stiffness equals the derivative of the force.
  auto force_at = [&](double d) {
    ContactGeometry<double> h = g;
    h.overlap = d;
    Vec z = Vec::Zero();
    return H::respond(params, h, z).normal;
  };
  const double h = 1e-10;
  CHECK_REL(H::normal_stiffness(params, g), (force_at(1e-6 + h) - force_at(1e-6 - h)) / (2 * h), 1e-6);
  // Stored energy is the integral of the force.
  CHECK_REL(f.stored_energy, 0.4 * f.normal * 1e-6, 1e-12);
}

int main() {
  appear_and_disappear();
  friction_limit();
  bond_excludes_contact();
  crushed_bond_becomes_contact();
  hertz_closed_form();
  return check::report("contacts");
}
