// Calibrates the concrete model on monotonic compression only (MODEL.md 6):
// E, f_c and eps_c by the exact stress and strain scalings, the shape ratio
// f_c / (E eps_c) by the bonds' compressive strength; then writes a parameter file
// for cyclic_compression and an honest report (every number in it is
// recomputed from the runs' own curves, which are kept).
//
//   calibrate --config examples/configs/monotonic_default.json --out out/calibration
//             [--E 30e9 --nu 0.2 --f_c 40e6 --eps_c 0.0022] [--max-runs 6] [--threads N]
#include "compression_driver.hpp"

#include <bdem/rig/tension.hpp>

#include <bdem/calibrate/calibration.hpp>

#include <charconv>
#include <cmath>
#include <string>

namespace {

struct CalibrateOptions {
  std::string config, out = "out/calibration";
  bdem::MonotonicTargets targets;
  int max_runs = 6, threads = 0;
  double tolerance = 0.05;
};

double number_option(const std::string& name, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (...) {
  }
  throw bdem::Error("option " + name + " = " + v + ": expected a number");
}
// A finite, positive target value.
double target_option(const std::string& name, const std::string& v) {
  const double x = number_option(name, v);
  if (!std::isfinite(x) || x <= 0) throw bdem::Error("option " + name + " = " + v + ": expected a finite number > 0");
  return x;
}
// A whole number >= lo (no fraction, no trailing characters, within int).
int count_option(const std::string& name, const std::string& v, int lo) {
  int x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo)
    throw bdem::Error("option " + name + " = " + v + ": expected a whole number >= " + std::to_string(lo));
  return x;
}

CalibrateOptions parse(int argc, char** argv) {
  CalibrateOptions o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw bdem::Error("option " + a + ": expected a value after it");
      return argv[++k];
    };
    if (a == "--config") o.config = value();
    else if (a == "--out") o.out = value();
    else if (a == "--E") o.targets.E = target_option(a, value());
    else if (a == "--nu") o.targets.nu = target_option(a, value());
    else if (a == "--f_c") o.targets.f_c = target_option(a, value());
    else if (a == "--eps_c") o.targets.eps_c = target_option(a, value());
    else if (a == "--tolerance") o.tolerance = target_option(a, value());
    else if (a == "--max-runs") o.max_runs = count_option(a, value(), 1);
    else if (a == "--threads") o.threads = count_option(a, value(), 1);
    else if (a == "--help" || a == "-h") {
      std::printf("usage: %s --config START.json [--out DIR] [--E Pa] [--nu -] [--f_c Pa] [--eps_c -]\n"
                  "          [--tolerance 0.05] [--max-runs 6] [--threads N]\n"
                  "  Targets default to the reference concrete (MODEL.md 7): E 30 GPa, nu 0.2,\n"
                  "  f_c 40 MPa, eps_c 0.0022, Popovics/Thorenfeldt descending branch.\n", argv[0]);
      std::exit(0);
    } else throw bdem::Error("unknown option '" + a + "' (see --help)");
  }
  if (o.config.empty()) throw bdem::Error("option --config: the start parameter file is required");
  return o;
}

int run(int argc, char** argv) {
  const auto opt = parse(argc, argv);
#if defined(_OPENMP)
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  driver::RunConfig cfg;
  cfg.protocol = bdem::Protocol::monotonic(3.3 * opt.targets.eps_c);
  driver::read_config(opt.config, cfg);
  // Each run goes past 3 eps_c of the target, where the branch is judged.
  cfg.protocol = bdem::Protocol::monotonic(3.3 * opt.targets.eps_c);
  cfg.eps_c = opt.targets.eps_c;
  cfg.vtk = false;
  const driver::fs::path out = opt.out;
  driver::fs::create_directories(out);
  const auto packing = driver::load_packing(cfg, true);

  bdem::CalibrationSettings settings;
  settings.targets = opt.targets;
  settings.tolerance = opt.tolerance;
  settings.max_runs = opt.max_runs;
  int index = 0;
  std::vector<std::vector<bdem::CurveRow>> curves;
  auto run_monotonic = [&](const bdem::ConcreteParameters& p) {
    auto test = driver::make_test(cfg, packing, p);
    std::printf("run %d: E_b(MM) %.4g GPa, sigma_t(MM) %.4g MPa, tension softening %.3g\n", ++index,
                p.mortar.E_b / 1e9, p.mortar.sigma_t / 1e6, p.mortar.tension_softening);
    auto rows = driver::run_with_progress(test, cfg, {}, {});
    if (driver::stop_requested) throw bdem::Error("calibration interrupted");
    curves.push_back(rows);
    // Keep every run's curve: the report's numbers can be recomputed from them.
    bdem::CsvWriter w(out / ("run" + std::to_string(index) + "_curve.csv"),
                      bdem::curve_columns(bdem::pair_names(test.sim->table())));
    for (const auto& r : rows) w.row(std::span<const double>(bdem::curve_values(r)));
    return rows;
  };
  auto on_run = [](const bdem::CalibrationRun& r) {
    std::printf("  -> E %.3f GPa (%+.1f %%), f_c %.2f MPa (%+.1f %%), eps_c %.3e (%+.1f %%), "
                "nu %.3f (alpha %.4g); sigma at 1.5/2/2.5/3 eps_c %+.1f/%+.1f/%+.1f/%+.1f %%, %.0f s\n",
                r.response.E / 1e9, 100 * r.error_E, r.response.f_c / 1e6, 100 * r.error_f_c,
                r.response.eps_c, 100 * r.error_eps_c, r.response.nu, r.params.mortar.alpha,
                100 * r.error_1_5, 100 * r.error_2, 100 * r.error_2_5, 100 * r.error_3, r.seconds);
  };
  std::signal(SIGINT, driver::on_signal);
  const auto report = bdem::calibrate(cfg.model, settings, run_monotonic, on_run);
  const auto& best = report.result();

  // Direct tension of the calibrated parameters (glued platens): f_t and
  // G_F against fib Model Code 2010 for this f_c (f_ctm = 0.3 (f_c - 8
  // MPa)^(2/3), G_F = 73 f_c^0.18 N/m, f_c in MPa). A check that the
  // report states, not a fit: the start file holds the tensile parameters.
  driver::RunConfig pull = cfg;
  pull.protocol = bdem::Protocol::direct_tension(5e-3);
  std::printf("direct tension of the calibrated parameters (to a tensile strain of 5e-3):\n");
  auto tension_test = driver::make_test(pull, packing, best.params);
  const auto tension_rows = driver::run_with_progress(tension_test, pull, {}, {});
  bdem::CsvWriter tw(out / "tension_curve.csv", bdem::curve_columns(bdem::pair_names(tension_test.sim->table())));
  for (const auto& r : tension_rows) tw.row(std::span<const double>(bdem::curve_values(r)));
  const auto tension = bdem::tension_response(tension_rows, pull.protocol, tension_test.rig->height0());
  const double fcm = opt.targets.f_c / 1e6;
  const double f_t_target = 0.3e6 * std::pow(std::max(fcm - 8, 0.0), 2.0 / 3.0);
  const double G_F_target = 73 * std::pow(fcm, 0.18);

  // The calibrated parameter file: the cyclic test with these parameters.
  driver::RunConfig calibrated = cfg;
  calibrated.model = best.params;
  calibrated.vtk = true;
  const std::vector<double> multiples{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  std::ofstream(out / "calibrated.json")
      << driver::config_json(calibrated, true, multiples, 0.5e6, 0).dump(2) << '\n';

  // Report: targets, reached values, errors, runs and time.
  driver::Json j;
  j["targets"] = {{"E", opt.targets.E}, {"nu", opt.targets.nu}, {"f_c", opt.targets.f_c},
                  {"eps_c", opt.targets.eps_c},
                  {"stress_at_1.5_eps_c", opt.targets.stress(1.5 * opt.targets.eps_c)},
                  {"stress_at_2_eps_c", opt.targets.stress(2 * opt.targets.eps_c)},
                  {"stress_at_2.5_eps_c", opt.targets.stress(2.5 * opt.targets.eps_c)},
                  {"stress_at_3_eps_c", opt.targets.stress(3 * opt.targets.eps_c)}};
  j["tension"] = {{"curve", "tension_curve.csv"}, {"f_t", tension.f_t}, {"G_F", tension.G_F},
                  {"G_F_post_peak", tension.G_F_post_peak}, {"softened", tension.softened},
                  {"eps_t_peak", tension.eps_t_peak},
                  {"f_t_target_fib2010", f_t_target}, {"G_F_target_fib2010", G_F_target},
                  {"error_f_t", tension.f_t / f_t_target - 1}, {"error_G_F", tension.G_F / G_F_target - 1}};
  j["converged"] = report.converged;
  j["best_run"] = report.best + 1;
  double total = 0;
  for (std::size_t k = 0; k < report.runs.size(); ++k) {
    const auto& r = report.runs[k];
    total += r.seconds;
    j["runs"].push_back({{"run", k + 1}, {"curve", "run" + std::to_string(k + 1) + "_curve.csv"},
                         {"E", r.response.E}, {"nu", r.response.nu}, {"f_c", r.response.f_c},
                         {"eps_c", r.response.eps_c}, {"stress_at_1.5_eps_c", r.response.stress_1_5},
                         {"stress_at_2_eps_c", r.response.stress_2},
                         {"stress_at_2.5_eps_c", r.response.stress_2_5},
                         {"stress_at_3_eps_c", r.response.stress_3}, {"error_E", r.error_E},
                         {"error_f_c", r.error_f_c}, {"error_eps_c", r.error_eps_c},
                         {"error_nu", r.error_nu}, {"error_1.5", r.error_1_5}, {"error_2", r.error_2},
                         {"error_2.5", r.error_2_5}, {"error_3", r.error_3},
                         {"alpha", r.params.mortar.alpha}, {"shape_factor_q", r.q},
                         {"seconds", r.seconds}});
  }
  j["total_seconds"] = total;
  std::ofstream(out / "calibration_report.json") << j.dump(2) << '\n';
  std::printf("\ncalibration %s after %zu run(s), %.0f s; best run %zu:\n"
              "  E     %.3f GPa  target %.3f  error %+.1f %%\n"
              "  f_c   %.2f MPa  target %.2f  error %+.1f %%\n"
              "  eps_c %.3e      target %.3e error %+.1f %%\n"
              "  nu    %.3f      target %.3f (fitted through alpha = %.4g)\n"
              "  sigma at 1.5, 2, 2.5, 3 eps_c: errors %+.1f, %+.1f, %+.1f, %+.1f %% (target curve)\n"
              "  direct tension: f_t %.2f MPa (fib MC2010 %.2f, %+.1f %%), G_F %.1f N/m (fib MC2010 %.1f, "
              "%+.1f %%)%s\n"
              "wrote %s/calibrated.json and calibration_report.json\n",
              report.converged ? "converged" : "did NOT converge", report.runs.size(), total,
              report.best + 1, best.response.E / 1e9, opt.targets.E / 1e9, 100 * best.error_E,
              best.response.f_c / 1e6, opt.targets.f_c / 1e6, 100 * best.error_f_c,
              best.response.eps_c, opt.targets.eps_c, 100 * best.error_eps_c, best.response.nu,
              opt.targets.nu, best.params.mortar.alpha, 100 * best.error_1_5, 100 * best.error_2,
              100 * best.error_2_5, 100 * best.error_3, tension.f_t / 1e6, f_t_target / 1e6,
              100 * (tension.f_t / f_t_target - 1), tension.G_F, G_F_target,
              100 * (tension.G_F / G_F_target - 1),
              tension.softened ? "" : " (not softened to 1 % of f_t: a lower bound)", out.c_str());
  return report.converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const bdem::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
