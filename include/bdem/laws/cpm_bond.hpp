#pragma once
// CpmBond: a bond law equivalent to YADE's concrete particle model (CpmMat,
// Ip2_CpmMat_CpmMat_CpmPhys, Law2_ScGeom_CpmPhys_Cpm) as it runs in
// Debian's yade 2023.02a (shared/reference/yade-cpm.md), so that one sample
// can be run in both codes. Parameters carry YADE's names.
//
//   eps_eq  = sqrt(<epsN - epsNPl>^2 + xi^2 |epsT|^2)        (xi = equivStrainShearContrib)
//   kappaD  = max over time of eps_eq
//   omega   = 0 for kappaD <= eps0, else
//             damLaw 1: 1 - (eps0/kappaD) exp(-(kappaD - eps0)/epsFracture)
//             damLaw 0: (1 - eps0/kappaD) / (1 - eps0/epsFracture)   (capped at 1)
//             epsFracture = relDuctility * eps0
//   sigmaN  = (1 - omega H(epsN - epsNPl)) E (epsN - epsNPl)  (omega acts in tension only)
//   optional compressive softening (epsSoft < 0): below epsN - epsNPl = epsSoft the
//             stress follows E (epsSoft + relKnSoft (epsN - epsSoft)); the excess goes
//             into epsNPl
//   sigmaT  = G epsT, G = poisson E; |sigmaT| <= max(0, sigmaT_coh (1 - omega) - sigmaN tanPhi)
//             by radial return (the engine keeps the returned elastic epsT)
//   removal when epsN > 0 and omega > omegaThreshold (default 1: never)
//
// One deviation, documented in docs/BOND-LAWS.md: with xi > 0, |epsT| in
// eps_eq is the elastic shear strain the engine carries (YADE uses the total
// one). With YADE's default xi = 0 the two agree.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace bdem {

template <class S = double>
class CpmBond {
public:
  using Scalar = S;

  // Defaults: YADE's examples/concrete/uniax.py and Law2 defaults.
  struct Params {
    S young = S(24e9);                 // E [Pa]
    S poisson = S(0.2);                // G / E (= ks/kn, not a Poisson ratio)
    S sigmaT = S(3.5e6);               // undamaged cohesion [Pa] (not the tensile strength)
    S tanFrictionAngle = S(0.8);       // tan(frictionAngle)
    S epsCrackOnset = S(1e-4);         // eps0
    S relDuctility = S(30);            // epsFracture / eps0
    int damLaw = 1;                    // 0 linear softening, 1 exponential
    S omegaThreshold = S(1);           // removal when omega exceeds it (>= 1: never)
    S epsSoft = S(1);                  // compressive softening onset (< 0 to activate)
    S relKnSoft = S(0.3);              // relative slope of the softened branch
    S equivStrainShearContrib = S(0);  // xi
    bool neverDamage = false;          // omega stays 0

    void validate(std::string_view context) const {
      const std::string c(context);
      require_positive(young, c + ": young");
      require_positive(poisson, c + ": poisson");
      require_non_negative(sigmaT, c + ": sigmaT");
      require_non_negative(tanFrictionAngle, c + ": tanFrictionAngle");
      require_positive(epsCrackOnset, c + ": epsCrackOnset");
      require_positive(relDuctility, c + ": relDuctility");
      require(damLaw == 0 || damLaw == 1, c + ": damLaw", damLaw,
              "must be 0 (linear) or 1 (exponential)");
      if (damLaw == 0)
        require(relDuctility > S(1), c + ": relDuctility", relDuctility,
                "must be > 1 with the linear damLaw (epsFracture > epsCrackOnset)");
      require_positive(omegaThreshold, c + ": omegaThreshold");
      require_finite(epsSoft, c + ": epsSoft");
      if (epsSoft < S(0))
        require(std::isfinite(relKnSoft) && relKnSoft > S(0) && relKnSoft <= S(1), c + ": relKnSoft",
                relKnSoft, "must lie in (0, 1] when epsSoft < 0");
      require_non_negative(equivStrainShearContrib, c + ": equivStrainShearContrib");
    }
    // frictionAngle in radians, in [0, pi/2).
    void set_frictionAngle(S radians) {
      require(std::isfinite(radians) && radians >= S(0) && radians < pi<S> / S(2),
              "CpmBond frictionAngle", radians, "must lie in [0, pi/2) rad");
      tanFrictionAngle = std::tan(radians);
    }
    S G() const { return poisson * young; }
    S epsFracture() const { return relDuctility * epsCrackOnset; }
  };

  struct State {
    static constexpr bool has_direction = false;  // (epsT lives in the bond store)
    S kappaD = S(0);  // largest equivalent strain
    S omega = S(0);   // damage, non-decreasing
    S epsNPl = S(0);  // plastic normal strain (compressive softening only)
    bool broken = false;
  };

  // YADE's funcG.
  static S damage_function(const Params& p, S kappaD) {
    const S e0 = p.epsCrackOnset;
    if (p.neverDamage || kappaD <= e0) return S(0);
    const S ef = p.epsFracture();
    if (p.damLaw == 1) return S(1) - (e0 / kappaD) * std::exp(-(kappaD - e0) / ef);
    return std::min(S(1), (S(1) - e0 / kappaD) / (S(1) - e0 / ef));
  }
  // Tensile envelope sigma(kappa) = (1 - omega(kappa)) E kappa.
  static S tension_envelope(const Params& p, S kappa) {
    return (S(1) - damage_function(p, kappa)) * p.young * kappa;
  }
  static S shear_limit(const Params& p, S omega, S sigmaN) {
    return std::max(S(0), p.sigmaT * (S(1) - omega) - sigmaN * p.tanFrictionAngle);
  }

  static BondStress<S> respond(const Params& p, State& s, BondStrain<S>& e) {
    const S E = p.young;
    const S epsN = e.normal;
    S el = epsN - s.epsNPl;
    const S xi = p.equivStrainShearContrib;
    S epsEq = std::max(el, S(0));
    if (xi > S(0)) epsEq = std::sqrt(epsEq * epsEq + xi * xi * e.shear.squaredNorm());
    if (epsEq > s.kappaD) {
      s.kappaD = epsEq;
      s.omega = std::max(s.omega, damage_function(p, epsEq));
    }
    S sigmaN = (S(1) - (el > S(0) ? s.omega : S(0))) * E * el;
    if (p.epsSoft < S(0) && el < p.epsSoft) {
      const S soft = E * (p.epsSoft + p.relKnSoft * (epsN - p.epsSoft));
      if (soft > sigmaN) {
        s.epsNPl += (sigmaN - soft) / E;
        sigmaN = soft;
      }
    }
    const S G = p.poisson * E;
    const S rT = shear_limit(p, s.omega, sigmaN);
    const S g2 = e.shear.squaredNorm();
    if (G * G * g2 > rT * rT) e.shear *= rT / (G * std::sqrt(g2));

    BondStress<S> out;
    if (epsN > S(0) && s.omega > p.omegaThreshold) {
      out.failure = BondFailure::tension;
      out.damage = S(1);
      s.broken = true;
      return out;
    }
    out.normal = sigmaN;
    out.shear = G * e.shear;
    out.damage = s.omega;
    return out;
  }

  static S normal_modulus(const Params& p) { return p.young; }
  static S shear_modulus(const Params& p) { return p.poisson * p.young; }
  static S stored_energy_density(const Params& p, const State& s, const BondStrain<S>& e) {
    if (s.broken) return S(0);
    const S el = e.normal - s.epsNPl;
    const S k = (S(1) - (el > S(0) ? s.omega : S(0))) * p.young;
    return S(0.5) * k * el * el + S(0.5) * p.poisson * p.young * e.shear.squaredNorm();
  }
  static S damage(const State& s) { return s.omega; }
};

}  // namespace bdem
