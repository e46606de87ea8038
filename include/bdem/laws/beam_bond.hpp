#pragma once
// BeamBond: elastic-brittle bond with bending and twisting moments, PFC's
// linear parallel bond (Potyondy & Cundall 2004, "A bonded-particle model
// for rock", Int. J. Rock Mech. Min. Sci. 41, 1329-1364, Eqs. 8-14; as
// LAMMPS' bond style bpm/rotational with its stiffnesses from one modulus).
// A beam of the bond's circular section, radius R, length L0:
//
//   sigma_n = E eps_n,  tau = G gamma,         G = E / kratio    (forces)
//   sigma_b = E eps_b,  tau_t = G gamma_t                        (moments)
//
// with the outer-fibre strains eps_b = R theta_b / L0 and gamma_t =
// R theta_t / L0 of the bending and twisting rotations of j relative to i
// (laws/concepts.hpp, BondRotation): the moments are M_b = E I theta_b / L0
// and M_t = G J theta_t / L0, I = pi R^4 / 4, J = 2 I, PFC's
// k_n I theta_b and k_s J theta_t with k_n = E / L0, k_s = G / L0. The bond
// breaks when the largest stresses of its section (PFC's, moment
// contribution factor 1) exceed its strengths, in PFC's order:
//
//   tension when sigma_n + |sigma_b| > tensile_strength          (pb_ten)
//   shear   when |tau| + |tau_t| > cohesion - sigma_n tan(phi)  (pb_coh, pb_fa)
//
// A broken bond carries nothing.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>
#include <bdem/laws/parallel_bond.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace bdem {

template <class S = double>
class BeamBond {
public:
  using Scalar = S;

  // ParallelBond's parameters (PFC's pb_emod, pb_kratio, pb_ten, pb_coh,
  // tan pb_fa); the moments follow from the same moduli.
  using Params = typename ParallelBond<S>::Params;

  // The rotation strains the bond has taken up (the forces' strains live in
  // the bond store). Bending is a vector, of j relative to i, perpendicular
  // to n: a swap of the ends turns it round. Twist is the relative rotation
  // about n: a swap turns both round and leaves it.
  struct State {
    static constexpr bool has_direction = true;
    S bending[3] = {S(0), S(0), S(0)};  // eps_b
    S twist = S(0);                     // gamma_t
    bool broken = false;

    void reverse_direction() {
      for (S& b : bending) b = -b;
    }
  };

  static BondStressWithMoments<S> respond(const Params& p, State& s, BondStrain<S>& e,
                                          const BondRotation<S>& r) {
    BondStressWithMoments<S> out;
    if (s.broken) {
      out.damage = S(1);
      return out;
    }
    const Vec3<S> bending = carried(Vec3<S>(s.bending[0], s.bending[1], s.bending[2]), r) + r.bending;
    for (int k = 0; k < 3; ++k) s.bending[k] = bending[k];
    s.twist += r.twist;
    const S G = p.G();
    const S sigma = p.young * e.normal;
    const S sigma_max = sigma + p.young * bending.norm();
    const S tau_max = G * e.shear.norm() + G * std::abs(s.twist);
    if (sigma_max > p.tensile_strength) {
      out.failure = BondFailure::tension;
    } else if (tau_max > shear_strength(p, sigma)) {
      out.failure = BondFailure::shear;
    } else {
      out.normal = sigma;
      out.shear = G * e.shear;
      out.bending = p.young * bending;
      out.twist = G * s.twist;
      return out;
    }
    s.broken = true;
    out.damage = S(1);
    return out;
  }
  // Without rotations (the single-bond driver): the ends do not turn
  // relative to each other over the step, the moments stay.
  static BondStress<S> respond(const Params& p, State& s, BondStrain<S>& e) {
    return respond(p, s, e, BondRotation<S>{});
  }

  // Shear strength at a normal stress (>= 0).
  static S shear_strength(const Params& p, S sigma_n) {
    return std::max(S(0), p.cohesion - sigma_n * p.friction_coefficient);
  }

  static S normal_modulus(const Params& p) { return p.young; }
  static S shear_modulus(const Params& p) { return p.G(); }
  // Per unit volume A L0: (E eps_n^2 + G gamma^2) / 2 for the forces, and
  // M theta / 2 = E I theta_b^2 / (2 L0) over A L0 = E eps_b^2 / 8 for
  // bending (I / A = R^2 / 4), G gamma_t^2 / 4 for twist (J / A = R^2 / 2).
  static S stored_energy_density(const Params& p, const State& s, const BondStrain<S>& e) {
    if (s.broken) return S(0);
    const S bending2 = s.bending[0] * s.bending[0] + s.bending[1] * s.bending[1] + s.bending[2] * s.bending[2];
    return S(0.5) * p.young * e.normal * e.normal + S(0.5) * p.G() * e.shear.squaredNorm() +
           S(0.125) * p.young * bending2 + S(0.25) * p.G() * s.twist * s.twist;
  }
  static S damage(const State& s) { return s.broken ? S(1) : S(0); }

private:
  // The bending strain taken up so far, carried with the pair as the engine
  // carries the shear displacement (parallel/pair_kinematics.hpp): onto the
  // plane perpendicular to the current normal, turned with the pair about
  // it, at its old length (a rigid motion bends nothing).
  static Vec3<S> carried(const Vec3<S>& b, const BondRotation<S>& r) {
    const S length2 = b.squaredNorm();
    if (!(length2 > S(0))) return b;
    const Vec3<S>& n = r.normal;
    Vec3<S> t = b - b.dot(n) * n;
    t += r.turn * n.cross(t);
    const S tt = t.squaredNorm();
    return tt > S(0) ? Vec3<S>(t * std::sqrt(length2 / tt)) : t;
  }
};

}  // namespace bdem
