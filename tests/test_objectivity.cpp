// Objectivity (MODEL.md 2.2): a bonded cluster given a rigid-body rotation
// (90 degrees about a skew axis, over many steps) develops no bond forces
// beyond round-off, and a pre-set shear displacement turns with the body
// while keeping its length. The motion is prescribed by an integrator
// policy of this test's own (the engine's loop is otherwise unchanged).
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <numbers>
#include <random>

using namespace bdem;
using Vec = Vec3<double>;

static Vec omega_axis() { return Vec(1, 2, 2).normalized(); }

// Rotates every particle rigidly about the origin at spin Omega.
struct RigidRotation {
  using Scalar = double;
  static inline double rate = 0;
  static StepReport<double> advance(ParticleStore<double>& p, double dt,
                                    const IntegratorSettings<double>&) {
    const Vec omega = rate * omega_axis();
    const Eigen::AngleAxis<double> turn(rate * dt, omega_axis());
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.position[k] = turn * p.position[k];
      p.velocity[k] = omega.cross(p.position[k]);
      p.spin[k] = omega;
    }
    return {};
  }
};
static_assert(Integrator<RigidRotation>);

struct RotatingModel : fixtures::ElasticModel {
  using Integrator = RigidRotation;
};

int main() {
  const double r = 1e-3, young = 1e9;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.05 * r, 0.05 * r);
  ParticleStore<double> p;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 2; ++c)
        p.add(Vec(2 * r * a + jitter(rng) - 2 * r, 2 * r * b + jitter(rng) - 2 * r,
                  2 * r * c + jitter(rng)), r, 2400, 0);
  Simulation<RotatingModel> sim(p, fixtures::one_phase_table(young, 0.5));
  const auto nb = sim.create_bonds({0.2, 1.0});
  CHECK(nb > 20);
  const int steps = 20000;
  const double total = std::numbers::pi / 2, dt = 1e-6;
  RigidRotation::rate = total / (steps * dt);
  sim.set_time_step(dt);

  // Pre-set shear displacement of bond 0: tangent to its normal.
  auto& bonds = sim.bonds();
  const auto& x = sim.particles().position;
  const Vec n0 = (x[bonds.j[0]] - x[bonds.i[0]]).normalized();
  const Vec u0 = 1e-9 * n0.cross(Vec(0.3, -0.4, 0.5)).normalized();
  bonds.shear_displacement[0] = u0;
  // The last force evaluation sees the positions before the last turn.
  const Eigen::AngleAxis<double> seen(total * (steps - 1) / steps, omega_axis());

  double worst_normal = 0, worst_shear = 0;
  Vec n_seen = n0;
  for (int s = 0; s < steps; ++s) {
    n_seen = (x[bonds.j[0]] - x[bonds.i[0]]).normalized();
    sim.step();
    for (std::size_t b = 1; b < bonds.size(); ++b) {
      worst_normal = std::max(worst_normal, std::abs(bonds.normal_force[b]));
      worst_shear = std::max(worst_shear, young * 0.5 * bonds.area[b] * bonds.shear_displacement[b].norm() / bonds.length0[b]);
    }
  }
  const double scale = young * std::numbers::pi * r * r;  // stress unit x area
  std::printf("largest bond forces over 90 deg: normal %.3g N, shear %.3g N (E A = %.3g N)\n",
              worst_normal, worst_shear, scale);
  // Round-off: positions are turned 2e4 times, each with ~1e-16 relative error.
  CHECK(worst_normal < 1e-11 * scale);
  CHECK(worst_shear < 1e-11 * scale);

  const Vec u = bonds.shear_displacement[0], expected = seen * u0;
  const double angle = std::acos(std::clamp(u.normalized().dot(expected.normalized()), -1.0, 1.0));
  std::printf("pre-set shear displacement: length ratio %.15g, direction error %.3g rad\n",
              u.norm() / u0.norm(), angle);
  CHECK_REL(u.norm(), u0.norm(), 1e-12);
  // Projection onto the new tangent plane is first order in the rotation
  // per step: the direction error is bounded by (total angle) x (angle per step).
  CHECK(angle < total * (total / steps));
  CHECK(std::abs(u.dot(n_seen)) < 1e-12 * u.norm());
  return check::report("objectivity");
}
