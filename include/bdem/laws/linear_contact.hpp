#pragma once
// Linear spring contact with Coulomb friction (MODEL.md 2.4):
//   k_n = 2 E R*  (R* = r_i r_j / (r_i + r_j); a wall: R* = r), so the
//   contact stiffness scales with particle size as in YADE's FrictPhys;
//   F_n = k_n delta; k_t = ratio k_n; |F_t| <= mu F_n.
#include <bdem/core/error.hpp>
#include <bdem/laws/coulomb_slip.hpp>

#include <string>

namespace bdem {

template <class S = double>
struct LinearContact {
  using Scalar = S;

  struct Params {
    S young = S(0);             // E_c, contact modulus [Pa]
    S stiffness_ratio = S(0);   // k_t / k_n
    S friction = S(0);          // Coulomb coefficient mu

    void validate(std::string_view context) const {
      const std::string c(context);
      require_positive(young, c + " young");
      require_non_negative(stiffness_ratio, c + " stiffness_ratio");
      require_non_negative(friction, c + " friction");
    }
  };

  static S normal_stiffness(const Params& p, const ContactGeometry<S>& g) {
    return S(2) * p.young * g.effective_radius;
  }

  static ContactForce<S> respond(const Params& p, const ContactGeometry<S>& g, Vec3<S>& u_s) {
    const S k_n = normal_stiffness(p, g);
    ContactForce<S> out;
    out.normal = k_n * g.overlap;
    out.stored_energy = S(0.5) * k_n * g.overlap * g.overlap;
    coulomb_tangential(p.stiffness_ratio * k_n, p.friction, out, u_s);
    return out;
  }
};

}  // namespace bdem
