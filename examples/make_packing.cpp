// make_packing: generates a concrete sample (MODEL.md 5), bonds it by Eq. 1
// and writes it in the plain-text packing format (io/packing_text.hpp).
//
//   make_packing --out sample.txt            the default sample (the one the
//                                            default cyclic example uses)
//   make_packing --preset paper --out paper.txt
//   make_packing --domain cylinder --diameter 50e-3 --height 100e-3
//                --aggregate-fraction 0.4 --seed 1 --out sample.txt   (one line)
//   make_packing --params mix.txt --out sample.txt
//
// The options and parameter files: packing/options.hpp (and --help).
// Prints counts per phase, the aggregate volume fraction, the solid
// fraction, the sieve curve achieved against the target, the bonds per
// phase pair (MM, ITZ), the mean coordination per phase and the time taken.
//
// How to make a sample with the library, in four steps: the settings, the
// packing (generate_packing), the file (write_packing_text), the bonds and
// the statistics (create_bonds, packing_statistics).
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/packing/options.hpp>
#include <bdem/packing/statistics.hpp>
#include <bdem/run/driver.hpp>
#include <bdem/search/cell_grid.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

int run(int argc, char** argv) {
  // 1. The settings: a preset, changed by the options (and parameter files).
  bdem::PackingOptions o = bdem::parse_packing_options(argc, argv);
  const int threads = bdem::use_threads(0);

  // 2. The packing: placed, then densified to the target solid fraction.
  const auto t0 = std::chrono::steady_clock::now();
  bdem::PackingReport<double> report;
  const auto packing = bdem::generate_packing(o.settings, &report);
  const auto t1 = std::chrono::steady_clock::now();

  // 3. The file: x y z r phase per line, with a '#' header.
  bdem::write_packing_text(o.out, packing);
  const auto t2 = std::chrono::steady_clock::now();

  // 4. The bonds of Eq. 1 (MM and ITZ; never aggregate-aggregate) and the statistics.
  auto stats = bdem::packing_statistics(packing, &o.settings.grading);
  double bond_seconds = 0;
  if (o.bond) {
    const auto table = bdem::bonding_topology(packing.phase_names);
    const auto particles = bdem::to_particle_store(packing, table, std::vector<double>{2400.0});
    bdem::BondStore<double, bdem::BondTopology> bonds;
    bdem::CellGridSearch<double> search;
    const auto tb = std::chrono::steady_clock::now();
    bdem::create_bonds(particles, table, bdem::BondingRule<double>{o.gamma, o.lambda_b}, search, bonds);
    bond_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    bdem::add_bond_statistics(stats, packing, bonds, table);
  }

  // What was made against the target, and how long it took.
  std::printf("make_packing: %s preset, domain %s", o.preset.c_str(), packing.domain.kind.c_str());
  for (const auto& [k, v] : packing.domain.parameters) std::printf(" %s %.6g mm", k.c_str(), v * 1e3);
  std::printf(", seed %llu\n", (unsigned long long)packing.seed);
  std::printf("target: aggregate volume fraction %.4f, solid fraction %.4f, aggregates %.4g-%.4g mm "
              "(%zu sieves), mortar radius %.4g-%.4g mm\n",
              o.settings.aggregate_fraction, o.settings.solid_fraction,
              o.settings.grading.min_size() * 1e3, o.settings.grading.max_size() * 1e3,
              o.settings.grading.size(), o.settings.mortar.r_min * 1e3, o.settings.mortar.r_max * 1e3);
  bdem::print_packing_statistics(std::cout, stats);
  if (o.profile > 0) {
    const auto profile = bdem::axial_solid_fraction_profile(packing, o.profile);
    bdem::print_axial_profile(std::cout, profile, packing.phase_names);
    const double width = profile.front().z_high - profile.front().z_low;
    const double interior = bdem::interior_solid_fraction(profile, 4 * width);
    std::printf("  interior (beyond %.3g mm of the ends) %.4f; end slabs %.4f and %.4f (%.3f and %.3f "
                "of the interior)\n",
                4e3 * width, interior, profile.front().solid_fraction, profile.back().solid_fraction,
                profile.front().solid_fraction / interior, profile.back().solid_fraction / interior);
  }
  if (o.bond)
    std::printf("bonding: Eq. 1 with gamma %.3g, lambda_b %.3g (MM: mortar-mortar, ITZ: "
                "aggregate-mortar; aggregate-aggregate never bonded)\n",
                o.gamma, o.lambda_b);
  const double gen = std::chrono::duration<double>(t1 - t0).count();
  std::printf("densification: placement at %.3f of the final radii (%zu attempts; end layers: %zu "
              "mortar particles on each end face, %zu without room there placed inside), %zu "
              "relaxation iterations, %zu neighbour-list builds\n",
              report.placement_scale, report.placement_attempts, report.end_layer,
              report.end_layer_in_volume, report.iterations, report.list_builds);
  std::printf("time: generation %.3f s, writing %.3f s, bonding %.3f s (%d thread(s))\n", gen,
              std::chrono::duration<double>(t2 - t1).count(), bond_seconds, threads);
  std::printf("wrote %s (%zu particles)\n", o.out.c_str(), packing.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_packing: error: %s\n", e.what());
    return 1;
  }
}
