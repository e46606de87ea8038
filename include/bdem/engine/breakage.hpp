#pragma once
// Bond breakage (MODEL.md 2.4): what a bond pass records of the bonds that
// failed (in bond order), the crack record it becomes, the contacts the
// removed bonds free and the masking of their rows (BondStore::kill: the
// rows stand, dead, until the engine compacts the store). A bond whose law
// keeps the pair as a crack face stays in the store (BondStress::crack_face).
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

// What a breaking bond leaves for the crack record (filled in the pass,
// recorded in bond order afterwards).
template <class S>
struct PendingBreak {
  std::size_t bond;
  BondFailure mode;
  Vec3<S> position;
  S normal_strain, shear_strain;
  bool crack_face;  // the row stays: its pair is a crack face (MODEL.md 2.4)
};

template <class S>
class Breakage {
public:
  // The breakages of the step, in bond order (a pass appends to it; a team
  // appends its threads' lists in thread order: the same order).
  std::vector<PendingBreak<S>>& list() { return breaks_; }
  bool empty() const { return breaks_.empty(); }
  // The engine's bond-row version after the last compaction of dead rows
  // (Simulation): what an executor rebuilds for those rows is breakage
  // work (PhaseTimes).
  std::uint64_t rows_removed = 0;
  void clear() { breaks_.clear(); }

  // Records the broken bonds at (step, time) in the store's crack record
  // and frees the contact candidates of the removed ones (a crack face
  // keeps its pair out of the contacts), calling freed(c) with each freed
  // candidate row (ContactStore::release_bond). Returns whether it freed any.
  template <class Bonds, class Freed>
  bool record(Bonds& B, ContactStore<S>& C, const ParticleStore<S>& P, std::uint64_t step, S time,
              Freed&& freed_row) {
    for (const auto& k : breaks_) {
      const std::size_t b = k.bond;
      B.broken.push_back({B.id[b], B.i[b], B.j[b], B.pair[b], k.mode, step, time, k.position,
                          k.normal_strain, k.shear_strain, k.crack_face});
    }
    bool freed = false;
    for (const auto& k : breaks_) {
      if (k.crack_face) continue;
      const Index i = B.i[k.bond], j = B.j[k.bond];
      const S overlap = P.radius[i] + P.radius[j] - (P.position[j] - P.position[i]).norm();
      freed_row(C.release_bond(i, j, overlap));
      freed = true;
    }
    return freed;
  }

  // Masks the rows of the recorded bonds that are not crack faces (they
  // stand, dead, and no pass evaluates them again) and clears the list.
  // Returns whether any row died. No row moves: what executors derived
  // from the rows stands.
  template <class Bonds>
  bool remove(Bonds& B) {
    bool removes = false;
    for (const auto& k : breaks_)
      if (!k.crack_face) {
        B.kill(k.bond);
        removes = true;
      }
    breaks_.clear();
    return removes;
  }

private:
  std::vector<PendingBreak<S>> breaks_;
};

}  // namespace bdem
