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

#if defined(__SSE2__)
#include <emmintrin.h>
#define BDEM_HAS_PAIR_KINEMATICS_X2 1
#endif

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


#if defined(BDEM_HAS_PAIR_KINEMATICS_X2)
// Two pairs at once, one per SSE2 lane: pair_frame() and
// advance_shear_displacement() for pair a (lane 0) and pair b (lane 1),
// with the same IEEE operations in the same order per lane, and the
// branches of the scalar code as exact selects, so each result is
// bit-identical to the scalar calls. Halves the instruction count and the
// divisions/square roots of the kinematics.
struct PairInput {
  const Vec3<double>* xi;
  const Vec3<double>* xj;
  const Vec3<double>* vi;
  const Vec3<double>* vj;
  const Vec3<double>* wi;
  const Vec3<double>* wj;
  double fraction_i;
};

namespace detail {
struct Lanes {
  __m128d v;
};
inline Lanes operator+(Lanes a, Lanes b) { return {_mm_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) { return {_mm_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) { return {_mm_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) { return {_mm_div_pd(a.v, b.v)}; }
inline Lanes lanes(double a, double b) { return {_mm_set_pd(b, a)}; }
inline Lanes broadcast(double a) { return {_mm_set1_pd(a)}; }
inline Lanes lanes_sqrt(Lanes a) { return {_mm_sqrt_pd(a.v)}; }
// mask ? a : b, lane by lane, bit for bit.
inline Lanes select(__m128d mask, Lanes a, Lanes b) {
  return {_mm_or_pd(_mm_and_pd(mask, a.v), _mm_andnot_pd(mask, b.v))};
}
inline void store(Lanes a, double& lane0, double& lane1) {
  _mm_storel_pd(&lane0, a.v);
  _mm_storeh_pd(&lane1, a.v);
}
}  // namespace detail

inline void pair_kinematics_x2(const PairInput& a, const PairInput& b, double dt,
                               PairFrame<double>& fa, PairFrame<double>& fb, Vec3<double>& ua,
                               Vec3<double>& ub) {
  using detail::Lanes;
  using detail::lanes;
  auto load = [](const Vec3<double>* p, const Vec3<double>* q, int k) { return lanes((*p)[k], (*q)[k]); };
  const Lanes d0 = load(a.xj, b.xj, 0) - load(a.xi, b.xi, 0);
  const Lanes d1 = load(a.xj, b.xj, 1) - load(a.xi, b.xi, 1);
  const Lanes d2 = load(a.xj, b.xj, 2) - load(a.xi, b.xi, 2);
  const Lanes dist = detail::lanes_sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  const Lanes n0 = d0 / dist, n1 = d1 / dist, n2 = d2 / dist;
  const Lanes fi = lanes(a.fraction_i, b.fraction_i);
  const Lanes fj = fi - detail::broadcast(1.0);
  const Lanes ai0 = fi * d0, ai1 = fi * d1, ai2 = fi * d2;
  const Lanes aj0 = fj * d0, aj1 = fj * d1, aj2 = fj * d2;
  const Lanes wi0 = load(a.wi, b.wi, 0), wi1 = load(a.wi, b.wi, 1), wi2 = load(a.wi, b.wi, 2);
  const Lanes wj0 = load(a.wj, b.wj, 0), wj1 = load(a.wj, b.wj, 1), wj2 = load(a.wj, b.wj, 2);
  const Lanes cj0 = wj1 * aj2 - wj2 * aj1, cj1 = wj2 * aj0 - wj0 * aj2, cj2 = wj0 * aj1 - wj1 * aj0;
  const Lanes ci0 = wi1 * ai2 - wi2 * ai1, ci1 = wi2 * ai0 - wi0 * ai2, ci2 = wi0 * ai1 - wi1 * ai0;
  const Lanes r0 = (load(a.vj, b.vj, 0) + cj0) - (load(a.vi, b.vi, 0) + ci0);
  const Lanes r1 = (load(a.vj, b.vj, 1) + cj1) - (load(a.vi, b.vi, 1) + ci1);
  const Lanes r2 = (load(a.vj, b.vj, 2) + cj2) - (load(a.vi, b.vi, 2) + ci2);
  // Shear displacement (advance_shear_displacement, both branches taken).
  const Lanes u0 = lanes(ua[0], ub[0]), u1 = lanes(ua[1], ub[1]), u2 = lanes(ua[2], ub[2]);
  const Lanes length2 = u0 * u0 + u1 * u1 + u2 * u2;
  const Lanes un = u0 * n0 + u1 * n1 + u2 * n2;
  Lanes t0 = u0 - un * n0, t1 = u1 - un * n1, t2 = u2 - un * n2;
  const Lanes s0 = wi0 + wj0, s1 = wi1 + wj1, s2 = wi2 + wj2;
  const Lanes twist = detail::broadcast(0.5) * (s0 * n0 + s1 * n1 + s2 * n2) * detail::broadcast(dt);
  const Lanes c0 = n1 * t2 - n2 * t1, c1 = n2 * t0 - n0 * t2, c2 = n0 * t1 - n1 * t0;
  t0 = t0 + twist * c0;
  t1 = t1 + twist * c1;
  t2 = t2 + twist * c2;
  const Lanes tt = t0 * t0 + t1 * t1 + t2 * t2;
  const __m128d rescale = _mm_cmpgt_pd(tt.v, _mm_setzero_pd());
  const Lanes scale = detail::lanes_sqrt(length2 / tt);  // unused lanes may be inf/NaN
  t0 = detail::select(rescale, t0 * scale, t0);
  t1 = detail::select(rescale, t1 * scale, t1);
  t2 = detail::select(rescale, t2 * scale, t2);
  const __m128d rotate = _mm_cmpgt_pd(length2.v, _mm_setzero_pd());
  const Lanes p0 = detail::select(rotate, t0, u0), p1 = detail::select(rotate, t1, u1),
              p2 = detail::select(rotate, t2, u2);
  const Lanes vn = r0 * n0 + r1 * n1 + r2 * n2;
  const Lanes h = detail::broadcast(dt);
  const Lanes q0 = p0 + (r0 - vn * n0) * h, q1 = p1 + (r1 - vn * n1) * h, q2 = p2 + (r2 - vn * n2) * h;
  detail::store(dist, fa.distance, fb.distance);
  detail::store(n0, fa.normal[0], fb.normal[0]);
  detail::store(n1, fa.normal[1], fb.normal[1]);
  detail::store(n2, fa.normal[2], fb.normal[2]);
  detail::store(ai0, fa.arm_i[0], fb.arm_i[0]);
  detail::store(ai1, fa.arm_i[1], fb.arm_i[1]);
  detail::store(ai2, fa.arm_i[2], fb.arm_i[2]);
  detail::store(aj0, fa.arm_j[0], fb.arm_j[0]);
  detail::store(aj1, fa.arm_j[1], fb.arm_j[1]);
  detail::store(aj2, fa.arm_j[2], fb.arm_j[2]);
  detail::store(r0, fa.relative_velocity[0], fb.relative_velocity[0]);
  detail::store(r1, fa.relative_velocity[1], fb.relative_velocity[1]);
  detail::store(r2, fa.relative_velocity[2], fb.relative_velocity[2]);
  detail::store(q0, ua[0], ub[0]);
  detail::store(q1, ua[1], ub[1]);
  detail::store(q2, ua[2], ub[2]);
}
#endif

}  // namespace bdem
