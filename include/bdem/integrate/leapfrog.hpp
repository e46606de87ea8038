#pragma once
// Leapfrog (central difference, MODEL.md 3) for spheres: velocities and
// spins live at half steps, positions at full steps,
//     v(t + dt/2) = v(t - dt/2) + dt F(t) / m,   x(t + dt) = x(t) + dt v(t + dt/2),
// the same for spins with the scalar inertia of a sphere. Local
// non-viscous (Cundall) damping reduces each force and torque component by
// alpha_d |F_k| against the sign of its velocity component; it is
// frame-dependent by design and acts only on the resultant.
//
// Parallel over particles (core/parallel.hpp): each particle's update is
// independent; the energy sums are taken over fixed blocks, so the report
// is bit-identical for any thread count, and a loop too small to share
// runs without entering OpenMP.
#include <bdem/core/parallel.hpp>
#include <bdem/integrate/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace bdem {

namespace detail {
template <class S>
inline S cundall(S f, S v, S alpha) {
  return v > S(0) ? f - alpha * std::abs(f) : (v < S(0) ? f + alpha * std::abs(f) : f);
}

// cundall(f, v + q / m, alpha) with q = dt f / 2, m > 0, bit for bit, but
// without the division and without a branch on the sign of the velocity
// (a coin toss the branch predictor loses half the time): sign(v + q/m) =
// sign(m v + q), and the computed m v + q is off by at most
// 2 eps (|m v| + |q|), so beyond 4 eps (|m v| + |q|) its sign is the one the
// division gives; f - copysign(a|f|, .) is f - a|f| or exactly f + a|f|.
// Inside the band of doubt (never in practice) the division decides.
template <class S>
inline S cundall_estimate(S f, S v, S q, S m, S alpha) {
  const S mv = m * v;
  const S a = mv + q;
  const S doubt = S(4) * std::numeric_limits<S>::epsilon() * (std::abs(mv) + std::abs(q));
  if (std::abs(a) <= doubt) [[unlikely]]
    return cundall(f, v + q / m, alpha);
  return f - std::copysign(alpha * std::abs(f), a);
}
}  // namespace detail

template <class S = double>
struct Leapfrog {
  using Scalar = S;
  // StepReport::max_displacement bounds every particle's move of the step
  // (the engine then skips the Verlet-skin scan while the sum stays small).
  static constexpr bool reports_max_displacement = true;
  // Below this many particles per thread the update runs on one thread.
  static constexpr std::size_t parallel_min_particles = 1024;

  static StepReport<S> advance(ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set) {
    const std::size_t n = p.size();
    std::vector<S> partial(4 * block_count(n), S(0));
    for_blocks(n, team_size(n, parallel_min_particles), [&](std::size_t k, std::size_t b0, std::size_t b1) {
      advance_block(p, dt, set, b0, b1, &partial[4 * k]);
    });
    return reduce(partial.data(), block_count(n));
  }

  // The update of particles [b0, b1) (one block of core/parallel.hpp);
  // writes the block's kinetic energy, damping work, gravity work and
  // largest squared move to partial[0..3]. An engine that runs its own
  // team calls this per block and reduce() after; advance() does both.
  static void advance_block(ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set,
                            std::size_t b0, std::size_t b1, S* partial) {
    const S alpha = set.local_damping;
    Vec3<S>* const force = p.force.data();
    Vec3<S>* const torque = p.torque.data();
    Vec3<S>* const velocity = p.velocity.data();
    Vec3<S>* const spin = p.spin.data();
    Vec3<S>* const position = p.position.data();
    const S* const mass = p.mass.data();
    const S* const inertia = p.inertia.data();
    S kinetic = 0, damping = 0, gravity = 0, max_move2 = 0;
    std::size_t i = b0;
#if defined(__SSE2__)
    if constexpr (std::is_same_v<S, double>) {
      // Two particles per SSE2 lane pair: the same operations per particle,
      // the sums taken particle by particle in order (bit-identical).
      const __m128d sign = _mm_set1_pd(-0.0);
      const __m128d half = _mm_set1_pd(0.5), vdt = _mm_set1_pd(dt), half_dt = _mm_set1_pd(S(0.5) * dt);
      const __m128d valpha = _mm_set1_pd(alpha), four_eps = _mm_set1_pd(S(4) * std::numeric_limits<S>::epsilon());
      auto lanes = [](double a, double b) { return _mm_set_pd(b, a); };
      auto damp = [&](__m128d f0, __m128d v, __m128d m) {
        const __m128d q = _mm_mul_pd(half_dt, f0);
        const __m128d mv = _mm_mul_pd(m, v);
        const __m128d a = _mm_add_pd(mv, q);
        const __m128d doubt =
            _mm_mul_pd(four_eps, _mm_add_pd(_mm_andnot_pd(sign, mv), _mm_andnot_pd(sign, q)));
        const __m128d mag = _mm_mul_pd(valpha, _mm_andnot_pd(sign, f0));
        __m128d r = _mm_sub_pd(f0, _mm_or_pd(mag, _mm_and_pd(sign, a)));
        const int unsure = _mm_movemask_pd(_mm_cmple_pd(_mm_andnot_pd(sign, a), doubt));
        if (unsure) [[unlikely]] {
          alignas(16) double rr[2], ff[2], vv[2], qq[2], mm[2];
          _mm_store_pd(rr, r);
          _mm_store_pd(ff, f0);
          _mm_store_pd(vv, v);
          _mm_store_pd(qq, q);
          _mm_store_pd(mm, m);
          for (int l = 0; l < 2; ++l)
            if (unsure & (1 << l)) rr[l] = detail::cundall(ff[l], vv[l] + qq[l] / mm[l], alpha);
          r = _mm_load_pd(rr);
        }
        return r;
      };
      auto dot = [](const __m128d* a, const __m128d* b) {
        return _mm_add_pd(_mm_add_pd(_mm_mul_pd(a[0], b[0]), _mm_mul_pd(a[1], b[1])), _mm_mul_pd(a[2], b[2]));
      };
      for (; i + 1 < b1; i += 2) {
        const std::size_t j = i + 1;
        const __m128d m = lanes(mass[i], mass[j]), I = lanes(inertia[i], inertia[j]);
        __m128d F[3], f[3], T[3], t[3], vo[3], wo[3], vn[3], wn[3], vm[3], wm[3], g[3];
        for (int c = 0; c < 3; ++c) {
          g[c] = _mm_mul_pd(m, _mm_set1_pd(set.gravity[c]));
          F[c] = _mm_add_pd(lanes(force[i][c], force[j][c]), g[c]);
          f[c] = F[c];
          T[c] = lanes(torque[i][c], torque[j][c]);
          t[c] = T[c];
          vo[c] = lanes(velocity[i][c], velocity[j][c]);
          wo[c] = lanes(spin[i][c], spin[j][c]);
        }
        if (alpha > S(0))
          for (int c = 0; c < 3; ++c) {
            f[c] = damp(F[c], vo[c], m);
            t[c] = damp(T[c], wo[c], I);
          }
        const __m128d dtm = _mm_div_pd(vdt, m), dti = _mm_div_pd(vdt, I);
        for (int c = 0; c < 3; ++c) {
          vn[c] = _mm_add_pd(vo[c], _mm_mul_pd(dtm, f[c]));
          wn[c] = _mm_add_pd(wo[c], _mm_mul_pd(dti, t[c]));
          vm[c] = _mm_mul_pd(half, _mm_add_pd(vo[c], vn[c]));
          wm[c] = _mm_mul_pd(half, _mm_add_pd(wo[c], wn[c]));
        }
        const __m128d ke =
            _mm_mul_pd(half, _mm_add_pd(_mm_mul_pd(m, dot(vm, vm)), _mm_mul_pd(I, dot(wm, wm))));
        __m128d df[3], dtq[3];
        for (int c = 0; c < 3; ++c) {
          // (force + m g - f): the applied force, re-added as the scalar code does.
          df[c] = _mm_sub_pd(_mm_add_pd(lanes(force[i][c], force[j][c]), g[c]), f[c]);
          dtq[c] = _mm_sub_pd(T[c], t[c]);
        }
        const __m128d dw = _mm_mul_pd(_mm_add_pd(dot(df, vm), dot(dtq, wm)), vdt);
        const __m128d gw = _mm_mul_pd(dot(g, vm), vdt);
        __m128d mv[3];
        for (int c = 0; c < 3; ++c) mv[c] = _mm_mul_pd(vdt, vn[c]);
        const __m128d m2 = dot(mv, mv);
        alignas(16) double out[8][2];
        _mm_store_pd(out[0], ke);
        _mm_store_pd(out[1], dw);
        _mm_store_pd(out[2], gw);
        _mm_store_pd(out[3], m2);
        for (int c = 0; c < 3; ++c) {
          _mm_storel_pd(&velocity[i][c], vn[c]);
          _mm_storeh_pd(&velocity[j][c], vn[c]);
          _mm_storel_pd(&spin[i][c], wn[c]);
          _mm_storeh_pd(&spin[j][c], wn[c]);
          const __m128d x = _mm_add_pd(lanes(position[i][c], position[j][c]), mv[c]);
          _mm_storel_pd(&position[i][c], x);
          _mm_storeh_pd(&position[j][c], x);
        }
        kinetic += out[0][0];
        damping += out[1][0];
        gravity += out[2][0];
        max_move2 = std::max(max_move2, out[3][0]);
        kinetic += out[0][1];
        damping += out[1][1];
        gravity += out[2][1];
        max_move2 = std::max(max_move2, out[3][1]);
      }
    }
#endif
    for (; i < b1; ++i) {
      const S m = mass[i], I = inertia[i];
      Vec3<S> f = force[i] + m * set.gravity;
      Vec3<S> t = torque[i];
      Vec3<S> v_old = velocity[i], w_old = spin[i];
      if (alpha > S(0)) {
        // Damping with the velocity estimated at t (half a step ahead):
        // v_old + dt f / (2 m), as ((0.5 dt) f) / m, without its division.
        for (int c = 0; c < 3; ++c) {
          const S f0 = f[c], t0 = t[c];
          f[c] = detail::cundall_estimate(f0, v_old[c], S(0.5) * dt * f0, m, alpha);
          t[c] = detail::cundall_estimate(t0, w_old[c], S(0.5) * dt * t0, I, alpha);
        }
      }
      const Vec3<S> v_new = v_old + (dt / m) * f;
      const Vec3<S> w_new = w_old + (dt / I) * t;
      const Vec3<S> v_mid = S(0.5) * (v_old + v_new), w_mid = S(0.5) * (w_old + w_new);
      kinetic += S(0.5) * (m * v_mid.squaredNorm() + I * w_mid.squaredNorm());
      // Work of the damping forces over the step (removed energy, >= 0).
      damping += ((force[i] + m * set.gravity - f).dot(v_mid) + (torque[i] - t).dot(w_mid)) * dt;
      gravity += (m * set.gravity).dot(v_mid) * dt;
      velocity[i] = v_new;
      spin[i] = w_new;
      const Vec3<S> move = dt * v_new;
      position[i] += move;
      max_move2 = std::max(max_move2, move.squaredNorm());
    }
    partial[0] = kinetic;
    partial[1] = damping;
    partial[2] = gravity;
    partial[3] = max_move2;
  }

  // Adds the block results in block order.
  static StepReport<S> reduce(const S* partial, std::size_t blocks) {
    StepReport<S> report;
    S max_move2 = 0;
    for (std::size_t k = 0; k < blocks; ++k) {
      report.kinetic_energy += partial[4 * k];
      report.damping_work += partial[4 * k + 1];
      report.gravity_work += partial[4 * k + 2];
      max_move2 = std::max(max_move2, partial[4 * k + 3]);
    }
    report.max_displacement = std::sqrt(max_move2);
    return report;
  }
};

}  // namespace bdem
