// The bond store's law-state column (core/law_state_column.hpp): a state
// with hot and cold parts is kept in two arrays, and every store operation
// (add, compaction, permutation, row copies, renumbering, checkpoints)
// keeps each bond's whole state together; a state without parts stays one
// std::vector.
#include "check.hpp"

#include <bdem/core/bonds.hpp>
#include <bdem/io/checkpoint.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/linear_elastic_bond.hpp>

#include <type_traits>
#include <vector>

using namespace bdem;
using State = CyclicDamageBond<double>::State;
using Store = BondStore<double, State>;

static_assert(SplitLawState<State>);
static_assert(std::is_same_v<Store::StateColumn, SplitStateColumn<State>>);
static_assert(std::is_same_v<LaneRow<State>, State::Hot>);
static_assert(!SplitLawState<CpmBond<double>::State>);
static_assert(std::is_same_v<BondStore<double, CpmBond<double>::State>::StateColumn,
                             std::vector<CpmBond<double>::State>>);
static_assert(std::is_same_v<LaneRow<LinearElasticBond<double>::State>, LinearElasticBond<double>::State>);

namespace {

// A state whose every field tells the bond it belongs to.
State tagged(int k) {
  State s{};
  s.kappa_t = 1 + k; s.kappa_c = 2 + k; s.D_t = 3 + k; s.D_c = 4 + k; s.D_s = 5 + k;
  s.kappa_s = 6 + k; s.slip = 7 + k;
  s.gamma_p[0] = 8 + k; s.gamma_p[1] = 9 + k; s.gamma_p[2] = 10 + k;
  return s;
}

bool is_tagged(const State& s, int k) {
  const State t = tagged(k);
  return s.kappa_t == t.kappa_t && s.kappa_c == t.kappa_c && s.D_t == t.D_t && s.D_c == t.D_c &&
         s.D_s == t.D_s && s.kappa_s == t.kappa_s && s.slip == t.slip && s.gamma_p[0] == t.gamma_p[0] &&
         s.gamma_p[1] == t.gamma_p[1] && s.gamma_p[2] == t.gamma_p[2];
}

Store store_of(int n) {
  Store store;
  for (int k = 0; k < n; ++k) {
    store.add(Index(k), Index(k + 1), 0, 1e-3, 1e-6, 0.5);
    store.state[std::size_t(k)] = tagged(k);
  }
  return store;
}

void parts_and_rows() {
  std::puts("the two parts hold the fields they declare; a row reads back whole");
  Store store = store_of(3);
  CHECK(store.state.hot.size() == 3 && store.state.cold.size() == 3);
  CHECK(lane_rows(store.state) == store.state.hot.data());
  CHECK(store.state.hot[1].kappa_t == 2 && store.state.hot[1].D_s == 6);
  CHECK(store.state.cold[1].slip == 8 && store.state.cold[1].gamma_p[2] == 11);
  for (int k = 0; k < 3; ++k) CHECK(is_tagged(std::as_const(store).state[std::size_t(k)], k));
  store.state[0] = store.state[2];  // row to row
  CHECK(is_tagged(store.state[0], 2) && is_tagged(store.state[2], 2));
}

void with_state_writes_back() {
  std::puts("with_state: the law works on a joined copy that is written back");
  Store store = store_of(2);
  const double r = with_state(store.state, 1, [](State& s) {
    s.kappa_t = 42;
    s.gamma_p[1] = -1;
    return s.slip;
  });
  CHECK(r == 8);
  const State changed = store.state[1];
  CHECK(changed.kappa_t == 42 && changed.gamma_p[1] == -1 && changed.D_c == 5);
  CHECK(is_tagged(store.state[0], 0));
  with_state(store.state, 0, [](State& s) { s.D_s = 0.5; });  // (void)
  CHECK(store.state.hot[0].D_s == 0.5);
  std::vector<CpmBond<double>::State> plain(1);
  with_state(plain, 0, [](auto& s) { s.omega = 0.25; });
  CHECK(plain[0].omega == 0.25);
}

void store_operations_keep_rows_whole() {
  std::puts("compaction, permutation, row copies and renumbering move both parts together");
  Store store = store_of(5);
  CHECK(store.compact({0, 1, 0, 1, 0}) == 2);
  CHECK(store.state.size() == 3 && store.state.cold.size() == 3);
  CHECK(is_tagged(store.state[0], 0) && is_tagged(store.state[1], 2) && is_tagged(store.state[2], 4));
  store.permute_rows({2, 0, 1});
  CHECK(is_tagged(store.state[0], 4) && is_tagged(store.state[1], 0) && is_tagged(store.state[2], 2));
  const Store part = store.rows({2, 0});
  CHECK(part.state.size() == 2 && is_tagged(part.state[0], 2) && is_tagged(part.state[1], 4));
  Store other = store_of(2);
  other.copy_history(store, {1, 1});
  CHECK(is_tagged(other.state[0], 0) && is_tagged(other.state[1], 0));
  // A renumbering that swaps bond 1's ends (particles 0 and 1) turns its net slip round.
  store.renumber({1, 0, 2, 3, 4, 5});
  const State turned = store.state[1];
  CHECK(turned.gamma_p[0] == -8 && turned.gamma_p[1] == -9 && turned.gamma_p[2] == -10);
  CHECK(turned.kappa_t == 1 && turned.slip == 7);
}

void checkpoint_round_trip() {
  std::puts("checkpoint: the column written and read back is the same, a mismatch is refused");
  const Store store = store_of(4);
  CheckpointWriter w;
  w(store.state);
  CheckpointReader r(w.file(), "memory");
  Store::StateColumn back;
  r(back);
  r.finish();
  for (int k = 0; k < 4; ++k) CHECK(is_tagged(back[std::size_t(k)], k));
  // hot part of 4 rows, cold part of 3
  CheckpointWriter bad;
  bad(store.state.hot);
  bad(std::vector<State::Cold>(3));
  CheckpointReader rb(bad.file(), "memory");
  CHECK_THROWS_WITH(rb(back), "different lengths");
}


void every_column_follows_the_rows() {
  std::puts("the column list: every per-bond column follows compaction, permutation, copies, checkpoints");
  Store store = store_of(5);
  for (std::size_t b = 0; b < 5; ++b) {
    store.normal_force[b] = 10.0 + double(b);
    store.damage[b] = 0.1 * double(b);
    store.strain_normal[b] = -1e-4 * double(b + 1);
  }
  CHECK(store.columns_agree());
  auto row_is = [](const Store& s, std::size_t row, std::size_t was) {
    return s.id[row] == Index(was) && s.i[row] == Index(was) && s.normal_force[row] == 10.0 + double(was) &&
           s.damage[row] == 0.1 * double(was) && s.strain_normal[row] == -1e-4 * double(was + 1) &&
           is_tagged(s.state[row], int(was));
  };
  store.compact({1, 0, 0, 1, 0});
  CHECK(store.columns_agree() && store.size() == 3);
  CHECK(row_is(store, 0, 1) && row_is(store, 1, 2) && row_is(store, 2, 4));
  store.permute_rows({2, 0, 1});
  CHECK(row_is(store, 0, 4) && row_is(store, 1, 1) && row_is(store, 2, 2));
  const Store part = store.rows({2, 0});
  CHECK(part.columns_agree() && row_is(part, 0, 2) && row_is(part, 1, 4));
  CheckpointWriter w;
  w(store);
  CheckpointReader r(w.file(), "memory");
  Store back;
  r(back);
  r.finish();
  CHECK(back.columns_agree() && back.size() == 3 && back.created() == 5);
  CHECK(row_is(back, 0, 4) && row_is(back, 1, 1) && row_is(back, 2, 2));
  // A store whose columns disagree is refused on loading.
  Store torn = store;
  torn.strain_normal.pop_back();
  CheckpointWriter bad;
  bad(torn);
  CheckpointReader rb(bad.file(), "memory");
  Store refused;
  CHECK_THROWS_WITH(rb(refused), "bond columns disagree");
}

}  // namespace

int main() {
  parts_and_rows();
  with_state_writes_back();
  store_operations_keep_rows_whole();
  checkpoint_round_trip();
  every_column_follows_the_rows();
  return check::report("test_law_state_column");
}
