#pragma once
// Critical time step of the explicit scheme (MODEL.md 3):
//     dt_crit = min_i min( sqrt(m_i / K_i), sqrt(I_i / R_i) ),
// K_i: sum of the translational stiffnesses acting on i (max of normal and
// shear per interaction), R_i: sum of k_s a_i^2 (rotational stiffness).
// For leapfrog the exact limit of a single pair is 2 / omega_max; by
// Gershgorin omega_max^2 <= 2 K_i / m_i, so this estimate is conservative
// by at least sqrt(2); the step used is safety * dt_crit.
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace bdem {

template <class S>
S critical_time_step(const ParticleStore<S>& p, const std::vector<S>& translational,
                     const std::vector<S>& rotational) {
  S dt = std::numeric_limits<S>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (translational[i] > S(0)) dt = std::min(dt, std::sqrt(p.mass[i] / translational[i]));
    if (rotational[i] > S(0)) dt = std::min(dt, std::sqrt(p.inertia[i] / rotational[i]));
  }
  return dt;
}

}  // namespace bdem
