#pragma once
// Exact scalings of the concrete model's monotonic response (MODEL.md 6).
// At a fixed packing and a quasi-static rate, the bond law's stress is a
// function of strain with parameters of two kinds: moduli and strengths
// (stresses) and softening scales (strains). Hence
//   * stress scaling k: every modulus and strength x k (bonds, contacts,
//     platens) => sigma(eps) -> k sigma(eps):        E, f_c x k; eps_c kept;
//   * strain scaling s: every strength x s and every softening scale x s,
//     moduli kept => sigma(eps) -> s sigma(eps / s): f_c, eps_c x s; E kept.
// Bonds scale exactly; contacts created by failure follow the stress
// scaling exactly and the strain scaling only approximately (their
// stiffness is not a strength), which the refinement runs correct.
// The ratio f_c / (E eps_c) is invariant under both: it is the "shape" the
// calibration fits with a shape parameter (softening ductility).
#include <bdem/concrete.hpp>

namespace bdem {

inline CyclicDamageBond<double>::Params scale_bond(CyclicDamageBond<double>::Params p, double k,
                                                   double s) {
  p.E_b *= k;
  p.sigma_t *= k * s;
  p.sigma_c *= k * s;
  p.cohesion *= k * s;
  p.tension_softening *= s;
  p.compression_softening *= s;
  p.shear_softening *= s;
  p.residual_compaction *= s;  // (0, never fading, stays 0)
  return p;
}

inline ConcreteParameters scale_concrete(ConcreteParameters p, double k, double s) {
  require_positive(k, "stress scaling k");
  require_positive(s, "strain scaling s");
  p.mortar = scale_bond(p.mortar, k, s);
  p.itz = scale_bond(p.itz, k, s);
  p.contact.young *= k;
  p.platen.young *= k;
  return p;
}

// Compressive strength factor q: sigma_c of every bond x q (the default
// shape parameter: bonds that crush earlier round the curve before the
// peak, lowering f_c / (E eps_c); the residual plateau follows rho_c).
inline ConcreteParameters scale_compressive_strength(ConcreteParameters p, double q) {
  require_positive(q, "compressive strength factor q");
  p.mortar.sigma_c *= q;
  p.itz.sigma_c *= q;
  return p;
}

// Crushing ductility d: the compressive and shear softening scales and the
// residual compaction x d, the tensile ones kept (so the direct tension's
// G_F stays): the descending branch of compression past the peak falls
// more slowly as d grows, while the peak hardly moves (the V2/V3 trials of
// docs/archive/RESULTS-40x80-2026-12-22.md).
inline ConcreteParameters scale_crushing_ductility(ConcreteParameters p, double d) {
  require_positive(d, "crushing ductility factor d");
  for (auto* b : {&p.mortar, &p.itz}) {
    b->compression_softening *= d;
    b->shear_softening *= d;
    b->residual_compaction *= d;
  }
  return p;
}

// Softening ductility q: every softening scale x q, strengths kept (a
// shape parameter: more ductile bonds descend more slowly after the peak;
// its effect on the shape ratio was measured to be weak, docs/archive/RESULTS-40x80-2026-12-22.md):
// the crushing ductility and the tensile softening together.
inline ConcreteParameters scale_ductility(ConcreteParameters p, double q) {
  require_positive(q, "ductility factor q");
  p.mortar.tension_softening *= q;
  p.itz.tension_softening *= q;
  return scale_crushing_ductility(p, q);
}

// Expected d log(f_t / f_c) / d log t: weak, as a lower sigma_t lowers f_c
// too (x 0.8: f_t -12 %, f_c -7.5 %; runs T1, T3 of
// docs/calibration/start_file_trials.csv).
inline constexpr double tensile_strength_sensitivity = 0.2;

// Expected d log(sigma(2 eps_c) / f_c) / d log d, the branch fit's first
// secant step (the V2/V3 trials: x3 on both scales took the branch at 2
// eps_c from 0.12 to 0.48 f_c, a slope near 1.3).
inline constexpr double crushing_ductility_sensitivity = 1.0;

// Tensile strength factor t: sigma_t of every bond x t (the direct
// tension's f_t / f_c, which both scalings keep).
inline ConcreteParameters scale_tensile_strength(ConcreteParameters p, double t) {
  require_positive(t, "tensile strength factor t");
  p.mortar.sigma_t *= t;
  p.itz.sigma_t *= t;
  return p;
}

enum class ShapeParameter { compressive_strength, ductility };

inline ConcreteParameters scale_shape(const ConcreteParameters& p, ShapeParameter which, double q) {
  return which == ShapeParameter::compressive_strength ? scale_compressive_strength(p, q)
                                                       : scale_ductility(p, q);
}
// Expected d log(shape ratio) / d log q, the first secant step.
inline double shape_sensitivity(ShapeParameter which) {
  return which == ShapeParameter::compressive_strength ? 0.5 : -0.5;
}

// The factors the calibration fits (calibration.hpp), each with the ratio
// it fits: alpha -> nu, q -> shape f_c / (E eps_c), d -> branch sigma(2
// eps_c) / f_c, t -> f_t / f_c.
enum class CalibrationFactor { alpha, q, d, t };

// The search's first Jacobian: d ratio(row) / d log factor(col), nu itself
// and the logarithms of the other ratios. Measured on the 75 x 150 mm
// sample (docs/calibration/start_file_trials.csv, runs S, T1, T3, W1: a
// lower bond sigma_t raises nu and the shape ratio), except nu's slope on
// alpha, measured on the 40 x 80 mm one; a cross-effect not measured is 0
// and learned from the runs. The tension softening is no factor: x 0.6
// moved G_F / (f_t eps_c) by -2 % (W1), so G_F is judged, not fitted.
inline double calibration_sensitivity(CalibrationFactor row, CalibrationFactor col, ShapeParameter shape) {
  using F = CalibrationFactor;
  if (row == col) {
    switch (row) {
      case F::alpha: return -0.04;
      case F::q: return shape_sensitivity(shape);
      case F::d: return crushing_ductility_sensitivity;
      case F::t: return tensile_strength_sensitivity;
    }
  }
  if (col == F::t) {
    switch (row) {
      case F::alpha: return -0.14;
      case F::q: return -0.41;
      case F::d: return -0.08;
      default: return 0;
    }
  }
  return 0;
}

}  // namespace bdem
