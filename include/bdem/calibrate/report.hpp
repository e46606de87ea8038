#pragma once
// What the calibrate driver reports (docs/RESULTS.md, "Calibration"): a
// line per run (with its direct tension when the calibration fits it) and
// the final table.
#include <bdem/calibrate/calibration.hpp>
#include <bdem/calibrate/targets.hpp>
#include <bdem/rig/tension.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace bdem {

// After each calibration run.
inline void print_calibration_run(const CalibrationRun& r) {
  std::printf("  -> E %.3f GPa (%+.1f %%), f_c %.2f MPa (%+.1f %%), eps_c %.3e (%+.1f %%), "
              "nu %.3f (alpha %.4g); sigma at 1.5/2/2.5/3 eps_c %+.1f/%+.1f/%+.1f/%+.1f %% "
              "(q %.3g, d %.3g), %.0f s\n",
              r.response.E / 1e9, 100 * r.error_E, r.response.f_c / 1e6, 100 * r.error_f_c, r.response.eps_c,
              100 * r.error_eps_c, r.response.nu, r.params.mortar.alpha, 100 * r.error_1_5, 100 * r.error_2,
              100 * r.error_2_5, 100 * r.error_3, r.q, r.d, r.seconds);
  if (std::isfinite(r.tension.f_t))
    std::printf("     direct tension: f_t %.2f MPa (%+.1f %%), G_F %.1f N/m (%+.1f %%) (t %.3g)%s\n",
                r.tension.f_t / 1e6, 100 * r.error_f_t, r.tension.G_F, 100 * r.error_G_F, r.t,
                r.tension.softened ? "" : ", not softened to 1 % of f_t: G_F a lower bound");
}

inline double total_seconds(const CalibrationReport& report) {
  double total = 0;
  for (const auto& r : report.runs) total += r.seconds;
  return total;
}

// The final table: the best run against the targets, and the direct tension.
inline void print_calibration_summary(const CalibrationReport& report, const MonotonicTargets& targets,
                                      const TensionResponse& tension, const TensionTargets& fib,
                                      const std::filesystem::path& out) {
  const auto& best = report.result();
  std::printf("\ncalibration %s after %zu run(s), %.0f s; best run %zu:\n"
              "  E     %.3f GPa  target %.3f  error %+.1f %%\n"
              "  f_c   %.2f MPa  target %.2f  error %+.1f %%\n"
              "  eps_c %.3e      target %.3e error %+.1f %%\n"
              "  nu    %.3f      target %.3f (fitted through alpha = %.4g)\n"
              "  sigma at 1.5, 2, 2.5, 3 eps_c: errors %+.1f, %+.1f, %+.1f, %+.1f %% (target curve)\n"
              "  direct tension: f_t %.2f MPa (fib MC2010 %.2f, %+.1f %%), G_F %.1f N/m (fib MC2010 %.1f, "
              "%+.1f %%)%s\n"
              "wrote %s/calibrated.json and calibration_report.json\n",
              report.converged ? "converged" : "did NOT converge", report.runs.size(), total_seconds(report),
              report.best + 1, best.response.E / 1e9, targets.E / 1e9, 100 * best.error_E, best.response.f_c / 1e6,
              targets.f_c / 1e6, 100 * best.error_f_c, best.response.eps_c, targets.eps_c, 100 * best.error_eps_c,
              best.response.nu, targets.nu, best.params.mortar.alpha, 100 * best.error_1_5, 100 * best.error_2,
              100 * best.error_2_5, 100 * best.error_3, tension.f_t / 1e6, fib.f_t / 1e6,
              100 * (tension.f_t / fib.f_t - 1), tension.G_F, fib.G_F, 100 * (tension.G_F / fib.G_F - 1),
              tension.softened ? "" : " (not softened to 1 % of f_t: a lower bound)", out.c_str());
}

}  // namespace bdem
