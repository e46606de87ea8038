#pragma once
// Hertz-Mindlin contact (no-slip Mindlin stiffness) with Coulomb friction
// (MODEL.md 2.4; Johnson, Contact Mechanics, 1985, ch. 4 and 7):
//   E* = E / (2 (1 - nu^2)),  G* = E / (4 (2 - nu)(1 + nu))  (same material),
//   F_n = 4/3 E* sqrt(R*) delta^{3/2},  k_n = dF_n/d delta = 2 E* sqrt(R* delta),
//   k_t = 8 G* sqrt(R* delta),  F_t = -k_t u_s,  |F_t| <= mu F_n.
#include <bdem/core/error.hpp>
#include <bdem/laws/coulomb_slip.hpp>

#include <cmath>
#include <string>

namespace bdem {

template <class S = double>
struct HertzMindlinContact {
  using Scalar = S;

  struct Params {
    S young = S(0);     // particle Young's modulus [Pa]
    S poisson = S(0);   // particle Poisson's ratio
    S friction = S(0);  // Coulomb coefficient mu

    void validate(std::string_view context) const {
      const std::string c(context);
      require_positive(young, c + " young");
      require(std::isfinite(poisson) && poisson > S(-1) && poisson < S(0.5), c + " poisson",
              poisson, "must lie in (-1, 0.5)");
      require_non_negative(friction, c + " friction");
    }
    S effective_young() const { return young / (S(2) * (S(1) - poisson * poisson)); }
    S effective_shear() const { return young / (S(4) * (S(2) - poisson) * (S(1) + poisson)); }
  };

  static S normal_stiffness(const Params& p, const ContactGeometry<S>& g) {
    return S(2) * p.effective_young() * std::sqrt(g.effective_radius * std::max(g.overlap, S(0)));
  }

  static ContactForce<S> respond(const Params& p, const ContactGeometry<S>& g, Vec3<S>& u_s) {
    const S root = std::sqrt(g.effective_radius * g.overlap);
    const S e_star = p.effective_young();
    ContactForce<S> out;
    out.normal = S(4) / S(3) * e_star * root * g.overlap;
    out.stored_energy = S(8) / S(15) * e_star * root * g.overlap * g.overlap;
    coulomb_tangential(S(8) * p.effective_shear() * root, p.friction, out, u_s);
    return out;
  }
};

}  // namespace bdem
