#pragma once
// Pairs {i, j} as compressed rows: for each i, the j > i in ascending
// order. What a neighbour search returns (search/concepts.hpp) and what the
// contact store rebuilds its candidates from (core/contacts.hpp).
#include <bdem/core/vector.hpp>

#include <cstddef>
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

}  // namespace bdem
