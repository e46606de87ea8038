// The flat end faces of a generated sample are as dense as the packing
// against a plane allows (generator.hpp, end layers; docs/PACKING.md):
//  - the axial profile (statistics.hpp) is exact: sphere segments add up to
//    the sphere, the slabs add up to the solid fraction;
//  - on 40 x 40 mm cylinders of the default mix (seeds 1 and 2), the solid
//    fraction of the first and the last 2.5 mm slab (about one mortar
//    diameter), and of every 2.5 mm slab within 10 mm of an end, is at
//    least 0.80 of the interior's (beyond 10 mm of both ends), 0.82 on
//    average over the four ends (0.83-0.85 here); the generator before the
//    end layers (end_layer_coverage 0) left 0.72-0.76 there, and still does
//    with the layers off. (0.9 is out of reach for spheres on a flat face:
//    even a layer held on the face until it jammed sideways gave 0.89;
//    docs/PACKING.md);
//  - more particles rest on the faces (gap < 0.05 R) than without layers;
//  - the coverage is in the header, a header without it (a packing from
//    before) reads back as 0, and a coverage the face cannot take is refused.
#include "check.hpp"

#include <bdem/packing/generator.hpp>
#include <bdem/packing/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace {

using Settings = bdem::PackingSettings<double>;
using Packing = bdem::Packing<double>;

constexpr double slab = 2.5e-3;            // about one mortar diameter (1.6-3.2 mm)
constexpr std::size_t steps = 10;          // slab positions: every slab / 10
constexpr double interior_from = 10e-3;    // interior: slabs farther than this from both ends
constexpr double required_ratio = 0.80;    // every end slab / interior
constexpr double required_mean = 0.82;     // the mean of the four first slabs / interior

Settings small_cylinder(std::uint64_t seed) {
  Settings s = bdem::default_packing_settings<double>();
  s.domain = bdem::DomainSpec<double>::cylinder(0.04, 0.04);
  s.seed = seed;
  return s;
}

struct Ends {
  double interior = 0, low = 0, high = 0;  // first and last slab
  double loosest = 0, loosest_at = 0;      // the loosest slab within interior_from of an end
  double worst() const { return std::min(low, high) / interior; }
};

// Slabs of `slab` height at every slab / steps (the mean of `steps` thin
// slabs), within interior_from of either end.
Ends end_slabs(const Packing& p, double height, const char* what) {
  const auto thin = bdem::axial_solid_fraction_profile(p, slab / steps);
  Ends e;
  e.interior = bdem::interior_solid_fraction(thin, interior_from);
  auto slab_at = [&](std::size_t first) {
    double sum = 0;
    for (std::size_t k = first; k < first + steps; ++k) sum += thin[k].solid_fraction;
    return sum / double(steps);
  };
  const std::size_t n = thin.size(), zone = std::size_t(std::llround(interior_from / height * double(n)));
  e.low = slab_at(0);
  e.high = slab_at(n - steps);
  e.loosest = 1;
  for (std::size_t k = 0; k + steps <= zone; ++k)
    for (const auto& [first, depth] : {std::pair{k, k}, std::pair{n - steps - k, k}})
      if (slab_at(first) < e.loosest) {
        e.loosest = slab_at(first);
        e.loosest_at = double(depth) * slab / steps;
      }
  std::printf("  %s: %zu particles; solid fraction: interior %.4f, first slab %.4f (%.3f), "
              "last slab %.4f (%.3f); loosest slab within %.3g mm of an end %.4f (%.3f), "
              "%.3g mm from it\n",
              what, p.size(), e.interior, e.low, e.low / e.interior, e.high, e.high / e.interior,
              interior_from * 1e3, e.loosest, e.loosest / e.interior, e.loosest_at * 1e3);
  return e;
}

// Particles resting on the end faces (gap below 0.05 of the radius).
std::pair<std::size_t, std::size_t> resting(const Packing& p, double height) {
  std::size_t low = 0, high = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i], z = p.position[i].z();
    low += z - r < 0.05 * r;
    high += height - z - r < 0.05 * r;
  }
  return {low, high};
}

}  // namespace

int main() {
  std::puts("sphere segments between planes add up to the sphere");
  {
    const double r = 1.3e-3, c = 0.7e-3;
    const double whole = 4.0 / 3.0 * bdem::pi<double> * r * r * r;
    CHECK_REL(bdem::sphere_slab_volume(c, r, -1.0, 1.0), whole, 1e-14);
    double sum = 0;
    for (int k = -10; k < 10; ++k) sum += bdem::sphere_slab_volume(c, r, k * 0.3e-3, (k + 1) * 0.3e-3);
    CHECK_REL(sum, whole, 1e-12);
    CHECK_REL(bdem::sphere_slab_volume(c, r, c, 1.0), whole / 2, 1e-14);
    CHECK(bdem::sphere_slab_volume(c, r, c + r, 1.0) == 0.0);
  }

  std::puts("40 x 40 mm cylinders, default mix: end slabs against the interior");
  double mean = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    Settings s = small_cylinder(seed);
    bdem::PackingReport<double> report;
    const Packing p = bdem::generate_packing(s, &report);
    const std::string what = "seed " + std::to_string(seed);
    const Ends e = end_slabs(p, 0.04, what.c_str());
    CHECK(e.worst() >= required_ratio);
    CHECK(e.loosest >= required_ratio * e.interior);
    mean += (e.low + e.high) / e.interior / 4;

    // The slabs add up to the solid fraction (per phase too).
    const auto profile = bdem::axial_solid_fraction_profile(p, slab);
    const auto st = bdem::packing_statistics(p);
    double total = 0, aggregate = 0;
    for (const auto& sl : profile) {
      total += sl.solid_fraction * (sl.z_high - sl.z_low) / 0.04;
      aggregate += sl.phase_fraction[0] * (sl.z_high - sl.z_low) / 0.04;
    }
    CHECK_REL(total, st.solid_fraction, 1e-12);
    CHECK_REL(aggregate, st.phases[0].volume_fraction, 1e-12);
    CHECK(profile.size() == 16);

    // Without the end layers: the loose layer the test is there to catch.
    s.densify.end_layer_coverage = 0;
    const Packing without = bdem::generate_packing(s);
    const Ends before = end_slabs(without, 0.04, (what + ", no end layers").c_str());
    CHECK(before.worst() < 0.78);

    // More particles rest on the faces.
    const auto [low, high] = resting(p, 0.04);
    const auto [low0, high0] = resting(without, 0.04);
    std::printf("    %zu mortar particles placed on each face; resting on the faces: %zu, %zu "
                "(without the layers %zu, %zu)\n",
                report.end_layer, low, high, low0, high0);
    CHECK(report.end_layer > 100);
    CHECK(low > low0 + report.end_layer / 4 && high > high0 + report.end_layer / 4);
  }
  std::printf("  mean of the first slabs / interior: %.3f\n", mean);
  CHECK(mean >= required_mean);

  std::puts("the coverage in the header; older headers; refused coverages");
  {
    const Settings s = small_cylinder(1);
    Packing p = bdem::generate_packing(s);
    CHECK(p.setting("end_layer_coverage") && *p.setting("end_layer_coverage") == "0.69999999999999996");
    CHECK(bdem::packing_settings_from_header(p).densify.end_layer_coverage == s.densify.end_layer_coverage);
    std::erase_if(p.settings, [](const auto& kv) { return kv.first == "end_layer_coverage"; });
    CHECK(bdem::packing_settings_from_header(p).densify.end_layer_coverage == 0.0);
    Settings bad = s;
    bad.densify.end_layer_coverage = 0.9;
    CHECK_THROWS_WITH(bdem::generate_packing(bad), "densify end_layer_coverage", "[0, 0.8]");
    bad.densify.end_layer_coverage = -0.1;
    CHECK_THROWS_WITH(bdem::generate_packing(bad), "densify end_layer_coverage");
  }
  return check::report("test_packing_end_layers");
}
