#pragma once
// Neighbour search with CGAL's kd-tree (Spatial_searching: Kd_tree and
// Fuzzy_sphere range queries): a second exact backend, where CGAL is found
// (BDEM_HAS_CGAL). The library itself uses CellGridSearch for bonding and
// packing, which measured faster for both (docs/PERFORMANCE-search.md).
//
// The tree stores particle indices and reads the coordinates from the
// caller's positions through a small search-traits class (the role of
// Search_traits_adapter's property map, without making CGAL Point_3
// objects); CGAL's points cache keeps a contiguous copy in the leaves.
// Queries run in Morton order, in parallel under OpenMP.
//
// Each pair is looked for from its larger sphere only: a query around i of
// radius scale * 2 r_i + margin holds every j with r_j <= r_i in range of
// i, so small spheres never pay for the largest radius of the set. The
// radius is widened by a few ulps and every hit is filtered by
// within_range(), so the pair set equals BruteForceSearch's.
//
// The tree is rebuilt on every call (CGAL allocates its nodes), so it fits
// one-off searches such as bonding better than repeated Verlet rebuilds.
#include <bdem/core/error.hpp>
#include <bdem/search/concepts.hpp>

#if !__has_include(<CGAL/Kd_tree.h>)
#error "bdem/search/cgal_kd_tree.hpp needs CGAL (found by CMake: BDEM_HAS_CGAL); use CellGridSearch without it"
#endif
#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Splitters.h>
#include <CGAL/Dimension.h>
#include <boost/iterator/function_output_iterator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bdem {

namespace detail {
// SearchTraits model whose points are indices into a column of Vec3.
template <class S>
struct IndexSearchTraits {
  using Dimension = CGAL::Dimension_tag<3>;
  using FT = S;
  using Point_d = Index;
  using Cartesian_const_iterator_d = const S*;
  struct Construct_cartesian_const_iterator_d {
    using result_type = const S*;
    const Vec3<S>* x = nullptr;
    const S* operator()(Index k) const { return x[k].data(); }
    const S* operator()(Index k, int) const { return x[k].data() + 3; }
  };

  const Vec3<S>* x = nullptr;
  Construct_cartesian_const_iterator_d construct_cartesian_const_iterator_d_object() const {
    return {x};
  }
};
}  // namespace detail

template <class S = double>
class CgalKdTreeSearch {
public:
  using Scalar = S;

  void find_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                  PairList& out) {
    validate(x, r, scale, margin);
    const std::size_t n = x.size();
    out.offsets.assign(n + 1, Index(0));
    out.neighbours.clear();
    if (n < 2) return;

    ids_.resize(n);
    for (std::size_t i = 0; i < n; ++i) ids_[i] = Index(i);
    morton_order(x);
    const Traits traits{x.data()};
    Tree tree(ids_.begin(), ids_.end(), typename Tree::Splitter(), traits);
    tree.build();  // before concurrent queries (lazy build is not thread safe)

    int threads = 1;
#ifdef _OPENMP
    if (n >= 4096 && !omp_in_parallel()) threads = omp_get_max_threads();
#endif
    if (pairs_.size() < std::size_t(threads)) pairs_.resize(std::size_t(threads));
    for (auto& p : pairs_) p.clear();

    const S eps = std::numeric_limits<S>::epsilon();
    const S floor_reach = S(4) * std::sqrt(std::numeric_limits<S>::min());
    const S huge = std::numeric_limits<S>::max();
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
#endif
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
      const Index i = order_[std::size_t(k)].second;
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      auto& found = pairs_[std::size_t(t)];
      // Widened as in CellGridSearch: accepted distances may exceed the
      // computed reach by a few ulps, or any amount once the square over-
      // or underflows.
      S radius = std::max(scale * (r[i] + r[i]) + margin, floor_reach) * (S(1) + S(16) * eps);
      if (!(radius * radius < std::numeric_limits<S>::infinity())) radius = huge;
      const Sphere query(i, radius, S(0), traits);
      tree.search(boost::make_function_output_iterator(Keep{x, r, scale, margin, i, &found}), query);
    }

    // Compressed rows by counting sort on the lower index, then each row
    // sorted: the result is canonical, whatever the thread split.
    std::size_t total = 0;
    for (const auto& p : pairs_) total += p.size();
    require(total < std::size_t(std::numeric_limits<Index>::max()), "pair count", total,
            "does not fit bdem::Index");
    for (const auto& p : pairs_)
      for (const auto& [a, b] : p) ++out.offsets[a + 1];
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
    cursor_.assign(out.offsets.begin(), out.offsets.end() - 1);
    out.neighbours.resize(total);
    for (const auto& p : pairs_)
      for (const auto& [a, b] : p) out.neighbours[cursor_[a]++] = b;
    for (std::size_t i = 0; i < n; ++i)
      std::sort(out.neighbours.begin() + out.offsets[i], out.neighbours.begin() + out.offsets[i + 1]);
  }

private:
  using Traits = detail::IndexSearchTraits<S>;
  // Points cache on: leaves keep their coordinates contiguous, instead of
  // one random read of x per point visited.
  using Tree = CGAL::Kd_tree<Traits, CGAL::Sliding_midpoint<Traits>, CGAL::Tag_true, CGAL::Tag_true>;
  using Sphere = CGAL::Fuzzy_sphere<Traits>;

  // Receives the hits of the query around i (CGAL copy-assigns output
  // iterators, so a plain struct rather than a capturing lambda).
  struct Keep {
    std::span<const Vec3<S>> x;
    std::span<const S> r;
    S scale, margin;
    Index i;
    std::vector<std::pair<Index, Index>>* found;
    void operator()(Index j) const {
      if (r[j] > r[i] || (r[j] == r[i] && j <= i)) return;  // j's own query has it
      const Index a = std::min(i, j), b = std::max(i, j);
      if (within_range(x[a], x[b], r[a], r[b], scale, margin)) found->emplace_back(a, b);
    }
  };

  // Queries in Morton (Z-curve) order: consecutive queries walk the same
  // tree nodes while they are in cache.
  void morton_order(std::span<const Vec3<S>> x) {
    Vec3<S> lo = x[0], hi = x[0];
    for (const auto& p : x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const S extent = (hi - lo).maxCoeff();
    const S to_grid = extent > S(0) && std::isfinite(extent) ? S(2097151) / extent : S(0);
    auto spread = [](std::uint64_t v) {  // 21 bits to every third of 63
      v &= 0x1FFFFF;
      v = (v | v << 32) & 0x1F00000000FFFFull;
      v = (v | v << 16) & 0x1F0000FF0000FFull;
      v = (v | v << 8) & 0x100F00F00F00F00Full;
      v = (v | v << 4) & 0x10C30C30C30C30C3ull;
      v = (v | v << 2) & 0x1249249249249249ull;
      return v;
    };
    order_.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::uint64_t key = 0;
      for (int k = 0; k < 3; ++k) {
        const S q = std::min((x[i][k] - lo[k]) * to_grid, S(2097151));
        key |= spread(std::uint64_t(q >= S(0) ? q : S(0))) << k;
      }
      order_[i] = {key, Index(i)};
    }
    std::sort(order_.begin(), order_.end());
  }

  static void validate(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin) {
    require(x.size() == r.size(), "radius count", r.size(), "must equal the position count");
    require(x.size() < std::size_t(std::numeric_limits<Index>::max()), "particle count",
            x.size(), "does not fit bdem::Index");
    require_non_negative(scale, "search scale");
    require_non_negative(margin, "search margin");
    for (std::size_t i = 0; i < x.size(); ++i) {  // messages built only on failure
      if (!(std::isfinite(r[i]) && r[i] >= S(0)))
        require(false, detail::concat("particle ", i, " radius"), r[i], "must be finite and >= 0");
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(x[i][k]))
          require(false, detail::concat("particle ", i, " position[", k, "]"), x[i][k],
                  "must be finite");
    }
  }

  std::vector<Index> ids_;
  std::vector<std::pair<std::uint64_t, Index>> order_;
  std::vector<Index> cursor_;
  std::vector<std::vector<std::pair<Index, Index>>> pairs_;  // per thread
};

}  // namespace bdem
