#pragma once
// Linear elastic bond (the reference law, MODEL.md 2.2): sigma_n = E_b eps_n,
// tau = alpha E_b gamma_s, never damaged, never broken.
#include <bdem/core/error.hpp>
#include <bdem/laws/concepts.hpp>

#include <string>

namespace bdem {

template <class S = double>
struct LinearElasticBond {
  using Scalar = S;

  struct Params {
    S young = S(0);   // E_b, normal modulus [Pa]
    S alpha = S(0);   // G_b / E_b, shear to normal stiffness ratio

    void validate(std::string_view context) const {
      const std::string c(context);
      require_positive(young, c + " young (E_b)");
      require_non_negative(alpha, c + " alpha (G_b/E_b)");
    }
  };

  struct State {};

  static BondStress<S> respond(const Params& p, State&, BondStrain<S>& e) {
    BondStress<S> out;
    out.normal = p.young * e.normal;
    out.shear = (p.alpha * p.young) * e.shear;
    return out;
  }

  static S normal_modulus(const Params& p) { return p.young; }
  static S shear_modulus(const Params& p) { return p.alpha * p.young; }
  static S damage(const State&) { return S(0); }
  static S stored_energy_density(const Params& p, const State&, const BondStrain<S>& e) {
    return S(0.5) * p.young * (e.normal * e.normal + p.alpha * e.shear.squaredNorm());
  }
};

}  // namespace bdem
