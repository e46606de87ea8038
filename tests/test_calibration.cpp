// The calibration converges on a small sample, and its report is honest.
// Targets are the response of a known parameter set (the start parameters
// scaled by known stress, strain and compressive-strength factors), so the calibration
// must find a response within its 5 % tolerance on E, f_c and eps_c; every
// reported number is recomputed here from the runs' own curve rows.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/calibrate/calibration.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_test.hpp>

using namespace bdem;

int main() {
  const auto packing = fixtures::small_concrete_packing(0.02, 0.04, 4e-3, 6e-3, 0.55);
  std::printf("sample: %zu particles\n", packing.size());

  ConcreteParameters start = fixtures::small_sample_concrete();
  for (auto* b : {&start.mortar, &start.itz}) b->sigma_c = 60e6;
  CompressionTestSettings ts;
  ts.strain_rate = 2.0;
  ts.output_every = 50;
  double final_strain = 0;
  std::vector<std::vector<CurveRow>> curves;
  auto run_monotonic = [&](const ConcreteParameters& p) {
    auto test = make_concrete_test(packing, p, Protocol::monotonic(final_strain), ts);
    curves.push_back(run_protocol(test, ts.output_every));
    return curves.back();
  };

  // The truth: known factors away from the start.
  const ConcreteParameters truth = scale_compressive_strength(scale_concrete(start, 1.25, 0.8), 0.6);
  final_strain = 3e-3;
  const auto truth_rows = run_monotonic(truth);
  const auto truth_response = monotonic_response(truth_rows);
  CalibrationSettings settings;
  settings.targets.E = truth_response.E;
  settings.targets.f_c = truth_response.f_c;
  settings.targets.eps_c = truth_response.eps_c;
  settings.targets.nu = 0.2;
  settings.max_runs = 6;
  std::printf("targets (truth run): E %.4g GPa, f_c %.4g MPa, eps_c %.4g\n", truth_response.E / 1e9,
              truth_response.f_c / 1e6, truth_response.eps_c);
  CHECK(std::isfinite(truth_response.E) && truth_response.f_c > 0 && truth_response.eps_c > 0);
  final_strain = 2.2 * truth_response.eps_c;
  curves.clear();
  const auto report = calibrate(start, settings, run_monotonic, [](const CalibrationRun& r) {
    std::printf("  run: E %+.2f %%, f_c %+.2f %%, eps_c %+.2f %%, q %.3g, %.1f s\n", 100 * r.error_E,
                100 * r.error_f_c, 100 * r.error_eps_c, r.q, r.seconds);
  });
  std::printf("converged %d after %zu runs (best %zu)\n", report.converged, report.runs.size(), report.best + 1);
  CHECK(report.converged);
  const auto& best = report.result();
  CHECK(std::abs(best.error_E) <= 0.05);
  CHECK(std::abs(best.error_f_c) <= 0.05);
  CHECK(std::abs(best.error_eps_c) <= 0.05);
  // Honest report: each run's numbers are those of its own curve.
  CHECK(curves.size() == report.runs.size());
  for (std::size_t k = 0; k < report.runs.size() && k < curves.size(); ++k) {
    const auto again = monotonic_response(curves[k]);
    CHECK(again.E == report.runs[k].response.E);
    CHECK(again.f_c == report.runs[k].response.f_c);
    CHECK(again.eps_c == report.runs[k].response.eps_c);
    CHECK_NEAR(report.runs[k].error_f_c, again.f_c / settings.targets.f_c - 1, 1e-15);
  }
  // The calibrated parameters reproduce the reported response when run again.
  const auto check_rows = run_monotonic(best.params);
  const auto rerun = monotonic_response(check_rows);
  CHECK_REL(rerun.f_c, best.response.f_c, 1e-9);
  return check::report("calibration");
}
