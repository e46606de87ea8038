#pragma once
// Contract of the neighbour-search policies (DESIGN.md, Shape).
//
// A search finds every unordered pair {i, j} with
//     |x_j - x_i| <= scale * (r_i + r_j) + margin
// (within_range below, the single predicate every backend uses), and
// returns it as compressed rows: for each i, the j > i in ascending order.
// Bonding (Eq. 1) uses scale = 1 + gamma, margin = 0; contact candidates
// use scale = 1, margin = Verlet skin.
#include <bdem/core/vector.hpp>

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace bdem {

struct PairList {
  std::vector<Index> offsets{0};  // row i is neighbours[offsets[i] .. offsets[i+1])
  std::vector<Index> neighbours;  // j > i, ascending within a row

  std::size_t rows() const { return offsets.size() - 1; }
  std::size_t size() const { return neighbours.size(); }
  void clear() {
    offsets.assign(1, 0);
    neighbours.clear();
  }
  friend bool operator==(const PairList&, const PairList&) = default;
};

template <class S>
inline bool within_range(const Vec3<S>& xi, const Vec3<S>& xj, S ri, S rj, S scale, S margin) {
  const S reach = scale * (ri + rj) + margin;
  return (xj - xi).squaredNorm() <= reach * reach;
}

template <class N>
concept NeighbourSearch =
    std::default_initializable<N> && requires { typename N::Scalar; } &&
    requires(N& search, std::span<const Vec3<typename N::Scalar>> x,
             std::span<const typename N::Scalar> r, typename N::Scalar scale,
             typename N::Scalar margin, PairList& out) {
      search.find_pairs(x, r, scale, margin, out);
    };

}  // namespace bdem
