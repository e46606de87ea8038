// Neighbour search as the engine uses it, on concrete packings (aggregates
// ~3-6x the mortar radius): the hierarchical cell grid returns exactly the
// brute-force pair set on 1 and 2 threads (the parallel query path runs
// above 4096 particles), for contact candidates (scale 1, margin = Verlet
// skin) and for bonding (Eq. 1, scale 1 + gamma); the engine with the grid
// and with brute force gives bit-identical runs (same candidates, same
// rebuild steps, including the cheap skin check); and the Verlet list
// built at some positions contains every overlapping pair once no
// particle has moved more than half the skin.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/concrete.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>
#include <bdem/search/brute_force.hpp>
#include <bdem/search/cell_grid.hpp>

#include <algorithm>
#include <cstring>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace bdem;

namespace {

using fixtures::set_threads;

Packing<double> packing(double diameter, double height, std::uint64_t seed) {
  auto s = default_packing_settings<double>();
  s.domain = DomainSpec<double>::cylinder(diameter, height);
  s.seed = seed;
  return generate_packing(s);
}

void grid_equals_brute_force() {
  const auto p = packing(0.045, 0.09, 3);  // ~4.6k particles
  std::printf("packing: %zu particles\n", p.size());
  CHECK(p.size() > 4096);
  const std::span<const Vec3<double>> x(p.position);
  const std::span<const double> r(p.radius);
  const double rmin = *std::min_element(p.radius.begin(), p.radius.end());
  for (const auto& [scale, margin] : {std::pair{1.0, 0.1 * rmin}, std::pair{1.3, 0.0}, std::pair{1.0, 2.0 * rmin}}) {
    PairList want;
    BruteForceSearch<double>{}.find_pairs(x, r, scale, margin, want);
    for (int threads : {1, 2}) {
      set_threads(threads);
      CellGridSearch<double> grid;
      PairList got;
      grid.find_pairs(x, r, scale, margin, got);
      grid.find_pairs(x, r, scale, margin, got);  // buffers reused
      // Both rows (the packing's relaxation lists): row i holds j iff {i, j}
      // is a pair, ascending, whatever the thread count.
      std::vector<Index> all_offsets, all;
      grid.find_all_pairs(x, r, scale, margin, all_offsets, all);
      set_threads(1);
      std::size_t misplaced = all.size() == 2 * want.size() ? 0 : 1;
      for (std::size_t i = 0; i + 1 < all_offsets.size() && misplaced == 0; ++i)
        for (Index k = all_offsets[i]; k < all_offsets[i + 1]; ++k) {
          const Index j = all[k], lo = std::min(Index(i), j), hi = std::max(Index(i), j);
          misplaced += !std::binary_search(want.neighbours.begin() + want.offsets[lo],
                                           want.neighbours.begin() + want.offsets[lo + 1], hi);
          if (k > all_offsets[i]) misplaced += all[k - 1] >= j;
        }
      CHECK(all_offsets.size() == x.size() + 1 && misplaced == 0);
      std::printf("  scale %.2f margin %.3g: %zu pairs, grid on %d thread(s) %s (%zu levels)\n", scale,
                  margin, want.size(), threads, got == want ? "equal" : "DIFFERENT", grid.level_count());
      CHECK(got == want);
    }
  }
}

struct BruteModel : ConcreteModel {
  using NeighbourSearch = BruteForceSearch<double>;
};

template <class Model>
std::pair<ParticleStore<double>, std::size_t> crush(const Packing<double>& p, int threads) {
  set_threads(threads);
  using Sim = Simulation<Model>;
  const ConcreteParameters model;
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  ss.verlet_skin = 2e-5;  // small: several rebuilds in the run
  Sim sim(concrete_particles(p, model), make_concrete_table(model), ss);
  sim.create_bonds(model.bonding);
  RigSettings<double> rs;
  rs.strain_rate = 60;
  CompressionRig<Sim> rig(sim, Protocol::monotonic(0.02), rs, model.platen);
  sim.enable_phase_timing();
  sim.run(1500);
  set_threads(1);
  std::printf("  %s, %d thread(s): %llu rebuilds, %llu exact skin scans in %llu steps, %zu contacts\n",
              std::is_same_v<Model, BruteModel> ? "brute force" : "cell grid", threads,
              (unsigned long long)sim.phase_times().rebuilds,
              (unsigned long long)sim.phase_times().exact_skin_checks,
              (unsigned long long)sim.step_count(), sim.active_contacts());
  CHECK(sim.phase_times().rebuilds >= 3);
  CHECK(sim.phase_times().exact_skin_checks < sim.step_count() / 2);
  return {sim.particles(), sim.phase_times().rebuilds};
}

void engine_with_grid_equals_brute_force() {
  const auto p = packing(0.025, 0.05, 4);
  const auto [a, ra] = crush<BruteModel>(p, 1);
  const auto [b, rb] = crush<ConcreteModel>(p, 1);
  const auto [c, rc] = crush<ConcreteModel>(p, 2);
  auto same = [](const ParticleStore<double>& u, const ParticleStore<double>& v) {
    return std::memcmp(u.position.data(), v.position.data(), u.size() * sizeof(u.position[0])) == 0 &&
           std::memcmp(u.velocity.data(), v.velocity.data(), u.size() * sizeof(u.velocity[0])) == 0;
  };
  CHECK(ra == rb && rb == rc);
  CHECK(same(a, b));
  CHECK(same(b, c));
}

// Verlet property: pairs overlapping after moves of at most half the skin
// are all in the list built before the moves.
void verlet_list_covers_moves() {
  const auto p = packing(0.03, 0.06, 5);
  const double rmin = *std::min_element(p.radius.begin(), p.radius.end());
  const double skin = 0.1 * rmin;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0, 1);
  // Grow the radii a little so that many pairs overlap after the moves.
  std::vector<double> r = p.radius;
  for (auto& v : r) v *= 1.0 + 0.2 * skin / rmin;
  PairList list;
  CellGridSearch<double> grid;
  grid.find_pairs(std::span<const Vec3<double>>(p.position), std::span<const double>(r), 1.0, skin, list);
  auto moved = p.position;
  for (auto& x : moved) {
    Vec3<double> d(g(rng), g(rng), g(rng));
    x += (0.4999 * skin / d.norm()) * d;
  }
  PairList touching;
  BruteForceSearch<double>{}.find_pairs(std::span<const Vec3<double>>(moved), std::span<const double>(r), 1.0, 0.0,
                                        touching);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < touching.rows(); ++i)
    for (Index k = touching.offsets[i]; k < touching.offsets[i + 1]; ++k) {
      const Index j = touching.neighbours[k];
      const auto* b = list.neighbours.data() + list.offsets[i];
      const auto* e = list.neighbours.data() + list.offsets[i + 1];
      if (!std::binary_search(b, e, j)) ++missing;
    }
  std::printf("Verlet list: %zu candidates, %zu overlapping after the moves, %zu missing\n", list.size(),
              touching.size(), missing);
  CHECK(touching.size() > 100);
  CHECK(missing == 0);
}

}  // namespace

int main() {
  grid_equals_brute_force();
  engine_with_grid_equals_brute_force();
  verlet_list_covers_moves();
  return check::report("parallel_search");
}
