#pragma once
// Small fixed-size vector math: Eigen's 3-vectors, scalar type as parameter.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace bdem {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

// One column of 3-vectors in a structure-of-arrays store. Eigen's fixed
// 3-vectors have no alignment requirement, so std::vector is fine.
template <class S>
using Vec3Column = std::vector<Vec3<S>>;

using Index = std::uint32_t;
using PhaseId = std::uint16_t;

template <class S>
inline constexpr S pi = S(3.14159265358979323846264338327950288);

}  // namespace bdem
