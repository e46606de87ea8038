// The packing generator (MODEL.md 5) on the default mix, checked
// independently of its own data structures (test_packing_mixes: two more
// mixes):
//  - no overlap beyond 1e-6 of the smaller radius (brute force over all
//    pairs) and every sphere inside the domain (closed-form distances);
//  - aggregate grading within 3 percentage points of the target at every
//    sieve and aggregate volume fraction within 0.01 of the target;
//  - solid fraction of the default mix >= 0.60 (printed);
//  - the same seed gives a bit-identical file, and so does regenerating
//    from the settings the file's header records; another seed gives
//    another packing inside the same tolerances;
//  - with OpenMP, the result does not depend on the thread count;
//  - bonding by Eq. 1 through the phase table after packing: no
//    aggregate-aggregate bond, every bond within Eq. 1, the same bonds
//    from the project's cell grid as from brute force.
#include "check.hpp"

#include <bdem/io/packing_text.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/packing/statistics.hpp>
#include <bdem/search/brute_force.hpp>
#include <bdem/search/cell_grid.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

using Settings = bdem::PackingSettings<double>;
using Packing = bdem::Packing<double>;

std::string text_of(const Packing& p) {
  std::ostringstream out;
  bdem::write_packing_text(out, p);
  return out.str();
}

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
  // Mix A: the default sample.
  const Settings a = bdem::default_packing_settings<double>();
  const Packing pa = timed(a, "default mix, seed 1");
  check_mix(pa, a, "default mix");
  {
    const auto st = bdem::packing_statistics(pa);  // the curve from the file header
    std::printf("default mix: solid fraction achieved %.4f (required >= 0.60)\n", st.solid_fraction);
    CHECK(st.solid_fraction >= 0.60);
    CHECK(st.max_grading_error <= 0.03);
  }

  // Reproducibility: same seed, same bytes; settings from the header, same bytes.
  const std::string text_a = text_of(pa);
  CHECK(text_of(timed(a, "default mix, seed 1 again")) == text_a);
  {
    std::istringstream in(text_a);
    const auto back = bdem::read_packing_text<double>(in, "default");
    const auto s = bdem::packing_settings_from_header(back);
    CHECK(text_of(timed(s, "default mix from the file header")) == text_a);
  }

  // Another seed: another packing, same tolerances.
  {
    Settings b = a;
    b.seed = 2;
    const Packing pb = timed(b, "default mix, seed 2");
    CHECK(text_of(pb) != text_a);
    CHECK(pb.position != pa.position);
    check_mix(pb, b, "default mix, seed 2");
  }

#if defined(_OPENMP)
  // Thread count: forced parallel on two threads equals one thread.
  {
    // (The first run was serial: the default sample is below parallel_min_particles.)
    Settings t = a;
    t.densify.parallel_min_particles = 0;
    omp_set_num_threads(2);
    const std::string two = text_of(timed(t, "default mix, forced parallel on 2 threads"));
    CHECK(two == text_a);
  }
#endif

  // Bonding by Eq. 1 after packing, through the phase table.
  {
    const auto table = bdem::bonding_topology(pa.phase_names);
    const auto particles = bdem::to_particle_store(pa, table, std::vector<double>{2400.0});
    const bdem::BondingRule<double> rule{0.3, 1.0};
    bdem::BondStore<double, bdem::BondTopology> grid_bonds, brute_bonds;
    bdem::CellGridSearch<double> grid;
    bdem::BruteForceSearch<double> brute;
    bdem::create_bonds(particles, table, rule, grid, grid_bonds);
    bdem::create_bonds(particles, table, rule, brute, brute_bonds);
    CHECK(grid_bonds.size() == brute_bonds.size());
    CHECK(grid_bonds.i == brute_bonds.i && grid_bonds.j == brute_bonds.j);
    std::size_t aa = 0, outside_eq1 = 0;
    for (std::size_t b = 0; b < grid_bonds.size(); ++b) {
      const auto i = grid_bonds.i[b], j = grid_bonds.j[b];
      aa += pa.phase[i] == 0 && pa.phase[j] == 0;
      const double d = (pa.position[j] - pa.position[i]).norm();
      outside_eq1 += d / (pa.radius[i] + pa.radius[j]) > 1 + rule.gamma;
    }
    CHECK(aa == 0);
    CHECK(outside_eq1 == 0);
    auto st = bdem::packing_statistics(pa);
    bdem::add_bond_statistics(st, pa, grid_bonds, table);
    std::size_t mm = 0, itz = 0;
    for (const auto& bc : st.bonds) {
      if (bc.pair == "mortar-mortar") mm = bc.count;
      if (bc.pair == "aggregate-mortar") itz = bc.count;
      if (bc.pair == "aggregate-aggregate") CHECK(bc.count == 0);
    }
    std::printf("bonds (gamma 0.3): %zu MM, %zu ITZ; per particle: aggregate %.2f, mortar %.2f\n",
                mm, itz, st.phases[0].bond_coordination, st.phases[1].bond_coordination);
    CHECK(mm > 0 && itz > 0 && mm + itz == grid_bonds.size());
    CHECK(st.phases[1].bond_coordination > 3);
    // Hardly any particle is left without a bond (a rattler in a cage wider
    // than Eq. 1 reaches): at most 1 in 1000.
    std::vector<int> degree(pa.size(), 0);
    for (std::size_t b = 0; b < grid_bonds.size(); ++b) {
      ++degree[grid_bonds.i[b]];
      ++degree[grid_bonds.j[b]];
    }
    std::size_t loose = 0;
    for (int d : degree) loose += d == 0;
    std::printf("particles without a bond: %zu of %zu\n", loose, pa.size());
    CHECK(loose == st.unbonded);
    CHECK(loose * 1000 <= pa.size());
  }
  return check::report("test_packing_generate");
}
