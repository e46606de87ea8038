#pragma once
// ParallelBond: elastic-brittle bond in the style of PFC's linear parallel
// bond (MODEL.md 2.3, "other bond laws"), without bending and twisting
// moments (MODEL.md 2.2 makes those optional).
//
//   sigma_n = E eps_n,   tau = G gamma,   G = E / kratio     (linear elastic)
//   tensile failure  when sigma_n > tensile_strength         (PFC pb_ten)
//   shear failure    when |tau| > cohesion - sigma_n tan(phi) (PFC pb_coh, pb_fa)
// checked in that order, as PFC does. A broken bond carries nothing.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace bdem {

template <class S = double>
class ParallelBond {
public:
  using Scalar = S;

  // PFC names in brackets: emod, kratio, ten, coh, fa (PFC gives fa in
  // degrees; here the friction coefficient tan(fa) is stored, so the hot
  // loop needs no tan()).
  struct Params {
    S young = S(30e9);              // normal modulus [Pa]            (pb_emod)
    S kratio = S(2.5);              // normal / shear stiffness, > 0  (pb_kratio)
    S tensile_strength = S(4e6);    // [Pa]                           (pb_ten)
    S cohesion = S(6e6);            // [Pa]                           (pb_coh)
    S friction_coefficient = S(0);  // tan of the friction angle, >= 0 (tan pb_fa)

    void validate(std::string_view context) const {
      const std::string c(context);
      require_positive(young, c + ": young");
      require_positive(kratio, c + ": kratio");
      require_positive(tensile_strength, c + ": tensile_strength");
      require_positive(cohesion, c + ": cohesion");
      require_non_negative(friction_coefficient, c + ": friction_coefficient");
    }
    // Sets the friction coefficient from an angle in radians, in [0, pi/2).
    void set_friction_angle(S radians) {
      require(std::isfinite(radians) && radians >= S(0) && radians < pi<S> / S(2),
              "ParallelBond friction angle", radians, "must lie in [0, pi/2) rad");
      friction_coefficient = std::tan(radians);
    }
    S G() const { return young / kratio; }
  };

  // Elastic-brittle: no history but the breakage flag (the shear strain
  // lives in the bond store).
  struct State {
    static constexpr bool has_direction = false;
    bool broken = false;
  };

  // Shear strength at a normal stress (>= 0).
  static S shear_strength(const Params& p, S sigma_n) {
    return std::max(S(0), p.cohesion - sigma_n * p.friction_coefficient);
  }

  static BondStress<S> respond(const Params& p, State& s, BondStrain<S>& e) {
    BondStress<S> out;
    const S sigma = p.young * e.normal;
    const S G = p.young / p.kratio;
    const S tc = shear_strength(p, sigma);
    if (sigma > p.tensile_strength) {
      out.failure = BondFailure::tension;
    } else if (G * G * e.shear.squaredNorm() > tc * tc) {
      out.failure = BondFailure::shear;
    } else {
      out.normal = sigma;
      out.shear = G * e.shear;
      return out;
    }
    s.broken = true;
    out.damage = S(1);
    return out;
  }

  static S normal_modulus(const Params& p) { return p.young; }
  static S shear_modulus(const Params& p) { return p.young / p.kratio; }
  static S stored_energy_density(const Params& p, const State& s, const BondStrain<S>& e) {
    if (s.broken) return S(0);
    return S(0.5) * p.young * e.normal * e.normal +
           S(0.5) * (p.young / p.kratio) * e.shear.squaredNorm();
  }
  static S damage(const State& s) { return s.broken ? S(1) : S(0); }
};

}  // namespace bdem
