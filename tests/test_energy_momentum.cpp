// Undamped bonded cluster: total energy (kinetic + bond elastic) does not
// drift (relative drift < 1e-6 over 1e5 steps), and linear and angular
// momentum are conserved to round-off (leapfrog with pair forces applied
// at a common contact point conserves both exactly in exact arithmetic).
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <random>

using namespace bdem;
using Vec = Vec3<double>;

int main() {
  const double r = 1e-3;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05 * r, 0.05 * r), unit(-1, 1);
  ParticleStore<double> p;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        p.add(Vec(2 * r * a + jitter(rng), 2 * r * b + jitter(rng), 2 * r * c + jitter(rng)),
              r * (1 + 0.1 * unit(rng)), 2400, 0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] = 1e-3 * Vec(unit(rng), unit(rng), unit(rng));
    p.spin[k] = 1.0 * Vec(unit(rng), unit(rng), unit(rng));
  }
  Simulation<fixtures::ElasticModel> sim(p, fixtures::one_phase_table(1e9, 0.5));
  const auto bonds = sim.create_bonds({0.25, 1.0});
  std::printf("cluster: %zu particles, %zu bonds\n", p.size(), bonds);
  CHECK(bonds > 40);
  sim.set_time_step(0.1 * sim.critical_time_step());

  auto momentum = [&] {
    const auto& q = sim.particles();
    Vec lin = Vec::Zero(), ang = Vec::Zero();
    double scale_lin = 0, scale_ang = 0;
    for (std::size_t k = 0; k < q.size(); ++k) {
      lin += q.mass[k] * q.velocity[k];
      ang += q.mass[k] * q.position[k].cross(q.velocity[k]) + q.inertia[k] * q.spin[k];
      scale_lin += q.mass[k] * q.velocity[k].norm();
      scale_ang += q.mass[k] * q.position[k].norm() * q.velocity[k].norm() + q.inertia[k] * q.spin[k].norm();
    }
    return std::tuple{lin, ang, scale_lin, scale_ang};
  };
  sim.step();
  const auto [lin0, ang0, sl, sa] = momentum();
  const int steps = 100000, window = 10000;
  double first = 0, last = 0, lo = 1e300, hi = -1e300;
  double worst_lin = 0, worst_ang = 0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const double e = sim.energy().kinetic + sim.energy().bond_stored;
    if (s < window) first += e / window;
    if (s >= steps - window) last += e / window;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    if (s % 1000 == 0) {
      const auto [lin, ang, a, b] = momentum();
      worst_lin = std::max(worst_lin, (lin - lin0).norm() / sl);
      worst_ang = std::max(worst_ang, (ang - ang0).norm() / sa);
    }
  }
  const double drift = std::abs(last - first) / first;
  std::printf("energy: mean first %.12g J, last %.12g J, relative drift %.3g, fluctuation %.3g\n",
              first, last, drift, (hi - lo) / first);
  std::printf("momentum: linear error %.3g, angular error %.3g (relative)\n", worst_lin, worst_ang);
  CHECK(drift < 1e-6);
  CHECK(worst_lin < 1e-13);
  CHECK(worst_ang < 1e-12);
  CHECK(sim.bonds().size() == bonds);
  return check::report("energy_momentum");
}
