#pragma once
// The packing's two uses of the library's one multilevel grid
// (search/cell_grid.hpp: radius levels, each with its own cells, so that
// aggregates ~10x mortar cost O(N) for any size ratio):
//
//  * SphereGrid: every pair of a static set of spheres, as half rows (a
//    NeighbourSearch policy) or as both rows. It is CellGridSearch behind
//    the packing's build-then-list interface.
//  * InsertionGrid: random sequential placement. The radii of all spheres
//    are known in advance and the spheres are inserted one by one; a
//    candidate sphere is tested against those inserted so far. The same
//    radius levels and cells (detail::radius_levels, detail::GridCells)
//    over the domain's box, filled as linked lists.
//
// Both are deterministic: rows come out sorted and overlaps() is a yes or
// no, so nothing depends on the order of a scan or on the thread count.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/search/cell_grid.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace bdem {

// Static set of spheres: build once for a range predicate, then list the
// pairs. Also a NeighbourSearch policy.
template <class S = double>
class SphereGrid {
public:
  using Scalar = S;

  // NeighbourSearch: every pair within scale (r_i + r_j) + margin.
  void find_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                  PairList& out) {
    build(x, r, scale, margin);
    half_pairs(out);
  }

  // Remembers the spheres (the spans must outlive the listing calls) and
  // the predicate; the pairs are found by the listing calls.
  void build(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin) {
    require(x.size() == r.size(), "radius count", r.size(), "must equal the position count");
    require(std::isfinite(scale) && scale > S(0), "search scale", scale, "must be finite and > 0");
    require(std::isfinite(margin) && margin >= S(0), "search margin", margin,
            "must be finite and >= 0");
    if (!r.empty()) {
      const S rmin = *std::min_element(r.begin(), r.end());
      require(rmin > S(0), "smallest radius", rmin, "must be > 0");
    }
    x_ = x;
    r_ = r;
    scale_ = scale;
    margin_ = margin;
  }

  // Every pair as compressed rows: row i lists j > i, ascending.
  void half_pairs(PairList& out) { grid_.find_pairs(x_, r_, scale_, margin_, out); }

  // Every pair in both rows (i lists all its neighbours, ascending).
  void full_lists(std::vector<Index>& offsets, std::vector<Index>& neighbours) {
    grid_.find_all_pairs(x_, r_, scale_, margin_, offsets, neighbours);
  }

  std::size_t level_count() const { return grid_.level_count(); }

private:
  CellGridSearch<S> grid_;
  std::span<const Vec3<S>> x_;
  std::span<const S> r_;
  S scale_ = S(1), margin_ = S(0);
};

// Dynamic multi-level grid for sequential placement: the radii of all
// particles are known in advance, particles are inserted one by one, and a
// candidate sphere is tested against those inserted so far.
template <class S = double>
class InsertionGrid {
public:
  // Cells over [lo, hi]; a position outside the box goes to its nearest
  // border cell (still found: the cell ranges are clamped the same way).
  InsertionGrid(const Vec3<S>& lo, const Vec3<S>& hi, std::span<const S> radii) {
    require(!radii.empty(), "insertion grid particle count", radii.size(), "must be > 0");
    require(radii.size() < std::size_t(std::numeric_limits<Index>::max()),
            "insertion grid particle count", radii.size(), "does not fit bdem::Index");
    for (std::size_t i = 0; i < radii.size(); ++i)
      if (!(std::isfinite(radii[i]) && radii[i] >= S(0)))
        require(false, detail::concat("insertion grid radius ", i), radii[i],
                "must be finite and >= 0");
    std::vector<std::size_t> counts;
    levels_.resize(detail::radius_levels(radii, S(2), level_of_, counts));
    for (std::size_t i = 0; i < radii.size(); ++i) {
      Level& L = levels_[level_of_[i]];
      L.r_max = std::max(L.r_max, radii[i]);
    }
    for (std::size_t l = 0; l < levels_.size(); ++l) {
      Level& L = levels_[l];
      L.cells.setup(lo, hi, 2 * L.r_max, counts[l]);
      L.head.assign(L.cells.buckets, none);
    }
    radius_.assign(radii.begin(), radii.end());
    position_.resize(radii.size());
    next_.assign(radii.size(), none);
  }

  // True if a sphere (x, r) overlaps an inserted particle (centres closer
  // than the sum of the radii).
  bool overlaps(const Vec3<S>& x, S r) const {
    const S eps = std::numeric_limits<S>::epsilon();
    for (const auto& L : levels_) {
      if (L.inserted == 0) continue;
      const detail::GridCells<S>& g = L.cells;
      const S s = g.half_width(r + L.r_max);
      std::array<std::int64_t, 3> a, b;
      for (int k = 0; k < 3; ++k) {
        const S c = g.coordinate(x, k);
        const S w = s + S(16) * eps * std::abs(c);  // a point far outside the box
        a[k] = g.cell(c - w, k);
        b[k] = g.cell(c + w, k);
      }
      for (std::int64_t z = a[2]; z <= b[2]; ++z)
        for (std::int64_t y = a[1]; y <= b[1]; ++y) {
          const std::uint64_t row = g.row(y, z);
          // A hashed bucket may also hold other cells: they are tested too,
          // which costs time, never a wrong answer.
          for (std::int64_t c = a[0]; c <= b[0]; ++c)
            for (Index j = L.head[g.bucket_of(c, row)]; j != none; j = next_[j]) {
              const S d = r + radius_[j];
              if ((position_[j] - x).squaredNorm() < d * d) return true;
            }
        }
    }
    return false;
  }

  void insert(Index i, const Vec3<S>& x) {
    require(i < radius_.size(), "insertion grid particle", i, "out of range");
    Level& L = levels_[level_of_[i]];
    const detail::GridCells<S>& g = L.cells;
    position_[i] = x;
    const std::uint64_t b = g.bucket_of(g.cell(g.coordinate(x, 0), 0),
                                        g.row(g.cell(g.coordinate(x, 1), 1), g.cell(g.coordinate(x, 2), 2)));
    next_[i] = L.head[b];
    L.head[b] = i;
    ++L.inserted;
  }

private:
  static constexpr Index none = std::numeric_limits<Index>::max();
  struct Level {
    S r_max = S(0);
    std::size_t inserted = 0;
    detail::GridCells<S> cells;
    std::vector<Index> head;  // first particle of each bucket, then next_
  };
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<S> radius_;
  Vec3Column<S> position_;
  std::vector<Index> next_;
};

}  // namespace bdem
