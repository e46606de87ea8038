#pragma once
// The routes of the owned pass (owned_team.hpp): which bond rows each
// thread evaluates as their owner, which bonds of other threads it
// evaluates as ghosts on its own copies, and its halo: the particles of
// other threads it reads, copied each step into rows of its own. And the
// split of the bond blocks between the threads, moved towards equal times.
#include <bdem/core/bonds.hpp>
#include <bdem/parallel/threads.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/parallel/prefetch.hpp>
#include <bdem/parallel/team_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace bdem {

// Thread t evaluates the bonds of its blocks (their history, outputs,
// power and breakage: it is their owner) and adds the sides it owns. A
// bond of another thread's blocks with a particle of t's is evaluated by t
// too, as a ghost: on t's own copy of its geometry, shear displacement and
// law state (`ghosts_before` / `ghosts_after`, the bonds before and after
// t's blocks), adding t's sides only. The copy's history stays the owner's
// bit for bit (the same operations on the same particle states), so no
// thread reads what another writes in the pass but the particle states of
// the step before (like the halo of a domain decomposition). The copies
// are taken when the routes are built and renewed after any step that did
// not advance them (a step of another executor) or after rows died (their
// dead flags are history: BondStore::history_of); edited or compacted bond
// rows rebuild the routes.
template <class Bonds>
struct TeamRoutes {
  std::size_t particles[2] = {0, 0};
  std::size_t bonds[2] = {0, 0};     // t's bond rows
  std::vector<Index> before, after;  // rows of other threads' bonds t ghosts, in order
  Bonds ghosts_before, ghosts_after;
  // Per block of t's rows: every bond's two particles are t's, so the
  // block runs as BondDelivery::direct (the same additions without the
  // owner tests; measured in docs/PERFORMANCE.md, section 2.15).
  std::vector<std::uint8_t> whole_block;
  // The halo: t copies its particles push_from[k] (position, velocity,
  // spin) to the halo rows push_to[k], where another thread reads them in
  // the pass (its own bonds' j through the renamed j column, its ghosts' i
  // and j): a line a thread wrote moves to the core that reads it
  // (docs/PERFORMANCE.md, section 2.15), so a thread that read another's
  // particles in place would take their lines from it for the rest of the
  // step. Each thread's halo rows start on a line of their own.
  std::vector<Index> push_from, push_to;
  // The threads whose halo rows t reads, and the first of t's blocks that
  // reads one (none: no_block): t waits for their copies only there, not
  // for the whole team at the start of the pass.
  static constexpr std::size_t no_block = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> halo_owners;
  std::size_t halo_block = no_block;
  // Empty, in the memory it holds (a rebuild then faults in no fresh
  // pages, which are slow to fault in: docs/PERFORMANCE.md 2.16).
  void reset() {
    particles[0] = particles[1] = bonds[0] = bonds[1] = 0;
    before.clear();
    after.clear();
    whole_block.clear();
    push_from.clear();
    push_to.clear();
    halo_owners.clear();
    halo_block = no_block;
  }
};

template <class S, class Bonds>
class OwnedRoutes {
public:
  using Routes = TeamRoutes<Bonds>;

  // How often (in owned steps) the team measures its threads and moves the
  // split, and by how much the slowest may exceed the mean before it does,
  // in bond blocks of its own time: moving one block off the slowest
  // thread changes its excess by about one block, so a move helps when the
  // excess is over half a block (a fixed fraction of the step left
  // imbalances of its own size in place, docs/PERFORMANCE.md 2.16).
  static constexpr std::uint32_t rebalance_interval = 128;
  static constexpr double rebalance_threshold = 0.75;

  // The bond-block boundaries (threads + 1 entries, ascending from 0 to the
  // number of bond blocks): thread t evaluates blocks [split[t], split[t +
  // 1]) as their owner and owns the particles from the i of its first bond
  // on. Empty (or one that does not fit the bonds): the next step starts
  // from the split by particle blocks.
  void set_split(std::vector<std::size_t> split) {
    split_ = std::move(split);
    valid_ = false;
  }
  const std::vector<std::size_t>& split() const { return split_; }
  bool split_fits(std::size_t threads, std::size_t bond_blocks) const {
    const auto& q = split_;
    if (q.size() != threads + 1 || q.front() != 0 || q.back() != bond_blocks) return false;
    for (std::size_t t = 0; t < threads; ++t)
      if (q[t + 1] <= q[t]) return false;
    return true;
  }

  // The shares by particle blocks (in `shares`) moved to the split: t's
  // bond blocks, and the particles from the i of its first bond.
  void apply_split(std::vector<TeamShare>& shares, std::size_t particles, const Bonds& B) {
    const std::size_t T = shares.size(), bond_blocks = block_count(B.size());
    if (!split_fits(T, bond_blocks)) {
      split_.assign(T + 1, 0);
      for (std::size_t t = 0; t < T; ++t) split_[t + 1] = shares[t].bond_blocks[1];
      if (!split_fits(T, bond_blocks)) {  // (fewer bond blocks than threads)
        split_.clear();
        return;
      }
    }
    auto first_i = [&](std::size_t block) {
      return block >= bond_blocks ? particles : std::size_t(B.i[block * reduction_block]);
    };
    for (std::size_t t = 0; t < T; ++t) {
      TeamShare& share = shares[t];
      share.bond_blocks = {split_[t], split_[t + 1]};
      share.owned_particles = {t == 0 ? 0 : first_i(split_[t]), t + 1 == T ? particles : first_i(split_[t + 1])};
    }
  }

  // The routes for the shares, rebuilt when the shares or the bond rows
  // (`rows`, their version) changed; else the ghosts' history renewed
  // unless the last owned step was the one before `step` and no row died
  // since the last renewal.
  void route(const std::vector<TeamShare>& shares, const ParticleStore<S>& P, const Bonds& B,
             std::uint64_t rows, std::uint64_t step) {
    const std::size_t threads = shares.size(), nb = B.size();
    bool valid = valid_ && rows_ == rows && routes_.size() == threads;
    for (std::size_t t = 0; valid && t < threads; ++t) {
      const TeamShare& share = shares[t];
      valid = routes_[t].particles[0] == share.owned_particles[0] &&
              routes_[t].particles[1] == share.owned_particles[1] &&
              routes_[t].bonds[0] == std::min(nb, share.bond_blocks[0] * reduction_block) &&
              routes_[t].bonds[1] == std::min(nb, share.bond_blocks[1] * reduction_block);
    }
    if (valid) {
      if (ghosts_current_at_ != step || masks_ != B.mask_version())
        for (Routes& r : routes_) {
          r.ghosts_before.copy_history(B, r.before);
          r.ghosts_after.copy_history(B, r.after);
        }
      masks_ = B.mask_version();
      return;
    }
    routes_.resize(threads);
    for (Routes& r : routes_) r.reset();
    for (std::size_t t = 0; t < threads; ++t) {
      Routes& r = routes_[t];
      const TeamShare& share = shares[t];
      r.particles[0] = share.owned_particles[0];
      r.particles[1] = share.owned_particles[1];
      r.bonds[0] = std::min(nb, share.bond_blocks[0] * reduction_block);
      r.bonds[1] = std::min(nb, share.bond_blocks[1] * reduction_block);
    }
    auto owner_of = [&](Index p) {
      std::size_t t = 0;
      while (t + 1 < threads && p >= routes_[t].particles[1]) ++t;
      return t;
    };
    for (std::size_t t = 0; t < threads; ++t)
      for (std::size_t b = routes_[t].bonds[0]; b < routes_[t].bonds[1]; ++b) {
        auto ghost_for = [&](std::size_t o) {
          if (o == t) return;
          Routes& r = routes_[o];
          (b < r.bonds[0] ? r.before : r.after).push_back(Index(b));
        };
        const std::size_t oi = owner_of(B.i[b]), oj = owner_of(B.j[b]);
        ghost_for(oi);
        if (oj != oi) ghost_for(oj);
        Routes& r = routes_[t];
        const std::size_t k = (b - r.bonds[0]) / reduction_block;
        if (k >= r.whole_block.size()) r.whole_block.push_back(1);
        if (oi != t || oj != t) r.whole_block[k] = 0;
      }
    for (Routes& r : routes_) {
      B.rows_into(r.before, r.ghosts_before);
      B.rows_into(r.after, r.ghosts_after);
    }
    route_halo(P.size(), B, owner_of);
    valid_ = true;
    rows_ = rows;
    masks_ = B.mask_version();
  }
  // After an owned step before `step`: its ghosts are current for it.
  void advanced(std::uint64_t step) { ghosts_current_at_ = step; }

  const Routes& routes(std::size_t t) const { return routes_[t]; }
  Routes& routes(std::size_t t) { return routes_[t]; }
  // The j column of the bonds with other threads' j renamed to halo rows.
  const Index* j_column() const { return team_j_.data(); }
  // The particle index from which an index names a halo row (the count).
  Index halo_from() const { return halo_from_; }
  const Vec3<S>* halo_x() const { return halo_x_.data(); }
  const Vec3<S>* halo_v() const { return halo_v_.data(); }
  const Vec3<S>* halo_w() const { return halo_w_.data(); }

  // Thread t copies its particles' rows into the halo rows others read
  // (past the cache: the reader's core holds these rows from the step
  // before, and an ordinary store would fetch each line back from it
  // first; measured in docs/PERFORMANCE.md 2.15).
  void push_halo(const ParticleStore<S>& P, std::size_t t) {
    const Routes& r = routes_[t];
    const Vec3Column<S>* from[3] = {&P.position, &P.velocity, &P.spin};
    Vec3Column<S>* to[3] = {&halo_x_, &halo_v_, &halo_w_};
    for (int c = 0; c < 3; ++c) {
      const Vec3<S>* const src = from[c]->data();
      Vec3<S>* const dst = to[c]->data();
      for (std::size_t k = 0; k < r.push_from.size(); ++k) stream_row(dst[r.push_to[k]], src[r.push_from[k]]);
    }
    stream_fence();
  }

  // Every rebalance_interval owned steps, the split moves so that each
  // thread's share of the rows (its bonds and ghosts) matches its measured
  // speed (`busy`: seconds in the pass since the last call, reset here),
  // when the slowest thread took longer than the mean by
  // rebalance_threshold of a block's time. Ghost counts change with the
  // split; the next rounds correct what this one misjudged.
  template <class Busy>
  void rebalance(std::size_t threads, std::size_t nb, Busy& busy_of) {
    if (++busy_steps_ < rebalance_interval) return;
    busy_steps_ = 0;
    const std::size_t T = threads, bond_blocks = block_count(nb);
    std::vector<double> busy(T);
    for (std::size_t t = 0; t < T; ++t) busy[t] = busy_of[t].seconds;
    for (auto& b : busy_of) b.seconds = 0;
    if (!split_fits(T, bond_blocks) || routes_.size() != T) return;
    std::vector<double> rows(T), ghosts(T), speed(T);
    double total = 0, speeds = 0, mean = 0;
    std::size_t slowest = 0;
    for (std::size_t t = 0; t < T; ++t) {
      const Routes& r = routes_[t];
      ghosts[t] = double(r.before.size() + r.after.size());
      rows[t] = double(r.bonds[1] - r.bonds[0]) + ghosts[t];
      speed[t] = rows[t] / std::max(busy[t], 1e-12);
      total += rows[t];
      speeds += speed[t];
      mean += busy[t] / double(T);
      if (busy[t] > busy[slowest]) slowest = t;
    }
    const double block_time = double(reduction_block) / speed[slowest];
    if (!(mean > 0) || busy[slowest] - mean < rebalance_threshold * block_time) return;
    std::vector<std::size_t> split(T + 1, 0);
    double owned_rows = 0;
    for (std::size_t t = 0; t + 1 < T; ++t) {
      owned_rows += std::max(0.0, total * speed[t] / speeds - ghosts[t]);
      const auto block = std::size_t(std::lround(owned_rows / double(reduction_block)));
      split[t + 1] = std::clamp(block, split[t] + 1, bond_blocks - (T - 1 - t));
    }
    split[T] = bond_blocks;
    if (split == split_) return;
    split_ = std::move(split);
    valid_ = false;
  }

private:
  // The halo of every thread (TeamRoutes::push_from): the particles of
  // other threads its pass reads, sorted, each given a halo row (named by
  // the index n + row); its bonds' j and its ghosts' i and j renamed.
  template <class OwnerOf>
  void route_halo(std::size_t n, const Bonds& B, const OwnerOf& owner_of) {
    const std::size_t threads = routes_.size();
    constexpr std::size_t line_rows = 8;  // (8 rows of 24 bytes: whole lines)
    auto pad = [](std::size_t r) { return (r + line_rows - 1) / line_rows * line_rows + line_rows; };
    halo_from_ = Index(n);
    team_j_.assign(B.j.begin(), B.j.end());
    std::vector<Index>& reads = reads_;
    std::vector<Index>& row_of = row_of_;
    row_of.resize(n);
    std::size_t row = 0;
    for (std::size_t t = 0; t < threads; ++t) {
      Routes& r = routes_[t];
      auto remote = [&](Index p) { return owner_of(p) != t; };
      reads.clear();
      for (std::size_t b = r.bonds[0]; b < r.bonds[1]; ++b)
        if (remote(B.j[b])) {
          reads.push_back(B.j[b]);
          r.halo_block = std::min(r.halo_block, (b - r.bonds[0]) / reduction_block);
        }
      for (const Bonds* g : {&r.ghosts_before, &r.ghosts_after})
        for (std::size_t k = 0; k < g->size(); ++k)
          for (Index p : {g->i[k], g->j[k]})
            if (remote(p)) reads.push_back(p);
      for (Index p : reads) r.halo_owners.push_back(owner_of(p));
      std::sort(r.halo_owners.begin(), r.halo_owners.end());
      r.halo_owners.erase(std::unique(r.halo_owners.begin(), r.halo_owners.end()), r.halo_owners.end());
      std::sort(reads.begin(), reads.end());
      reads.erase(std::unique(reads.begin(), reads.end()), reads.end());
      for (Index p : reads) {
        row_of[p] = Index(n + row);
        Routes& from = routes_[owner_of(p)];
        from.push_from.push_back(p);
        from.push_to.push_back(Index(row++));
      }
      for (std::size_t b = r.bonds[0]; b < r.bonds[1]; ++b)
        if (remote(B.j[b])) team_j_[b] = row_of[B.j[b]];
      for (Bonds* g : {&r.ghosts_before, &r.ghosts_after})
        for (std::size_t k = 0; k < g->size(); ++k) {
          if (remote(g->i[k])) g->i[k] = row_of[g->i[k]];
          if (remote(g->j[k])) g->j[k] = row_of[g->j[k]];
        }
      row = pad(row);
    }
    // (room for a halo twice this one's, as a moved split changes it: a
    // rebuild then faults in no fresh pages)
    for (auto* c : {&halo_x_, &halo_v_, &halo_w_}) {
      if (c->capacity() < row) c->reserve(2 * row);
      c->resize(row);
    }
  }

  std::vector<std::size_t> split_;
  std::vector<Routes> routes_;
  bool valid_ = false;
  std::uint64_t rows_ = 0;  // (the bond rows the routes were built for)
  std::uint64_t masks_ = 0;  // (the store's dead flags the ghosts copied: BondStore::mask_version)
  std::uint64_t ghosts_current_at_ = std::numeric_limits<std::uint64_t>::max();
  std::vector<Index> team_j_;
  Index halo_from_ = ~Index(0);
  Vec3Column<S> halo_x_, halo_v_, halo_w_;
  std::vector<Index> reads_, row_of_;  // (route_halo's scratch)
  std::uint32_t busy_steps_ = 0;
};

}  // namespace bdem
