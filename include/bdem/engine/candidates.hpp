#pragma once
// The contact candidates of a run and when to renew them (Verlet skin):
// the lists are rebuilt when some particle moved more than half the skin
// since the last build. With an integrator that reports its largest move
// (Leapfrog), the sum of those moves bounds every particle's displacement,
// and the exact scan over all particles runs only once that bound reaches
// half the skin. Particles moved outside the integrator start a new motion
// epoch (moved_outside()). It also keeps the positions of the last
// reordering (settings.reorder_distance).
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/search/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace bdem {

template <class S, NeighbourSearch Search, bool ReportsMoves>
class ContactCandidates {
public:
  bool valid() const { return valid_; }
  // The bonds changed before the first step: the lists must be built.
  void invalidate() { valid_ = false; }

  // Whether some particle may have moved more than half the skin since
  // the last build (the exact scan counted in `exact_checks`, when given).
  bool needs_rebuild(const ParticleStore<S>& P, S skin, std::uint64_t* exact_checks) {
    const S half = S(0.5) * skin;
    // The bound sums the largest move of each step: no particle moved more.
    // The 1 % margin covers the round-off of the sum and of the positions.
    if (ReportsMoves && moved_bound_ < S(0.99) * half) return false;
    if (exact_checks) ++*exact_checks;
    const S limit2 = half * half;
    S worst = 0;
    for (std::size_t p = 0; p < P.size(); ++p) {
      const S d2 = (P.position[p] - built_at_[p]).squaredNorm();
      if (d2 > limit2) return true;
      worst = std::max(worst, d2);
    }
    moved_bound_ = std::sqrt(worst);
    return false;
  }

  // The candidates within the skin, the history of the pairs kept, and
  // which of them have an intact bond.
  template <class Bonds>
  void rebuild(const ParticleStore<S>& P, const Bonds& B, ContactStore<S>& C, S skin) {
    search_.find_pairs(std::span<const Vec3<S>>(P.position), std::span<const S>(P.radius), S(1), skin,
                       pairs_);
    bond_keys_.resize(B.size());
    for (std::size_t b = 0; b < B.size(); ++b) bond_keys_[b] = ContactStore<S>::pair_key(B.i[b], B.j[b]);
    std::sort(bond_keys_.begin(), bond_keys_.end());
    C.rebuild(pairs_, bond_keys_);
    built_at_ = P.position;
    moved_bound_ = S(0);
    valid_ = true;
  }

  // Whether some particle moved more than `distance` since the last
  // reordering (the first call only records the positions).
  bool moved_far_since_reorder(const ParticleStore<S>& P, S distance) {
    if (reordered_at_.size() != P.size()) {
      reordered_at_ = P.position;
      return false;
    }
    const S limit2 = distance * distance;
    for (std::size_t p = 0; p < P.size(); ++p)
      if ((P.position[p] - reordered_at_[p]).squaredNorm() > limit2) return true;
    return false;
  }
  // The particles were reordered (new k = old order[k], empty: none moved).
  void reordered(const ParticleStore<S>& P, const std::vector<Index>& order) {
    if (!order.empty() && built_at_.size() == order.size()) {
      auto copy = built_at_;
      for (std::size_t k = 0; k < order.size(); ++k) built_at_[k] = copy[order[k]];
    }
    reordered_at_ = P.position;
  }

  // A step moved every particle by at most `max_displacement`.
  void moved(S max_displacement) {
    moved_bound_ += max_displacement;
    motion_.moved += max_displacement;
  }
  // Positions were changed outside the integrator: the skin is checked
  // exactly at the next step, and a new motion epoch begins.
  void moved_outside() {
    moved_bound_ = std::numeric_limits<S>::infinity();
    motion_ = {S(0), motion_.epoch + 1};
  }
  // A bound on how far any particle has moved since motion().epoch began
  // (infinite with an integrator that does not report its moves).
  MotionBound<S> motion() const {
    return ReportsMoves ? motion_ : MotionBound<S>{std::numeric_limits<S>::infinity(), motion_.epoch};
  }

  // Checkpoints: the reference positions and the bound; a restored state
  // begins a new motion epoch.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar(built_at_); ar(reordered_at_); ar(moved_bound_); ar(valid_);
    if constexpr (Archive::loading) motion_ = {S(0), motion_.epoch + 1};
  }
  // Whether the restored reference positions fit `n` particles.
  bool fits(std::size_t n) const { return built_at_.empty() || built_at_.size() == n; }

private:
  Search search_;
  PairList pairs_;
  std::vector<std::uint64_t> bond_keys_;
  Vec3Column<S> built_at_, reordered_at_;
  S moved_bound_ = S(0);
  MotionBound<S> motion_{};
  bool valid_ = false;
};

}  // namespace bdem
