#pragma once
// Contract of the integrator policy: advances positions, velocities and
// spins of a ParticleStore over one step from the forces and torques.
#include <bdem/core/particles.hpp>

#include <concepts>

namespace bdem {

template <class S>
struct IntegratorSettings {
  S local_damping = S(0);              // Cundall alpha_d in [0, 1)
  Vec3<S> gravity = Vec3<S>::Zero();   // body acceleration [m/s^2]
  // Doubles per vector lane set (parallel/lanes.hpp) for an integrator that
  // has vector kernels: 0 the widest this machine runs, 1 scalar.
  unsigned vector_width = 0;
};

// What one step did, for energy accounting and the Verlet skin.
template <class S>
struct StepReport {
  S kinetic_energy = S(0);    // at the force time t_n (velocities averaged)
  S damping_work = S(0);      // energy removed by local damping this step (>= 0)
  S gravity_work = S(0);      // work of the body force this step
  S max_displacement = S(0);  // largest |x(t+dt) - x(t)|
};

template <class I>
concept Integrator =
    requires { typename I::Scalar; } &&
    requires(ParticleStore<typename I::Scalar>& p, typename I::Scalar dt,
             const IntegratorSettings<typename I::Scalar>& settings) {
      { I::advance(p, dt, settings) } -> std::same_as<StepReport<typename I::Scalar>>;
    };

}  // namespace bdem
