#pragma once
// Kinematics of one interacting pair (bond or contact), MODEL.md 2.2:
// normal, contact point, relative tangential velocity at the contact point
// (both spins included) and the objective update of the shear
// displacement u_s: it is kept tangent to the current normal (projected
// and rescaled to its old length, i.e. rotated with the normal), turned with
// the mean spin about the normal (twist), then incremented by v_t dt, as in
// PFC and YADE (Smilauer et al., Yade documentation, "ScGeom"). A rigid-body motion therefore leaves |u_s| unchanged and
// adds nothing to it.
#include <bdem/core/vector.hpp>

#include <cmath>

namespace bdem {

template <class S>
struct PairFrame {
  Vec3<S> normal;      // unit, from i to j
  S distance;          // |x_j - x_i|
  Vec3<S> arm_i;       // contact point - x_i
  Vec3<S> arm_j;       // contact point - x_j
  Vec3<S> relative_velocity;  // of j with respect to i at the contact point
};

// `fraction_i` places the contact point at x_i + fraction_i * d.
template <class S>
inline PairFrame<S> pair_frame(const Vec3<S>& xi, const Vec3<S>& xj, const Vec3<S>& vi,
                               const Vec3<S>& vj, const Vec3<S>& wi, const Vec3<S>& wj,
                               S fraction_i) {
  PairFrame<S> f;
  const Vec3<S> d = xj - xi;
  f.distance = d.norm();
  f.normal = d / f.distance;
  f.arm_i = fraction_i * d;
  f.arm_j = (fraction_i - S(1)) * d;
  f.relative_velocity = (vj + wj.cross(f.arm_j)) - (vi + wi.cross(f.arm_i));
  return f;
}

template <class S>
inline void advance_shear_displacement(Vec3<S>& u_s, const PairFrame<S>& f, const Vec3<S>& wi,
                                       const Vec3<S>& wj, S dt) {
  const Vec3<S>& n = f.normal;
  const S length2 = u_s.squaredNorm();
  if (length2 > S(0)) {
    // Rotate with the normal (drop the normal component) and twist with
    // the mean spin about it (first-order rotation n x t), then restore
    // the length: a rotation never changes |u_s|. Per step the direction
    // error is second order in the rotation angle, which is ~1e-8 rad in
    // quasi-static runs.
    Vec3<S> t = u_s - u_s.dot(n) * n;
    t += (S(0.5) * (wi + wj).dot(n) * dt) * n.cross(t);
    const S t2 = t.squaredNorm();
    if (t2 > S(0)) t *= std::sqrt(length2 / t2);
    u_s = t;
  }
  const Vec3<S>& v = f.relative_velocity;
  u_s += (v - v.dot(n) * n) * dt;
}

}  // namespace bdem
