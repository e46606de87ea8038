#pragma once
// The numerical guards of a run (docs/RELIABILITY.md): after a step, a
// throw naming the step, the particle (or bond) and the likely cause when
// the step blew up. They read the state only: a run is the same with or
// without them.
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/engine/ledger.hpp>
#include <bdem/integrate/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace bdem {

// What the guard reads of a Simulation after a step.
template <class S, class Bonds>
struct GuardView {
  const ParticleStore<S>& particles;
  const Bonds& bonds;
  const EnergyLedger<S>& energy;
  const StepReport<S>& last_step;
  const std::vector<Index>& particle_ids;  // (the index at the start, for the message)
  std::uint64_t step;
  S time, dt;
  S initial_energy;  // held by the sample before any loading
  S mass_scaling;
};

template <class S>
class NumericalGuard {
public:
  // Throws bdem::Error when the last step blew up:
  //  * kinetic energy not finite (every call, one comparison),
  //  * some particle moved more than max_move_fraction x its radius in the
  //    step (every call: the integrator's largest move against the smallest
  //    radius; the particles are scanned only when that bound is exceeded),
  //  * with full_scan (every output interval): a position, velocity or
  //    spin, or a bond force, that is not finite; kinetic energy above the
  //    external work done plus the energy the packing held at the start.
  // stiffness(kt, kr): each particle's stiffness, for the likely cause.
  template <class Bonds, class Stiffness>
  void check(const GuardView<S, Bonds>& v, const Stiffness& stiffness, S max_move_fraction,
             bool full_scan) const {
    const auto& P = v.particles;
    const auto& E = v.energy;
    if (v.step == 0 || P.empty()) return;
    if (!std::isfinite(E.kinetic)) {
      std::size_t worst = 0;
      for (std::size_t p = 0; p < P.size(); ++p)
        if (!P.velocity[p].allFinite() || !P.position[p].allFinite()) {
          worst = p;
          break;
        }
      blow_up(v, stiffness, worst, detail::concat("the kinetic energy is ", E.kinetic));
    }
    if (max_move_fraction > S(0)) {
      if (min_radius_ <= S(0)) min_radius_ = *std::min_element(P.radius.begin(), P.radius.end());
      if (!(v.last_step.max_displacement <= max_move_fraction * min_radius_))
        for (std::size_t p = 0; p < P.size(); ++p) {
          // Leapfrog: x(t+dt) - x(t) = dt v(t+dt/2).
          const S move = P.velocity[p].norm() * v.dt;
          if (!(move <= max_move_fraction * P.radius[p]))
            blow_up(v, stiffness, p,
                    detail::concat("it moved ", move, " m in one step, more than ", max_move_fraction,
                                   " x its radius ", P.radius[p], " m"));
        }
    }
    if (!full_scan) return;
    for (std::size_t p = 0; p < P.size(); ++p)
      if (!P.position[p].allFinite() || !P.velocity[p].allFinite() || !P.spin[p].allFinite())
        blow_up(v, stiffness, p, "its position, velocity or spin is not finite");
    const auto& B = v.bonds;
    for (std::size_t b = 0; b < B.size(); ++b)
      if (!B.is_dead(b) && !std::isfinite(B.normal_force[b]))
        blow_up(v, stiffness, B.i[b],
                detail::concat("bond ", B.id[b], " (particles ", B.i[b], "-", B.j[b],
                               ") has the normal force ", B.normal_force[b]));
    const S external = E.boundary_work + E.gravity_work;
    const S allowed = S(1.1) * (std::max(external, S(0)) + v.initial_energy);
    if (E.kinetic > allowed && E.kinetic > S(0)) {
      std::size_t worst = 0;
      S most = -1;
      for (std::size_t p = 0; p < P.size(); ++p) {
        const S k = P.mass[p] * P.velocity[p].squaredNorm();
        if (k > most) {
          most = k;
          worst = p;
        }
      }
      blow_up(v, stiffness, worst,
              detail::concat("the kinetic energy ", E.kinetic, " J exceeds the external work done ",
                             external, " J (plus the initial stored energy ", v.initial_energy,
                             " J); this particle is the fastest"));
    }
  }

  // The particles changed (a checkpoint restored): measure them again.
  void forget() { min_radius_ = S(0); }

private:
  // The error: the step, the particle and the likely cause.
  template <class Bonds, class Stiffness>
  [[noreturn]] static void blow_up(const GuardView<S, Bonds>& v, const Stiffness& stiffness,
                                   std::size_t p, const std::string& what) {
    const auto& P = v.particles;
    std::string cause;
    if (p < P.size()) {
      std::vector<S> kt, kr;
      stiffness(kt, kr);
      S own = std::numeric_limits<S>::infinity();
      if (kt[p] > S(0)) own = std::min(own, std::sqrt(P.mass[p] / kt[p]));
      if (kr[p] > S(0)) own = std::min(own, std::sqrt(P.inertia[p] / kr[p]));
      if (!(v.dt <= own))
        cause = detail::concat("the time step ", v.dt, " s exceeds this particle's critical estimate ",
                               own, " s (stiffness ", kt[p], " N/m on mass ", P.mass[p],
                               " kg): time step too large, stiffness too high or mass scaling (",
                               v.mass_scaling, ") too small");
      else
        cause = detail::concat("a force too large for one step while the time step ", v.dt,
                               " s is below this particle's critical estimate ", own,
                               " s: stiffness too high for contacts that formed since the estimate "
                               "(try adaptive_time_step or a smaller time_step_safety), mass "
                               "scaling too small, or overlapping particles at the start");
    }
    const auto& ids = v.particle_ids;
    throw Error(detail::concat("numerical blow-up at step ", v.step, " (t = ", v.time,
                               " s): particle ", p,
                               p < ids.size() ? detail::concat(" (number ", ids[p], " at the start)")
                                              : std::string(),
                               ": ", what, "; likely cause: ", cause));
  }

  mutable S min_radius_ = S(0);  // (of the sample, measured at the first check)
};

}  // namespace bdem
