#pragma once
// Per-interaction results for a two-pass force executor (parallel/): the
// force on j and the torques on i and j of each bond or contact, written
// by the pass and gathered per particle afterwards.
#include <bdem/core/vector.hpp>

#include <cstddef>

#if defined(__GNUC__)
#define BDEM_FLATTEN [[gnu::flatten]]
#else
#define BDEM_FLATTEN
#endif

namespace bdem {

template <class S>
struct ForceRows {
  Vec3<S>* force = nullptr;
  Vec3<S>* torque_i = nullptr;
  Vec3<S>* torque_j = nullptr;
};

template <class S>
struct ForceColumns {
  Vec3Column<S> force, torque_i, torque_j;
  void resize(std::size_t n) {
    force.resize(n);
    torque_i.resize(n);
    torque_j.resize(n);
  }
  ForceRows<S> rows() { return {force.data(), torque_i.data(), torque_j.data()}; }
};

}  // namespace bdem
