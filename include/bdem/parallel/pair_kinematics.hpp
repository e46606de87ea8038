#pragma once
// Kinematics of one interacting pair (bond or contact), MODEL.md 2.2:
// normal, contact point, relative tangential velocity at the contact point
// (both spins included) and the objective update of the shear
// displacement u_s: it is kept tangent to the current normal (projected
// and rescaled to its old length, i.e. rotated with the normal), turned with
// the mean spin about the normal (twist), then incremented by v_t dt, as in
// PFC and YADE (Smilauer et al., Yade documentation, "ScGeom"). A rigid-body motion therefore leaves |u_s| unchanged and
// adds nothing to it.
#include <bdem/parallel/lanes.hpp>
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
//
// Written component by component: the same operations, in the same order,
// as the Eigen expressions they replace (Eigen evaluates a 3-vector dot as
// (x0 y0 + x1 y1) + x2 y2, so results are bit-identical), without the
// shuffles of Eigen's 2+1 packet split of 3-vectors under SSE2.
template <class S>
inline PairFrame<S> pair_frame(const Vec3<S>& xi, const Vec3<S>& xj, const Vec3<S>& vi,
                               const Vec3<S>& vj, const Vec3<S>& wi, const Vec3<S>& wj,
                               S fraction_i) {
  PairFrame<S> f;
  const S d0 = xj[0] - xi[0], d1 = xj[1] - xi[1], d2 = xj[2] - xi[2];
  const S dist = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  f.distance = dist;
  f.normal = Vec3<S>(d0 / dist, d1 / dist, d2 / dist);
  const S fj = fraction_i - S(1);
  const S ai0 = fraction_i * d0, ai1 = fraction_i * d1, ai2 = fraction_i * d2;
  const S aj0 = fj * d0, aj1 = fj * d1, aj2 = fj * d2;
  f.arm_i = Vec3<S>(ai0, ai1, ai2);
  f.arm_j = Vec3<S>(aj0, aj1, aj2);
  // (v_j + w_j x arm_j) - (v_i + w_i x arm_i)
  const S cj0 = wj[1] * aj2 - wj[2] * aj1, cj1 = wj[2] * aj0 - wj[0] * aj2,
          cj2 = wj[0] * aj1 - wj[1] * aj0;
  const S ci0 = wi[1] * ai2 - wi[2] * ai1, ci1 = wi[2] * ai0 - wi[0] * ai2,
          ci2 = wi[0] * ai1 - wi[1] * ai0;
  f.relative_velocity =
      Vec3<S>((vj[0] + cj0) - (vi[0] + ci0), (vj[1] + cj1) - (vi[1] + ci1), (vj[2] + cj2) - (vi[2] + ci2));
  return f;
}

template <class S>
inline void advance_shear_displacement(Vec3<S>& u_s, const PairFrame<S>& f, const Vec3<S>& wi,
                                       const Vec3<S>& wj, S dt) {
  const S n0 = f.normal[0], n1 = f.normal[1], n2 = f.normal[2];
  S u0 = u_s[0], u1 = u_s[1], u2 = u_s[2];
  const S length2 = u0 * u0 + u1 * u1 + u2 * u2;
  if (length2 > S(0)) {
    // Rotate with the normal (drop the normal component) and twist with
    // the mean spin about it (first-order rotation n x t), then restore
    // the length: a rotation never changes |u_s|. Per step the direction
    // error is second order in the rotation angle, which is ~1e-8 rad in
    // quasi-static runs.
    const S un = u0 * n0 + u1 * n1 + u2 * n2;
    S t0 = u0 - un * n0, t1 = u1 - un * n1, t2 = u2 - un * n2;
    const S s0 = wi[0] + wj[0], s1 = wi[1] + wj[1], s2 = wi[2] + wj[2];
    const S twist = S(0.5) * (s0 * n0 + s1 * n1 + s2 * n2) * dt;
    const S c0 = n1 * t2 - n2 * t1, c1 = n2 * t0 - n0 * t2, c2 = n0 * t1 - n1 * t0;
    t0 += twist * c0;
    t1 += twist * c1;
    t2 += twist * c2;
    const S tt = t0 * t0 + t1 * t1 + t2 * t2;
    if (tt > S(0)) {
      const S scale = std::sqrt(length2 / tt);
      t0 *= scale;
      t1 *= scale;
      t2 *= scale;
    }
    u0 = t0;
    u1 = t1;
    u2 = t2;
  }
  const Vec3<S>& v = f.relative_velocity;
  const S vn = v[0] * n0 + v[1] * n1 + v[2] * n2;
  u_s = Vec3<S>(u0 + (v[0] - vn * n0) * dt, u1 + (v[1] - vn * n1) * dt, u2 + (v[2] - vn * n2) * dt);
}


#if defined(BDEM_HAS_LANES)
// W = L::width pairs at once, one per lane (parallel/lanes.hpp): pair_frame()
// and advance_shear_displacement() for pair l in lane l, with the same IEEE
// operations in the same order per lane and the branches of the scalar code
// as exact selects, so each result is bit-identical to the scalar calls.
// Cuts the instruction count and the divisions / square roots by W.
struct PairInput {
  const Vec3<double>* xi;
  const Vec3<double>* xj;
  const Vec3<double>* vi;
  const Vec3<double>* vj;
  const Vec3<double>* wi;
  const Vec3<double>* wj;
};

// The Lanes templates are only ever inlined into the kernels of their own
// target (BDEM_LANES_KERNEL), so the ABI GCC warns about is never used.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
template <class L>
struct PairFrameLanes {
  L normal[3];
  L distance;
  L arm_i[3];
  L arm_j[3];
  L relative_velocity[3];
};

// `u` holds the shear displacements of the W pairs (component k in u[k]).
// (Results by reference: returning 32- or 64-byte vectors from a function
// compiled for the default target would change the ABI.)
template <class L>
inline void pair_kinematics_lanes(const PairInput (&in)[L::width], const L& fi, double dt,
                                  L (&u)[3], PairFrameLanes<L>& f) {
  auto load = [&](const Vec3<double>* PairInput::*field, int k) {
    return L::make([&](int l) { return (*(in[l].*field))[k]; });
  };
  L d[3];
  for (int k = 0; k < 3; ++k) d[k] = load(&PairInput::xj, k) - load(&PairInput::xi, k);
  const L dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  f.distance = dist;
  for (int k = 0; k < 3; ++k) f.normal[k] = d[k] / dist;
  const L fj = fi - L::broadcast(1.0);
  L ai[3], aj[3], wi[3], wj[3];
  for (int k = 0; k < 3; ++k) {
    ai[k] = fi * d[k];
    aj[k] = fj * d[k];
    wi[k] = load(&PairInput::wi, k);
    wj[k] = load(&PairInput::wj, k);
    f.arm_i[k] = ai[k];
    f.arm_j[k] = aj[k];
  }
  // (v_j + w_j x arm_j) - (v_i + w_i x arm_i)
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const L cj = wj[k1] * aj[k2] - wj[k2] * aj[k1];
    const L ci = wi[k1] * ai[k2] - wi[k2] * ai[k1];
    f.relative_velocity[k] = (load(&PairInput::vj, k) + cj) - (load(&PairInput::vi, k) + ci);
  }
  const L* const n = f.normal;
  const L* const r = f.relative_velocity;
  // Shear displacement (advance_shear_displacement, both branches taken).
  const L length2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const L un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
  L t[3];
  for (int k = 0; k < 3; ++k) t[k] = u[k] - un * n[k];
  const L s0 = wi[0] + wj[0], s1 = wi[1] + wj[1], s2 = wi[2] + wj[2];
  const L twist = L::broadcast(0.5) * (s0 * n[0] + s1 * n[1] + s2 * n[2]) * L::broadcast(dt);
  const L c0 = n[1] * t[2] - n[2] * t[1], c1 = n[2] * t[0] - n[0] * t[2],
          c2 = n[0] * t[1] - n[1] * t[0];
  t[0] = t[0] + twist * c0;
  t[1] = t[1] + twist * c1;
  t[2] = t[2] + twist * c2;
  const L tt = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
  const auto rescale = positive(tt);
  const L scale = sqrt(length2 / tt);  // unused lanes may be inf/NaN
  const auto rotate = positive(length2);
  const L vn = r[0] * n[0] + r[1] * n[1] + r[2] * n[2];
  const L h = L::broadcast(dt);
  for (int k = 0; k < 3; ++k) {
    const L p = select(rotate, select(rescale, t[k] * scale, t[k]), u[k]);
    u[k] = p + (r[k] - vn * n[k]) * h;
  }
}
#pragma GCC diagnostic pop
#endif

}  // namespace bdem
