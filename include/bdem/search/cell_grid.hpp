#pragma once
// Hierarchical cell grid for strongly polydisperse spheres (Ogarko & Luding,
// "A fast multilevel algorithm for contact detection of arbitrarily
// polydisperse objects", Comput. Phys. Commun. 183 (2012) 931-936).
//
// A single grid sized for the largest sphere puts hundreds of mortar
// particles in every cell when aggregates are ~10x larger; one sized for the
// smallest makes each aggregate scan thousands of cells. So particles are
// binned into levels by radius (geometric classes), each level gets its own
// grid with cells as large as its own largest reach, and a particle of
// level a looks into the grid of level b only over the box of half-width
// R_ab = scale (rmax_a + rmax_b) + margin around itself. Work is linear in N
// for a fixed size distribution.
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

template <class S = double>
class CellGridSearch {
public:
  using Scalar = S;

  // What one level looks like after the last find_pairs (diagnostics).
  struct LevelInfo {
    S max_radius;
    S cell_size;
    std::size_t particles;
    std::size_t buckets;
    bool hashed;
  };

  CellGridSearch() = default;

  // Radius classes of a level span a factor `level_ratio` (> 1).
  explicit CellGridSearch(S level_ratio) : level_ratio_(level_ratio) {
    require(std::isfinite(level_ratio) && level_ratio > S(1), "CellGridSearch level_ratio",
            level_ratio, "must be finite and > 1");
  }

  void find_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                  PairList& out) {
    validate(x, r, scale, margin);
    const std::size_t n = x.size();
    out.offsets.assign(n + 1, Index(0));
    out.neighbours.clear();
    level_count_ = 0;
    if (n < 2) return;
    bin(x, r);
    for (std::size_t l = 0; l < level_count_; ++l) build_level(levels_[l], x, r, scale, margin);
    set_reach(scale, margin);
    query(n, scale, margin, out);
  }

  std::size_t level_count() const { return level_count_; }
  LevelInfo level(std::size_t l) const {
    require(l < level_count_, "CellGridSearch level", l, "out of range");
    const Level& v = levels_[l];
    return {v.r_max, v.cell_size, v.entries.size(), v.buckets, v.hashed};
  }

private:
  static constexpr int max_classes = 64;
  // Per-axis cell count cap: keeps cell ids in 64 bits and the round-off of
  // a cell coordinate (~eps * cells) far below one cell.
  static constexpr std::int64_t max_cells_per_axis =
      std::min<std::int64_t>(std::int64_t(1) << 20,
                             std::int64_t(S(1) / (S(1024) * std::numeric_limits<S>::epsilon())));
  static constexpr std::size_t parallel_min_particles = 4096;

  struct Entry {  // what a distance test reads, contiguous per cell
    Vec3<S> x;
    S r;
    Index id;
  };

  struct Level {
    S r_max = S(0);
    Vec3<S> origin = Vec3<S>::Zero();
    S cell_size = S(1), inv_cell = S(1);
    std::array<std::int64_t, 3> dims{1, 1, 1};
    S cells_max = S(1);  // largest of dims, for the round-off widening
    bool hashed = false;
    std::uint64_t buckets = 1;
    std::vector<Index> members;             // particle ids, ascending
    std::vector<std::uint64_t> member_cell;  // scratch: cell id of members[k]
    std::vector<Index> start;               // bucket b holds entries[start[b] .. start[b+1])
    std::vector<Entry> entries;             // copies of x, r, bucket order
    std::vector<std::uint64_t> entry_cell;  // hashed only: cell id, tells collisions apart
  };

  static std::uint64_t mix(std::uint64_t v) {  // splitmix64 finaliser
    v += 0x9E3779B97F4A7C15ull;
    v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
    v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
    return v ^ (v >> 31);
  }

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

  // Geometric radius classes above the smallest positive radius; only the
  // classes that occur become levels.
  void bin(std::span<const Vec3<S>> x, std::span<const S> r) {
    const std::size_t n = x.size();
    S r_lo = std::numeric_limits<S>::infinity();
    for (S v : r)
      if (v > S(0)) r_lo = std::min(r_lo, v);
    const S log_ratio = std::log(level_ratio_);
    level_of_.resize(n);
    std::array<int, max_classes> level_of_class;
    level_of_class.fill(-1);
    std::array<std::size_t, max_classes> class_count{};
    for (std::size_t i = 0; i < n; ++i) {
      int c = 0;
      if (r[i] > r_lo) {
        const S t = std::floor(std::log(r[i] / r_lo) / log_ratio);
        c = t >= S(max_classes - 1) ? max_classes - 1 : std::max(0, int(t));
      }
      level_of_[i] = std::uint8_t(c);
      ++class_count[c];
    }
    for (int c = 0; c < max_classes; ++c)
      if (class_count[c] > 0) level_of_class[c] = int(level_count_++);
    if (levels_.size() < level_count_) levels_.resize(level_count_);
    for (std::size_t l = 0; l < level_count_; ++l) levels_[l].members.clear();
    for (int c = 0; c < max_classes; ++c)
      if (class_count[c] > 0) levels_[level_of_class[c]].members.reserve(class_count[c]);
    for (std::size_t i = 0; i < n; ++i) {
      level_of_[i] = std::uint8_t(level_of_class[level_of_[i]]);
      levels_[level_of_[i]].members.push_back(Index(i));
    }
  }

  // Cell coordinate of x along axis k: the same expression for binning and
  // for queries, so its round-off is bounded in one place (set_reach).
  static S cell_coordinate(const Level& v, const Vec3<S>& x, int k) {
    return (x[k] - v.origin[k]) * v.inv_cell;
  }

  std::uint64_t bucket_of(const Level& v, std::int64_t c0, std::uint64_t row) const {
    if (!v.hashed) return std::uint64_t(c0) + std::uint64_t(v.dims[0]) * row;
    return (std::uint64_t(c0) + mix(row)) & (v.buckets - 1);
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
    v.origin = lo;
    const S extent = (hi - lo).maxCoeff();
    // Cells as large as the level's own largest reach (27-cell stencil within
    // the level); coarser when that would exceed the per-axis cap.
    S h = reach(v.r_max, v.r_max, scale, margin);
    h = std::max(h, extent / S(max_cells_per_axis - 2));
    if (!std::isfinite(h)) h = extent > S(0) ? extent : S(1);
    h = std::max(h, S(4) * std::numeric_limits<S>::min());  // 1/h stays finite
    v.cell_size = h;
    v.inv_cell = S(1) / h;
    std::uint64_t cells = 1;
    v.cells_max = S(1);
    for (int k = 0; k < 3; ++k) {
      v.dims[k] = std::int64_t(std::floor(cell_coordinate(v, hi, k))) + 1;
      cells *= std::uint64_t(v.dims[k]);
      v.cells_max = std::max(v.cells_max, S(v.dims[k]));
    }
    v.hashed = cells > 4 * std::uint64_t(m) + 64;
    v.buckets = v.hashed ? std::bit_ceil(2 * std::uint64_t(m)) : cells;

    v.member_cell.resize(m);
    v.start.assign(v.buckets + 1, Index(0));
    for (std::size_t k = 0; k < m; ++k) {
      std::array<std::int64_t, 3> c;
      for (int a = 0; a < 3; ++a)
        c[a] = std::min(std::int64_t(std::floor(cell_coordinate(v, x[v.members[k]], a))),
                        v.dims[a] - 1);
      const std::uint64_t row = std::uint64_t(c[1]) + std::uint64_t(v.dims[1]) * std::uint64_t(c[2]);
      v.member_cell[k] = std::uint64_t(c[0]) + std::uint64_t(v.dims[0]) * row;
      ++v.start[bucket_of(v, c[0], row) + 1];
    }
    for (std::uint64_t b = 0; b < v.buckets; ++b) v.start[b + 1] += v.start[b];
    // Counting sort into buckets; start[b] is used as the cursor, then
    // shifted back. Members are ascending, so each bucket is too.
    v.entries.resize(m);
    v.entry_cell.resize(v.hashed ? m : 0);
    const auto d0 = std::uint64_t(v.dims[0]);
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint64_t cell = v.member_cell[k];
      const std::uint64_t b = bucket_of(v, std::int64_t(cell % d0), cell / d0);
      const Index i = v.members[k];
      if (v.hashed) v.entry_cell[v.start[b]] = cell;
      v.entries[v.start[b]++] = Entry{x[i], r[i], i};
    }
    for (std::uint64_t b = v.buckets; b > 0; --b) v.start[b] = v.start[b - 1];
    v.start[0] = 0;
  }

  // Half-width, in cells of level b, of the box a particle of level a scans.
  // Widened for round-off: within_range may accept a distance a few ulps
  // above the computed reach, a squared reach that underflows accepts any
  // distance below ~sqrt(min), and each cell coordinate carries a relative
  // error of a few eps times the number of cells. 16 eps covers all three.
  // A squared reach that overflows accepts any distance: scan everything.
  void set_reach(S scale, S margin) {
    const S eps = std::numeric_limits<S>::epsilon();
    const S floor_reach = S(4) * std::sqrt(std::numeric_limits<S>::min());
    half_width_.resize(level_count_ * level_count_);
    for (std::size_t a = 0; a < level_count_; ++a)
      for (std::size_t b = 0; b < level_count_; ++b) {
        const Level& v = levels_[b];
        S R = std::max(reach(levels_[a].r_max, v.r_max, scale, margin), floor_reach);
        if (!(R * R < std::numeric_limits<S>::infinity())) R = std::numeric_limits<S>::infinity();
        half_width_[a * level_count_ + b] =
            R * v.inv_cell * (S(1) + S(16) * eps) + S(16) * eps * (v.cells_max + S(2));
      }
  }

  // Appends to `row` the j > i (unsorted) within range of particle q.id,
  // which belongs to level a (q is its entry: no random read of x and r).
  template <class Row>
  void row_candidates(const Entry& q, std::size_t a, S scale, S margin, Row& row) const {
    const Vec3<S>& xi = q.x;
    const S ri = q.r;
    const Index i = q.id;
    for (std::size_t b = 0; b < level_count_; ++b) {
      const Level& v = levels_[b];
      const S s = half_width_[a * level_count_ + b];
      std::array<std::int64_t, 3> lo, hi;
      bool empty = false;
      for (int k = 0; k < 3; ++k) {
        const S top = S(v.dims[k] - 1);
        if (!(s < std::numeric_limits<S>::infinity())) {
          lo[k] = 0;
          hi[k] = v.dims[k] - 1;
          continue;
        }
        const S c = cell_coordinate(v, xi, k);
        const S q_lo = c - s, q_hi = c + s;
        if (!(q_lo < top + S(1)) || !(q_hi >= S(0))) {  // box misses the level's cells
          empty = true;
          break;
        }
        lo[k] = q_lo > S(0) ? std::int64_t(std::floor(q_lo)) : 0;
        hi[k] = q_hi < top ? std::int64_t(std::floor(q_hi)) : v.dims[k] - 1;
      }
      if (empty) continue;
      const auto run = std::uint64_t(hi[0] - lo[0]);  // cells in a run, minus one

      // Appends the hits among entries [e0, e1), optionally only those whose
      // cell lies in [first_cell, first_cell + run]. Branch-free: with ids
      // in no spatial order, "j > i" is a coin toss that a branch would
      // mispredict half the time.
      auto scan = [&](Index e0, Index e1, bool check_cell, std::uint64_t first_cell) {
        const std::size_t base = row.size();
        row.resize(base + (e1 - e0));
        Index* w = row.data() + base;
        for (Index e = e0; e < e1; ++e) {
          const Entry& p = v.entries[e];
          bool keep = (p.id > i) & within_range(xi, p.x, ri, p.r, scale, margin);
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
        scan(0, Index(v.entries.size()), false, 0);
        continue;
      }
      for (std::int64_t c2 = lo[2]; c2 <= hi[2]; ++c2)
        for (std::int64_t c1 = lo[1]; c1 <= hi[1]; ++c1) {
          const std::uint64_t rowid = std::uint64_t(c1) + std::uint64_t(v.dims[1]) * std::uint64_t(c2);
          const std::uint64_t first = std::uint64_t(lo[0]) + std::uint64_t(v.dims[0]) * rowid;
          // A run of x-neighbouring cells is a run of adjacent buckets; dense
          // runs hold only the wanted cells, hashed ones may hold others.
          const std::uint64_t b0 = bucket_of(v, lo[0], rowid);
          if (b0 + run < v.buckets) {
            scan(v.start[b0], v.start[b0 + run + 1], v.hashed, first);
          } else {  // hashed run wraps around; run + 1 <= box < entries <= buckets / 2
            scan(v.start[b0], v.start[v.buckets], true, first);
            scan(0, v.start[b0 + run + 1 - v.buckets], true, first);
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
      f(levels_[l].entries[e], l);
    }
  }

  void query(std::size_t n, S scale, S margin, PairList& out) {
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

#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
#endif
    for (std::ptrdiff_t bk = 0; bk < std::ptrdiff_t(blocks); ++bk) {
      auto& rows = block_rows_[std::size_t(bk)];
      rows.clear();
      for_queries(block_begin(std::size_t(bk)), block_begin(std::size_t(bk) + 1),
                  [&](const Entry& q, std::size_t a) {
                    const auto begin = rows.size();
                    row_candidates(q, a, scale, margin, rows);
                    std::sort(rows.begin() + std::ptrdiff_t(begin), rows.end());
                    out.offsets[q.id + 1] = Index(rows.size() - begin);  // row length for now
                  });
    }
    std::size_t total = 0;
    for (std::size_t bk = 0; bk < blocks; ++bk) total += block_rows_[bk].size();
    require(total < std::size_t(std::numeric_limits<Index>::max()), "pair count", total,
            "does not fit bdem::Index");
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
    out.neighbours.resize(total);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
    for (std::ptrdiff_t bk = 0; bk < std::ptrdiff_t(blocks); ++bk) {
      const Index* from = block_rows_[std::size_t(bk)].data();
      for_queries(block_begin(std::size_t(bk)), block_begin(std::size_t(bk) + 1),
                  [&](const Entry& q, std::size_t) {
                    const Index len = out.offsets[q.id + 1] - out.offsets[q.id];
                    std::copy(from, from + len, out.neighbours.begin() + out.offsets[q.id]);
                    from += len;
                  });
    }
  }

  S level_ratio_ = S(2);
  std::size_t level_count_ = 0;
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;
  std::vector<S> half_width_;
  std::vector<std::size_t> level_first_;        // query k of level l: k - level_first_[l]
  std::vector<std::vector<Index>> block_rows_;  // rows of a block of queries, in query order
};

}  // namespace bdem
