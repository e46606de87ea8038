#pragma once
// Leapfrog (central difference, MODEL.md 3) for spheres: velocities and
// spins live at half steps, positions at full steps,
//     v(t + dt/2) = v(t - dt/2) + dt F(t) / m,   x(t + dt) = x(t) + dt v(t + dt/2),
// the same for spins with the scalar inertia of a sphere. Local
// non-viscous (Cundall) damping reduces each force and torque component by
// alpha_d |F_k| against the sign of its velocity component; it is
// frame-dependent by design and acts only on the resultant.
//
// Parallel over particles (parallel/threads.hpp): each particle's update is
// independent; the energy sums are taken over fixed blocks, so the report
// is bit-identical for any thread count, and a loop too small to share
// runs without entering OpenMP.
#include <bdem/parallel/threads.hpp>
#include <bdem/parallel/prefetch.hpp>
#include <bdem/integrate/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include <bdem/parallel/lanes.hpp>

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

// How far ahead (particles) the vector update hints its rows.
inline constexpr std::size_t leapfrog_prefetch_distance = 64;

#if defined(BDEM_HAS_LANES)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // (see pair_kinematics_lanes)
// Leapfrog::advance_block for particles b0 .. (the largest multiple of W
// that fits), W = L::width at a time; adds the block sums particle by
// particle in order to sums[0..3], or, with `terms`, writes each particle's
// four terms to terms[4 (k - b0) ..]; returns the first particle not done.
template <class L>
inline std::size_t leapfrog_lanes(ParticleStore<double>& p, double dt,
                                  const IntegratorSettings<double>& set, std::size_t b0,
                                  std::size_t b1, double (&sums)[4], double* terms) {
  constexpr int W = L::width;
  const double alpha = set.local_damping;
  Vec3<double>* const force = p.force.data();
  Vec3<double>* const torque = p.torque.data();
  Vec3<double>* const velocity = p.velocity.data();
  Vec3<double>* const spin = p.spin.data();
  Vec3<double>* const position = p.position.data();
  const double* const mass = p.mass.data();
  const double* const inertia = p.inertia.data();
  const L half = L::broadcast(0.5), vdt = L::broadcast(dt), half_dt = L::broadcast(0.5 * dt);
  const L valpha = L::broadcast(alpha);
  const L four_eps = L::broadcast(4 * std::numeric_limits<double>::epsilon());
  // cundall_estimate, lane by lane; the lanes in its band of doubt go to cundall().
  auto damp = [&](const L& f0, const L& v, const L& m) {
    const L q = half_dt * f0;
    const L mv = m * v;
    const L a = mv + q;
    const L doubt = four_eps * (abs(mv) + abs(q));
    L r = f0 - with_sign_of(valpha * abs(f0), a);
    const int unsure = L::bits(less_equal(abs(a), doubt));
    if (unsure) [[unlikely]] {
      alignas(64) double rr[W], ff[W], vv[W], qq[W], mm[W];
      r.store(rr);
      f0.store(ff);
      v.store(vv);
      q.store(qq);
      m.store(mm);
      for (int l = 0; l < W; ++l)
        if (unsure & (1 << l)) rr[l] = cundall(ff[l], vv[l] + qq[l] / mm[l], alpha);
      r = L::load(rr);
    }
    return r;
  };
  auto dot = [](const L* a, const L* b) { return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]; };
  std::size_t i = b0;
  const std::size_t n = p.size();
  for (; i + W <= b1; i += W) {
    // The rows leapfrog_prefetch_distance ahead, as the bond pass does
    // (parallel/prefetch.hpp): seven streams at once outrun the hardware's
    // prefetcher once the particles leave the cache.
    if (const std::size_t a = i + leapfrog_prefetch_distance; a + W <= n) {
      prefetch_rows<W>(force + a);
      prefetch_rows<W>(torque + a);
      prefetch_rows<W, true>(velocity + a);
      prefetch_rows<W, true>(spin + a);
      prefetch_rows<W, true>(position + a);
      prefetch_rows<W>(mass + a);
      prefetch_rows<W>(inertia + a);
    }
    auto column = [&](const Vec3<double>* a, int c) { return L::make([&](int l) { return a[i + l][c]; }); };
    const L m = L::make([&](int l) { return mass[i + l]; });
    const L I = L::make([&](int l) { return inertia[i + l]; });
    L F[3], f[3], T[3], t[3], vo[3], wo[3], vn[3], wn[3], vm[3], wm[3], g[3];
    for (int c = 0; c < 3; ++c) {
      g[c] = m * L::broadcast(set.gravity[c]);
      F[c] = column(force, c) + g[c];
      f[c] = F[c];
      T[c] = column(torque, c);
      t[c] = T[c];
      vo[c] = column(velocity, c);
      wo[c] = column(spin, c);
    }
    if (alpha > 0)
      for (int c = 0; c < 3; ++c) {
        f[c] = damp(F[c], vo[c], m);
        t[c] = damp(T[c], wo[c], I);
      }
    const L dtm = vdt / m, dti = vdt / I;
    for (int c = 0; c < 3; ++c) {
      vn[c] = vo[c] + dtm * f[c];
      wn[c] = wo[c] + dti * t[c];
      vm[c] = half * (vo[c] + vn[c]);
      wm[c] = half * (wo[c] + wn[c]);
    }
    L df[3], dtq[3], mv[3];
    for (int c = 0; c < 3; ++c) {
      // (force + m g - f): the applied force, re-added as the scalar code does.
      df[c] = (column(force, c) + g[c]) - f[c];
      dtq[c] = T[c] - t[c];
      mv[c] = vdt * vn[c];
    }
    alignas(64) double out[4][W], lane[3][W];
    (half * (m * dot(vm, vm) + I * dot(wm, wm))).store(out[0]);
    ((dot(df, vm) + dot(dtq, wm)) * vdt).store(out[1]);
    (dot(g, vm) * vdt).store(out[2]);
    dot(mv, mv).store(out[3]);
    auto scatter = [&](Vec3<double>* a, const L (&value)[3]) {
      for (int c = 0; c < 3; ++c) value[c].store(lane[c]);
      for (int l = 0; l < W; ++l) a[i + l] = Vec3<double>(lane[0][l], lane[1][l], lane[2][l]);
    };
    scatter(velocity, vn);
    scatter(spin, wn);
    L x[3];
    for (int c = 0; c < 3; ++c) x[c] = column(position, c) + mv[c];
    scatter(position, x);
    if (terms) [[unlikely]] {
      for (int l = 0; l < W; ++l)
        for (int c = 0; c < 4; ++c) terms[4 * (i + std::size_t(l) - b0) + std::size_t(c)] = out[c][l];
    } else {
      for (int l = 0; l < W; ++l) {
        sums[0] += out[0][l];
        sums[1] += out[1][l];
        sums[2] += out[2][l];
        sums[3] = std::max(sums[3], out[3][l]);
      }
    }
  }
  return i;
}
#pragma GCC diagnostic pop

using LeapfrogKernel = std::size_t (*)(ParticleStore<double>&, double, const IntegratorSettings<double>&,
                                       std::size_t, std::size_t, double (&)[4], double*);
#define BDEM_LEAPFROG_KERNEL(W, isa)                                                           \
  BDEM_LANES_KERNEL(isa)                                                                       \
  inline std::size_t leapfrog_##W(ParticleStore<double>& p, double dt,                         \
                                  const IntegratorSettings<double>& set, std::size_t b0,        \
                                  std::size_t b1, double(&sums)[4], double* terms) {            \
    return leapfrog_lanes<Lanes<W>>(p, dt, set, b0, b1, sums, terms);                          \
  }
BDEM_LEAPFROG_KERNEL(2, "sse2")
#if defined(BDEM_HAS_WIDE_LANES)
BDEM_LEAPFROG_KERNEL(4, "avx")
// (prfchw: the write hints become PREFETCHW, which fetches a line another
// core holds in a writable state at once; on generic x86-64 GCC emits a
// read prefetch for them. Every AVX-512F processor has PREFETCHW.)
BDEM_LEAPFROG_KERNEL(8, "avx512f,prfchw")
#endif
#undef BDEM_LEAPFROG_KERNEL
// The kernel of `width` lanes (0: the widest this machine runs; 1: none).
inline LeapfrogKernel leapfrog_kernel(unsigned width) {
  static const unsigned widest = widest_vector_width();
  if (width == 0 || !vector_width_supported(width)) width = widest;
  switch (width) {
    case 2: return &leapfrog_2;
#if defined(BDEM_HAS_WIDE_LANES)
    case 4: return &leapfrog_4;
    case 8: return &leapfrog_8;
#endif
    default: return nullptr;
  }
}
#endif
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

  // The update of particles [b0, b1) (one block of parallel/threads.hpp);
  // writes the block's kinetic energy, damping work, gravity work and
  // largest squared move to partial[0..3]. An engine that runs its own
  // team calls this per block and reduce() after; advance() does both.
  // With `terms`, each particle's four terms instead, in terms[4 (k - b0)
  // ..] (partial is not written): a team whose thread begins inside a block
  // adds them to the sums that the thread before it left (the same bits).
  static void advance_block(ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set,
                            std::size_t b0, std::size_t b1, S* partial, S* terms = nullptr) {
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
#if defined(BDEM_HAS_LANES)
    if constexpr (std::is_same_v<S, double>) {
      // W particles per vector (detail::leapfrog_lanes): the same operations
      // per particle, the sums taken particle by particle in order.
      S sums[4] = {0, 0, 0, 0};
      if (const auto kernel = detail::leapfrog_kernel(set.vector_width))
        i = kernel(p, dt, set, b0, b1, sums, terms);
      kinetic = sums[0];
      damping = sums[1];
      gravity = sums[2];
      max_move2 = sums[3];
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
      const S kinetic_i = S(0.5) * (m * v_mid.squaredNorm() + I * w_mid.squaredNorm());
      // Work of the damping forces over the step (removed energy, >= 0).
      const S damping_i =
          ((force[i] + m * set.gravity - f).dot(v_mid) + (torque[i] - t).dot(w_mid)) * dt;
      const S gravity_i = (m * set.gravity).dot(v_mid) * dt;
      velocity[i] = v_new;
      spin[i] = w_new;
      const Vec3<S> move = dt * v_new;
      position[i] += move;
      if (terms) {
        S* const out = terms + 4 * (i - b0);
        out[0] = kinetic_i;
        out[1] = damping_i;
        out[2] = gravity_i;
        out[3] = move.squaredNorm();
        continue;
      }
      kinetic += kinetic_i;
      damping += damping_i;
      gravity += gravity_i;
      max_move2 = std::max(max_move2, move.squaredNorm());
    }
    if (terms) return;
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
