#pragma once
// Multi-level cell grids for strongly polydisperse spheres (aggregates ~10x
// mortar), used by the packing generator (placement, relaxation, overlap
// checks) and usable as a NeighbourSearch policy (search/concepts.hpp).
//
// Particles are binned into levels by radius (level l holds radii in
// [r_min 2^l, r_min 2^(l+1))); each level has its own uniform grid, with
// cells as large as the reach of two of its largest particles. A pair is
// looked for from its smaller-level particle in the 27 cells around it on
// its own and every larger level, so a mortar particle never scans a grid
// of aggregate-sized cells full of mortar and an aggregate never scans
// thousands of mortar-sized cells: the work is O(N) for any size ratio
// (Ogarko & Luding 2012 use the same idea).
//
// Everything is deterministic: cell contents are in index order, rows come
// out sorted, and parallel loops work on fixed chunks merged in order, so
// the result does not depend on the thread count.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace bdem {

namespace detail {

// Radius levels adapted to the radii present: level l holds the radii in
// [low_l, 2 low_l], and the next level starts at the next radius present, so
// a gap between mortar and aggregate sizes costs no empty level.
template <class S>
struct RadiusLevels {
  static constexpr int max_levels = 32;
  std::vector<S> low;  // lower bound of each level, increasing
  int count = 0;

  // O(N) per level, no sort (this runs at every neighbour-list rebuild).
  void setup(std::span<const S> radii) {
    low.clear();
    if (radii.empty()) {
      count = 0;
      return;
    }
    S next = *std::min_element(radii.begin(), radii.end());
    for (;;) {
      low.push_back(next);
      if (int(low.size()) == max_levels) break;
      const S top = 2 * next;
      bool more = false;
      S smallest_above = S(0);
      for (S r : radii)
        if (r > top && (!more || r < smallest_above)) {
          smallest_above = r;
          more = true;
        }
      if (!more) break;
      next = smallest_above;
    }
    count = int(low.size());
  }
  int of(S r) const {
    int l = 0;
    while (l + 1 < count && r >= low[std::size_t(l) + 1]) ++l;
    return l;
  }
};

// One uniform grid over a box.
template <class S>
struct CellLayout {
  Vec3<S> origin = Vec3<S>::Zero();
  S cell = S(1);
  S inverse = S(1);
  std::array<std::int64_t, 3> dims{1, 1, 1};

  // A grid over [lo, hi] with cells >= min_cell and at most max_cells.
  void setup(const Vec3<S>& lo, const Vec3<S>& hi, S min_cell, std::size_t max_cells) {
    origin = lo;
    cell = min_cell > S(0) ? min_cell : S(1);
    for (int attempt = 0; attempt < 64; ++attempt) {
      double total = 1;
      for (int k = 0; k < 3; ++k) {
        const S extent = std::max(S(0), hi[k] - lo[k]);
        dims[k] = std::int64_t(std::floor(extent / cell)) + 1;
        total *= double(dims[k]);
      }
      if (total <= double(max_cells)) break;
      cell *= S(std::max(1.05, std::cbrt(total / double(max_cells))));
    }
    inverse = S(1) / cell;
  }
  std::int64_t coord(S x, int k) const {
    const auto c = std::int64_t(std::floor((x - origin[k]) * inverse));
    return std::clamp<std::int64_t>(c, 0, dims[k] - 1);
  }
  std::size_t size() const { return std::size_t(dims[0] * dims[1] * dims[2]); }
  std::size_t index(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    return std::size_t((cz * dims[1] + cy) * dims[0] + cx);
  }
  std::size_t index_of(const Vec3<S>& x) const {
    return index(coord(x[0], 0), coord(x[1], 1), coord(x[2], 2));
  }
};

}  // namespace detail

// Static multi-level grid: build once for a set of spheres and a range
// predicate, then list pairs. Also a NeighbourSearch policy.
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

  void build(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin) {
    require(x.size() == r.size(), "radius count", r.size(), "must equal the position count");
    require(x.size() < std::size_t(0xffffffffu), "particle count", x.size(), "must fit in Index");
    require(std::isfinite(scale) && scale > S(0), "search scale", scale, "must be finite and > 0");
    require(std::isfinite(margin) && margin >= S(0), "search margin", margin,
            "must be finite and >= 0");
    x_ = x;
    r_ = r;
    scale_ = scale;
    margin_ = margin;
    level_of_.assign(x.size(), 0);
    if (x.empty()) {
      levels_.clear();
      return;
    }
    Vec3<S> lo = x[0], hi = x[0];
    S rmin = r[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
      rmin = std::min(rmin, r[i]);
    }
    require(rmin > S(0), "smallest radius", rmin, "must be > 0");
    radius_levels_.setup(r);
    levels_.resize(std::size_t(radius_levels_.count));  // buffers kept between builds
    for (auto& L : levels_) {
      L.r_max = S(0);
      L.count = 0;
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int l = radius_levels_.of(r[i]);
      level_of_[i] = std::uint8_t(l);
      auto& L = levels_[std::size_t(l)];
      L.r_max = std::max(L.r_max, r[i]);
      ++L.count;
    }
    const std::size_t max_cells = std::max<std::size_t>(64, 2 * x.size());
    for (auto& L : levels_) {
      if (L.count == 0) continue;
      L.layout.setup(lo, hi, scale * 2 * L.r_max + margin, std::max<std::size_t>(64, std::min(max_cells, 8 * L.count + 64)));
      L.start.assign(L.layout.size() + 1, 0);
    }
    // Counting sort of each level's particles by cell, index order inside a cell.
    cell_of_.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      auto& L = levels_[level_of_[i]];
      cell_of_[i] = Index(L.layout.index_of(x[i]));
      ++L.start[cell_of_[i] + 1];
    }
    for (auto& L : levels_) {
      if (L.count == 0) continue;
      for (std::size_t c = 1; c < L.start.size(); ++c) L.start[c] += L.start[c - 1];
      L.entries.resize(L.count);
      L.fill = L.start;
    }
    // Copies of x and r in cell order: a scan reads contiguous memory.
    for (std::size_t i = 0; i < x.size(); ++i) {
      auto& L = levels_[level_of_[i]];
      L.entries[L.fill[cell_of_[i]]++] = Entry{x[i], r[i], Index(i)};
    }
    for (auto& L : levels_) std::vector<Index>().swap(L.fill);
  }

  // Calls f(j) for every j in range of particle i that i "owns": j on a
  // larger level, or on the same level in a later cell or later in the same
  // cell. Every pair is visited exactly once over all i.
  template <class F>
  void for_each_owned(Index i, F&& f) const {
    const Vec3<S>& xi = x_[i];
    const S ri = r_[i];
    for (std::size_t b = level_of_[i]; b < levels_.size(); ++b) {
      const auto& L = levels_[b];
      if (L.count == 0) continue;
      const bool same = b == level_of_[i];
      // Cells that hold the centres within reach (reach <= cell size),
      // widened a little so that round-off can never drop a pair that
      // within_range accepts (binning is monotone in the coordinate).
      const S reach = (scale_ * (ri + L.r_max) + margin_) * S(1.000001);
      std::int64_t a[3], e[3];
      for (int k = 0; k < 3; ++k) {
        a[k] = L.layout.coord(xi[k] - reach, k);
        e[k] = L.layout.coord(xi[k] + reach, k);
      }
      // On its own level a particle scans only the cells after its own (in
      // storage order) and, in its own cell, the particles after it: every
      // pair of the level is met once, from its first cell (the box around
      // either particle holds the other).
      const std::int64_t own[3] = {L.layout.coord(xi[0], 0), L.layout.coord(xi[1], 1),
                                   L.layout.coord(xi[2], 2)};
      const std::int64_t z0 = same ? own[2] : a[2];
      for (std::int64_t z = z0; z <= e[2]; ++z) {
        const std::int64_t y0 = same && z == own[2] ? own[1] : a[1];
        for (std::int64_t y = y0; y <= e[1]; ++y) {
          const bool own_row = same && z == own[2] && y == own[1];
          const std::int64_t x0 = own_row ? own[0] : a[0];
          const std::size_t row = L.layout.index(0, y, z);
          const Entry* first = L.entries.data() + L.start[row + std::size_t(x0)];
          const Entry* last = L.entries.data() + L.start[row + std::size_t(e[0]) + 1];
          if (own_row) {  // own cell: only the particles after i (index order in a cell)
            const Entry* own_end = L.entries.data() + L.start[row + std::size_t(x0) + 1];
            while (first != own_end && first->id <= i) ++first;
          }
          for (const Entry* q = first; q != last; ++q)
            if (within_range(xi, q->x, ri, q->r, scale_, margin_)) f(q->id);
        }
      }
    }
  }

  // Every pair as compressed rows: row i lists j > i, ascending.
  void half_pairs(PairList& out) {
    collect();
    out.clear();
    const std::size_t n = x_.size();
    out.offsets.assign(n + 1, 0);
    std::size_t total = 0;
    for (const auto& part : parts_) {
      total += part.size();
      for (const auto& [a, b] : part) ++out.offsets[std::min(a, b) + 1];
    }
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
    out.neighbours.resize(total);
    fill_.assign(out.offsets.begin(), out.offsets.end() - 1);
    for (const auto& part : parts_)
      for (const auto& [a, b] : part) out.neighbours[fill_[std::min(a, b)]++] = std::max(a, b);
    sort_rows(out.offsets, out.neighbours);
  }

  // Every pair in both rows (i lists all its neighbours, ascending).
  void full_lists(std::vector<Index>& offsets, std::vector<Index>& neighbours) {
    collect();
    const std::size_t n = x_.size();
    offsets.assign(n + 1, 0);
    std::size_t total = 0;
    for (const auto& part : parts_) {
      total += part.size();
      for (const auto& [a, b] : part) {
        ++offsets[a + 1];
        ++offsets[b + 1];
      }
    }
    for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    neighbours.resize(2 * total);
    fill_.assign(offsets.begin(), offsets.end() - 1);
    for (const auto& part : parts_)
      for (const auto& [a, b] : part) {
        neighbours[fill_[a]++] = b;
        neighbours[fill_[b]++] = a;
      }
    sort_rows(offsets, neighbours);
  }

  std::size_t level_count() const { return levels_.size(); }

private:
  struct Entry {
    Vec3<S> x;
    S r;
    Index id;
  };
  struct Level {
    S r_max = S(0);
    std::size_t count = 0;
    detail::CellLayout<S> layout;
    std::vector<Index> start, fill;
    std::vector<Entry> entries;
  };

  // Found pairs (owner, other), in owner order, chunk by chunk (buffers
  // kept between calls: a rebuild allocates nothing in steady state).
  void collect() {
    const std::size_t n = x_.size();
    constexpr std::size_t chunk = 2048;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    parts_.resize(chunks);
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic, 1) if (chunks >= 8)
#endif
    for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(chunks); ++c) {
      auto& part = parts_[std::size_t(c)];
      part.clear();
      const std::size_t end = std::min(n, std::size_t(c + 1) * chunk);
      for (std::size_t i = std::size_t(c) * chunk; i < end; ++i)
        for_each_owned(Index(i), [&](Index j) { part.emplace_back(Index(i), j); });
    }
  }

  static void sort_rows(const std::vector<Index>& offsets, std::vector<Index>& neighbours) {
    const std::ptrdiff_t n = std::ptrdiff_t(offsets.size()) - 1;
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (n >= 20000)
#endif
    for (std::ptrdiff_t i = 0; i < n; ++i)
      std::sort(neighbours.begin() + offsets[std::size_t(i)],
                neighbours.begin() + offsets[std::size_t(i) + 1]);
  }

  std::span<const Vec3<S>> x_;
  std::span<const S> r_;
  S scale_ = S(1), margin_ = S(0);
  detail::RadiusLevels<S> radius_levels_;
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<Index> cell_of_, fill_;
  std::vector<std::vector<std::pair<Index, Index>>> parts_;
};

// Dynamic multi-level grid for sequential placement: the radii of all
// particles are known in advance, particles are inserted one by one, and a
// candidate sphere is tested against those inserted so far.
template <class S = double>
class InsertionGrid {
public:
  InsertionGrid(const Vec3<S>& lo, const Vec3<S>& hi, std::span<const S> radii) {
    require(!radii.empty(), "insertion grid particle count", radii.size(), "must be > 0");
    radius_levels_.setup(radii);
    levels_.resize(std::size_t(radius_levels_.count));
    level_of_.resize(radii.size());
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const int l = radius_levels_.of(radii[i]);
      level_of_[i] = std::uint8_t(l);
      levels_[std::size_t(l)].r_max = std::max(levels_[std::size_t(l)].r_max, radii[i]);
      ++levels_[std::size_t(l)].capacity;
    }
    for (auto& L : levels_) {
      if (L.capacity == 0) continue;
      L.layout.setup(lo, hi, 2 * L.r_max, std::max<std::size_t>(64, 8 * L.capacity + 64));
      L.head.assign(L.layout.size(), none);
    }
    radius_.assign(radii.begin(), radii.end());
    position_.resize(radii.size());
    next_.assign(radii.size(), none);
  }

  // True if a sphere (x, r) overlaps an inserted particle.
  bool overlaps(const Vec3<S>& x, S r) const {
    for (const auto& L : levels_) {
      if (L.inserted == 0) continue;
      const S reach = (r + L.r_max) * S(1.000001);
      std::array<std::int64_t, 3> a, b;
      for (int k = 0; k < 3; ++k) {
        a[k] = L.layout.coord(x[k] - reach, k);
        b[k] = L.layout.coord(x[k] + reach, k);
      }
      for (std::int64_t z = a[2]; z <= b[2]; ++z)
        for (std::int64_t y = a[1]; y <= b[1]; ++y)
          for (std::int64_t c = a[0]; c <= b[0]; ++c)
            for (Index j = L.head[L.layout.index(c, y, z)]; j != none; j = next_[j]) {
              const S s = r + radius_[j];
              if ((position_[j] - x).squaredNorm() < s * s) return true;
            }
    }
    return false;
  }

  void insert(Index i, const Vec3<S>& x) {
    auto& L = levels_[level_of_[i]];
    position_[i] = x;
    const std::size_t c = L.layout.index_of(x);
    next_[i] = L.head[c];
    L.head[c] = i;
    ++L.inserted;
  }

private:
  static constexpr Index none = Index(0xffffffffu);
  struct Level {
    S r_max = S(0);
    std::size_t capacity = 0, inserted = 0;
    detail::CellLayout<S> layout;
    std::vector<Index> head;
  };
  detail::RadiusLevels<S> radius_levels_;
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<S> radius_;
  Vec3Column<S> position_;
  std::vector<Index> next_;
};

}  // namespace bdem
