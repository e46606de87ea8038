// Calibrates the concrete model on monotonic compression only (MODEL.md 6):
// E, f_c and eps_c by the exact stress and strain scalings, the shape ratio
// f_c / (E eps_c) by the bonds' compressive strength; then writes a parameter file
// for cyclic_compression and an honest report (every number in it is
// recomputed from the runs' own curves, which are kept).
//
//   calibrate --config examples/configs/monotonic_default.json --out out/calibration
//             [--E 30e9 --nu 0.2 --f_c 40e6 --eps_c 0.0022] [--max-runs 6] [--threads N]
//
// How to calibrate with the library: bdem::calibrate (calibrate/calibration.hpp)
// drives the search and calls back for each monotonic run, which is a
// compression test of the same sample with the trial parameters.
#include <bdem/calibrate/calibration.hpp>
#include <bdem/calibrate/options.hpp>
#include <bdem/calibrate/report.hpp>
#include <bdem/calibrate/report_json.hpp>
#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/io/vtk.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/tension.hpp>
#include <bdem/run/driver.hpp>
#include <bdem/run/progress.hpp>
#include <bdem/run/stop.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

// A run's curve, kept beside the report: its numbers can be recomputed.
void write_curve(const std::filesystem::path& path, const bdem::ConcreteCompressionTest& test,
                 const std::vector<bdem::CurveRow>& rows) {
  bdem::CsvWriter w(path, bdem::curve_columns(bdem::pair_names(test.sim->table())));
  for (const auto& r : rows) w.row(std::span<const double>(bdem::curve_values(r)));
}
std::string run_curve(std::size_t k) { return "run" + std::to_string(k) + "_curve.csv"; }

int run(int argc, char** argv) {
  // 1. The targets and the start parameters; each run goes past 3 eps_c
  //    of the target, where the descending branch is judged.
  const auto opt = bdem::parse_calibrate_options(argc, argv);
  bdem::use_threads(opt.threads);
  bdem::CompressionRunConfig cfg;
  cfg.protocol = bdem::Protocol::monotonic(3.3 * opt.targets.eps_c);
  bdem::read_compression_config(opt.config, cfg);
  cfg.protocol = bdem::Protocol::monotonic(3.3 * opt.targets.eps_c);
  cfg.eps_c = opt.targets.eps_c;
  cfg.vtk = false;
  const std::filesystem::path out = opt.out;
  std::filesystem::create_directories(out);

  // 2. The sample, the same for every run.
  const auto packing = bdem::load_packing(cfg, true);

  // 3. Calibrate: each trial is a monotonic compression test.
  bdem::CalibrationSettings settings;
  settings.targets = opt.targets;
  settings.tolerance = opt.tolerance;
  settings.max_runs = opt.max_runs;
  settings.fit_branch = opt.fit_branch;
  std::size_t index = 0;
  auto run_monotonic = [&](const bdem::ConcreteParameters& p) {
    auto test = bdem::make_concrete_test(packing, p, cfg.protocol, cfg.run);
    std::printf("run %zu: E_b(MM) %.4g GPa, sigma_t(MM) %.4g MPa, tension softening %.3g\n", ++index,
                p.mortar.E_b / 1e9, p.mortar.sigma_t / 1e6, p.mortar.tension_softening);
    auto rows = bdem::run_protocol_with_progress(test, cfg.run.output_every, {}, {}, &bdem::stop_requested);
    if (bdem::stop_requested) throw bdem::Error("calibration interrupted");
    write_curve(out / run_curve(index), test, rows);
    return rows;
  };
  bdem::stop_on_signals();
  const auto report = bdem::calibrate(cfg.model, settings, run_monotonic, bdem::print_calibration_run);
  const auto& best = report.result();

  // 4. Direct tension of the calibrated parameters (glued platens): f_t
  //    and G_F against fib Model Code 2010, a check that the report states,
  //    not a fit (the start file holds the tensile parameters).
  bdem::CompressionRunConfig pull = cfg;
  pull.protocol = bdem::Protocol::direct_tension(5e-3);
  std::printf("direct tension of the calibrated parameters (to a tensile strain of 5e-3):\n");
  auto tension_test = bdem::make_concrete_test(packing, best.params, pull.protocol, pull.run);
  const auto tension_rows = bdem::run_protocol_with_progress(tension_test, pull.run.output_every, {}, {},
                                                             &bdem::stop_requested);
  write_curve(out / "tension_curve.csv", tension_test, tension_rows);
  const auto tension = bdem::tension_response(tension_rows, pull.protocol, tension_test.rig->height0());
  const auto fib = bdem::fib2010_tension_targets(opt.targets.f_c);

  // 5. The calibrated parameter file (the cyclic test with these
  //    parameters) and the report.
  bdem::CompressionRunConfig calibrated = cfg;
  calibrated.model = best.params;
  calibrated.vtk = true;
  const std::vector<double> multiples{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  std::ofstream(out / "calibrated.json")
      << bdem::compression_config_json(calibrated, true, multiples, 0.5e6, 0).dump(2) << '\n';
  std::ofstream(out / "calibration_report.json")
      << bdem::calibration_report_json(report, opt.targets, tension, fib, "tension_curve.csv", run_curve).dump(2)
      << '\n';
  bdem::print_calibration_summary(report, opt.targets, tension, fib, out);
  return report.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return bdem::run_guarded([&] { return run(argc, argv); });
}
