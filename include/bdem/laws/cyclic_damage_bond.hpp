#pragma once
// CyclicDamageBond: the bond law of the paper's model (MODEL.md 2.3).
//
// Normal part: tension and compression damage on strain envelopes, secant
// unloading (the paper's reading) or the revised paths (compressive
// hardening with elastic unloading, a plastic part of the softening
// compaction, a residual tensile opening, a residual that fades),
// unilateral crack closure with stiffness recovery w_c. Shear part:
// elastic with constant modulus G = alpha E_b, Mohr-Coulomb limit
//     tau_lim = xi c + mu(xi) <-sigma_n>,   xi = (1 - C_t)(1 - D_s),
//     C_t = D_t (the paper) or 1 - f_t(kappa_t)/sigma_t (cohesion_from_strength),
//     mu(xi)  = mu_r + (mu_b - mu_r) xi    (residual friction once xi -> 0),
// radial return (slip) above it; cohesion softens with slip.
// Breakage: xi <= break_tolerance (compression alone never breaks a bond);
// the pair then either is removed or stays as a crack face.
// docs/BOND-LAWS.md gives the equations and the choices made where MODEL.md
// is silent (how kappa_s is tracked under slip, D with plastic strains, ...).
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace bdem {

// Shape of a softening branch past the strength (MODEL.md 2.3 "Envelopes").
// Both shapes share the initial softening slope strength/scale: linear
// reaches zero (or the residual) at kappa_0 + scale, exponential decays
// with e-folding strain `scale`.
enum class SofteningShape : std::uint8_t { linear = 0, exponential = 1 };

inline const char* to_string(SofteningShape s) {
  return s == SofteningShape::linear ? "linear" : "exponential";
}

template <class S = double>
class CyclicDamageBond {
public:
  using Scalar = S;

  // The defaults are the paper's reading, "damage only": secant unloading,
  // no hardening, a residual plateau that never ends, a broken bond lost.
  // The revised paths of MODEL.md 2.3 are switched on by the fields marked
  // (revised); docs/BOND-LAWS.md gives the equations.
  struct Params {
    S E_b = S(30e9);                  // normal modulus [Pa]
    S alpha = S(0.3);                 // G_b / E_b
    S sigma_t = S(4e6);               // tensile strength [Pa]
    S tension_softening = S(2e-4);    // tensile softening scale (strain past the peak)
    S sigma_c = S(40e6);              // compressive strength [Pa]
    S compression_softening = S(2e-3);// compressive softening scale (strain)
    S rho_c = S(0.2);                 // residual compressive stress / sigma_c, in [0, 1]
    S cohesion = S(6e6);              // c [Pa]
    S mu_b = S(0.6);                  // bond friction coefficient
    S shear_softening = S(5e-4);      // shear (cohesion) softening scale (shear strain)
    S mu_r = S(0.4);                  // residual friction (also of crack faces), in [0, mu_b]
    S w_c = S(1);                     // stiffness recovery on crack closure, in [0, 1]
    // (revised) compressive elastic limit / sigma_c, in (0, 1]; below 1 the
    // envelope hardens from there to sigma_c (a parabola leaving the elastic
    // line at its slope), unloading elastically: compaction is plastic.
    S compression_elastic_limit = S(1);
    // (revised) plastic part of the inelastic strain past the compressive
    // peak, in [0, 1]; the rest is damage (loss of unloading stiffness).
    S compression_plastic_fraction = S(0);
    // (revised) residual opening of a softened tensile crack / its
    // inelastic opening, in [0, 1): where unloading meets zero stress.
    S tension_residual_opening = S(0);
    // (revised) compaction past the peak over which the residual rho_c
    // sigma_c fades, exp(-x / scale); 0: it never fades.
    S residual_compaction = S(0);
    // (revised) a broken bond leaves crack faces (MODEL.md 2.4): its pair
    // carries compression and friction mu_r once back at the bond's plastic
    // offset, nothing while open. false: the bond is removed.
    bool crack_faces = false;
    // (revised) the cohesion a softened tensile crack keeps is the fraction
    // of the tensile strength it still carries, f_t(kappa_t) / sigma_t (the
    // ligament of a cohesive crack), not its secant stiffness 1 - D_t (the
    // paper's reading, false). docs/BOND-LAWS.md.
    bool cohesion_from_strength = false;
    SofteningShape softening = SofteningShape::linear;
    S break_tolerance = S(1e-3);      // break when (1 - C_t)(1 - D_s) <= this, in [0, 1)

    void validate(std::string_view context) const {
      const std::string c(context);
      auto name = [&](const char* n) { return c + ": " + n; };
      require_positive(E_b, name("E_b"));
      require_positive(alpha, name("alpha"));
      require_positive(sigma_t, name("sigma_t"));
      require_positive(tension_softening, name("tension_softening"));
      require_positive(sigma_c, name("sigma_c"));
      require_positive(compression_softening, name("compression_softening"));
      require_in_range(rho_c, S(0), S(1), name("rho_c (residual / sigma_c)"));
      require_positive(cohesion, name("cohesion"));
      require_positive(shear_softening, name("shear_softening"));
      require_non_negative(mu_b, name("mu_b"));
      require_non_negative(mu_r, name("mu_r"));
      require(mu_r <= mu_b, name("mu_r"), mu_r,
              detail::concat("residual friction must not exceed mu_b = ", mu_b));
      require_in_range(w_c, S(0), S(1), name("w_c"));
      require(std::isfinite(compression_elastic_limit) && compression_elastic_limit > S(0) &&
                  compression_elastic_limit <= S(1),
              name("compression_elastic_limit"), compression_elastic_limit, "must lie in (0, 1]");
      require_in_range(compression_plastic_fraction, S(0), S(1),
                       name("compression_plastic_fraction"));
      require(std::isfinite(tension_residual_opening) && tension_residual_opening >= S(0) &&
                  tension_residual_opening < S(1),
              name("tension_residual_opening"), tension_residual_opening, "must lie in [0, 1)");
      require_non_negative(residual_compaction, name("residual_compaction (0: never fades)"));
      require(std::isfinite(break_tolerance) && break_tolerance >= S(0) && break_tolerance < S(1),
              name("break_tolerance"), break_tolerance, "must lie in [0, 1)");
      require(softening == SofteningShape::linear || softening == SofteningShape::exponential,
              name("softening"), int(softening), "must be linear (0) or exponential (1)");
    }

    S G() const { return alpha * E_b; }
    S eps_t0() const { return sigma_t / E_b; }        // elastic limit in tension
    // Compressive elastic limit, and the strain at the compressive peak:
    // the hardening parabola from the limit has the elastic slope there and
    // reaches sigma_c after 2 (sigma_c - limit) / E_b.
    S eps_ce() const { return compression_elastic_limit * sigma_c / E_b; }
    S eps_c0() const { return (S(2) * sigma_c - compression_elastic_limit * sigma_c) / E_b; }
    S gamma_0() const { return cohesion / G(); }      // elastic limit in pure shear
  };

  // History per bond. kappa_t, kappa_c: largest tensile / compressive
  // envelope strains reached; ep_t, ep_c: plastic normal strains (opening,
  // compaction; magnitudes) they left; kappa_s: largest cohesive shear
  // strain (|gamma_el + gamma_p| - mu_b <-sigma_n>/G at a slip step); slip:
  // the accumulated slip (path length of the plastic shear strain);
  // gamma_p: the plastic shear strain vector (net slip, in the frame of the
  // shear strain; not turned with the bond, docs/BOND-LAWS.md); faces: the
  // bond broke and its pair is a crack face. D_*: damages, kept so that the
  // hot path evaluates no transcendental unless a kappa grows. Two parts
  // (core/law_state_column.hpp): what the vector path reads on every step,
  // and what only the scalar path does (slip, crack faces).
  struct Hot {
    S kappa_t = S(0), kappa_c = S(0);
    S D_t = S(0), D_c = S(0), D_s = S(0);
    S ep_t = S(0), ep_c = S(0);
    S C_t = S(0);  // the tensile crack's loss of cohesion (D_t in the paper's reading)
  };
  struct Cold {
    S kappa_s = S(0), slip = S(0);
    S gamma_p[3] = {S(0), S(0), S(0)};
    S faces = S(0);  // 1: broken, a crack face (a Scalar keeps the part padding-free)
    // Dissipation per unit volume by mechanism, for the energy books: the
    // work of the normal stress on the plastic strains, and of the shear
    // stress on slip (bond and crack face); what the bond dissipates beyond
    // them is damage. (Rectangle rule on the step's final stress.)
    S plastic_work = S(0), slip_work = S(0);
  };
  struct State : Hot, Cold {
    static constexpr bool has_direction = true;  // gamma_p, measured from i to j

    // The bond's ends were swapped (BondStore::renumber): the net slip,
    // measured like the shear displacement from i to j, turns round.
    void reverse_direction() {
      for (S& g : this->gamma_p) g = -g;
    }
  };

  // --- envelopes (closed forms, also used by the tests) -------------------

  // Softening function of the strain past the peak x >= 0, in [0, 1].
  static S soften(const Params& p, S x, S scale) {
    if (p.softening == SofteningShape::linear) return std::max(S(0), S(1) - x / scale);
    return std::exp(-x / scale);
  }
  // Tensile stress envelope f_t(kappa), kappa >= 0.
  static S tension_envelope(const Params& p, S kappa) {
    const S e0 = p.eps_t0();
    if (kappa <= e0) return p.E_b * kappa;
    return p.sigma_t * soften(p, kappa - e0, p.tension_softening);
  }
  // Compressive stress envelope f_c(kappa) (magnitude), kappa >= 0: elastic,
  // hardening (when the elastic limit is below sigma_c), softening to the
  // residual, which fades with further compaction when residual_compaction > 0.
  static S compression_envelope(const Params& p, S kappa) {
    const S e0 = p.eps_c0();
    if (kappa <= e0) {
      const S ee = p.eps_ce();
      if (kappa <= ee) return p.E_b * kappa;
      const S x = (kappa - ee) / (e0 - ee), limit = p.compression_elastic_limit * p.sigma_c;
      return limit + (p.sigma_c - limit) * x * (S(2) - x);
    }
    const S x = kappa - e0;
    const S residual =
        p.residual_compaction > S(0) ? p.rho_c * std::exp(-x / p.residual_compaction) : p.rho_c;
    return p.sigma_c * (residual + (S(1) - p.rho_c) * soften(p, x, p.compression_softening));
  }
  // Remaining cohesion fraction 1 - D_s at cohesive shear strain kappa_s.
  static S cohesion_fraction(const Params& p, S kappa_s) {
    const S g0 = p.gamma_0();
    if (kappa_s <= g0) return S(1);
    return soften(p, kappa_s - g0, p.shear_softening);
  }
  // Plastic strains (magnitudes) left by the envelope strains. Tension: a
  // fraction of the inelastic opening kappa - f_t/E. Compression: all the
  // inelastic strain of the hardening range, and a fraction of what the
  // softening range adds.
  static S tension_plastic_strain(const Params& p, S kappa_t) {
    if (kappa_t <= p.eps_t0() || p.tension_residual_opening == S(0)) return S(0);
    return p.tension_residual_opening * (kappa_t - tension_envelope(p, kappa_t) / p.E_b);
  }
  static S compression_plastic_strain(const Params& p, S kappa_c) {
    if (kappa_c <= p.eps_ce()) return S(0);
    const S e0 = p.eps_c0(), peak = e0 - p.sigma_c / p.E_b;
    if (kappa_c <= e0) return kappa_c - compression_envelope(p, kappa_c) / p.E_b;
    if (p.compression_plastic_fraction == S(0)) return peak;
    return peak + p.compression_plastic_fraction *
                      (kappa_c - compression_envelope(p, kappa_c) / p.E_b - peak);
  }
  // Damage = loss of the unloading stiffness: 1 - f(kappa) / (E (kappa - eps_p)).
  // Without plastic strains this is MODEL.md's secant loss 1 - f / (E kappa).
  static S tension_damage(const Params& p, S kappa) {
    if (kappa <= p.eps_t0()) return S(0);
    const S f = tension_envelope(p, kappa);
    return std::clamp(S(1) - f / (p.E_b * (kappa - tension_plastic_strain(p, kappa))), S(0), S(1));
  }
  static S compression_damage(const Params& p, S kappa) {
    if (kappa <= p.eps_c0()) return S(0);
    const S f = compression_envelope(p, kappa);
    return std::clamp(S(1) - f / (p.E_b * (kappa - compression_plastic_strain(p, kappa))), S(0),
                      S(1));
  }
  // Shear limit for a state and a normal stress (a crack face: friction only).
  static S shear_limit(const Params& p, const State& s, S sigma_n) {
    if (s.faces != S(0)) return p.mu_r * std::max(S(0), -sigma_n);
    const S xi = (S(1) - s.C_t) * (S(1) - s.D_s);
    return xi * p.cohesion + (p.mu_r + (p.mu_b - p.mu_r) * xi) * std::max(S(0), -sigma_n);
  }

  // --- the kernel -----------------------------------------------------------

  static BondStress<S> respond(const Params& p, State& s, BondStrain<S>& e) {
    const S plastic0 = s.ep_t + s.ep_c, slip0 = s.slip;
    BondStress<S> out = cohesive(p, s, e);
    s.plastic_work += std::abs(out.normal) * (s.ep_t + s.ep_c - plastic0);
    s.slip_work += out.shear.norm() * (s.slip - slip0);
    return out;
  }

  static S normal_modulus(const Params& p) { return p.E_b; }
  static S shear_modulus(const Params& p) { return p.alpha * p.E_b; }

  // 1/2 k (eps - eps_p)^2 with the active branch stiffness, plus 1/2 G gamma_el^2.
  static S stored_energy_density(const Params& p, const State& s, const BondStrain<S>& e) {
    const S d = e.normal - (s.ep_t - s.ep_c);
    if (s.faces != S(0)) {
      if (d >= S(0)) return S(0);
    } else if ((S(1) - s.C_t) * (S(1) - s.D_s) <= p.break_tolerance) {
      return S(0);
    }
    const S k = d >= S(0) ? (S(1) - s.D_t) * (S(1) - s.D_c) * p.E_b
                          : (S(1) - s.D_c) * (S(1) - (S(1) - p.w_c) * s.D_t) * p.E_b;
    return S(0.5) * k * d * d + S(0.5) * p.alpha * p.E_b * e.shear.squaredNorm();
  }

  static S damage(const State& s) {
    if (s.faces != S(0)) return S(1);
    return S(1) - (S(1) - s.C_t) * (S(1) - s.D_c) * (S(1) - s.D_s);
  }

private:
  // The bond (or its crack face) without the energy books.
  static BondStress<S> cohesive(const Params& p, State& s, BondStrain<S>& e) {
    const S eps = e.normal;
    const S offset = s.ep_t - s.ep_c;  // the stress-free strain
    if (s.faces != S(0)) [[unlikely]]
      return crack_face(p, s, e, offset);
    S sigma;
    if (eps >= offset) {
      // Tension branch; the tensile envelope strain is measured from the
      // compaction, so that reloading meets the envelope where it left.
      const S et = eps + s.ep_c;
      if (et > s.kappa_t) {
        s.kappa_t = et;
        if (et > p.eps_t0()) {
          s.D_t = std::max(s.D_t, tension_damage(p, et));
          s.C_t = p.cohesion_from_strength ? std::max(s.C_t, S(1) - tension_envelope(p, et) / p.sigma_t)
                                           : s.D_t;
          s.ep_t = tension_plastic_strain(p, et);
        }
      }
      sigma = (S(1) - s.D_t) * (S(1) - s.D_c) * p.E_b * (eps - (s.ep_t - s.ep_c));
    } else {
      sigma = compression(p, s, eps);
    }

    // Shear: elastic trial with constant G, Mohr-Coulomb radial return.
    const S G = p.alpha * p.E_b;
    const S fr = std::max(S(0), -sigma);
    S xi = (S(1) - s.C_t) * (S(1) - s.D_s);
    S lim = xi * p.cohesion + (p.mu_r + (p.mu_b - p.mu_r) * xi) * fr;
    const S g2 = e.shear.squaredNorm();
    if (G * G * g2 > lim * lim) {
      const S g = std::sqrt(g2);
      // Cohesive shear strain from the total shear strain (elastic trial +
      // net slip): a state function that grows only with slip. Slip back
      // towards the start does not raise it: cohesion is lost with the
      // largest displacement, not with the distance slid to and fro.
      const Vec3<S> total(e.shear[0] + s.gamma_p[0], e.shear[1] + s.gamma_p[1],
                          e.shear[2] + s.gamma_p[2]);
      const S kc = total.norm() - p.mu_b * fr / G;
      if (kc > s.kappa_s) {
        s.kappa_s = kc;
        s.D_s = std::max(s.D_s, S(1) - cohesion_fraction(p, kc));
        xi = (S(1) - s.C_t) * (S(1) - s.D_s);
        lim = xi * p.cohesion + (p.mu_r + (p.mu_b - p.mu_r) * xi) * fr;
      }
      const S g_el = lim / G;
      const S return_fraction = (g - g_el) / g;
      for (int k = 0; k < 3; ++k) s.gamma_p[k] += return_fraction * e.shear[k];
      e.shear *= g_el / g;
      s.slip += g - g_el;
    }

    BondStress<S> out;
    if (xi <= p.break_tolerance) {
      // Tensile or shear capacity exhausted: the cohesive bond is lost now.
      // Mode: the factor that alone reached the tolerance; mixed when only
      // their product did. Without crack faces the bond carries nothing
      // from now on; with them its pair goes on as a crack face, from this
      // step (a bond that fails in shear under compression stays closed).
      const bool t = (S(1) - s.C_t) <= p.break_tolerance;
      const bool sh = (S(1) - s.D_s) <= p.break_tolerance;
      BondFailure mode = t ? BondFailure::tension : (sh ? BondFailure::shear : BondFailure::mixed);
      if (t && sh) mode = s.D_s > s.C_t ? BondFailure::shear : BondFailure::tension;
      if (p.crack_faces) {
        s.faces = S(1);
        out = crack_face(p, s, e, s.ep_t - s.ep_c);
        out.crack_face = true;
      }
      out.failure = mode;
      out.damage = S(1);
      return out;
    }
    out.normal = sigma;
    out.shear = G * e.shear;
    out.damage = S(1) - xi * (S(1) - s.D_c);
    return out;
  }

  // Compression branch (eps below the stress-free strain): the compressive
  // envelope, the plastic compaction it leaves, unilateral recovery w_c.
  static S compression(const Params& p, State& s, S eps) {
    const S ec = s.ep_t - eps;
    if (ec > s.kappa_c) {
      s.kappa_c = ec;
      if (ec > p.eps_ce()) {
        s.D_c = std::max(s.D_c, compression_damage(p, ec));
        s.ep_c = compression_plastic_strain(p, ec);
      }
    }
    return (S(1) - s.D_c) * (S(1) - (S(1) - p.w_c) * s.D_t) * p.E_b * (eps - (s.ep_t - s.ep_c));
  }

  // A crack face (MODEL.md 2.4): open above the stress-free strain of the
  // broken bond (its shear displacement forgotten), closed below it, where
  // it carries the bond's compression branch and Coulomb friction mu_r on
  // the shear displacement accumulated while closed.
  static BondStress<S> crack_face(const Params& p, State& s, BondStrain<S>& e, S offset) {
    BondStress<S> out;
    out.damage = S(1);
    if (e.normal >= offset) {
      e.shear.setZero();
      return out;
    }
    const S sigma = compression(p, s, e.normal);
    const S G = p.alpha * p.E_b;
    const S lim = p.mu_r * std::max(S(0), -sigma);
    const S g2 = e.shear.squaredNorm();
    if (G * G * g2 > lim * lim) {
      const S g = std::sqrt(g2), g_el = lim / G;
      e.shear *= g_el / g;
      s.slip += g - g_el;
    }
    out.normal = sigma;
    out.shear = G * e.shear;
    return out;
  }
};

}  // namespace bdem

// Its vector path for the common case of the engine's bond batches.
#include <bdem/laws/cyclic_damage_bond_lanes.hpp>
