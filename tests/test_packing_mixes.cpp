// The packing generator (MODEL.md 5) on two more mixes than the default
// one (test_packing_generate), checked independently of its own data
// structures:
//  - no overlap beyond 1e-6 of the smaller radius (brute force over all
//    pairs) and every sphere inside the domain (closed-form distances);
//  - aggregate grading within 3 percentage points of the target at every
//    sieve and aggregate volume fraction within 0.01 of the target;
//  - solid fraction within 0.01 of each mix's target.
#include "check.hpp"

#include <bdem/packing/generator.hpp>
#include <bdem/packing/statistics.hpp>
#include <bdem/search/brute_force.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>


namespace {

using Settings = bdem::PackingSettings<double>;
using Packing = bdem::Packing<double>;

Packing timed(const Settings& s, const char* what) {
  const auto t0 = std::chrono::steady_clock::now();
  bdem::PackingReport<double> rep;
  auto p = bdem::generate_packing(s, &rep);
  std::printf("%s: %zu particles (%zu aggregates), %zu iterations, %.2f s\n", what, p.size(),
              rep.aggregates, rep.iterations,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return p;
}

// Geometry checks that do not use the generator's grid or Domain class.
void check_geometry(const Packing& p) {
  bdem::PairList pairs;
  // Pairs closer than 1.01 (r_i + r_j): the overlaps and the smallest gaps.
  bdem::BruteForceSearch<double>{}.find_pairs(p.position, p.radius, 1.01, 0.0, pairs);
  double worst = -1;
  for (std::size_t i = 0; i < pairs.rows(); ++i)
    for (auto k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
      const auto j = pairs.neighbours[k];
      const double overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
      worst = std::max(worst, overlap / std::min(p.radius[i], p.radius[j]));
    }
  std::printf("  largest overlap / smaller radius (brute force): %.3g (%zu pairs within 1.01 (r_i + r_j))\n",
              worst, pairs.size());
  CHECK(worst <= 1e-6);
  double outside = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.position[i];
    const double r = p.radius[i];
    double excess;
    if (p.domain.kind == "cylinder") {
      const double R = p.domain.get("diameter") / 2, H = p.domain.get("height");
      excess = std::max({std::hypot(x[0], x[1]) + r - R, r - x[2], x[2] + r - H});
    } else {
      const double L[3] = {p.domain.get("length_x"), p.domain.get("length_y"),
                           p.domain.get("length_z")};
      excess = -1e300;
      for (int k = 0; k < 3; ++k) excess = std::max({excess, r - x[k], x[k] + r - L[k]});
    }
    outside = std::max(outside, excess / r);
  }
  std::printf("  largest protrusion / radius: %.3g\n", outside);
  CHECK(outside <= 1e-6);
}

void check_mix(const Packing& p, const Settings& s, const char* what) {
  const auto st = bdem::packing_statistics(p, &s.grading);
  bdem::print_packing_statistics(std::cout, st);
  check_geometry(p);
  CHECK(st.aggregate.has_value());
  CHECK(std::abs(st.aggregate_fraction - s.aggregate_fraction) <= 0.01);
  CHECK(st.max_grading_error <= 0.03);
  CHECK(st.sieve.size() == s.grading.size());
  CHECK_NEAR(st.solid_fraction, s.solid_fraction, 0.01);
  // Sizes inside their ranges, phases as named.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] == 0) {
      CHECK(2 * p.radius[i] >= s.grading.min_size() && 2 * p.radius[i] <= s.grading.max_size());
    } else {
      CHECK(p.phase[i] == 1);
      CHECK(p.radius[i] >= s.mortar.r_min && p.radius[i] <= s.mortar.r_max);
    }
  }
  std::printf("%s: solid fraction %.4f, aggregate fraction %.4f (target %.4f), worst sieve error "
              "%.2f points\n",
              what, st.solid_fraction, st.aggregate_fraction, s.aggregate_fraction,
              100 * st.max_grading_error);
}

}  // namespace

int main() {
  // Mix B: a prism, a user grading table (not Fuller), more aggregate.
  Settings m;
  m.domain = bdem::DomainSpec<double>::prism(40e-3, 40e-3, 60e-3);
  m.grading.sieve = {4.75e-3, 6.3e-3, 8e-3, 9.5e-3, 12.5e-3};
  m.grading.passing = {0.0, 0.15, 0.45, 0.7, 1.0};
  m.aggregate_fraction = 0.42;
  m.mortar = {0.7e-3, 1.4e-3};
  m.solid_fraction = 0.63;
  m.seed = 5;
  const Packing pm = timed(m, "mix B (prism, table grading)");
  check_mix(pm, m, "mix B");

  // Mix C: a cylinder, Fuller curve with exponent 0.45 over 6 sieves.
  Settings c;
  c.domain = bdem::DomainSpec<double>::cylinder(45e-3, 70e-3);
  c.grading = bdem::GradingCurve<double>::fuller(4e-3, 9e-3, 0.45, 6);
  c.aggregate_fraction = 0.35;
  c.mortar = {0.9e-3, 1.5e-3};
  c.solid_fraction = 0.61;
  c.seed = 9;
  const Packing pc = timed(c, "mix C (cylinder, Fuller n = 0.45)");
  check_mix(pc, c, "mix C");

  return check::report("test_packing_mixes");
}
