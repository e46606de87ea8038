// Two bonded particles oscillate axially with period 2 pi sqrt(m_eff / k_n)
// and in shear with 2 pi sqrt(m_eff / k_s), k = E A / L0 (MODEL.md 2.2).
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <numbers>
#include <vector>

using namespace bdem;

// Period of a signal from its upward zero crossings (linear interpolation).
static double measured_period(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (y[k - 1] < 0 && y[k] >= 0) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-y[k - 1]) / (y[k] - y[k - 1]));
  if (crossings.size() < 3) return -1;
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

static void oscillation(bool shear) {
  const double r = 1e-3, rho = 2400, young = 2e9, alpha = 0.4;
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
  ParticleStore<double> p;
  // Shear mode: rotations frozen by a huge inertia, so the mode is pure shear.
  const double inertia = shear ? 1e12 * m * r * r : 0.4 * m * r * r;
  p.add_with_mass({0, 0, 0}, r, m, inertia, 0);
  p.add_with_mass({2 * r, 0, 0}, r, m, inertia, 0);
  const double v0 = 1e-6;
  const int axis = shear ? 1 : 0;
  p.velocity[0][axis] = -v0;
  p.velocity[1][axis] = v0;
  Simulation<fixtures::ElasticModel> sim(p, fixtures::one_phase_table(young, alpha));
  CHECK(sim.create_bonds({0.05, 1.0}) == 1);
  const double area = std::numbers::pi * r * r, l0 = 2 * r;
  const double k = (shear ? alpha * young : young) * area / l0;
  const double expected = 2 * std::numbers::pi * std::sqrt(0.5 * m / k);
  sim.set_time_step(expected / 400);
  std::vector<double> t, y;
  for (int s = 0; s < 400 * 12; ++s) {
    sim.step();
    const auto& x = sim.particles().position;
    t.push_back(sim.time());
    y.push_back(shear ? x[1][1] - x[0][1] : (x[1] - x[0]).norm() - l0);
  }
  const double period = measured_period(t, y);
  std::printf("%s mode: period %.9g s, expected %.9g s, error %.3g %%\n", shear ? "shear" : "axial",
              period, expected, 100 * (period / expected - 1));
  CHECK_REL(period, expected, 0.005);
  CHECK(sim.bonds().size() == 1);
}

int main() {
  oscillation(false);
  oscillation(true);
  return check::report("two_particle_oscillation");
}
