#pragma once
// Brute-force O(N^2) neighbour search: the oracle of every other backend.
#include <bdem/core/error.hpp>
#include <bdem/search/concepts.hpp>

namespace bdem {

template <class S = double>
struct BruteForceSearch {
  using Scalar = S;

  void find_pairs(std::span<const Vec3<S>> x, std::span<const S> r, S scale, S margin,
                  PairList& out) const {
    require(x.size() == r.size(), "radius count", r.size(), "must equal the position count");
    out.clear();
    out.offsets.reserve(x.size() + 1);
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t j = i + 1; j < x.size(); ++j)
        if (within_range(x[i], x[j], r[i], r[j], scale, margin))
          out.neighbours.push_back(Index(j));
      out.offsets.push_back(Index(out.neighbours.size()));
    }
  }
};

}  // namespace bdem
