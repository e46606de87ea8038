#pragma once
// Calibration on monotonic compression only (MODEL.md 6): few full runs,
// thanks to the exact scalings of calibrate/scaling.hpp.
//   1. Run the start parameters; measure E, f_c, eps_c, the branch.
//   2. Stress scaling k = E_target / E and strain scaling s = eps_c_target /
//      eps_c put E and eps_c on target at once. What scaling cannot change
//      is the shape ratio f_c / (E eps_c); a shape parameter q (default:
//      the bonds' compressive strength factor) is fitted to it by a secant
//      iteration on log q, each trial followed by the scalings.
//   3. Poisson's ratio (fit_nu), before the shape: while nu is out of its
//      tolerance, a run changes only the bonds' alpha = G_b/E_b (a secant on
//      log alpha: nu falls as alpha grows) and the scalings.
//   4. The branch (fit_branch): the stress at 2 eps_c relative to f_c is
//      invariant under both scalings, so a second shape parameter, the
//      crushing ductility d (scale_crushing_ductility), is fitted to it by
//      its own secant on log d in the same runs as q (each parameter moves
//      mainly its own ratio; the secants take what remains).
//   5. Stop when E, f_c, eps_c (and nu, and the branch at 2 eps_c) are
//      within their tolerances (and report the descending branch at 1.5,
//      2, 2.5 and 3 eps_c against the target curve), or after max_runs.
// The run itself is a callback (a monotonic compression of the sample),
// so the same loop calibrates any packing and any rig settings.
#include <bdem/calibrate/scaling.hpp>
#include <bdem/calibrate/targets.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <vector>

namespace bdem {

struct CalibrationSettings {
  MonotonicTargets targets;
  double tolerance = 0.05;          // on E, f_c, eps_c (relative)
  double branch_tolerance = 0.10;   // on the stress at 1.5 and 2 eps_c (relative to f_c... of the target curve)
  int max_runs = 6;
  ShapeParameter shape = ShapeParameter::compressive_strength;
  double q_min = 0.05, q_max = 20;  // bounds of the shape factor
  bool fit_nu = true;               // fit Poisson's ratio through alpha
  double nu_tolerance = 0.02;       // absolute
  double alpha_min = 0.01, alpha_max = 1.0;
  // Largest change of log alpha in one run: alpha also moves the strength
  // (on the 75 x 150 mm sample a first step of x 3.3 took f_c from 37 to
  // over 60 MPa), so the Poisson secant walks rather than jumps.
  double max_log_alpha_step = 0.5;
  bool fit_branch = false;          // fit the stress at 2 eps_c through the crushing ductility d
  double d_min = 0.1, d_max = 10;   // bounds of d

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
    require(d_min > 0 && d_max > d_min, "calibration ductility range", d_max, "needs 0 < d_min < d_max");
  }
};

struct CalibrationRun {
  ConcreteParameters params;
  double q = 1;                     // shape factor relative to the start
  double d = 1;                     // crushing ductility factor relative to the start
  MonotonicResponse response;
  double seconds = 0;
  // Relative errors against the targets (response / target - 1).
  double error_E = NAN, error_f_c = NAN, error_eps_c = NAN, error_1_5 = NAN, error_2 = NAN;
  double error_2_5 = NAN, error_3 = NAN;
  double error_nu = NAN;            // absolute: nu - target
};

struct CalibrationReport {
  std::vector<CalibrationRun> runs;
  std::size_t best = 0;             // index of the run returned
  bool converged = false;
  const CalibrationRun& result() const { return runs.at(best); }
};

inline double shape_ratio(const MonotonicResponse& r) { return r.f_c / (r.E * r.eps_c); }
// sigma(2 eps_c) / f_c, floored at 1 % (a branch that fell to nothing still
// has a logarithm for the secant).
inline double branch_ratio(const MonotonicResponse& r) { return std::max(r.stress_2 / r.f_c, 0.01); }

inline void score_run(CalibrationRun& run, const MonotonicTargets& t) {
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
}

inline bool within(const CalibrationRun& r, const CalibrationSettings& s) {
  return std::abs(r.error_E) <= s.tolerance && std::abs(r.error_f_c) <= s.tolerance &&
         std::abs(r.error_eps_c) <= s.tolerance &&
         (!s.fit_nu || std::abs(r.error_nu) <= s.nu_tolerance) &&
         (!s.fit_branch || std::abs(r.error_2) <= s.branch_tolerance);
}

// alpha = G_b/E_b of every bond x f.
inline ConcreteParameters scale_alpha(ConcreteParameters p, double f) {
  require_positive(f, "alpha factor");
  p.mortar.alpha *= f;
  p.itz.alpha *= f;
  return p;
}

// `run_monotonic(params)` returns the curve rows of one monotonic test.
inline CalibrationReport calibrate(
    const ConcreteParameters& start, const CalibrationSettings& settings,
    const std::function<std::vector<CurveRow>(const ConcreteParameters&)>& run_monotonic,
    const std::function<void(const CalibrationRun&)>& on_run = {}) {
  settings.validate();
  start.validate();
  const auto& t = settings.targets;
  const double target_shape = t.f_c / (t.E * t.eps_c);
  CalibrationReport report;
  double q = 1;  // shape factor relative to the start
  double d = 1;  // crushing ductility factor relative to the start
  const double target_branch = t.stress(2 * t.eps_c) / t.f_c;
  std::vector<std::pair<double, double>> branch_history;  // (log d, log branch ratio)
  // (log q, log shape) of earlier runs for the secant.
  std::vector<std::pair<double, double>> shape_history;
  // (log alpha, nu) of earlier runs for the Poisson secant; the first step
  // from d nu / d log alpha measured on the default sample (docs/RESULTS.md).
  std::vector<std::pair<double, double>> nu_history;
  constexpr double nu_sensitivity = -0.04;
  ConcreteParameters params = start;
  for (int k = 0; k < settings.max_runs; ++k) {
    CalibrationRun run;
    run.params = params;
    run.q = q;
    run.d = d;
    const auto t0 = std::chrono::steady_clock::now();
    const auto rows = run_monotonic(params);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.response = monotonic_response(rows);
    score_run(run, t);
    report.runs.push_back(run);
    if (on_run) on_run(run);
    const auto& r = run.response;
    if (!(std::isfinite(r.E) && r.E > 0 && std::isfinite(r.f_c) && r.eps_c > 0))
      throw Error(detail::concat("calibration run ", k + 1,
                                 ": no usable monotonic response (E, f_c or eps_c missing)"));
    auto err = [&](const CalibrationRun& x) {
      return std::abs(x.error_E) + std::abs(x.error_f_c) + std::abs(x.error_eps_c) +
             (settings.fit_nu ? std::abs(x.error_nu) / t.nu : 0.0) +
             (settings.fit_branch && std::isfinite(x.error_2) ? std::abs(x.error_2) : 0.0);
    };
    if (err(run) < err(report.runs[report.best])) report.best = report.runs.size() - 1;
    if (within(run, settings)) {
      report.best = report.runs.size() - 1;
      report.converged = true;
      break;
    }
    const double k_stress = t.E / r.E, s_strain = t.eps_c / r.eps_c;
    // Poisson first (alpha only, a secant on log alpha; alpha also softens
    // E, which the scalings take back), then the shape with alpha fixed:
    // a shape secant across runs of different alpha would mix the two.
    if (settings.fit_nu && std::isfinite(r.nu) && std::abs(run.error_nu) > settings.nu_tolerance) {
      const double log_alpha = std::log(params.mortar.alpha);
      nu_history.push_back({log_alpha, r.nu});
      double slope = nu_sensitivity;
      const std::size_t n = nu_history.size();
      if (n >= 2 && nu_history[n - 1].first != nu_history[n - 2].first) {
        const double s = (nu_history[n - 1].second - nu_history[n - 2].second) /
                         (nu_history[n - 1].first - nu_history[n - 2].first);
        if (s < 0.1 * nu_sensitivity) slope = s;  // (keep the known direction)
      }
      const double step = std::clamp((t.nu - r.nu) / slope, -settings.max_log_alpha_step,
                                     settings.max_log_alpha_step);
      const double next =
          std::clamp(log_alpha + step, std::log(settings.alpha_min), std::log(settings.alpha_max));
      params = scale_concrete(scale_alpha(params, std::exp(next - log_alpha)), k_stress, s_strain);
      shape_history.clear();
      branch_history.clear();
      continue;
    }
    // Shape: secant on log q once two values of q were run, else a first
    // step from the expected sensitivity.
    shape_history.push_back({std::log(q), std::log(shape_ratio(r))});
    const double miss = std::log(target_shape) - std::log(shape_ratio(r));
    double log_q = std::log(q);
    if (std::abs(miss) > 0.5 * settings.tolerance) {
      const double expected = shape_sensitivity(settings.shape);
      double slope = expected;
      const std::size_t n = shape_history.size();
      if (n >= 2 && shape_history[n - 1].first != shape_history[n - 2].first) {
        slope = (shape_history[n - 1].second - shape_history[n - 2].second) /
                (shape_history[n - 1].first - shape_history[n - 2].first);
        if (!(slope * expected > 0.02 * expected * expected)) slope = expected;  // keep the known direction
      }
      log_q = std::clamp(log_q + miss / slope, std::log(settings.q_min), std::log(settings.q_max));
    }
    // Branch: the same secant on log d (its history restarts with alpha).
    double log_d = std::log(d);
    if (settings.fit_branch && std::isfinite(r.stress_2) &&
        std::abs(run.error_2) > 0.5 * settings.branch_tolerance) {
      branch_history.push_back({log_d, std::log(branch_ratio(r))});
      double slope = crushing_ductility_sensitivity;
      const std::size_t n = branch_history.size();
      if (n >= 2 && branch_history[n - 1].first != branch_history[n - 2].first) {
        const double s = (branch_history[n - 1].second - branch_history[n - 2].second) /
                         (branch_history[n - 1].first - branch_history[n - 2].first);
        if (s > 0.1 * crushing_ductility_sensitivity) slope = s;  // (keep the known direction)
      }
      log_d = std::clamp(log_d + (std::log(target_branch) - std::log(branch_ratio(r))) / slope,
                         std::log(settings.d_min), std::log(settings.d_max));
    }
    // New shape factors, then the exact scalings measured on this run (they
    // leave the shape unchanged; the next run measures what q and d did).
    params = scale_concrete(scale_crushing_ductility(scale_shape(params, settings.shape, std::exp(log_q) / q),
                                                     std::exp(log_d) / d),
                            k_stress, s_strain);
    q = std::exp(log_q);
    d = std::exp(log_d);
  }
  return report;
}

}  // namespace bdem
