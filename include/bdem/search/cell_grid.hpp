#pragma once
// Hierarchical cell grid for strongly polydisperse spheres (Ogarko & Luding,
// "A fast multilevel algorithm for contact detection of arbitrarily
// polydisperse objects", Comput. Phys. Commun. 183 (2012) 931-936).
//
// A single grid sized for the largest sphere puts hundreds of mortar
// particles in every cell when aggregates are ~10x larger; one sized for the
// smallest makes each aggregate scan thousands of cells. So particles are
// binned into levels by radius (ranges of a factor 2 that start at the
// radii present), each level gets its own grid with cells as large as its
// own largest reach, and a particle of level a looks into the grid of
// level b only over the box of half-width R_ab = scale (rmax_a + rmax_b) +
// margin around itself. Work is linear in N for a fixed size distribution.
//
// Exactness: the pair test is within_range() itself, on bit-identical
// copies of the inputs, so the pair set equals BruteForceSearch's. The cell
// range scanned is widened by a few ulps of the cell coordinate so that
// round-off in binning can never lose a pair that within_range accepts
// (particles on cell borders, pairs at exactly the threshold distance).
//
// Cells of a level are stored densely when its bounding box holds few
// enough cells, else hashed into ~2 buckets per particle (sparse sets,
// outliers); a hashed bucket keeps x-neighbouring cells adjacent and every
// entry carries its cell id, so collisions cost time, never correctness.
//
// Queries run in cell order (cache reuse) and their rows are then moved to
// their place by index; with OpenMP, blocks of queries run in parallel and
// the result equals the serial one. Buffers are kept between calls (Verlet
// rebuilds): steady state allocates nothing unless the input grows.
//
// This is the library's one multilevel grid: the neighbour search of the
// simulations and of bonding (find_pairs, half rows), the packing
// generator's relaxation lists (find_all_pairs, both rows) and, through
// detail::radius_levels and detail::GridCells, the packing's insertion
// grid (packing/sphere_grid.hpp), which stores the same levels and cells
// as linked lists filled one sphere at a time.
#include <bdem/core/error.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bdem {

namespace detail {

// Radius levels: level l holds the radii in [low_l, level_ratio low_l],
// and the next level starts at the smallest radius present above that, so
// a gap between mortar and aggregate sizes costs no empty level and a
// size range of one ratio is one level, wherever it starts. Writes each
// particle's level to level_of and each level's particle count to counts;
// returns the number of levels (at most 64: the last takes the rest).
// O(N) per level, no sort: this runs at every neighbour-list rebuild.
template <class S>
std::size_t radius_levels(std::span<const S> r, S level_ratio, std::vector<std::uint8_t>& level_of,
                          std::vector<std::size_t>& counts) {
  constexpr std::size_t max_levels = 64;
  const std::size_t n = r.size();
  std::array<S, max_levels> low;
  std::size_t levels = 0;
  level_of.resize(n);
  counts.clear();
  if (n == 0) return 0;
  S next = *std::min_element(r.begin(), r.end());
  for (;;) {
    low[levels++] = next;
    if (levels == max_levels) break;
    const S top = level_ratio * next;
    bool more = false;
    S smallest_above = S(0);
    for (S v : r)
      if (v > top && (!more || v < smallest_above)) {
        smallest_above = v;
        more = true;
      }
    if (!more) break;
    next = smallest_above;
  }
  counts.assign(levels, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t l = 0;
    while (l + 1 < levels && r[i] >= low[l + 1]) ++l;
    level_of[i] = std::uint8_t(l);
    ++counts[l];
  }
  return levels;
}

// The cells of one level: a uniform grid over a box, stored densely when
// the box holds few enough cells for the level's particles, else hashed
// into ~2 buckets per particle. A hashed bucket keeps x-neighbouring cells
// adjacent: a run of cells along x is a run of adjacent buckets (modulo
// the bucket count).
template <class S>
struct GridCells {
  // Per-axis cell count cap: keeps cell ids in 64 bits and the round-off
  // of a cell coordinate (~eps * cells) far below one cell.
  static constexpr std::int64_t max_cells_per_axis =
      std::min<std::int64_t>(std::int64_t(1) << 20,
                             std::int64_t(S(1) / (S(1024) * std::numeric_limits<S>::epsilon())));

  Vec3<S> origin = Vec3<S>::Zero();
  S cell_size = S(1), inv_cell = S(1);
  std::array<std::int64_t, 3> dims{1, 1, 1};
  S cells_max = S(1);  // largest of dims, for the round-off widening
  bool hashed = false;
  std::uint64_t buckets = 1;

  // Cells of at least `cell` (coarser when the per-axis cap asks) over
  // [lo, hi], for `particles` particles.
  void setup(const Vec3<S>& lo, const Vec3<S>& hi, S cell, std::size_t particles) {
    origin = lo;
    const S extent = (hi - lo).maxCoeff();
    S h = std::max(cell, extent / S(max_cells_per_axis - 2));
    if (!std::isfinite(h)) h = extent > S(0) ? extent : S(1);
    h = std::max(h, S(4) * std::numeric_limits<S>::min());  // 1/h stays finite
    cell_size = h;
    inv_cell = S(1) / h;
    std::uint64_t cells = 1;
    cells_max = S(1);
    for (int k = 0; k < 3; ++k) {
      dims[k] = std::int64_t(std::floor(coordinate(hi, k))) + 1;
      cells *= std::uint64_t(dims[k]);
      cells_max = std::max(cells_max, S(dims[k]));
    }
    hashed = cells > 4 * std::uint64_t(particles) + 64;
    buckets = hashed ? std::bit_ceil(2 * std::uint64_t(particles)) : cells;
  }

  // Cell coordinate of x along axis k: the same expression for binning and
  // for queries, so its round-off is bounded in one place (half_width).
  S coordinate(const Vec3<S>& x, int k) const { return (x[k] - origin[k]) * inv_cell; }
  // The cell of a coordinate, clamped to the grid (monotone in c).
  std::int64_t cell(S c, int k) const {
    if (c >= S(dims[k] - 1)) return dims[k] - 1;
    return c > S(0) ? std::int64_t(std::floor(c)) : 0;
  }
  std::uint64_t row(std::int64_t c1, std::int64_t c2) const {
    return std::uint64_t(c1) + std::uint64_t(dims[1]) * std::uint64_t(c2);
  }
  std::uint64_t bucket_of(std::int64_t c0, std::uint64_t row_id) const {
    if (!hashed) return std::uint64_t(c0) + std::uint64_t(dims[0]) * row_id;
    return (std::uint64_t(c0) + mix(row_id)) & (buckets - 1);
  }

  // Half-width, in cells, of the box that holds every centre within R of
  // a point. Widened for round-off: within_range may accept a distance a
  // few ulps above the computed reach, a squared reach that underflows
  // accepts any distance below ~sqrt(min), and each cell coordinate
  // carries a relative error of a few eps times the number of cells. 16
  // eps covers all three. A squared reach that overflows accepts any
  // distance: infinite, scan everything.
  S half_width(S R) const {
    const S eps = std::numeric_limits<S>::epsilon();
    R = std::max(R, S(4) * std::sqrt(std::numeric_limits<S>::min()));
    if (!(R * R < std::numeric_limits<S>::infinity())) R = std::numeric_limits<S>::infinity();
    return R * inv_cell * (S(1) + S(16) * eps) + S(16) * eps * (cells_max + S(2));
  }

  static std::uint64_t mix(std::uint64_t v) {  // splitmix64 finaliser
    v += 0x9E3779B97F4A7C15ull;
    v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
    v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
    return v ^ (v >> 31);
  }
};

}  // namespace detail

template <class S = double>
class CellGridSearch {
public:
  using Scalar = S;

  // What one level looks like after the last search (diagnostics).
  struct LevelInfo {
    S max_radius;
    S cell_size;
    std::size_t particles;
    std::size_t buckets;
    bool hashed;
  };

  CellGridSearch() = default;

  // The radii of a level span a factor `level_ratio` (> 1).
  explicit CellGridSearch(S level_ratio) : level_ratio_(level_ratio) {
    require(std::isfinite(level_ratio) && level_ratio > S(1), "CellGridSearch level_ratio",
            level_ratio, "must be finite and > 1");
  }

  // NeighbourSearch: every pair within scale (r_i + r_j) + margin, as rows
  // of the j > i, ascending.
  void find_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                  PairList& out) {
    search<false>(x, r, scale, margin, out.offsets, out.neighbours);
  }

  // The same pairs in both rows: row i lists every j in range of i (j != i),
  // ascending (the packing's relaxation reads a particle's whole
  // neighbourhood). offsets has n + 1 entries.
  void find_all_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                      std::vector<Index>& offsets, std::vector<Index>& neighbours) {
    search<true>(x, r, scale, margin, offsets, neighbours);
  }

  std::size_t level_count() const { return level_count_; }
  LevelInfo level(std::size_t l) const {
    require(l < level_count_, "CellGridSearch level", l, "out of range");
    const Level& v = levels_[l];
    return {v.r_max, v.cells.cell_size, v.entries.size(), v.cells.buckets, v.cells.hashed};
  }

private:
  static constexpr std::size_t parallel_min_particles = 4096;

  struct Entry {  // what a distance test reads, contiguous per cell
    Vec3<S> x;
    S r;
    Index id;
  };

  struct Level {
    S r_max = S(0);
    detail::GridCells<S> cells;
    std::vector<Index> members;             // particle ids, ascending
    std::vector<std::uint64_t> member_cell;  // scratch: cell id of members[k]
    std::vector<Index> start;               // bucket b holds entries[start[b] .. start[b+1])
    std::vector<Entry> entries;             // copies of x, r, bucket order
    std::vector<std::uint64_t> entry_cell;  // hashed only: cell id, tells collisions apart
  };

  static void validate(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin) {
    require(x.size() == r.size(), "radius count", r.size(), "must equal the position count");
    require(x.size() < std::size_t(std::numeric_limits<Index>::max()), "particle count",
            x.size(), "does not fit bdem::Index");
    require_non_negative(scale, "search scale");
    require_non_negative(margin, "search margin");
    Vec3<S> lo = Vec3<S>::Constant(std::numeric_limits<S>::max());
    Vec3<S> hi = -lo;
    // The messages are built only on failure (this runs every rebuild).
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(std::isfinite(r[i]) && r[i] >= S(0)))
        require(false, detail::concat("particle ", i, " radius"), r[i], "must be finite and >= 0");
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(x[i][k]))
          require(false, detail::concat("particle ", i, " position[", k, "]"), x[i][k],
                  "must be finite");
        lo[k] = std::min(lo[k], x[i][k]);
        hi[k] = std::max(hi[k], x[i][k]);
      }
    }
    for (int k = 0; k < 3 && !x.empty(); ++k)
      require(std::isfinite(hi[k] - lo[k]), detail::concat("position extent[", k, "]"),
              hi[k] - lo[k], "must be finite (coordinates too far apart)");
  }

  static S reach(S ra, S rb, S scale, S margin) { return scale * (ra + rb) + margin; }

  // Rows of the j > i (both_rows: of every j != i) within range.
  template <bool both_rows>
  void search(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
              std::vector<Index>& offsets, std::vector<Index>& neighbours) {
    validate(x, r, scale, margin);
    const std::size_t n = x.size();
    offsets.assign(n + 1, Index(0));
    neighbours.clear();
    level_count_ = 0;
    if (n < 2) return;
    bin(x, r);
    for (std::size_t l = 0; l < level_count_; ++l) build_level(levels_[l], x, r, scale, margin);
    set_reach(scale, margin);
    query<both_rows>(n, scale, margin, offsets, neighbours);
  }

  void bin(std::span<const Vec3<S>> x, std::span<const S> r) {
    const std::size_t n = x.size();
    level_count_ = detail::radius_levels(r, level_ratio_, level_of_, level_counts_);
    if (levels_.size() < level_count_) levels_.resize(level_count_);
    for (std::size_t l = 0; l < level_count_; ++l) {
      levels_[l].members.clear();
      levels_[l].members.reserve(level_counts_[l]);
    }
    for (std::size_t i = 0; i < n; ++i) levels_[level_of_[i]].members.push_back(Index(i));
  }

  void build_level(Level& v, std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin) {
    const std::size_t m = v.members.size();
    v.r_max = S(0);
    Vec3<S> lo = Vec3<S>::Constant(std::numeric_limits<S>::max()), hi = -lo;
    for (Index i : v.members) {
      v.r_max = std::max(v.r_max, r[i]);
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    // Cells as large as the level's own largest reach (27-cell stencil
    // within the level), over the box of its own members.
    detail::GridCells<S>& g = v.cells;
    g.setup(lo, hi, reach(v.r_max, v.r_max, scale, margin), m);

    v.member_cell.resize(m);
    v.start.assign(g.buckets + 1, Index(0));
    for (std::size_t k = 0; k < m; ++k) {
      std::array<std::int64_t, 3> c;
      for (int a = 0; a < 3; ++a) c[a] = g.cell(g.coordinate(x[v.members[k]], a), a);
      const std::uint64_t row = g.row(c[1], c[2]);
      v.member_cell[k] = std::uint64_t(c[0]) + std::uint64_t(g.dims[0]) * row;
      ++v.start[g.bucket_of(c[0], row) + 1];
    }
    for (std::uint64_t b = 0; b < g.buckets; ++b) v.start[b + 1] += v.start[b];
    // Counting sort into buckets; start[b] is used as the cursor, then
    // shifted back. Members are ascending, so each bucket is too.
    v.entries.resize(m);
    v.entry_cell.resize(g.hashed ? m : 0);
    const auto d0 = std::uint64_t(g.dims[0]);
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint64_t cell = v.member_cell[k];
      const std::uint64_t b = g.bucket_of(std::int64_t(cell % d0), cell / d0);
      const Index i = v.members[k];
      if (g.hashed) v.entry_cell[v.start[b]] = cell;
      v.entries[v.start[b]++] = Entry{x[i], r[i], i};
    }
    for (std::uint64_t b = g.buckets; b > 0; --b) v.start[b] = v.start[b - 1];
    v.start[0] = 0;
  }

  // Half-width, in cells of level b, of the box a particle of level a scans.
  void set_reach(S scale, S margin) {
    half_width_.resize(level_count_ * level_count_);
    for (std::size_t a = 0; a < level_count_; ++a)
      for (std::size_t b = 0; b < level_count_; ++b)
        half_width_[a * level_count_ + b] =
            levels_[b].cells.half_width(reach(levels_[a].r_max, levels_[b].r_max, scale, margin));
  }

  // Appends to `row` candidates of particle q.id, which is entry e_q of
  // level a (q is that entry: no random read of x and r), unsorted:
  //  * half rows (owned = false): every j > i within range, on every level;
  //  * owned pairs (owned = true): every j within range that this query
  //    owns: on a larger level, or on its own level at a later entry. Each
  //    pair is then met once, so only the half of its own level's box
  //    after its own cell is scanned.
  template <bool owned, class Row>
  void row_candidates(const Entry& q, std::size_t a, std::size_t e_q, S scale, S margin,
                      Row& row) const {
    const Vec3<S>& xi = q.x;
    const S ri = q.r;
    const Index i = q.id;
    for (std::size_t b = owned ? a : 0; b < level_count_; ++b) {
      const Level& v = levels_[b];
      const detail::GridCells<S>& g = v.cells;
      const S s = half_width_[a * level_count_ + b];
      std::array<std::int64_t, 3> lo, hi;
      bool empty = false;
      for (int k = 0; k < 3; ++k) {
        const S top = S(g.dims[k] - 1);
        if (!(s < std::numeric_limits<S>::infinity())) {
          lo[k] = 0;
          hi[k] = g.dims[k] - 1;
          continue;
        }
        const S c = g.coordinate(xi, k);
        const S q_lo = c - s, q_hi = c + s;
        if (!(q_lo < top + S(1)) || !(q_hi >= S(0))) {  // box misses the level's cells
          empty = true;
          break;
        }
        lo[k] = q_lo > S(0) ? std::int64_t(std::floor(q_lo)) : 0;
        hi[k] = q_hi < top ? std::int64_t(std::floor(q_hi)) : g.dims[k] - 1;
      }
      if (empty) continue;
      const auto run = std::uint64_t(hi[0] - lo[0]);  // cells in a run, minus one
      // Entries at or before `first_entry` are not this query's.
      const bool own_level = owned && b == a;
      const std::size_t first_entry = own_level ? e_q + 1 : 0;

      // Appends the hits among entries [e0, e1), optionally only those whose
      // cell lies in [first_cell, first_cell + run]. Branch-free: with ids
      // in no spatial order, "j > i" is a coin toss that a branch would
      // mispredict half the time.
      auto scan = [&](std::size_t e0, std::size_t e1, bool check_cell, std::uint64_t first_cell) {
        e0 = std::max(e0, first_entry);
        if (e0 >= e1) return;
        const std::size_t base = row.size();
        row.resize(base + (e1 - e0));
        Index* w = row.data() + base;
        for (std::size_t e = e0; e < e1; ++e) {
          const Entry& p = v.entries[e];
          bool keep = within_range(xi, p.x, ri, p.r, scale, margin);
          if (!owned) keep &= p.id > i;
          if (check_cell) keep &= v.entry_cell[e] - first_cell <= run;
          *w = p.id;
          w += keep;
        }
        row.resize(std::size_t(w - row.data()));
      };

      // A box of more cells than the level has particles (a sparse level,
      // or one of far smaller spheres): testing them all is cheaper, and
      // keeps the cost of a query bounded by the level's size.
      const std::uint64_t box =
          (run + 1) * std::uint64_t(hi[1] - lo[1] + 1) * std::uint64_t(hi[2] - lo[2] + 1);
      if (box >= v.entries.size()) {
        scan(0, v.entries.size(), false, 0);
        continue;
      }
      // On its own level, dense cells in storage order hold the entries in
      // order: the rows of cells before its own hold no later entry.
      std::int64_t z0 = lo[2], y0 = lo[1];
      if (own_level && !g.hashed) {
        z0 = std::max(z0, g.cell(g.coordinate(xi, 2), 2));
        y0 = std::max(y0, g.cell(g.coordinate(xi, 1), 1));
      }
      for (std::int64_t c2 = z0; c2 <= hi[2]; ++c2)
        for (std::int64_t c1 = c2 == z0 ? y0 : lo[1]; c1 <= hi[1]; ++c1) {
          const std::uint64_t rowid = g.row(c1, c2);
          const std::uint64_t first = std::uint64_t(lo[0]) + std::uint64_t(g.dims[0]) * rowid;
          // A run of x-neighbouring cells is a run of adjacent buckets; dense
          // runs hold only the wanted cells, hashed ones may hold others.
          const std::uint64_t b0 = g.bucket_of(lo[0], rowid);
          if (b0 + run < g.buckets) {
            scan(v.start[b0], v.start[b0 + run + 1], g.hashed, first);
          } else {  // hashed run wraps around; run + 1 <= box < entries <= buckets / 2
            scan(v.start[b0], v.start[g.buckets], true, first);
            scan(0, v.start[b0 + run + 1 - g.buckets], true, first);
          }
        }
    }
  }

  // Rows are computed in cell order, level by level, so that consecutive
  // queries scan the same cells while they are in cache, into per-block
  // scratch; then each row is moved to its place by index. Blocks are
  // contiguous in that order and every row is sorted, so the result does
  // not depend on the number of threads.
  template <class F>
  void for_queries(std::size_t k0, std::size_t k1, F&& f) const {
    std::size_t l = 0;
    while (level_first_[l + 1] <= k0) ++l;
    std::size_t e = k0 - level_first_[l];
    for (std::size_t k = k0; k < k1; ++k, ++e) {
      while (e == levels_[l].entries.size()) ++l, e = 0;
      f(levels_[l].entries[e], l, e);
    }
  }

  // Half rows: each query's row is its own j > i, sorted in place, then
  // copied to its place. Both rows: each query's owned pairs, then every
  // pair written into both its rows, which are then sorted.
  template <bool both_rows>
  void query(std::size_t n, S scale, S margin, std::vector<Index>& offsets,
             std::vector<Index>& neighbours) {
    level_first_.assign(level_count_ + 1, 0);
    for (std::size_t l = 0; l < level_count_; ++l)
      level_first_[l + 1] = level_first_[l] + levels_[l].entries.size();
    int threads = 1;
#ifdef _OPENMP
    if (n >= parallel_min_particles && !omp_in_parallel()) threads = omp_get_max_threads();
#endif
    const std::size_t blocks = threads > 1 ? std::min(n, std::size_t(threads) * 16) : 1;
    if (block_rows_.size() < blocks) block_rows_.resize(blocks);
    auto block_begin = [&](std::size_t bk) { return n * bk / blocks; };
    if (both_rows) owned_count_.resize(n);

#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
#endif
    for (std::ptrdiff_t bk = 0; bk < std::ptrdiff_t(blocks); ++bk) {
      auto& rows = block_rows_[std::size_t(bk)];
      rows.clear();
      for_queries(block_begin(std::size_t(bk)), block_begin(std::size_t(bk) + 1),
                  [&](const Entry& q, std::size_t a, std::size_t e) {
                    const auto begin = rows.size();
                    row_candidates<both_rows>(q, a, e, scale, margin, rows);
                    if (both_rows) {
                      owned_count_[q.id] = Index(rows.size() - begin);
                    } else {
                      std::sort(rows.begin() + std::ptrdiff_t(begin), rows.end());
                      offsets[q.id + 1] = Index(rows.size() - begin);  // row length for now
                    }
                  });
    }
    std::size_t total = 0;
    for (std::size_t bk = 0; bk < blocks; ++bk) total += block_rows_[bk].size();
    if (both_rows) total *= 2;
    require(total < std::size_t(std::numeric_limits<Index>::max()), "pair count", total,
            "does not fit bdem::Index");
    if constexpr (both_rows) {
      for (std::size_t bk = 0; bk < blocks; ++bk) {
        const Index* j = block_rows_[bk].data();
        for_queries(block_begin(bk), block_begin(bk + 1), [&](const Entry& q, std::size_t, std::size_t) {
          offsets[q.id + 1] += owned_count_[q.id];
          for (const Index* end = j + owned_count_[q.id]; j != end; ++j) ++offsets[*j + 1];
        });
      }
    }
    for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    neighbours.resize(total);
    if constexpr (both_rows) {
      cursor_.assign(offsets.begin(), offsets.end() - 1);
      for (std::size_t bk = 0; bk < blocks; ++bk) {
        const Index* j = block_rows_[bk].data();
        for_queries(block_begin(bk), block_begin(bk + 1), [&](const Entry& q, std::size_t, std::size_t) {
          for (const Index* end = j + owned_count_[q.id]; j != end; ++j) {
            neighbours[cursor_[q.id]++] = *j;
            neighbours[cursor_[*j]++] = q.id;
          }
        });
      }
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
      for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i)
        std::sort(neighbours.begin() + offsets[std::size_t(i)],
                  neighbours.begin() + offsets[std::size_t(i) + 1]);
    } else {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
      for (std::ptrdiff_t bk = 0; bk < std::ptrdiff_t(blocks); ++bk) {
        const Index* from = block_rows_[std::size_t(bk)].data();
        for_queries(block_begin(std::size_t(bk)), block_begin(std::size_t(bk) + 1),
                    [&](const Entry& q, std::size_t, std::size_t) {
                      const Index len = offsets[q.id + 1] - offsets[q.id];
                      std::copy(from, from + len, neighbours.begin() + offsets[q.id]);
                      from += len;
                    });
      }
    }
  }

  S level_ratio_ = S(2);
  std::size_t level_count_ = 0;
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<std::size_t> level_counts_;
  std::vector<S> half_width_;
  std::vector<std::size_t> level_first_;        // query k of level l: k - level_first_[l]
  std::vector<std::vector<Index>> block_rows_;  // rows of a block of queries, in query order
  std::vector<Index> owned_count_;              // both rows: pairs each query owns
  std::vector<Index> cursor_;                   // both rows: next free place of each row
};

}  // namespace bdem
