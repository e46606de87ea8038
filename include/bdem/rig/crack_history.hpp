#pragma once
// Crack history through cycles (issue: which cracks close on unloading and
// reopen on reloading). Each bond's crack state:
//   intact   - no damage yet,
//   open     - damaged and in tension,
//   closed   - damaged and in compression (the crack faces bear),
//   reopened - in tension again after having closed,
//   broken   - removed (tension or shear capacity exhausted).
// States are sampled at the output interval; every change is an event with
// the step, the cycle and the axial strain at which it was seen, and, when
// update() is given the particle positions, the bond's direction then: the
// unit vector from particle i's centre to particle j's (for a broken bond,
// at the first sample after the breakage; zero without positions). Crack
// orientations: the angle between it and the loading axis z
// (scripts/crack_orientation.py).
#include <bdem/core/bonds.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace bdem {

enum class CrackState : std::uint8_t { intact = 0, open = 1, closed = 2, reopened = 3, broken = 4 };

inline const char* to_string(CrackState s) {
  switch (s) {
    case CrackState::intact: return "intact";
    case CrackState::open: return "open";
    case CrackState::closed: return "closed";
    case CrackState::reopened: return "reopened";
    case CrackState::broken: return "broken";
  }
  return "unknown";
}

struct CrackEvent {
  Index bond = 0, i = 0, j = 0;
  PairIndex pair = 0;
  CrackState from = CrackState::intact, to = CrackState::intact;
  std::uint64_t step = 0;
  std::size_t cycle = 0;
  double strain = 0;
  std::array<double, 3> normal{};  // unit vector from i to j when seen (zero: no positions given)
};

class CrackHistory {
public:
  // `damage_threshold`: damage below it counts as intact (round-off).
  explicit CrackHistory(double damage_threshold = 1e-6) : threshold_(damage_threshold) {}

  // `positions` (the particles' centres, optional): the events' bond directions.
  template <class S, class State>
  void update(const BondStore<S, State>& bonds, std::uint64_t step, std::size_t cycle, double strain,
              const Vec3Column<S>* positions = nullptr) {
    if (state_.size() < bonds.created()) state_.resize(bonds.created(), CrackState::intact);
    auto change = [&](Index id, Index i, Index j, PairIndex pair, CrackState to) {
      if (state_[id] == to) return;
      std::array<double, 3> n{};
      if (positions && i < positions->size() && j < positions->size()) {
        const Vec3<S> d = (*positions)[j] - (*positions)[i];
        const S length = d.norm();
        if (length > S(0))
          for (int c = 0; c < 3; ++c) n[c] = double(d[c] / length);
      }
      events_.push_back({id, i, j, pair, state_[id], to, step, cycle, strain, n});
      state_[id] = to;
    };
    for (; broken_seen_ < bonds.broken.size(); ++broken_seen_) {
      const auto& b = bonds.broken[broken_seen_];
      change(b.id, b.i, b.j, b.pair, CrackState::broken);
    }
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      if (double(bonds.damage[b]) <= threshold_) continue;
      const bool tension = bonds.normal_force[b] > S(0);
      const CrackState now = state_[bonds.id[b]];
      CrackState next = now;
      if (now == CrackState::intact) next = tension ? CrackState::open : CrackState::closed;
      else if (now == CrackState::open || now == CrackState::reopened) next = tension ? now : CrackState::closed;
      else if (now == CrackState::closed && tension) next = CrackState::reopened;
      change(bonds.id[b], bonds.i[b], bonds.j[b], bonds.pair[b], next);
    }
  }

  CrackState state(Index bond_id) const {
    return bond_id < state_.size() ? state_[bond_id] : CrackState::intact;
  }
  // States of the bonds of `bonds`, in its current order (for VTK output).
  template <class S, class State>
  std::vector<std::uint8_t> states_of(const BondStore<S, State>& bonds) const {
    std::vector<std::uint8_t> out(bonds.size());
    for (std::size_t b = 0; b < bonds.size(); ++b) out[b] = std::uint8_t(state(bonds.id[b]));
    return out;
  }
  const std::vector<CrackEvent>& events() const { return events_; }
  std::size_t count(CrackState s) const {
    std::size_t n = 0;
    for (auto x : state_) n += x == s;
    return n;
  }

  // Checkpoints (io/checkpoint.hpp): states per bond id, events, progress.
  template <class Archive>
  void checkpoint(Archive& a) {
    a.section("crack history");
    a.expect(threshold_, "crack damage threshold");
    a(state_);
    a(events_);
    a(broken_seen_);
  }

private:
  double threshold_;
  std::vector<CrackState> state_;
  std::vector<CrackEvent> events_;
  std::size_t broken_seen_ = 0;
};

}  // namespace bdem
