// Every neighbour-search backend returns exactly BruteForceSearch's pair set
// (full PairList equality, first difference printed): random polydisperse
// sets with size ratio 10 from dilute to overlapping-dense, several scale
// and margin values, constructed cases with particles on cell borders and
// pairs at exactly the threshold distance, degenerate sets, float, several
// OpenMP thread counts, and invalid input.
#include <bdem/search/brute_force.hpp>
#include <bdem/search/cell_grid.hpp>
#ifdef BDEM_HAS_CGAL
#include <bdem/search/cgal_kd_tree.hpp>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using bdem::PairList;
using bdem::Vec3;

int failures = 0;
bool saw_hashed = false, saw_dense = false;
std::size_t most_levels = 0;

template <class S>
struct Cloud {
  std::string name;
  std::vector<Vec3<S>> x;
  std::vector<S> r;
};

// Compares full PairLists; prints the first difference.
bool same_pairs(const PairList& want, const PairList& got, const std::string& label,
                bool quiet = false) {
  if (want == got) return true;
  if (quiet) return false;
  std::printf("FAIL %s: %zu rows / %zu pairs expected, got %zu rows / %zu pairs\n", label.c_str(),
              want.rows(), want.size(), got.rows(), got.size());
  if (want.rows() != got.rows() || got.offsets.empty() || got.offsets[0] != 0) return false;
  for (std::size_t i = 0; i < want.rows(); ++i) {
    const auto w0 = want.offsets[i], w1 = want.offsets[i + 1];
    const auto g0 = got.offsets[i], g1 = got.offsets[i + 1];
    if (g1 < g0 || g1 > got.neighbours.size()) {
      std::printf("  row %zu: bad offsets [%u, %u)\n", i, g0, g1);
      return false;
    }
    for (std::size_t k = 0; k < std::max(w1 - w0, g1 - g0); ++k) {
      const long w = k < w1 - w0 ? long(want.neighbours[w0 + k]) : -1;
      const long g = k < g1 - g0 ? long(got.neighbours[g0 + k]) : -1;
      if (w != g) {
        std::printf("  row %zu, entry %zu: expected j = %ld, got j = %ld (-1: none)\n", i, k, w, g);
        return false;
      }
    }
  }
  std::printf("  rows equal, offsets differ\n");
  return false;
}

// The pairs in both rows: row i lists every j paired with i, ascending.
PairList both_rows(const PairList& half) {
  PairList full;
  const std::size_t n = half.rows();
  full.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = half.offsets[i]; k < half.offsets[i + 1]; ++k) {
      ++full.offsets[i + 1];
      ++full.offsets[half.neighbours[k] + 1];
    }
  for (std::size_t i = 0; i < n; ++i) full.offsets[i + 1] += full.offsets[i];
  full.neighbours.resize(2 * half.size());
  std::vector<bdem::Index> at(full.offsets.begin(), full.offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i)  // j < i first (ascending i), then the row's own j > i
    for (auto k = half.offsets[i]; k < half.offsets[i + 1]; ++k)
      full.neighbours[at[half.neighbours[k]]++] = bdem::Index(i);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = half.offsets[i]; k < half.offsets[i + 1]; ++k)
      full.neighbours[at[i]++] = half.neighbours[k];
  return full;
}

template <class S, class Search>
void check(Search& search, const std::string& backend, const Cloud<S>& c, S scale, S margin,
           const PairList& want) {
  PairList got;
  got.offsets.assign(5, 7);  // stale content must be overwritten
  got.neighbours.assign(9, 3);
  search.find_pairs(std::span<const Vec3<S>>(c.x), std::span<const S>(c.r), scale, margin, got);
  const std::string label = backend + " on " + c.name + " (N = " + std::to_string(c.x.size()) +
                            ", scale = " + std::to_string(double(scale)) +
                            ", margin = " + std::to_string(double(margin)) + ")";
  if (!same_pairs(want, got, label)) ++failures;
  // The grid's both-rows listing (the packing's relaxation lists).
  if constexpr (requires { search.find_all_pairs(c.x, c.r, scale, margin, got.offsets, got.neighbours); }) {
    PairList all;
    all.offsets.assign(3, 5);  // stale content must be overwritten
    all.neighbours.assign(4, 1);
    search.find_all_pairs(std::span<const Vec3<S>>(c.x), std::span<const S>(c.r), scale, margin,
                          all.offsets, all.neighbours);
    if (!same_pairs(both_rows(want), all, label + ", both rows")) ++failures;
  }
  if constexpr (requires { search.level_count(); }) {
    most_levels = std::max(most_levels, search.level_count());
    for (std::size_t l = 0; l < search.level_count(); ++l)
      (search.level(l).hashed ? saw_hashed : saw_dense) = true;
  }
}

struct Backends {
  bdem::CellGridSearch<double> grid;
  bdem::CellGridSearch<double> grid_fine{1.5};  // more levels
#ifdef BDEM_HAS_CGAL
  bdem::CgalKdTreeSearch<double> kd;
#endif
};

// One search object per backend for the whole run: buffers are reused
// across sizes and shapes, as in repeated Verlet rebuilds.
void check_all(Backends& b, const Cloud<double>& c, double scale, double margin) {
  PairList want;
  bdem::BruteForceSearch<double>{}.find_pairs(std::span<const Vec3<double>>(c.x),
                                              std::span<const double>(c.r), scale, margin, want);
  check(b.grid, "CellGridSearch", c, scale, margin, want);
  check(b.grid_fine, "CellGridSearch(1.5)", c, scale, margin, want);
#ifdef BDEM_HAS_CGAL
  check(b.kd, "CgalKdTreeSearch", c, scale, margin, want);
#endif
}

// 90 % small spheres r in [0.5, 1] r0, 10 % large r in [5, 10] r0, uniform in
// a box sized for the nominal solid fraction phi (> 1: heavily overlapping).
Cloud<double> polydisperse(std::size_t n, double phi, std::uint64_t seed, double r0 = 1e-3,
                           Vec3<double> centre = Vec3<double>(0.01, -0.02, 0.005)) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud<double> c;
  c.name = "polydisperse phi=" + std::to_string(phi) + " seed=" + std::to_string(seed);
  double volume = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = u(gen) < 0.1 ? r0 * (5 + 5 * u(gen)) : r0 * (0.5 + 0.5 * u(gen));
    c.r.push_back(r);
    volume += 4.0 / 3.0 * 3.141592653589793 * r * r * r;
  }
  const double side = std::cbrt(volume / phi);
  for (std::size_t i = 0; i < n; ++i)
    c.x.push_back(centre + side * Vec3<double>(u(gen) - 0.5, u(gen) - 0.5, u(gen) - 0.5));
  return c;
}

// Simple cubic lattice, spacing a, corner `lo`, radius r: with the right
// scale and margin every particle sits on a cell border and nearest
// neighbours are at exactly the threshold distance (all values dyadic).
Cloud<double> lattice(int n, double a, Vec3<double> lo, double r, const std::string& name) {
  Cloud<double> c;
  c.name = name;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        c.x.push_back(lo + a * Vec3<double>(i, j, k));
        c.r.push_back(r);
      }
  return c;
}

std::size_t brute_count(const Cloud<double>& c, double scale, double margin) {
  PairList p;
  bdem::BruteForceSearch<double>{}.find_pairs(std::span<const Vec3<double>>(c.x),
                                              std::span<const double>(c.r), scale, margin, p);
  return p.size();
}

void expect(bool ok, const std::string& what) {
  if (!ok) {
    std::printf("FAIL %s\n", what.c_str());
    ++failures;
  }
}

template <class Search>
void expect_error(Search& search, const std::string& what, const std::vector<Vec3<double>>& x,
                  const std::vector<double>& r, double scale, double margin) {
  PairList out;
  try {
    search.find_pairs(std::span<const Vec3<double>>(x), std::span<const double>(r), scale, margin,
                      out);
  } catch (const bdem::Error& e) {
    return;
  }
  std::printf("FAIL %s: no bdem::Error\n", what.c_str());
  ++failures;
}

template <class Search>
void invalid_input(Search& search, const std::string& backend) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3<double>> x{{0, 0, 0}, {1, 0, 0}};
  const std::vector<double> r{0.5, 0.5};
  expect_error(search, backend + ": x and r sizes differ", x, {0.5}, 1.0, 0.0);
  expect_error(search, backend + ": negative scale", x, r, -1.0, 0.0);
  expect_error(search, backend + ": NaN scale", x, r, nan, 0.0);
  expect_error(search, backend + ": negative margin", x, r, 1.0, -0.1);
  expect_error(search, backend + ": infinite margin", x, r, 1.0, inf);
  expect_error(search, backend + ": NaN radius", x, {0.5, nan}, 1.0, 0.0);
  expect_error(search, backend + ": infinite radius", x, {inf, 0.5}, 1.0, 0.0);
  expect_error(search, backend + ": negative radius", x, {0.5, -0.5}, 1.0, 0.0);
  expect_error(search, backend + ": NaN position", {{0, 0, 0}, {1, nan, 0}}, r, 1.0, 0.0);
  expect_error(search, backend + ": infinite position", {{0, 0, -inf}, {1, 0, 0}}, r, 1.0, 0.0);
}

}  // namespace

int main() {
  Backends b;

  // The comparison itself can fail: a one-entry change is detected.
  {
    const auto c = polydisperse(200, 0.3, 99);
    PairList want;
    bdem::BruteForceSearch<double>{}.find_pairs(std::span<const Vec3<double>>(c.x),
                                                std::span<const double>(c.r), 1.1, 0.0, want);
    PairList changed = want;
    expect(!changed.neighbours.empty(), "self-check set has pairs");
    if (!changed.neighbours.empty()) changed.neighbours.back() += 1;
    expect(!same_pairs(want, changed, "", true), "comparison detects a changed entry");
  }

  // The oracle's threshold is inclusive: on a unit lattice with reach 1
  // exactly the 3 n^2 (n - 1) face neighbours are pairs.
  {
    const int n = 6;
    const auto c = lattice(n, 1.0, Vec3<double>(0, 0, 0), 0.5, "unit lattice");
    expect(brute_count(c, 1.0, 0.0) == std::size_t(3 * n * n * (n - 1)),
           "brute force keeps pairs at exactly the threshold distance");
  }

  // Random polydisperse sets, size ratio 10, dilute to overlapping-dense.
  const std::vector<std::pair<double, double>> scale_margin{
      {1.0, 0.0}, {1.1, 0.0}, {1.0, 1e-4}, {1.5, 5e-4}, {0.0, 2e-3}, {0.0, 0.0}};
  std::uint64_t seed = 1;
  for (double phi : {1e-6, 1e-3, 0.02, 0.2, 0.6, 2.0})
    for (std::size_t n : {2u, 17u, 400u, 2500u})
      for (const auto& [scale, margin] : scale_margin) {
        if (n == 2500 && (scale == 1.5 || scale == 0.0)) continue;  // keep the run short
        check_all(b, polydisperse(n, phi, seed++), scale, margin);
      }

  // Far from the origin: round-off of the cell coordinate is largest there.
  check_all(b, polydisperse(1500, 0.4, 77, 1e-3, Vec3<double>(1e6, -3e5, 2.5e4)), 1.1, 0.0);
  check_all(b, polydisperse(1500, 0.4, 78, 1e-3, Vec3<double>(1e6, -3e5, 2.5e4)), 1.0, 2e-4);

  // Constructed: every particle on a cell border, nearest neighbours (and,
  // on the half-spacing lattice, second neighbours) at exactly the reach.
  {
    const auto unit = lattice(7, 1.0, Vec3<double>(0, 0, 0), 0.5, "unit lattice");
    check_all(b, unit, 1.0, 0.0);                                   // reach 1 = cell size
    check_all(b, unit, 0.5, 0.5);                                   // reach 1 via margin
    check_all(b, lattice(7, 1.0, Vec3<double>(-3, -4, -5), 0.25, "shifted lattice"), 1.0, 0.5);
    check_all(b, lattice(8, 0.5, Vec3<double>(-2, 0, 1), 0.5, "half lattice"), 1.0, 0.0);
    check_all(b, lattice(6, 0.75, Vec3<double>(0.25, 0.5, -0.75), 0.375, "3/4 lattice"), 1.0, 0.0);
    check_all(b, lattice(6, 1.0, Vec3<double>(0, 0, 0), 0.5, "lattice 2x"), 2.0, 0.0);
  }
  {
    // Two levels, across-level pairs at exactly the reach 5 (Pythagorean
    // offsets), one ulp inside and one ulp outside.
    Cloud<double> c;
    c.name = "exact across levels";
    auto add = [&](Vec3<double> x, double r) {
      c.x.push_back(x);
      c.r.push_back(r);
    };
    const Vec3<double> centres[] = {{0, 0, 0}, {20, 0, 0}, {0, -16, 8}, {-12, 12, 12}};
    for (const auto& o : centres) {
      add(o, 4.5);
      for (const Vec3<double>& d : {Vec3<double>(3, 4, 0), Vec3<double>(0, 3, 4),
                                    Vec3<double>(-4, 0, -3), Vec3<double>(5, 0, 0),
                                    Vec3<double>(0, -5, 0), Vec3<double>(0, 0, 5)})
        add(o + d, 0.5);
      add(o + Vec3<double>(std::nextafter(5.0, 6.0), 0, 0) * -1.0, 0.5);     // just outside
      add(o + Vec3<double>(0, std::nextafter(-5.0, 0.0), 0), 0.5);            // just inside
      add(o + Vec3<double>(0, 0, -5.5), 1.0);                                  // exact, r = 1
      add(o + Vec3<double>(9, 0, 0), 4.5);                                     // exact big-big
    }
    // Small particles a unit apart (exactly at reach) between the clusters.
    for (int i = 0; i < 12; ++i) add(Vec3<double>(6 + i, 10, -10), 0.5);
    check_all(b, c, 1.0, 0.0);
    check_all(b, c, 0.5, 2.5);  // same reach 5 for the 4.5 + 0.5 pairs
    check_all(b, c, 1.1, 0.0);
  }

  // Degenerate sets.
  {
    Cloud<double> empty;
    empty.name = "empty";
    check_all(b, empty, 1.0, 0.0);
    Cloud<double> one;
    one.name = "one particle";
    one.x.push_back(Vec3<double>(1, 2, 3));
    one.r.push_back(0.5);
    check_all(b, one, 1.0, 0.0);
    Cloud<double> same;
    same.name = "identical positions";
    for (int i = 0; i < 60; ++i) {
      same.x.push_back(Vec3<double>(0.3, -0.2, 1.7));
      same.r.push_back(i % 3 == 0 ? 0.0 : (i % 3 == 1 ? 1e-3 : 1e-2));
    }
    check_all(b, same, 1.0, 0.0);
    check_all(b, same, 0.0, 0.0);  // reach 0: only coincident pairs
    Cloud<double> zero = polydisperse(300, 0.5, 5);
    zero.name = "zero radii with duplicates";
    for (std::size_t i = 0; i < zero.r.size(); ++i) {
      zero.r[i] = 0.0;
      if (i % 7 == 3) zero.x[i] = zero.x[i - 1];
    }
    check_all(b, zero, 1.0, 0.0);
    check_all(b, zero, 1.0, 1e-3);
    Cloud<double> tiny = zero;
    tiny.name = "subnormal radii";
    for (auto& r : tiny.r) r = 1e-310;
    check_all(b, tiny, 1.0, 0.0);
    // Subnormal next to ordinary radii: levels 2^60 apart in size (the
    // query box of the large ones spans ~1e15 cells of the small level).
    Cloud<double> mixed = polydisperse(400, 0.3, 12);
    mixed.name = "subnormal and ordinary radii";
    for (std::size_t i = 0; i < mixed.r.size(); i += 3) mixed.r[i] = 1e-310;
    check_all(b, mixed, 1.0, 0.0);
    check_all(b, mixed, 1.1, 1e-4);
    // Very sparse: pairs far apart in a huge box (hashed cells), plus a
    // dense cluster with one outlier far away (coarsened cells).
    Cloud<double> sparse = polydisperse(600, 1e-12, 6);
    sparse.name = "very sparse";
    for (std::size_t i = 0; i + 1 < sparse.x.size(); i += 5)
      sparse.x[i + 1] = sparse.x[i] + Vec3<double>(sparse.r[i] + sparse.r[i + 1], 0, 0);
    check_all(b, sparse, 1.0, 0.0);
    Cloud<double> outlier = polydisperse(800, 0.5, 7);
    outlier.name = "cluster with outlier";
    outlier.x.push_back(Vec3<double>(3e9, -1e9, 7e8));
    outlier.r.push_back(5e-3);
    check_all(b, outlier, 1.1, 0.0);
    // All in one radius class, and huge reach (every pair).
    check_all(b, polydisperse(300, 0.3, 8), 1e6, 0.0);
  }

  // Float scalars against the float oracle.
  {
    const auto d = polydisperse(1200, 0.4, 9, 1.0, Vec3<double>(3, -2, 1));
    std::vector<Vec3<float>> x;
    std::vector<float> r;
    for (std::size_t i = 0; i < d.x.size(); ++i) {
      x.push_back(d.x[i].cast<float>());
      r.push_back(float(d.r[i]));
    }
    for (auto [scale, margin] : {std::pair{1.0f, 0.0f}, std::pair{1.1f, 0.05f}}) {
      PairList want;
      bdem::BruteForceSearch<float>{}.find_pairs(std::span<const Vec3<float>>(x),
                                                 std::span<const float>(r), scale, margin, want);
      Cloud<float> c{"float polydisperse", x, r};
      bdem::CellGridSearch<float> grid;
      check(grid, "CellGridSearch<float>", c, scale, margin, want);
#ifdef BDEM_HAS_CGAL
      bdem::CgalKdTreeSearch<float> kd;
      check(kd, "CgalKdTreeSearch<float>", c, scale, margin, want);
#endif
    }
  }

#ifdef _OPENMP
  // Parallel rows give the serial result (sets above the parallel threshold).
  {
    const int saved = omp_get_max_threads();
    for (int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      check_all(b, polydisperse(6000, 0.5, 10), 1.1, 0.0);
      check_all(b, polydisperse(5000, 0.02, 11), 1.0, 1e-4);
    }
    omp_set_num_threads(saved);
  }
#endif

  expect(saw_dense && saw_hashed, "the cases exercise both dense and hashed cell storage");
  expect(most_levels >= 3, "the cases exercise three or more grid levels");

  invalid_input(b.grid, "CellGridSearch");
#ifdef BDEM_HAS_CGAL
  invalid_input(b.kd, "CgalKdTreeSearch");
#endif
  try {
    bdem::CellGridSearch<double> bad(1.0);
    std::printf("FAIL level_ratio 1 accepted\n");
    ++failures;
  } catch (const bdem::Error&) {
  }

  if (failures) {
    std::printf("%d failure(s)\n", failures);
    return 1;
  }
  std::printf("all neighbour-search comparisons equal brute force\n");
  return 0;
}
