#pragma once
// calibration_report.json (needs nlohmann-json, as every *json* header):
// the targets, the direct tension, and every run with its curve's
// file, response, errors, parameters and time, so that each number can be
// recomputed from the curves kept beside it.
#include <bdem/calibrate/calibration.hpp>
#include <bdem/calibrate/report.hpp>
#include <bdem/io/json_config.hpp>
#include <bdem/rig/tension.hpp>

#include <cmath>
#include <string>

namespace bdem {

// `curve(k)`, `tension_curve_of(k)`: the file names of run k's curves
// (1-based); `tension_curve`: the final direct tension's (the best run's).
template <class CurveName>
config::Json calibration_report_json(const CalibrationReport& report, const MonotonicTargets& t,
                                     const TensionResponse& tension, const TensionTargets& fib,
                                     const std::string& tension_curve, CurveName curve,
                                     CurveName tension_curve_of) {
  using config::Json;
  Json j;
  j["targets"] = {{"E", t.E}, {"nu", t.nu}, {"f_c", t.f_c}, {"eps_c", t.eps_c},
                  {"stress_at_1.5_eps_c", t.stress(1.5 * t.eps_c)}, {"stress_at_2_eps_c", t.stress(2 * t.eps_c)},
                  {"stress_at_2.5_eps_c", t.stress(2.5 * t.eps_c)}, {"stress_at_3_eps_c", t.stress(3 * t.eps_c)}};
  j["tension"] = {{"curve", tension_curve}, {"f_t", tension.f_t}, {"G_F", tension.G_F},
                  {"G_F_post_peak", tension.G_F_post_peak}, {"softened", tension.softened},
                  {"eps_t_peak", tension.eps_t_peak}, {"f_t_target_fib2010", fib.f_t},
                  {"G_F_target_fib2010", fib.G_F}, {"error_f_t", tension.f_t / fib.f_t - 1},
                  {"error_G_F", tension.G_F / fib.G_F - 1}};
  j["converged"] = report.converged;
  j["best_run"] = report.best + 1;
  for (std::size_t k = 0; k < report.runs.size(); ++k) {
    const auto& r = report.runs[k];
    j["runs"].push_back({{"run", k + 1}, {"curve", curve(k + 1)}, {"E", r.response.E}, {"nu", r.response.nu},
                         {"f_c", r.response.f_c}, {"eps_c", r.response.eps_c},
                         {"stress_at_1.5_eps_c", r.response.stress_1_5}, {"stress_at_2_eps_c", r.response.stress_2},
                         {"stress_at_2.5_eps_c", r.response.stress_2_5}, {"stress_at_3_eps_c", r.response.stress_3},
                         {"error_E", r.error_E}, {"error_f_c", r.error_f_c}, {"error_eps_c", r.error_eps_c},
                         {"error_nu", r.error_nu}, {"error_1.5", r.error_1_5}, {"error_2", r.error_2},
                         {"error_2.5", r.error_2_5}, {"error_3", r.error_3}, {"alpha", r.params.mortar.alpha},
                         {"shape_factor_q", r.q}, {"crushing_ductility_d", r.d},
                         {"tensile_strength_t", r.t}, {"seconds", r.seconds}});
    if (std::isfinite(r.tension.f_t))
      j["runs"].back()["tension"] = {{"curve", tension_curve_of(k + 1)}, {"f_t", r.tension.f_t},
                                     {"G_F", r.tension.G_F}, {"G_F_post_peak", r.tension.G_F_post_peak},
                                     {"softened", r.tension.softened}, {"error_f_t", r.error_f_t},
                                     {"error_G_F", r.error_G_F}};
  }
  j["total_seconds"] = total_seconds(report);
  return j;
}

}  // namespace bdem
