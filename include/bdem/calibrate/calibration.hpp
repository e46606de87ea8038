#pragma once
// Calibration on monotonic compression and direct tension only (MODEL.md
// 6): few full runs, thanks to the exact scalings of calibrate/scaling.hpp.
//   1. Run the start parameters; measure E, nu, f_c, eps_c, the branch
//      (and, with fit_tension, f_t and G_F of a direct tension test).
//   2. Stress scaling k = E_target / E and strain scaling s = eps_c_target /
//      eps_c put E and eps_c on target at once. What they cannot change are
//      the ratios they leave invariant, each fitted by a factor on a group
//      of bond parameters (relative to the start, in logarithms):
//        nu                          <- alpha = G_b/E_b       (fit_nu)
//        shape f_c / (E eps_c)       <- q, the shape parameter (always)
//        branch sigma(2 eps_c) / f_c <- d, crushing ductility  (fit_branch)
//        f_t / f_c                   <- t, bond sigma_t        (fit_tension)
//      G_F / (f_t eps_c), a length, is checked, not fitted: the bonds'
//      tension softening hardly moves it (scaling.hpp), so with f_t on
//      target G_F follows.
//   3. The factors move together, by a quasi-Newton step (broyden.hpp)
//      from a Jacobian of measured sensitivities (scaling.hpp): a factor
//      moves the other ratios too (a lower sigma_t raises nu), and each run
//      teaches the search how much. A step is shortened so that no factor
//      changes by more than e^max_log_step (alpha: e^max_log_alpha_step).
//   4. Stop when E, f_c, eps_c (and nu, the branch at 2 eps_c, f_t and G_F)
//      are within their tolerances, or after max_runs.
// The runs themselves are callbacks (a monotonic compression and a direct
// tension of the sample), so the same loop calibrates any packing and rig.
#include <bdem/calibrate/broyden.hpp>
#include <bdem/calibrate/scaling.hpp>
#include <bdem/calibrate/targets.hpp>
#include <bdem/rig/tension.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <vector>

namespace bdem {

struct CalibrationSettings {
  MonotonicTargets targets;
  double tolerance = 0.05;          // on E, f_c, eps_c (relative)
  double branch_tolerance = 0.10;   // on the stress at 2 eps_c, relative to the target curve's
  int max_runs = 6;
  ShapeParameter shape = ShapeParameter::compressive_strength;
  double q_min = 0.05, q_max = 20;  // bounds of the shape factor
  bool fit_nu = true;               // fit Poisson's ratio through alpha
  double nu_tolerance = 0.02;       // absolute
  double alpha_min = 0.01, alpha_max = 1.0;
  // Largest change of log alpha in one run: alpha also moves the strength
  // (on the 75 x 150 mm sample a first step of x 3.3 took f_c from 37 to
  // over 60 MPa), so the Poisson search walks rather than jumps.
  double max_log_alpha_step = 0.5;
  double max_log_step = 0.5;        // the same bound for q, d and t
  bool fit_branch = false;          // fit the stress at 2 eps_c through the crushing ductility d
  double d_min = 0.1, d_max = 10;   // bounds of d
  bool fit_tension = false;         // fit f_t of direct tension (t); G_F judged, not fitted
  TensionTargets tension;           // f_t, G_F targets; zeros: fib Model Code 2010 of targets.f_c
  double tension_tolerance = 0.15;  // on f_t (relative); G_F is reported against it

  TensionTargets tension_targets() const {
    return tension.f_t > 0 ? tension : fib2010_tension_targets(targets.f_c);
  }
  void validate() const {
    targets.validate();
    require_positive(tolerance, "calibration tolerance");
    require_positive(branch_tolerance, "calibration branch_tolerance");
    require(max_runs >= 1, "calibration max_runs", max_runs, "must be >= 1");
    require(q_min > 0 && q_max > q_min, "calibration q range", q_max, "needs 0 < q_min < q_max");
    require_positive(nu_tolerance, "calibration nu_tolerance");
    require(alpha_min > 0 && alpha_max > alpha_min, "calibration alpha range", alpha_max,
            "needs 0 < alpha_min < alpha_max");
    require_positive(max_log_alpha_step, "calibration max_log_alpha_step");
    require_positive(max_log_step, "calibration max_log_step");
    require(d_min > 0 && d_max > d_min, "calibration ductility range", d_max, "needs 0 < d_min < d_max");
    require_positive(tension_tolerance, "calibration tension_tolerance");
    require(!(fit_tension && shape == ShapeParameter::ductility), "calibration fit_tension", 1.0,
            "needs the compressive-strength shape parameter (the ductility one moves the tension softening)");
    if (fit_tension) {
      require_positive(tension_targets().f_t, "calibration tension target f_t");
      require_positive(tension_targets().G_F, "calibration tension target G_F");
    }
  }
};

struct CalibrationRun {
  ConcreteParameters params;
  double q = 1;                     // shape factor relative to the start
  double d = 1;                     // crushing ductility factor relative to the start
  double t = 1;                     // tensile strength factor relative to the start
  MonotonicResponse response;
  TensionResponse tension;          // NANs unless fit_tension
  double seconds = 0;               // both tests
  // Relative errors against the targets (response / target - 1).
  double error_E = NAN, error_f_c = NAN, error_eps_c = NAN, error_1_5 = NAN, error_2 = NAN;
  double error_2_5 = NAN, error_3 = NAN;
  double error_nu = NAN;            // absolute: nu - target
  double error_f_t = NAN, error_G_F = NAN;
};

struct CalibrationReport {
  std::vector<CalibrationRun> runs;
  std::size_t best = 0;             // index of the run returned
  bool converged = false;
  const CalibrationRun& result() const { return runs.at(best); }
};

inline double shape_ratio(const MonotonicResponse& r) { return r.f_c / (r.E * r.eps_c); }
// sigma(2 eps_c) / f_c, floored at 1 % (a branch that fell to nothing still
// has a logarithm for the search).
inline double branch_ratio(const MonotonicResponse& r) { return std::max(r.stress_2 / r.f_c, 0.01); }

inline void score_run(CalibrationRun& run, const MonotonicTargets& t, const TensionTargets& tension) {
  const auto& r = run.response;
  run.error_E = r.E / t.E - 1;
  run.error_f_c = r.f_c / t.f_c - 1;
  run.error_eps_c = r.eps_c / t.eps_c - 1;
  // The branch is judged at the model's own eps_c multiples, against the
  // target curve at the same multiples, relative to the target stress there.
  run.error_1_5 = r.stress_1_5 / t.stress(1.5 * t.eps_c) - 1;
  run.error_2 = r.stress_2 / t.stress(2.0 * t.eps_c) - 1;
  run.error_2_5 = r.stress_2_5 / t.stress(2.5 * t.eps_c) - 1;
  run.error_3 = r.stress_3 / t.stress(3.0 * t.eps_c) - 1;
  run.error_nu = r.nu - t.nu;
  run.error_f_t = run.tension.f_t / tension.f_t - 1;
  run.error_G_F = run.tension.G_F / tension.G_F - 1;
}

inline bool within(const CalibrationRun& r, const CalibrationSettings& s) {
  return std::abs(r.error_E) <= s.tolerance && std::abs(r.error_f_c) <= s.tolerance &&
         std::abs(r.error_eps_c) <= s.tolerance &&
         (!s.fit_nu || std::abs(r.error_nu) <= s.nu_tolerance) &&
         (!s.fit_branch || std::abs(r.error_2) <= s.branch_tolerance) &&
         (!s.fit_tension || std::abs(r.error_f_t) <= s.tension_tolerance);
}

// alpha = G_b/E_b of every bond x f.
inline ConcreteParameters scale_alpha(ConcreteParameters p, double f) {
  require_positive(f, "alpha factor");
  p.mortar.alpha *= f;
  p.itz.alpha *= f;
  return p;
}

namespace detail {

// The fitted factors, in the order of the Jacobian's columns and of the
// ratios they fit, its rows (a run fits those its settings switch on).

inline std::vector<CalibrationFactor> active_factors(const CalibrationSettings& s) {
  std::vector<CalibrationFactor> f;
  if (s.fit_nu) f.push_back(CalibrationFactor::alpha);
  f.push_back(CalibrationFactor::q);
  if (s.fit_branch) f.push_back(CalibrationFactor::d);
  if (s.fit_tension) f.push_back(CalibrationFactor::t);
  return f;
}

// The ratio a factor fits, measured (nu itself; logarithms of the others).
inline double fitted_ratio(CalibrationFactor f, const CalibrationRun& r) {
  const auto& m = r.response;
  switch (f) {
    case CalibrationFactor::alpha: return m.nu;
    case CalibrationFactor::q: return std::log(shape_ratio(m));
    case CalibrationFactor::d: return std::log(branch_ratio(m));
    case CalibrationFactor::t: return std::log(r.tension.f_t / m.f_c);
  }
  return NAN;
}
inline double target_ratio(CalibrationFactor f, const MonotonicTargets& t, const TensionTargets& tension) {
  switch (f) {
    case CalibrationFactor::alpha: return t.nu;
    case CalibrationFactor::q: return std::log(t.f_c / (t.E * t.eps_c));
    case CalibrationFactor::d: return std::log(t.stress(2 * t.eps_c) / t.f_c);
    case CalibrationFactor::t: return std::log(tension.f_t / t.f_c);
  }
  return NAN;
}

// Applies the factor e^step to the bonds.
inline ConcreteParameters apply_factor(ConcreteParameters p, CalibrationFactor f, double factor,
                                       ShapeParameter shape) {
  switch (f) {
    case CalibrationFactor::alpha: return scale_alpha(p, factor);
    case CalibrationFactor::q: return scale_shape(p, shape, factor);
    case CalibrationFactor::d: return scale_crushing_ductility(p, factor);
    case CalibrationFactor::t: return scale_tensile_strength(p, factor);
  }
  return p;
}

}  // namespace detail

using MonotonicRun = std::function<std::vector<CurveRow>(const ConcreteParameters&)>;
using TensionRun = std::function<TensionResponse(const ConcreteParameters&)>;

// `run_monotonic(params)` returns the curve rows of one monotonic test;
// `run_tension(params)` the response of one direct tension test (needed
// with fit_tension only).
inline CalibrationReport calibrate(const ConcreteParameters& start, const CalibrationSettings& settings,
                                   const MonotonicRun& run_monotonic,
                                   const std::function<void(const CalibrationRun&)>& on_run = {},
                                   const TensionRun& run_tension = {}) {
  settings.validate();
  start.validate();
  require(!settings.fit_tension || bool(run_tension), "calibration run_tension", 0.0,
          "is needed to fit the direct tension");
  const auto& t = settings.targets;
  const auto tension_targets = settings.tension_targets();
  const auto factors = detail::active_factors(settings);
  const auto n = Eigen::Index(factors.size());
  Eigen::MatrixXd prior(n, n);
  Eigen::VectorXd target(n), max_step(n), lo(n), hi(n), x = Eigen::VectorXd::Zero(n);
  const double log_alpha0 = std::log(start.mortar.alpha);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) prior(i, j) = calibration_sensitivity(factors[i], factors[j], settings.shape);
    target(i) = detail::target_ratio(factors[i], t, tension_targets);
    const bool alpha = factors[i] == CalibrationFactor::alpha;
    max_step(i) = alpha ? settings.max_log_alpha_step : settings.max_log_step;
    switch (factors[i]) {
      case CalibrationFactor::alpha:
        lo(i) = std::log(settings.alpha_min) - log_alpha0;
        hi(i) = std::log(settings.alpha_max) - log_alpha0;
        break;
      case CalibrationFactor::q: lo(i) = std::log(settings.q_min); hi(i) = std::log(settings.q_max); break;
      case CalibrationFactor::d: lo(i) = std::log(settings.d_min); hi(i) = std::log(settings.d_max); break;
      default: lo(i) = -std::log(20.0); hi(i) = std::log(20.0);
    }
  }
  BroydenSearch search(prior);
  auto factor_of = [&](CalibrationFactor f) {
    for (Eigen::Index i = 0; i < n; ++i)
      if (factors[i] == f) return std::exp(x(i));
    return 1.0;
  };
  CalibrationReport report;
  ConcreteParameters params = start;
  for (int k = 0; k < settings.max_runs; ++k) {
    CalibrationRun run;
    run.params = params;
    run.q = factor_of(CalibrationFactor::q);
    run.d = factor_of(CalibrationFactor::d);
    run.t = factor_of(CalibrationFactor::t);
    const auto t0 = std::chrono::steady_clock::now();
    const auto rows = run_monotonic(params);
    if (settings.fit_tension) run.tension = run_tension(params);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.response = monotonic_response(rows);
    score_run(run, t, tension_targets);
    report.runs.push_back(run);
    if (on_run) on_run(run);
    const auto& r = run.response;
    if (!(std::isfinite(r.E) && r.E > 0 && std::isfinite(r.f_c) && r.eps_c > 0))
      throw Error(detail::concat("calibration run ", k + 1,
                                 ": no usable monotonic response (E, f_c or eps_c missing)"));
    auto err = [&](const CalibrationRun& z) {
      auto finite = [](double e) { return std::isfinite(e) ? std::abs(e) : 1.0; };
      return std::abs(z.error_E) + std::abs(z.error_f_c) + std::abs(z.error_eps_c) +
             (settings.fit_nu ? finite(z.error_nu) / t.nu : 0.0) +
             (settings.fit_branch ? finite(z.error_2) : 0.0) +
             (settings.fit_tension ? finite(z.error_f_t) : 0.0);
    };
    if (err(run) < err(report.runs[report.best])) report.best = report.runs.size() - 1;
    if (within(run, settings)) {
      report.best = report.runs.size() - 1;
      report.converged = true;
      break;
    }
    // The ratios now; a ratio this run could not measure (no branch at 2
    // eps_c, a nu or tension missing) is taken as on target, its factor
    // moved only through the others.
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      y(i) = detail::fitted_ratio(factors[i], run);
      if (!std::isfinite(y(i))) y(i) = target(i);
    }
    search.observe(x, y);
    Eigen::VectorXd next = x + search.step(target, max_step);
    next = next.cwiseMax(lo).cwiseMin(hi);
    // The new factors, then the exact scalings measured on this run (they
    // keep every ratio; the next run measures what the factors did).
    for (Eigen::Index i = 0; i < n; ++i)
      params = detail::apply_factor(params, factors[i], std::exp(next(i) - x(i)), settings.shape);
    params = scale_concrete(params, t.E / r.E, t.eps_c / r.eps_c);
    x = next;
  }
  return report;
}

}  // namespace bdem
