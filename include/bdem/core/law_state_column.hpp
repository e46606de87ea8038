#pragma once
// The bond store's column of law states.
//
// A law whose vector path reads only part of its state on every step may
// say which part: a State built from two bases, `Hot` (what every step
// reads, and may write) and `Cold` (what only the scalar path reads: slip,
// failure, the rarely used history). The column then keeps the two parts
// in two arrays, so that a step moves only the hot bytes through memory.
// Why: once the bond rows no longer fit the cache, the bond pass is bound
// by its memory traffic, and the cyclic law's 40 cold bytes of an 80-byte
// state were read and written back on every step for nothing
// (docs/PERFORMANCE.md, section 2.10). Any other State is kept in one
// std::vector, as before.
//
// The split column hands out whole states by value (reads: a const
// column's operator[]) and through a row proxy (assignment: a non-const
// column's); a law's scalar respond() works on a joined copy that
// with_state() writes back, so the law itself sees one struct.
#include <bdem/core/error.hpp>
#include <bdem/core/law_state.hpp>  // SplitLawState

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace bdem {

template <SplitLawState State>
class SplitStateColumn {
public:
  using value_type = State;
  using Hot = typename State::Hot;
  using Cold = typename State::Cold;

  std::vector<Hot> hot;
  std::vector<Cold> cold;

  static State join(const Hot& h, const Cold& c) {
    State s{};
    static_cast<Hot&>(s) = h;
    static_cast<Cold&>(s) = c;
    return s;
  }

  // Row k of a column that may be assigned: a whole state, or another row.
  // It has no fields: read them from a State (a const column's row, or
  // State(row)), change them through with_state(). A proxy with fields
  // would either not write back or write back late, silently.
  class Row {
  public:
    Row(Hot& h, Cold& c) : h_(h), c_(c) {}
    Row& operator=(const State& s) {
      h_ = static_cast<const Hot&>(s);
      c_ = static_cast<const Cold&>(s);
      return *this;
    }
    Row& operator=(const Row& r) { return *this = State(r); }
    operator State() const { return join(h_, c_); }

  private:
    Hot& h_;
    Cold& c_;
  };

  std::size_t size() const { return hot.size(); }
  bool empty() const { return hot.empty(); }
  void resize(std::size_t n) {
    hot.resize(n);
    cold.resize(n);
  }
  void reserve(std::size_t n) {
    hot.reserve(n);
    cold.reserve(n);
  }
  void push_back(const State& s) {
    hot.push_back(static_cast<const Hot&>(s));
    cold.push_back(static_cast<const Cold&>(s));
  }
  State operator[](std::size_t k) const { return join(hot[k], cold[k]); }
  Row operator[](std::size_t k) { return Row(hot[k], cold[k]); }

  // Checkpoints (io/checkpoint.hpp): the hot array, then the cold one.
  template <class Archive>
  void checkpoint(Archive& a) {
    a(hot);
    a(cold);
    if (hot.size() != cold.size())
      throw Error("checkpoint: the bond law states' two parts have different lengths (corrupt)");
  }
};

template <class State>
struct law_state_column {
  using type = std::vector<State>;
};
template <SplitLawState State>
struct law_state_column<State> {
  using type = SplitStateColumn<State>;
};
template <class State>
using LawStateColumn = typename law_state_column<State>::type;

// The rows a law's vector path reads: the hot parts of a split column, the
// whole states otherwise.
template <class State>
struct lane_row {
  using type = State;
};
template <SplitLawState State>
struct lane_row<State> {
  using type = typename State::Hot;
};
template <class State>
using LaneRow = typename lane_row<State>::type;

template <class State>
typename State::Hot* lane_rows(SplitStateColumn<State>& c) { return c.hot.data(); }
template <class State>
const typename State::Hot* lane_rows(const SplitStateColumn<State>& c) { return c.hot.data(); }
template <class State>
State* lane_rows(std::vector<State>& c) { return c.data(); }
template <class State>
const State* lane_rows(const std::vector<State>& c) { return c.data(); }

// f(State&) on row k; a split row is joined for f and written back after.
template <class State, class F>
decltype(auto) with_state(std::vector<State>& c, std::size_t k, F&& f) {
  return f(c[k]);
}
template <class State, class F>
decltype(auto) with_state(SplitStateColumn<State>& c, std::size_t k, F&& f) {
  State s = c[k];
  if constexpr (std::is_void_v<decltype(f(s))>) {
    f(s);
    c[k] = s;
  } else {
    auto r = f(s);
    c[k] = s;
    return r;
  }
}

}  // namespace bdem
