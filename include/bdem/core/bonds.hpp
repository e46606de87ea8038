#pragma once
// Structure-of-arrays store of cohesive bonds (MODEL.md 2.2) with the law's
// history per bond. Broken bonds are removed, unless their law keeps the
// pair as a crack face (the row stays); their records are kept for crack
// output. A removed bond's row is first masked where it stands (`dead`,
// kill()) and compacted out later (compact_dead()): the engine compacts at
// its neighbour rebuilds and before any reader sees the store
// (docs/ENGINE.md, "Dead rows").
#include <bdem/core/error.hpp>
#include <bdem/core/law_state.hpp>
#include <bdem/core/law_state_column.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/vector.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

namespace bdem {

template <class S>
struct BrokenBond {
  Index id = 0;                        // the bond's stable identity
  Index i = 0, j = 0;
  PairIndex pair = 0;
  BondFailure mode = BondFailure::none;
  std::uint64_t step = 0;
  S time = S(0);
  Vec3<S> position = Vec3<S>::Zero();  // contact point at breakage
  S normal_strain = S(0);              // eps_n at breakage
  S shear_strain = S(0);               // |u_s| / L0 at breakage
  bool crack_face = false;             // its row stayed: the pair is a crack face

  // Checkpoints (io/checkpoint.hpp): field by field (Vec3 is not trivially copyable).
  template <class Archive>
  void checkpoint(Archive& a) {
    a(id); a(i); a(j); a(pair); a(mode); a(step); a(time); a(position);
    a(normal_strain); a(shear_strain); a(crack_face);
  }
};

template <class S, class State>
class BondStore {
  // (laws/concepts.hpp: a state says whether it keeps a direction, and
  // names its hot and cold parts only if it is exactly those)
  static_assert(LawStateDirection<State>,
                "a non-empty bond-law State declares `static constexpr bool has_direction`, "
                "and provides reverse_direction() exactly when it is true");
  static_assert(LawStateLayout<State>, "a State that names Hot or Cold must be SplitLawState");

public:
  using Scalar = S;
  using LawState = State;
  using StateColumn = LawStateColumn<State>;

  std::vector<Index> id;              // stable identity (creation order), survives compaction
  std::vector<Index> i, j;            // particle indices, i < j
  std::vector<PairIndex> pair;        // phase-pair index in the PhaseTable
  std::vector<S> length0;             // L0, initial centre distance
  std::vector<S> area;                // A = pi r_b^2
  std::vector<S> branch_i;            // fraction of |d| from x_i to the contact point
  Vec3Column<S> shear_displacement;   // u_s, tangent to the current normal
  StateColumn state;                  // law history (core/law_state_column.hpp)
  // Last response, for output and the stored energy (not history).
  std::vector<S> normal_force;        // sigma_n A, positive in tension
  std::vector<S> damage;
  std::vector<S> strain_normal;       // eps_n at the last force evaluation
  // 1: the bond broke and its row waits for compact_dead(); every pass and
  // reader skips it (not checkpointed: a store is compacted before a save).
  std::vector<std::uint8_t> dead;

  std::vector<BrokenBond<S>> broken;  // the crack record

  // Every per-bond column, in one list: adding, compaction, permutation,
  // copies of rows and checkpoints all run over it, so a new column is
  // named here and nowhere else. (A tuple of references; `self` is the
  // store, const or not.)
  template <class Self>
  static auto columns_of(Self& self) {
    return std::tie(self.id, self.i, self.j, self.pair, self.length0, self.area, self.branch_i,
                    self.shear_displacement, self.state, self.normal_force, self.damage,
                    self.strain_normal, self.dead);
  }
  // The history a bond carries from step to step (of columns_of): what a
  // copy of rows must renew to evaluate them as their owner would (whether
  // the bond still stands included).
  template <class Self>
  static auto history_of(Self& self) {
    return std::tie(self.shear_displacement, self.state, self.dead);
  }
  auto columns() { return columns_of(*this); }
  auto columns() const { return columns_of(*this); }

  // Rows: intact bonds and the crack faces of broken ones (those whose law
  // kept the pair, BondStress::crack_face), and the dead rows of removed
  // ones until compact_dead().
  std::size_t size() const { return i.size(); }
  // Dead rows (flagged in `dead`), and whether row b is one.
  std::size_t dead_rows() const { return dead_rows_; }
  bool is_dead(std::size_t b) const { return dead[b] != 0; }
  // Changes whenever a row dies or the dead rows go (kill, compact_dead,
  // compact): what a copy of the flags (OwnedRoutes) compares.
  std::uint64_t mask_version() const { return mask_version_; }
  // Masks row b: the bond is removed, its row stays until compact_dead().
  void kill(std::size_t b) {
    if (dead[b]) return;
    dead[b] = 1;
    ++dead_rows_;
    ++mask_version_;
  }
  // Removes the dead rows, keeping the order of the rest. Returns the
  // number removed.
  std::size_t compact_dead() {
    if (dead_rows_ == 0) return 0;
    const std::vector<std::uint8_t> remove = dead;
    return compact(remove);
  }
  std::size_t crack_faces() const {
    return std::size_t(std::count_if(broken.begin(), broken.end(),
                                     [](const BrokenBond<S>& b) { return b.crack_face; }));
  }
  std::size_t intact() const { return created_ - broken.size(); }
  bool empty() const { return i.empty(); }
  // Bonds ever created (intact + broken): the range of `id`.
  std::size_t created() const { return created_; }
  // Restores the creation count of a checkpointed store (ids stay unique).
  void set_created(std::size_t n) { created_ = n; }
  // Whether every column has size() rows.
  bool columns_agree() const {
    bool ok = true;
    each(columns(), [&](const auto& c) { ok = ok && c.size() == size(); });
    return ok;
  }

  Index add(Index a, Index b, PairIndex k, S l0, S a_bond, S branch) {
    if (a > b) {
      std::swap(a, b);
      branch = S(1) - branch;
    }
    const std::size_t row = size();
    each(columns(), [](auto& c) {  // (a row of zeros, then the bond's values)
      if constexpr (requires { c.emplace_back(); }) c.emplace_back();
      else c.push_back(State{});
    });
    id[row] = Index(created_++);
    i[row] = a;
    j[row] = b;
    pair[row] = k;
    length0[row] = l0;
    area[row] = a_bond;
    branch_i[row] = branch;
    shear_displacement[row] = Vec3<S>::Zero();
    state[row] = State{};
    return Index(row);
  }

  // Removes the bonds whose flag is set, keeping the order of the rest.
  // Returns the number removed. (The records go in `broken` beforehand.)
  std::size_t compact(const std::vector<std::uint8_t>& remove) {
    const std::size_t n = size();
    std::size_t w = 0;
    for (std::size_t r = 0; r < n; ++r) {
      if (remove[r]) continue;
      if (w != r) each(columns(), [&](auto& c) { c[w] = c[r]; });
      ++w;
    }
    each(columns(), [&](auto& c) { c.resize(w); });
    recount_dead();
    ++mask_version_;
    return n - w;
  }

  // Reorders the bond rows: new row k is old row rows[k] (rows is a
  // permutation of [0, size())). Identities and the crack record stay.
  void permute_rows(const std::vector<std::size_t>& rows) {
    each(columns(), [&](auto& column) {
      auto copy = column;
      for (std::size_t k = 0; k < rows.size(); ++k) column[k] = copy[rows[k]];
    });
  }

  // Sorts the rows by (i, j), the order create_bonds makes and the loops
  // read best (particle i's bonds together, j ascending).
  void sort_by_particles() {
    std::vector<std::size_t> rows(size());
    for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = k;
    std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return i[a] != i[b] ? i[a] < i[b] : (j[a] != j[b] ? j[a] < j[b] : a < b);
    });
    bool sorted = true;
    for (std::size_t k = 0; k < rows.size() && sorted; ++k) sorted = rows[k] == k;
    if (!sorted) permute_rows(rows);
  }

  // A store of the given rows (in that order): geometry, history, outputs.
  BondStore rows(const std::vector<Index>& r) const {
    BondStore out;
    rows_into(r, out);
    return out;
  }
  // The same into `out`, in the memory it holds (fresh pages are slow to
  // fault in on some machines: docs/PERFORMANCE.md, section 2.16).
  void rows_into(const std::vector<Index>& r, BondStore& out) const {
    take_rows(columns_of(out), columns(), r, true);
    out.broken.clear();
    out.created_ = created_;
    out.recount_dead();
    ++out.mask_version_;
  }
  // Row k takes the history (shear displacement, law state, dead flag) of
  // from's row r[k].
  void copy_history(const BondStore& from, const std::vector<Index>& r) {
    take_rows(history_of(*this), history_of(from), r, false);
    recount_dead();
    ++mask_version_;
  }

  // Checkpoints (io/checkpoint.hpp): the columns but `dead` (a store is
  // saved compacted: compact_dead() first), the crack record and the
  // creation count; a loaded store whose columns disagree is refused.
  template <class Archive>
  void checkpoint(Archive& ar) {
    if constexpr (!Archive::loading)
      require(dead_rows_ == 0, "dead bond rows at a save", dead_rows_, "compact_dead() first");
    each(columns(), [&](auto& c) {
      if (static_cast<const void*>(&c) != static_cast<const void*>(&dead)) ar(c);
    });
    ar(broken);
    std::uint64_t created = created_;
    ar(created);
    if constexpr (Archive::loading) {
      dead.assign(i.size(), 0);
      dead_rows_ = 0;
      ++mask_version_;
      if (!columns_agree() || created + crack_faces() < size() + broken.size())
        ar.fail("corrupt: the stored bond columns disagree");
      created_ = std::size_t(created);
    }
  }

  // Renames particle indices after a particle permutation (new k = old order[k]).
  void renumber(const std::vector<Index>& order) {
    std::vector<Index> new_index(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = Index(k);
    for (std::size_t b = 0; b < size(); ++b) {
      Index a = new_index[i[b]], c = new_index[j[b]];
      if (a > c) {
        // i and j trade places: what is measured from i to j turns round,
        // in the store and in a law state that keeps a direction.
        std::swap(a, c);
        branch_i[b] = S(1) - branch_i[b];
        shear_displacement[b] = -shear_displacement[b];
        if constexpr (DirectionalState<State>)
          with_state(state, b, [](State& st) { st.reverse_direction(); });
      }
      i[b] = a;
      j[b] = c;
    }
  }

private:
  template <class Columns, class F>
  static void each(Columns&& columns, F&& f) {
    std::apply([&](auto&... c) { (f(c), ...); }, columns);
  }
  // to[k] = from[r[k]] for every column of the two lists (resized first
  // when `resize`, else rows 0 .. r.size() must exist).
  template <class To, class From>
  static void take_rows(To&& to, const From& from, const std::vector<Index>& r, bool resize) {
    [&]<std::size_t... c>(std::index_sequence<c...>) {
      auto one = [&](auto& out, const auto& in) {
        if (resize) out.resize(r.size());
        for (std::size_t k = 0; k < r.size(); ++k) out[k] = in[r[k]];
      };
      (one(std::get<c>(to), std::get<c>(from)), ...);
    }(std::make_index_sequence<std::tuple_size_v<std::remove_reference_t<To>>>{});
  }

  void recount_dead() { dead_rows_ = std::size_t(std::count(dead.begin(), dead.end(), std::uint8_t(1))); }

  std::size_t created_ = 0;
  std::size_t dead_rows_ = 0;
  std::uint64_t mask_version_ = 0;
};

}  // namespace bdem
