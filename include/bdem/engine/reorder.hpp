#pragma once
// Spatial orders of particles (locality, docs/PERFORMANCE.md): sorting
// particles along a space-filling curve puts neighbours close in memory, so
// the gathers of the bond and contact loops hit cache lines that the
// previous interactions already loaded. Keys are computed on a 2^21 grid
// per axis over the bounding cube of the positions.
//   Morton (Z-order): bit interleaving; cheap, with jumps between octants.
//   Hilbert: Skilling's transform ("Programming the Hilbert curve", AIP
//   Conf. Proc. 707, 2004); consecutive cells are always face neighbours.
#include <bdem/core/vector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

namespace bdem {

enum class SpaceFillingCurve : std::uint8_t { morton = 0, hilbert = 1 };

inline const char* to_string(SpaceFillingCurve c) {
  return c == SpaceFillingCurve::morton ? "morton" : "hilbert";
}

namespace detail {

inline constexpr int curve_bits = 21;

inline std::uint64_t spread_bits(std::uint32_t c) {  // bit k -> bit 3k
  std::uint64_t v = c & 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

inline std::uint64_t morton3(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spread_bits(x) << 2 | spread_bits(y) << 1 | spread_bits(z);
}

// Skilling's AxesToTranspose for 3 axes of `curve_bits` bits, then the
// transposed bits read out most significant first.
inline std::uint64_t hilbert3(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t M = 1u << (curve_bits - 1);
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & Q) {
        X[0] ^= P;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & P;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  return morton3(X[0], X[1], X[2]);
}

}  // namespace detail

// Curve key of every position (2^21 cells per axis over the bounding cube).
template <class S>
std::vector<std::uint64_t> curve_keys(std::span<const Vec3<S>> x, SpaceFillingCurve curve) {
  std::vector<std::uint64_t> keys(x.size());
  if (x.empty()) return keys;
  Vec3<S> lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const S extent = (hi - lo).maxCoeff();
  const S cells = S((1u << detail::curve_bits) - 1);
  const S scale = extent > S(0) ? cells / extent : S(0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const S q = (x[k][a] - lo[a]) * scale;
      c[a] = q <= S(0) ? 0u : (q >= cells ? std::uint32_t(cells) : std::uint32_t(q));
    }
    keys[k] = curve == SpaceFillingCurve::morton ? detail::morton3(c[0], c[1], c[2])
                                                 : detail::hilbert3(c[0], c[1], c[2]);
  }
  return keys;
}

// The permutation that sorts positions along the curve: new index k holds
// old index order[k] (ties keep the old order, so the result is unique).
template <class S>
std::vector<Index> spatial_order(std::span<const Vec3<S>> x,
                                 SpaceFillingCurve curve = SpaceFillingCurve::hilbert) {
  const auto keys = curve_keys(x, curve);
  std::vector<Index> order(x.size());
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  return order;
}

// new_index[old] = new, the inverse of an order.
inline std::vector<Index> inverse_order(const std::vector<Index>& order) {
  std::vector<Index> inverse(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) inverse[order[k]] = Index(k);
  return inverse;
}

}  // namespace bdem
