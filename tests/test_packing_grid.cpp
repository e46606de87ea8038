// The packing's multi-level grids against brute force: SphereGrid finds
// exactly BruteForceSearch's pairs (half rows and full rows) for strongly
// polydisperse sets (size ratio 1, 3, 10, 30), and InsertionGrid answers
// "does this sphere overlap one inserted" as the O(N^2) loop does.
#include "check.hpp"

#include <bdem/packing/random.hpp>
#include <bdem/packing/sphere_grid.hpp>
#include <bdem/search/brute_force.hpp>

#include <cstdio>
#include <vector>

int main() {
  using V = bdem::Vec3<double>;
  static_assert(bdem::NeighbourSearch<bdem::SphereGrid<double>>);
  for (double ratio : {1.0, 3.0, 10.0, 30.0}) {
    bdem::PackingRandom rng(std::uint64_t(ratio * 10));
    const std::size_t n = 1500;
    std::vector<V> x(n);
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Mostly small spheres, a few large ones (aggregate-like).
      const bool large = rng.uniform() < 0.05;
      r[i] = large ? rng.uniform(0.5 * ratio, ratio) * 1e-3 : rng.uniform(0.8, 1.0) * 1e-3;
      for (int k = 0; k < 3; ++k) x[i][k] = rng.uniform(0.0, 0.03 + 0.003 * ratio);
    }
    // Some exact duplicates and pairs exactly at the threshold distance.
    x[10] = x[11];
    x[20] = x[21] + V(r[20] + r[21], 0, 0);
    for (auto [scale, margin] : {std::pair{1.0, 0.0}, {1.1, 0.0}, {1.0, 2e-4}, {1.02, 3e-4}}) {
      bdem::PairList a, b;
      bdem::BruteForceSearch<double>{}.find_pairs(x, r, scale, margin, a);
      bdem::SphereGrid<double> grid;
      grid.find_pairs(x, r, scale, margin, b);
      CHECK(a == b);
      std::vector<bdem::Index> off, nb;
      grid.full_lists(off, nb);
      CHECK(nb.size() == 2 * a.size());
      // Full rows: j in row i iff {i, j} is a pair.
      std::size_t mismatches = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (bdem::Index k = off[i]; k < off[i + 1]; ++k) {
          const auto j = nb[k];
          const auto lo = std::min<bdem::Index>(bdem::Index(i), j),
                     hi = std::max<bdem::Index>(bdem::Index(i), j);
          bool found = false;
          for (bdem::Index q = a.offsets[lo]; q < a.offsets[lo + 1]; ++q) found |= a.neighbours[q] == hi;
          mismatches += !found;
          if (k > off[i]) mismatches += nb[k - 1] >= j;  // ascending rows
        }
      CHECK(mismatches == 0);
      std::printf("  ratio %4.0f scale %.2f margin %.0e: %zu pairs, %zu levels\n", ratio, scale,
                  margin, a.size(), grid.level_count());
    }
    // Insertion grid: candidate spheres tested against the inserted ones.
    bdem::InsertionGrid<double> ins(V::Zero(), V::Constant(0.03 + 0.003 * ratio), r);
    std::size_t disagreements = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 2 == 0) ins.insert(bdem::Index(i), x[i]);
      const V probe = x[(i * 7 + 3) % n] + V(0.3e-3, -0.2e-3, 0.1e-3);
      const double rp = r[(i * 13) % n];
      bool brute = false;
      for (std::size_t j = 0; j <= i; j += 2) {
        const double s = rp + r[j];
        brute |= (x[j] - probe).squaredNorm() < s * s;
      }
      disagreements += brute != ins.overlaps(probe, rp);
    }
    CHECK(disagreements == 0);
  }
  return check::report("test_packing_grid");
}
