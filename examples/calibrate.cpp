// Calibrates the concrete model on monotonic compression and direct tension
// only (MODEL.md 6): E, f_c and eps_c by the exact stress and strain
// scalings; nu, the shape ratio f_c / (E eps_c), the branch and f_t by
// factors on the bonds (calibration.hpp); then writes a parameter file
// for cyclic_compression and an honest report (every number in it is
// recomputed from the runs' own curves, which are kept).
//
//   calibrate --config examples/configs/monotonic_default.json --out out/calibration
//             [--E 30e9 --nu 0.2 --f_c 40e6 --eps_c 0.0022] [--max-runs 6] [--threads N]
//             [--fit-branch] [--fit-tension] [--tension-rate 1] [--tension-strain 1e-3]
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
std::string tension_curve(std::size_t k) { return "run" + std::to_string(k) + "_tension_curve.csv"; }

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

  // 3. Calibrate: each trial is a monotonic compression test (and, with
  //    --fit-tension, a direct tension test between glued platens).
  bdem::CalibrationSettings settings;
  settings.targets = opt.targets;
  settings.tolerance = opt.tolerance;
  settings.max_runs = opt.max_runs;
  settings.fit_branch = opt.fit_branch;
  settings.fit_tension = opt.fit_tension;
  bdem::CompressionRunConfig pull = cfg;
  pull.run.strain_rate = opt.tension_rate;
  std::size_t index = 0, pulled = 0;
  auto run_monotonic = [&](const bdem::ConcreteParameters& p) {
    auto test = bdem::make_concrete_test(packing, p, cfg.protocol, cfg.run);
    std::printf("run %zu: E_b(MM) %.4g GPa, sigma_t(MM) %.4g MPa, tension softening %.3g\n", ++index,
                p.mortar.E_b / 1e9, p.mortar.sigma_t / 1e6, p.mortar.tension_softening);
    auto rows = bdem::run_protocol_with_progress(test, cfg.run.output_every, {}, {}, &bdem::stop_requested);
    if (bdem::stop_requested) throw bdem::Error("calibration interrupted");
    write_curve(out / run_curve(index), test, rows);
    return rows;
  };
  auto run_tension = [&](const bdem::ConcreteParameters& p, double strain, const std::string& file) {
    std::printf("direct tension (to a tensile strain of %.3g at %.3g /s):\n", strain, opt.tension_rate);
    pull.protocol = bdem::Protocol::direct_tension(strain);
    auto test = bdem::make_concrete_test(packing, p, pull.protocol, pull.run);
    const auto rows = bdem::run_protocol_with_progress(test, pull.run.output_every, {}, {}, &bdem::stop_requested);
    if (bdem::stop_requested) throw bdem::Error("calibration interrupted");
    write_curve(out / file, test, rows);
    return bdem::tension_response(rows, pull.protocol, test.rig->height0());
  };
  bdem::stop_on_signals();
  const auto report = bdem::calibrate(
      cfg.model, settings, run_monotonic, bdem::print_calibration_run,
      [&](const bdem::ConcreteParameters& p) { return run_tension(p, opt.tension_strain, tension_curve(++pulled)); });
  const auto& best = report.result();

  // 4. The direct tension of the calibrated parameters through the
  //    softening branch, f_t and G_F against fib Model Code 2010.
  const auto fib = bdem::fib2010_tension_targets(opt.targets.f_c);
  const std::string final_tension = "tension_curve.csv";
  const auto tension = run_tension(best.params, opt.fracture_strain, final_tension);

  // 5. The calibrated parameter file (the cyclic test with these
  //    parameters) and the report.
  bdem::CompressionRunConfig calibrated = cfg;
  calibrated.model = best.params;
  calibrated.vtk = true;
  const std::vector<double> multiples{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  std::ofstream(out / "calibrated.json")
      << bdem::compression_config_json(calibrated, true, multiples, 0.5e6, 0).dump(2) << '\n';
  std::ofstream(out / "calibration_report.json")
      << bdem::calibration_report_json(report, opt.targets, tension, fib, final_tension, run_curve,
                                                 tension_curve).dump(2)
      << '\n';
  bdem::print_calibration_summary(report, opt.targets, tension, fib, out);
  return report.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return bdem::run_guarded([&] { return run(argc, argv); });
}
