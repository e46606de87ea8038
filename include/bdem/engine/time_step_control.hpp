#pragma once
// The time step of a run: chosen as safety x the critical estimate
// (integrate/time_step.hpp) at the first step, renewed at neighbour
// rebuilds and, with settings.adaptive_time_step, after steps that broke
// bonds; or forced. With settings.time_step_target > 0 the first choice
// scales the masses of the particles that would hold the step below the
// target ("density scaling", once).
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/engine/settings.hpp>
#include <bdem/integrate/time_step.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace bdem {

// Translational and rotational stiffness of the bonds and of the contacts
// (with `potential`, also every unbonded candidate, as if it overlapped by
// the skin) on each particle: kt and kr are set, not added to.
template <class BondLaw, class ContactLaw, class S, class Bonds, class Contacts, class PairOf>
void interaction_stiffness(const ParticleStore<S>& P, const Bonds& B,
                           const std::vector<typename BondLaw::Params>& bond_params,
                           const Contacts& C,
                           const std::vector<typename ContactLaw::Params>& contact_params,
                           const PairOf& pair_of, bool potential, S skin, std::vector<S>& kt,
                           std::vector<S>& kr) {
  kt.assign(P.size(), S(0));
  kr.assign(P.size(), S(0));
  for (std::size_t b = 0; b < B.size(); ++b) {
    if (B.is_dead(b)) continue;  // (a removed bond's row, not yet compacted)
    const auto& p = bond_params[B.pair[b]];
    const S scale = B.area[b] / B.length0[b];
    const S kn = BondLaw::normal_modulus(p) * scale, ks = BondLaw::shear_modulus(p) * scale;
    const S li = B.branch_i[b] * B.length0[b], lj = B.length0[b] - li;
    kt[B.i[b]] += std::max(kn, ks);
    kt[B.j[b]] += std::max(kn, ks);
    kr[B.i[b]] += ks * li * li;
    kr[B.j[b]] += ks * lj * lj;
  }
  for (std::size_t c = 0; c < C.size(); ++c) {
    if (!C.touching[c] && !(potential && !C.bonded[c])) continue;
    const Index a = C.i[c], b = C.j[c];
    const S ra = P.radius[a], rb = P.radius[b];
    const S dist = (P.position[b] - P.position[a]).norm();
    const S ma = P.mass[a], mb = P.mass[b];
    ContactGeometry<S> g{ra + rb - dist, ra * rb / (ra + rb), S(0), ma * mb / (ma + mb)};
    if (!C.touching[c]) g.overlap = std::max(g.overlap, skin);
    const S kn = ContactLaw::normal_stiffness(contact_params[pair_of(a, b)], g);
    kt[a] += kn;
    kt[b] += kn;
    kr[a] += kn * ra * ra;
    kr[b] += kn * rb * rb;
  }
}

template <class S>
class TimeStepControl {
public:
  S dt() const { return dt_; }
  bool chosen() const { return dt_ > S(0); }
  bool forced() const { return dt_forced_; }
  std::uint64_t estimates() const { return estimates_; }
  S added_mass_fraction() const { return added_mass_fraction_; }

  // Forces `dt`; above `critical` it is refused.
  void force(S dt, S critical) {
    require_positive(dt, "time step");
    require(dt <= critical, "time step", dt,
            detail::concat("is above the critical estimate ", critical,
                           " s (stiffest particle); reduce it or use mass scaling"));
    dt_ = dt;
    dt_forced_ = true;
  }

  // dt = safety x critical (after the density scaling, the first time).
  // stiffness(kt, kr): each particle's, as Simulation::stiffness.
  template <class Stiffness>
  void choose(ParticleStore<S>& P, const SimulationSettings<S>& settings, std::uint64_t step,
              const Stiffness& stiffness) {
    std::vector<S> kt, kr;
    if (settings.time_step_target > S(0) && !density_scaled_) {
      stiffness(kt, kr);
      scale_densities(P, settings, kt, kr);
    }
    stiffness(kt, kr);
    const S critical = critical_time_step(P, kt, kr);
    require(std::isfinite(critical), "critical time step", critical,
            "no stiffness acts on any particle: force a time step with set_time_step");
    dt_ = settings.time_step_safety * critical;
    last_estimate_ = step;
    ++estimates_;
  }
  // At a neighbour rebuild: a chosen step follows the new contacts.
  template <class Stiffness>
  void renew_at_rebuild(ParticleStore<S>& P, const SimulationSettings<S>& settings,
                        std::uint64_t step, const Stiffness& stiffness) {
    if (!dt_forced_ && dt_ > S(0)) choose(P, settings, step, stiffness);
  }
  // The step broke bonds (an adaptive step is renewed after it).
  void bonds_broke() { bonds_broke_ = true; }
  // After step `step`: the adaptive renewal, at most every time_step_interval steps.
  template <class Stiffness>
  void after_step(ParticleStore<S>& P, const SimulationSettings<S>& settings, std::uint64_t step,
                  const Stiffness& stiffness) {
    if (settings.adaptive_time_step && !dt_forced_) {
      if (bonds_broke_) renew_ = true;
      if (renew_ && step >= last_estimate_ + settings.time_step_interval) {
        choose(P, settings, step, stiffness);
        renew_ = false;
      }
    }
    bonds_broke_ = false;
  }

  template <class Archive>
  void checkpoint(Archive& ar) {
    ar(dt_); ar(dt_forced_); ar(density_scaled_); ar(bonds_broke_); ar(renew_);
    ar(added_mass_fraction_); ar(last_estimate_); ar(estimates_);
  }

private:
  // Per-particle mass scaling to settings.time_step_target (once).
  void scale_densities(ParticleStore<S>& P, const SimulationSettings<S>& settings,
                       const std::vector<S>& kt, const std::vector<S>& kr) {
    density_scaled_ = true;
    const S wanted = settings.time_step_target / settings.time_step_safety;
    S total = 0, added = 0;
    for (std::size_t p = 0; p < P.size(); ++p) {
      total += P.mass[p];
      S own = std::numeric_limits<S>::infinity();
      if (kt[p] > S(0)) own = std::min(own, std::sqrt(P.mass[p] / kt[p]));
      if (kr[p] > S(0)) own = std::min(own, std::sqrt(P.inertia[p] / kr[p]));
      if (!(own < wanted)) continue;
      const S factor = (wanted / own) * (wanted / own);
      added += P.mass[p] * (factor - S(1));
      P.mass[p] *= factor;
      P.inertia[p] *= factor;
    }
    added_mass_fraction_ = total > S(0) ? added / total : S(0);
  }

  S dt_ = S(0);
  bool dt_forced_ = false, density_scaled_ = false, bonds_broke_ = false, renew_ = false;
  S added_mass_fraction_ = S(0);
  std::uint64_t last_estimate_ = 0, estimates_ = 0;
};

}  // namespace bdem
