#pragma once
// Contact candidates (Verlet list) with their history (MODEL.md 2.4).
// Candidates are the pairs within r_i + r_j + skin at the last rebuild,
// in the neighbour search's row order (i ascending, then j ascending).
// A candidate is a contact while it overlaps and the pair has no intact
// bond; its shear displacement survives rebuilds and is reset when the
// pair separates (the contact disappears). A pair whose bond broke while
// the spheres overlapped (a crushed bond) keeps that overlap as its
// reference: the contact pushes only for further approach, as a plastically
// compacted contact would, instead of springing the crushed overlap back at
// once (which would create energy from nothing).
#include <bdem/core/pair_list.hpp>
#include <bdem/core/vector.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

template <class S>
class ContactStore {
public:
  std::vector<Index> i, j;
  Vec3Column<S> shear_displacement;
  std::vector<std::uint8_t> touching;  // overlapping and not bonded at the last step
  std::vector<std::uint8_t> bonded;    // the pair has an intact bond
  std::vector<S> normal_force;         // last repulsive force magnitude, for output
  std::vector<S> reference_overlap;    // overlap at bond breakage (>= 0), kept as history

  std::size_t size() const { return i.size(); }
  std::size_t active() const { return std::size_t(std::count(touching.begin(), touching.end(), 1)); }

  // Replaces the candidates by `pairs`, carrying the history of pairs that
  // are in both lists. `bond_keys` is the sorted list of intact bond pairs.
  void rebuild(const PairList& pairs, const std::vector<std::uint64_t>& bond_keys) {
    std::vector<Index> ni, nj;
    Vec3Column<S> nus;
    std::vector<std::uint8_t> ntouch, nbond;
    std::vector<S> nref;
    nref.reserve(pairs.size());
    ni.reserve(pairs.size());
    nj.reserve(pairs.size());
    nus.reserve(pairs.size());
    std::size_t old = 0;
    for (std::size_t a = 0; a < pairs.rows(); ++a) {
      for (Index k = pairs.offsets[a]; k < pairs.offsets[a + 1]; ++k) {
        const Index b = pairs.neighbours[k];
        const std::uint64_t key = pair_key(Index(a), b);
        while (old < size() && pair_key(i[old], j[old]) < key) ++old;
        const bool kept = old < size() && pair_key(i[old], j[old]) == key;
        ni.push_back(Index(a));
        nj.push_back(b);
        nus.push_back(kept ? shear_displacement[old] : Vec3<S>::Zero());
        ntouch.push_back(kept ? touching[old] : 0);
        nref.push_back(kept && old < reference_overlap.size() ? reference_overlap[old] : S(0));
        nbond.push_back(std::binary_search(bond_keys.begin(), bond_keys.end(), key) ? 1 : 0);
      }
    }
    i.swap(ni);
    j.swap(nj);
    shear_displacement.swap(nus);
    touching.swap(ntouch);
    bonded.swap(nbond);
    reference_overlap.swap(nref);
    normal_force.assign(size(), S(0));
  }

  // The bond of pair (a, b), a < b, broke: the pair may now be in contact;
  // `overlap` (> 0 for a crushed bond) becomes its reference overlap.
  // Returns the pair's candidate row (size() when it is no candidate).
  std::size_t release_bond(Index a, Index b, S overlap = S(0)) {
    const std::uint64_t key = pair_key(a, b);
    auto lo = std::lower_bound(i.begin(), i.end(), a);
    for (auto k = std::size_t(lo - i.begin()); k < size() && i[k] == a; ++k)
      if (pair_key(i[k], j[k]) == key) {
        bonded[k] = 0;
        if (reference_overlap.size() != size()) reference_overlap.resize(size(), S(0));
        reference_overlap[k] = std::max(S(0), overlap);
        return k;
      }
    return size();
  }

  // Renames particle indices after a particle permutation (new k = old
  // order[k]) and restores the row order; the history of each pair is kept
  // (a swapped pair's shear displacement changes sign: it is that of j
  // relative to i).
  void renumber(const std::vector<Index>& order) {
    std::vector<Index> new_index(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = Index(k);
    for (std::size_t c = 0; c < size(); ++c) {
      Index a = new_index[i[c]], b = new_index[j[c]];
      if (a > b) {
        std::swap(a, b);
        shear_displacement[c] = -shear_displacement[c];
      }
      i[c] = a;
      j[c] = b;
    }
    std::vector<std::size_t> rows(size());
    for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = k;
    std::sort(rows.begin(), rows.end(),
              [&](std::size_t x, std::size_t y) { return pair_key(i[x], j[x]) < pair_key(i[y], j[y]); });
    auto apply = [&](auto& column) {
      auto copy = column;
      for (std::size_t k = 0; k < rows.size(); ++k) column[k] = copy[rows[k]];
    };
    if (reference_overlap.size() != size()) reference_overlap.resize(size(), S(0));
    apply(i); apply(j); apply(shear_displacement); apply(touching); apply(bonded); apply(normal_force);
    apply(reference_overlap);
  }

  // Checkpoints (io/checkpoint.hpp): every column, in a fixed order.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar(i); ar(j); ar(shear_displacement); ar(touching); ar(bonded); ar(normal_force);
    ar(reference_overlap);
  }

  static std::uint64_t pair_key(Index a, Index b) {
    return (std::uint64_t(a) << 32) | std::uint64_t(b);
  }
};

}  // namespace bdem
