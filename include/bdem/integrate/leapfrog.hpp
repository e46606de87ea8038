#pragma once
// Leapfrog (central difference, MODEL.md 3) for spheres: velocities and
// spins live at half steps, positions at full steps,
//     v(t + dt/2) = v(t - dt/2) + dt F(t) / m,   x(t + dt) = x(t) + dt v(t + dt/2),
// the same for spins with the scalar inertia of a sphere. Local
// non-viscous (Cundall) damping reduces each force and torque component by
// alpha_d |F_k| against the sign of its velocity component; it is
// frame-dependent by design and acts only on the resultant.
#include <bdem/integrate/concepts.hpp>

#include <algorithm>
#include <cmath>

namespace bdem {

namespace detail {
template <class S>
inline S cundall(S f, S v, S alpha) {
  return v > S(0) ? f - alpha * std::abs(f) : (v < S(0) ? f + alpha * std::abs(f) : f);
}
}  // namespace detail

template <class S = double>
struct Leapfrog {
  using Scalar = S;

  static StepReport<S> advance(ParticleStore<S>& p, S dt, const IntegratorSettings<S>& set) {
    StepReport<S> report;
    const S alpha = set.local_damping;
    S kinetic = 0, damping = 0, gravity = 0, max_move2 = 0;
    const std::size_t n = p.size();
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) reduction(+ : kinetic, damping, gravity) reduction(max : max_move2) if (n >= 20000)
#endif
    for (std::size_t i = 0; i < n; ++i) {
      const S m = p.mass[i], I = p.inertia[i];
      Vec3<S> f = p.force[i] + m * set.gravity;
      Vec3<S> t = p.torque[i];
      Vec3<S> v_old = p.velocity[i], w_old = p.spin[i];
      if (alpha > S(0)) {
        // Damping with the velocity estimated at t (half a step ahead).
        for (int k = 0; k < 3; ++k) {
          const S f0 = f[k], t0 = t[k];
          f[k] = detail::cundall(f0, v_old[k] + S(0.5) * dt * f0 / m, alpha);
          t[k] = detail::cundall(t0, w_old[k] + S(0.5) * dt * t0 / I, alpha);
        }
      }
      const Vec3<S> v_new = v_old + (dt / m) * f;
      const Vec3<S> w_new = w_old + (dt / I) * t;
      const Vec3<S> v_mid = S(0.5) * (v_old + v_new), w_mid = S(0.5) * (w_old + w_new);
      kinetic += S(0.5) * (m * v_mid.squaredNorm() + I * w_mid.squaredNorm());
      // Work of the damping forces over the step (removed energy, >= 0).
      damping += ((p.force[i] + m * set.gravity - f).dot(v_mid) + (p.torque[i] - t).dot(w_mid)) * dt;
      gravity += (m * set.gravity).dot(v_mid) * dt;
      p.velocity[i] = v_new;
      p.spin[i] = w_new;
      const Vec3<S> move = dt * v_new;
      p.position[i] += move;
      max_move2 = std::max(max_move2, move.squaredNorm());
    }
    report.kinetic_energy = kinetic;
    report.damping_work = damping;
    report.gravity_work = gravity;
    report.max_displacement = std::sqrt(max_move2);
    return report;
  }
};

}  // namespace bdem
