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

// A model response in closed form (fast, noise-free), built to obey the
// scalings exactly: E = E_b (1 + alpha) / 2, f_c = sigma_c / 2, eps_c = f_c
// / (0.6 E) (sigma_c / sigma_t / 4)^-0.3 (the shape ratio grows with the
// compressive strength factor), nu = 0.16 - 0.04 ln(alpha / 0.3); a
// Popovics curve with these E, f_c, eps_c to 4 eps_c, or past the peak
// sigma = f_c b^((x - 1)^2), x = eps / eps_c, when a branch ratio b > 0 is
// given (sigma(2 eps_c) = b f_c).
// With a tension coupling R0 > 0, a bond strength ratio R = sigma_t /
// cohesion away from R0 also moves f_c (x (R/R0)^0.35) and nu (-0.14 ln
// (R/R0)), as a lower sigma_t does in the model.
std::vector<CurveRow> closed_form_rows(const ConcreteParameters& p, double b = 0, double R0 = 0) {
  const double a = p.mortar.alpha;
  const double rr = R0 > 0 ? p.mortar.sigma_t / p.mortar.cohesion / R0 : 1.0;
  const double E = p.mortar.E_b * (1 + a) / 2, f_c = 0.5 * p.mortar.sigma_c * std::pow(rr, 0.35);
  const double eps_c = f_c / (0.6 * E) * std::pow(p.mortar.sigma_c / p.mortar.sigma_t / 4, -0.3);
  const double nu = 0.16 - 0.04 * std::log(a / 0.3) - 0.14 * std::log(rr);
  std::vector<CurveRow> rows;
  for (int k = 0; k <= 800; ++k) {
    CurveRow r;
    r.strain = 4 * eps_c * k / 800.0;
    const double x = r.strain / eps_c, n = E / (E - f_c / eps_c);
    r.stress = (x <= 1 || b <= 0) ? f_c * n * x / (n - 1 + std::pow(x, n)) : f_c * std::pow(b, (x - 1) * (x - 1));
    r.lateral_strain = nu * r.strain;
    rows.push_back(r);
  }
  return rows;
}

// The reference concrete's targets (MODEL.md 7), up to 10 runs.
CalibrationSettings reference_settings() {
  CalibrationSettings settings;
  settings.targets.E = 30e9;
  settings.targets.f_c = 40e6;
  settings.targets.nu = 0.2;
  settings.targets.eps_c = 0.0022;
  settings.max_runs = 10;
  return settings;
}

// The Poisson step on the closed-form response: from alpha 0.3 the fit
// must reach nu 0.2 +- 0.02 (alpha near 0.11) and still put E, f_c and
// eps_c on target.
void poisson_fit() {
  ConcreteParameters start = fixtures::small_sample_concrete();
  start.mortar.alpha = start.itz.alpha = 0.3;
  auto response = [](const ConcreteParameters& p) { return closed_form_rows(p); };
  CalibrationSettings settings = reference_settings();
  std::vector<double> alphas;
  const auto report = calibrate(start, settings, response, [&](const CalibrationRun& r) {
    alphas.push_back(r.params.mortar.alpha);
    std::printf("  model run: E %+.2f %%, f_c %+.2f %%, eps_c %+.2f %%, nu %+.4f (alpha %.4g)\n",
                100 * r.error_E, 100 * r.error_f_c, 100 * r.error_eps_c, r.error_nu,
                r.params.mortar.alpha);
  });
  CHECK(report.converged);
  const auto& best = report.result();
  CHECK(std::abs(best.error_nu) <= 0.02);
  CHECK(std::abs(best.error_E) <= 0.05 && std::abs(best.error_f_c) <= 0.05 &&
        std::abs(best.error_eps_c) <= 0.05);
  CHECK(best.params.itz.alpha == best.params.mortar.alpha);
  CHECK(best.params.mortar.alpha < 0.15 && best.params.mortar.alpha > 0.07);
  // No Poisson step larger than the settings allow (alpha x e^0.5 at most).
  for (std::size_t k = 1; k < alphas.size(); ++k)
    CHECK(std::abs(std::log(alphas[k] / alphas[k - 1])) <= settings.max_log_alpha_step * (1 + 1e-12));
  // Without the Poisson fit alpha stays and nu stays off target.
  settings.fit_nu = false;
  const auto plain = calibrate(start, settings, response);
  CHECK(plain.result().params.mortar.alpha == 0.3);
  CHECK(std::abs(plain.result().error_nu) > 0.03);
}

// The branch fit on the closed-form response (alpha already on target)
// with the branch ratio b = 0.2 (D / D0)^0.8, D = compression_softening /
// (sigma_t / E_b): a softening scale against the bond's cracking strain,
// invariant under both scalings (as in the model), moved by the crushing
// ductility d. From b = 0.2 the fit must reach the target curve's
// sigma(2 eps_c) / f_c within 10 % (d near 2.6) with E, f_c and eps_c still
// on target.
void branch_fit() {
  ConcreteParameters start = fixtures::small_sample_concrete();
  start.mortar.alpha = start.itz.alpha = 0.11;
  const double D0 = start.mortar.compression_softening / (start.mortar.sigma_t / start.mortar.E_b);
  auto response = [D0](const ConcreteParameters& p) {
    const double D = p.mortar.compression_softening / (p.mortar.sigma_t / p.mortar.E_b);
    return closed_form_rows(p, std::min(0.2 * std::pow(D / D0, 0.8), 0.95));
  };
  CalibrationSettings settings = reference_settings();
  settings.fit_branch = true;
  const auto report = calibrate(start, settings, response, [](const CalibrationRun& r) {
    std::printf("  model run: E %+.2f %%, f_c %+.2f %%, eps_c %+.2f %%, nu %+.4f, branch at 2 eps_c %+.2f %% "
                "(q %.3g, d %.3g)\n",
                100 * r.error_E, 100 * r.error_f_c, 100 * r.error_eps_c, r.error_nu, 100 * r.error_2, r.q, r.d);
  });
  CHECK(report.converged);
  const auto& best = report.result();
  CHECK(std::abs(best.error_2) <= 0.10);
  CHECK(std::abs(best.error_E) <= 0.05 && std::abs(best.error_f_c) <= 0.05 &&
        std::abs(best.error_eps_c) <= 0.05 && std::abs(best.error_nu) <= 0.02);
  CHECK(best.d > 1.8 && best.d < 4);
  // The tensile softening is not the branch's parameter: against the
  // cracking strain sigma_t / E_b (which both scalings keep) it is the
  // start's, so the direct tension's G_F is left to the scalings.
  auto tensile_ductility = [](const CyclicDamageBond<double>::Params& m) {
    return m.tension_softening / (m.sigma_t / m.E_b);
  };
  CHECK_REL(tensile_ductility(best.params.mortar), tensile_ductility(start.mortar), 1e-12);
  CHECK(best.params.mortar.shear_softening / start.mortar.shear_softening >
        1.5 * best.params.mortar.tension_softening / start.mortar.tension_softening);
  // Without the branch fit d stays 1 and the branch stays low.
  settings.fit_branch = false;
  const auto plain = calibrate(start, settings, response);
  CHECK(plain.result().d == 1);
  CHECK(plain.result().error_2 < -0.3);
}

// The tension fit on the closed-form response with the coupling R0: f_t
// = 0.085 f_c (R/R0)^0.2 (weak: f_c falls with sigma_t too), G_F = 0.024 m
// f_t eps_c. From f_t / f_c 12 % above fib Model Code 2010's (R = R0),
// with nu on target, the fit must bring f_t within 15 % while holding nu
// within 0.02 (a lower sigma_t raises nu, so alpha must rise) and E, f_c,
// eps_c within 5 %; the runs' tension responses are the callback's own.
void tension_fit() {
  ConcreteParameters start = fixtures::small_sample_concrete();
  const double R0 = start.mortar.sigma_t / start.mortar.cohesion;
  // alpha with nu = 0.2 at R = R0: 0.16 - 0.04 ln(a / 0.3) = 0.2.
  start.mortar.alpha = start.itz.alpha = 0.3 * std::exp(-1.0);
  auto tension = [R0](const ConcreteParameters& p) {
    const auto m = monotonic_response(closed_form_rows(p, 0, R0));
    TensionResponse r;
    r.f_t = 0.085 * m.f_c * std::pow(p.mortar.sigma_t / p.mortar.cohesion / R0, 0.2);
    r.G_F = 0.024 * r.f_t * m.eps_c;
    r.softened = true;
    return r;
  };
  std::vector<double> pulled;  // f_t of each tension run, in order
  auto counted = [&](const ConcreteParameters& p) {
    pulled.push_back(tension(p).f_t);
    return tension(p);
  };
  CalibrationSettings settings = reference_settings();
  settings.fit_tension = true;
  auto response = [R0](const ConcreteParameters& p) { return closed_form_rows(p, 0, R0); };
  const auto report = calibrate(start, settings, response, [](const CalibrationRun& r) {
    std::printf("  model run: E %+.2f %%, f_c %+.2f %%, eps_c %+.2f %%, nu %+.4f, f_t %+.2f %% (alpha %.3g, q %.3g, "
                "t %.3g)\n",
                100 * r.error_E, 100 * r.error_f_c, 100 * r.error_eps_c, r.error_nu, 100 * r.error_f_t,
                r.params.mortar.alpha, r.q, r.t);
  }, counted);
  // The start is off in tension: f_t / f_c 12 % above the target's.
  const auto& first = report.runs.front();
  CHECK(first.tension.f_t / first.response.f_c > 1.1 * fib2010_tension_targets(40e6).f_t / 40e6);
  CHECK(report.converged);
  const auto& best = report.result();
  CHECK(std::abs(best.error_f_t) <= 0.15);
  CHECK(std::abs(best.error_nu) <= 0.02);
  CHECK(std::abs(best.error_E) <= 0.05 && std::abs(best.error_f_c) <= 0.05 &&
        std::abs(best.error_eps_c) <= 0.05);
  CHECK(best.t < 0.9);                                  // sigma_t fell against sigma_c
  CHECK(best.params.mortar.alpha > start.mortar.alpha);  // and alpha rose to hold nu
  CHECK_REL(best.params.itz.sigma_t / best.params.mortar.sigma_t, start.itz.sigma_t / start.mortar.sigma_t, 1e-12);
  CHECK(pulled.size() == report.runs.size());
  for (std::size_t k = 0; k < report.runs.size() && k < pulled.size(); ++k) {
    CHECK(report.runs[k].tension.f_t == pulled[k]);
    CHECK_NEAR(report.runs[k].error_f_t, pulled[k] / fib2010_tension_targets(40e6).f_t - 1, 1e-15);
  }
  // Without the tension fit no tension runs and t stays 1; the fit without
  // a tension test is refused.
  settings.fit_tension = false;
  pulled.clear();
  const auto plain = calibrate(start, settings, response, {}, counted);
  CHECK(pulled.empty() && plain.result().t == 1 && std::isnan(plain.result().error_f_t));
  settings.fit_tension = true;
  CHECK_THROWS_WITH(calibrate(start, settings, response), "run_tension");
}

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
  settings.targets.nu = truth_response.nu;
  settings.max_runs = 8;
  std::printf("targets (truth run): E %.4g GPa, f_c %.4g MPa, eps_c %.4g, nu %.4f (alpha %.3g, start %.3g)\n",
              truth_response.E / 1e9, truth_response.f_c / 1e6, truth_response.eps_c,
              truth_response.nu, truth.mortar.alpha, start.mortar.alpha);
  CHECK(std::isfinite(truth_response.E) && truth_response.f_c > 0 && truth_response.eps_c > 0);
  final_strain = 2.2 * truth_response.eps_c;
  curves.clear();
  const auto report = calibrate(start, settings, run_monotonic, [](const CalibrationRun& r) {
    std::printf("  run: E %+.2f %%, f_c %+.2f %%, eps_c %+.2f %%, nu %+.4f (alpha %.3g), q %.3g, %.1f s\n",
                100 * r.error_E, 100 * r.error_f_c, 100 * r.error_eps_c, r.error_nu,
                r.params.mortar.alpha, r.q, r.seconds);
  });
  std::printf("converged %d after %zu runs (best %zu)\n", report.converged, report.runs.size(), report.best + 1);
  CHECK(report.converged);
  const auto& best = report.result();
  CHECK(std::abs(best.error_E) <= 0.05);
  CHECK(std::abs(best.error_f_c) <= 0.05);
  CHECK(std::abs(best.error_eps_c) <= 0.05);
  CHECK(std::abs(best.error_nu) <= 0.02);  // (the truth's alpha: no Poisson step needed)
  CHECK(std::isfinite(truth_response.nu) && truth_response.nu > 0);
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
  poisson_fit();
  branch_fit();
  tension_fit();
  return check::report("calibration");
}
