#pragma once
// The command line of the calibrate driver: --config START.json (required)
// --out DIR, the targets (--E --nu --f_c --eps_c), --tolerance, --max-runs,
// --threads, --help. A malformed option is a bdem::Error naming it.
#include <bdem/calibrate/targets.hpp>
#include <bdem/core/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace bdem {

struct CalibrateOptions {
  std::string config, out = "out/calibration";
  MonotonicTargets targets;
  int max_runs = 6, threads = 0;
  double tolerance = 0.05;
  bool fit_branch = false;
  bool fit_tension = false;
  // The direct tension tests: their strain rate [1/s] (slower than the
  // compression's: the fracture of a 150 mm specimen is a fast event, and
  // at 4 /s it came out dynamic, docs/RESULTS.md), the final tensile strain
  // of a fitting run (past the peak: f_t) and of the final test of the
  // calibrated parameters (the softening branch: G_F).
  double tension_rate = 0.5, tension_strain = 4e-4, fracture_strain = 2e-3;
};

namespace detail {

inline double number_option(const std::string& name, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (...) {
  }
  throw Error("option " + name + " = " + v + ": expected a number");
}
// A finite, positive value.
inline double positive_option(const std::string& name, const std::string& v) {
  const double x = number_option(name, v);
  if (!std::isfinite(x) || x <= 0) throw Error("option " + name + " = " + v + ": expected a finite number > 0");
  return x;
}
// A whole number >= lo (no fraction, no trailing characters, within int).
inline int count_option(const std::string& name, const std::string& v, int lo) {
  int x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || x < lo)
    throw Error("option " + name + " = " + v + ": expected a whole number >= " + std::to_string(lo));
  return x;
}

}  // namespace detail

// --help prints the usage and exits.
inline CalibrateOptions parse_calibrate_options(int argc, char** argv) {
  CalibrateOptions o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw Error("option " + a + ": expected a value after it");
      return argv[++k];
    };
    if (a == "--config") o.config = value();
    else if (a == "--out") o.out = value();
    else if (a == "--E") o.targets.E = detail::positive_option(a, value());
    else if (a == "--nu") o.targets.nu = detail::positive_option(a, value());
    else if (a == "--f_c") o.targets.f_c = detail::positive_option(a, value());
    else if (a == "--eps_c") o.targets.eps_c = detail::positive_option(a, value());
    else if (a == "--tolerance") o.tolerance = detail::positive_option(a, value());
    else if (a == "--max-runs") o.max_runs = detail::count_option(a, value(), 1);
    else if (a == "--threads") o.threads = detail::count_option(a, value(), 1);
    else if (a == "--fit-branch") o.fit_branch = true;
    else if (a == "--fit-tension") o.fit_tension = true;
    else if (a == "--tension-rate") o.tension_rate = detail::positive_option(a, value());
    else if (a == "--tension-strain") o.tension_strain = detail::positive_option(a, value());
    else if (a == "--fracture-strain") o.fracture_strain = detail::positive_option(a, value());
    else if (a == "--help" || a == "-h") {
      std::printf("usage: %s --config START.json [--out DIR] [--E Pa] [--nu -] [--f_c Pa] [--eps_c -]\n"
                  "          [--tolerance 0.05] [--max-runs 6] [--threads N] [--fit-branch] [--fit-tension]\n"
                  "          [--tension-rate 0.5] [--tension-strain 4e-4] [--fracture-strain 2e-3]\n"
                  "  Targets default to the reference concrete (MODEL.md 7): E 30 GPa, nu 0.2,\n"
                  "  f_c 40 MPa, eps_c 0.0022, Popovics/Thorenfeldt descending branch.\n"
                  "  --fit-branch: also fit the stress at 2 eps_c (within 10 %%) through the\n"
                  "  bonds' crushing ductility (compressive and shear softening scales).\n"
                  "  --fit-tension: every run adds a direct tension test and fits its f_t to fib\n"
                  "  Model Code 2010 (within 15 %%) through the bonds' sigma_t; G_F is reported.\n"
                  "  The calibrated parameters get a direct tension test to --fracture-strain\n"
                  "  (G_F); --tension-rate: the tension tests' strain rate [1/s]; --tension-strain:\n"
                  "  the final tensile strain of a fitting run's tension test (past the peak).\n", argv[0]);
      std::exit(0);
    } else throw Error("unknown option '" + a + "' (see --help)");
  }
  if (o.config.empty()) throw Error("option --config: the start parameter file is required");
  return o;
}

}  // namespace bdem
