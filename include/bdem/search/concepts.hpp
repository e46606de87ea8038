#pragma once
// Contract of the neighbour-search policies (DESIGN.md, Shape).
//
// A search finds every unordered pair {i, j} with
//     |x_j - x_i| <= scale * (r_i + r_j) + margin
// (within_range below, the single predicate every backend uses), and
// returns it as compressed rows: for each i, the j > i in ascending order.
// Bonding (Eq. 1) uses scale = 1 + gamma, margin = 0; contact candidates
// use scale = 1, margin = Verlet skin. The rows are a PairList
// (core/pair_list.hpp, where the contact store reads them).
#include <bdem/core/pair_list.hpp>
#include <bdem/core/vector.hpp>

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace bdem {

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
