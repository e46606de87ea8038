// Grading curves and size drawing (MODEL.md 5): the Fuller/Talbot table,
// interpolation, validation of bad tables and ranges, and that drawn
// aggregates follow the table at every sieve and fill the target volume.
#include "check.hpp"

#include <bdem/packing/grading.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  using bdem::GradingCurve;
  using bdem::SizeRange;

  // Fuller table: P(d) = (d^n - dmin^n) / (dmax^n - dmin^n) at geometric sieves.
  {
    const auto c = GradingCurve<double>::fuller(5e-3, 10e-3, 0.5, 4);
    CHECK(c.size() == 5);
    CHECK(c.sieve.front() == 5e-3 && c.sieve.back() == 10e-3);
    CHECK(c.passing.front() == 0.0 && c.passing.back() == 1.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double d = 5e-3 * std::pow(2.0, double(k) / 4);
      CHECK_REL(c.sieve[k], d, 1e-14);
      const double p = (std::sqrt(d) - std::sqrt(5e-3)) / (std::sqrt(10e-3) - std::sqrt(5e-3));
      CHECK_NEAR(c.passing[k], p, 1e-14);
    }
    // Linear between sieves, 0 below, 1 above.
    CHECK(c.passing_at(1e-3) == 0.0);
    CHECK(c.passing_at(20e-3) == 1.0);
    const double mid = 0.5 * (c.sieve[1] + c.sieve[2]);
    CHECK_NEAR(c.passing_at(mid), 0.5 * (c.passing[1] + c.passing[2]), 1e-14);
    CHECK_NEAR(c.passing_at(c.sieve[3]), c.passing[3], 1e-15);
    // Exponent changes the curve: a larger exponent passes less at mid sizes.
    const auto c7 = GradingCurve<double>::fuller(5e-3, 10e-3, 0.7, 4);
    CHECK(c7.passing[2] < c.passing[2]);
  }

  // Drawing: every sieve within half a particle of its interval, the total
  // within half of the smallest aggregate; check at two sample sizes and
  // two curves.
  {
    struct Case {
      GradingCurve<double> curve;
      double volume;
    };
    GradingCurve<double> table;
    table.sieve = {4.75e-3, 6.3e-3, 8e-3, 9.5e-3, 12.5e-3};
    table.passing = {0.0, 0.15, 0.45, 0.7, 1.0};
    const std::vector<Case> cases = {
        {GradingCurve<double>::fuller(5e-3, 10e-3, 0.5, 4), 4e-5},
        {GradingCurve<double>::fuller(4.75e-3, 10e-3, 0.45, 6), 6e-4},
        {table, 5e-5},
    };
    for (const auto& cs : cases) {
      bdem::PackingRandom rng(7);
      const auto d = bdem::draw_aggregate_diameters(cs.curve, cs.volume, rng);
      double total = 0;
      for (double x : d) {
        CHECK(x >= cs.curve.min_size() && x <= cs.curve.max_size());
        total += bdem::sphere_volume_from_diameter(x);
      }
      CHECK(std::abs(total - cs.volume) <=
            0.5 * bdem::sphere_volume_from_diameter(cs.curve.sieve[1]) + 1e-18);
      const auto achieved = bdem::passing_fractions(cs.curve, d);
      double worst = 0;
      for (std::size_t k = 0; k < cs.curve.size(); ++k)
        worst = std::max(worst, std::abs(achieved[k] - cs.curve.passing[k]));
      std::printf("  drew %zu aggregates, volume %.6g of %.6g, worst sieve error %.4f\n", d.size(),
                  total, cs.volume, worst);
      CHECK(worst <= 0.03);
      CHECK(achieved.back() == 1.0);
    }
    // Same seed, same draw; another seed, another draw.
    bdem::PackingRandom a(3), b(3), c(4);
    const auto curve = GradingCurve<double>::fuller(5e-3, 10e-3);
    const auto da = bdem::draw_aggregate_diameters(curve, 4e-5, a);
    CHECK(da == bdem::draw_aggregate_diameters(curve, 4e-5, b));
    CHECK(da != bdem::draw_aggregate_diameters(curve, 4e-5, c));
  }

  // Mortar radii: inside the range, volume within half a particle.
  {
    bdem::PackingRandom rng(11);
    const SizeRange<double> m{0.8e-3, 1.6e-3};
    const auto r = bdem::draw_radii(m, 2.5e-5, rng);
    double total = 0, mean = 0;
    for (double x : r) {
      CHECK(x >= m.r_min && x <= m.r_max);
      total += bdem::sphere_volume(x);
      mean += x;
    }
    mean /= double(r.size());
    CHECK(std::abs(total - 2.5e-5) <= 0.5 * bdem::sphere_volume(m.r_max));
    CHECK_NEAR(mean, 1.2e-3, 0.02e-3);
    CHECK_REL(m.mean_volume() * double(r.size()), total, 0.03);
  }

  // Bad tables and ranges: clear errors.
  {
    GradingCurve<double> c;
    c.sieve = {5e-3, 7e-3, 6e-3, 10e-3};
    c.passing = {0, 0.3, 0.5, 1};
    CHECK_THROWS_WITH(c.validate(), "sieve[2]", "strictly increasing");
    c.sieve = {5e-3, 6e-3, 7e-3, 10e-3};
    c.passing = {0, 0.5, 0.3, 1};
    CHECK_THROWS_WITH(c.validate(), "passing[2]", "not monotone");
    c.passing = {0.2, 0.5, 0.7, 1};
    CHECK_THROWS_WITH(c.validate(), "passing[0]", "must be 0");
    c.passing = {0, 0.5, 0.7, 0.9};
    CHECK_THROWS_WITH(c.validate(), "passing[last]", "must be 1");
    c.passing = {0, 0.5, 1.2, 1};
    CHECK_THROWS_WITH(c.validate(), "passing[2]", "[0, 1]");
    c.sieve = {-5e-3, 6e-3, 7e-3, 10e-3};
    c.passing = {0, 0.5, 0.7, 1};
    CHECK_THROWS_WITH(c.validate(), "sieve[0]", "> 0");
    c.sieve = {5e-3};
    c.passing = {0};
    CHECK_THROWS_WITH(c.validate(), "sieve count", ">= 2");
    c.sieve = {5e-3, 6e-3};
    c.passing = {0, 0.5, 1};
    CHECK_THROWS_WITH(c.validate(), "passing count");
    CHECK_THROWS_WITH(GradingCurve<double>::fuller(10e-3, 5e-3), "d_max", "inverted");
    CHECK_THROWS_WITH(GradingCurve<double>::fuller(-1e-3, 5e-3), "d_min", "> 0");
    CHECK_THROWS_WITH(GradingCurve<double>::fuller(1e-3, 5e-3, -0.5), "exponent", "> 0");

    CHECK_THROWS_WITH((SizeRange<double>{1.6e-3, 0.8e-3}.validate("mortar")), "mortar r_max",
                      "inverted");
    CHECK_THROWS_WITH((SizeRange<double>{-0.8e-3, 1.6e-3}.validate("mortar")), "mortar r_min",
                      "> 0");
    CHECK_THROWS_WITH((SizeRange<double>{0.8e-3, -1.6e-3}.validate("mortar")), "mortar r_max",
                      "> 0");
    bdem::PackingRandom rng(1);
    CHECK_THROWS_WITH(bdem::draw_aggregate_diameters(GradingCurve<double>::fuller(5e-3, 10e-3),
                                                     -1.0, rng),
                      "target aggregate volume");
  }
  return check::report("test_packing_grading");
}
