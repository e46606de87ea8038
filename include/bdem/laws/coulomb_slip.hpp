#pragma once
// Coulomb limit on a tangential spring, shared by the contact laws
// (MODEL.md 2.4): trial force F_t = -k_t u_s; if |F_t| > mu F_n the shear
// displacement is scaled back onto the cone and the slip dissipates
// mu F_n times the slip distance.
#include <bdem/laws/concepts.hpp>

#include <cmath>

namespace bdem {

template <class S>
inline void coulomb_tangential(S k_t, S friction, ContactForce<S>& out, Vec3<S>& u_s) {
  const S limit = friction * out.normal;
  const S trial = k_t * u_s.norm();
  if (trial > limit) {
    const S keep = trial > S(0) ? limit / trial : S(0);
    const S slip = (S(1) - keep) * u_s.norm();
    u_s *= keep;
    out.slip_work = limit * slip;
  }
  out.tangential = -k_t * u_s;
  out.stored_energy += S(0.5) * k_t * u_s.squaredNorm();
}

}  // namespace bdem
