// CyclicDamageBond (MODEL.md 2.3) against closed forms, through the
// single-bond driver: monotonic envelopes in tension, compression and shear
// (linear and exponential softening), secant and plastic unloading and
// reloading, crack closure with w_c = 1 and w_c = 0, the compressive plateau,
// Mohr-Coulomb growth with compression, breakage step and mode, monotonic
// damage; the revised paths of MODEL.md 2.3: compressive hardening with
// elastic unloading, the plastic part of the softening compaction, the
// residual tensile opening, the residual that fades, and crack faces
// (closure at the residual opening, friction, nothing while open).
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <cmath>
#include <cstdio>
#include <functional>

using Law = bdem::CyclicDamageBond<double>;
using P = Law::Params;
using Driver = bdem::SingleBondDriver<Law>;
using V = bdem::Vec3<double>;

namespace {
int failures = 0;
int checks = 0;

void check(bool ok, const char* what, double got = 0, double want = 0) {
  ++checks;
  if (!ok) {
    ++failures;
    if (failures < 40) std::printf("FAIL %s: got %.17g want %.17g\n", what, got, want);
  }
}
// Relative error below tol, with an absolute floor `scale * tol`.
void near(double got, double want, double scale, const char* what, double tol = 1e-9) {
  check(std::abs(got - want) <= tol * std::max(std::abs(want), scale), what, got, want);
}

P base(bdem::SofteningShape shape) {
  P p;
  p.E_b = 30e9;
  p.alpha = 0.25;
  p.sigma_t = 3e6;          // eps_t0 = 1e-4
  p.tension_softening = 2e-4;
  p.sigma_c = 30e6;         // eps_c0 = 1e-3
  p.compression_softening = 1e-3;
  p.rho_c = 0.25;
  p.cohesion = 4.5e6;       // G = 7.5e9, gamma_0 = 6e-4
  p.mu_b = 0.7;
  p.shear_softening = 5e-4;
  p.mu_r = 0.35;
  p.softening = shape;
  p.break_tolerance = 1e-3;
  return p;
}

double soft(const P& p, double x, double scale) {
  return p.softening == bdem::SofteningShape::linear ? std::max(0.0, 1 - x / scale)
                                                     : std::exp(-x / scale);
}
// Closed-form envelopes, written independently of the law.
double ft(const P& p, double k) {
  const double e0 = p.sigma_t / p.E_b;
  return k <= e0 ? p.E_b * k : p.sigma_t * soft(p, k - e0, p.tension_softening);
}
double fc(const P& p, double k) {
  const double e0 = p.sigma_c / p.E_b;
  return k <= e0 ? p.E_b * k
                 : p.sigma_c * (p.rho_c + (1 - p.rho_c) * soft(p, k - e0, p.compression_softening));
}
double hs(const P& p, double k) {
  const double g0 = p.cohesion / (p.alpha * p.E_b);
  return k <= g0 ? 1.0 : soft(p, k - g0, p.shear_softening);
}
// Smallest x in [lo, hi] with pred(x) true (pred monotone), by bisection.
double first_true(std::function<bool(double)> pred, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (pred(m) ? hi : lo) = m;
  }
  return hi;
}

void monotonic_tension(bdem::SofteningShape shape) {
  const P p = base(shape);
  Driver d(p, /*phase=*/3);
  const double de = 1.37e-7;  // not commensurate with the break strain
  // Break when 1 - D_t = f_t / (E kappa) <= tol (beta_p = 0).
  const double kb = first_true([&](double k) { return ft(p, k) / (p.E_b * k) <= p.break_tolerance; },
                               p.sigma_t / p.E_b, 1.0);
  std::size_t expect_step = 0;
  for (std::size_t k = 1;; ++k) {
    const double eps = double(k) * de;
    const auto& r = d.step(eps);
    if (eps >= kb && expect_step == 0) expect_step = k - 1;
    if (r.broken) break;
    near(r.stress.normal, ft(p, eps), p.sigma_t, "tension envelope");
    check(r.stress.shear.norm() == 0.0, "tension: no shear stress");
    near(r.state.D_t, eps <= 1e-4 ? 0.0 : 1 - ft(p, eps) / (p.E_b * eps), 1.0, "D_t secant loss");
    if (k > 100000) { check(false, "tension never broke"); return; }
  }
  check(d.broken(), "tension breaks");
  check(d.breakage().mode == bdem::BondFailure::tension, "tension failure mode");
  check(d.breakage().phase == 3, "failure records the phase pair");
  check(d.breakage().step == expect_step, "breaks at the step the rule says",
        double(d.breakage().step), double(expect_step));
  // After breakage: no stress, damage 1, dissipation = all the work.
  const auto& r = d.step(d.strain().normal - 1e-4);
  check(r.stress.normal == 0 && r.damage == 1 && r.broken, "broken bond carries nothing");
  check(d.dissipated() > 0, "breakage dissipates");
}

void monotonic_compression(bdem::SofteningShape shape) {
  const P p = base(shape);
  Driver d(p);
  const double de = 1.1e-6;
  double last_Dc = 0;
  for (int k = 1; k <= 20000; ++k) {  // down to -0.022 = 22 eps_c0
    const double eps = -de * k;
    const auto& r = d.step(eps);
    check(!r.broken, "compression alone never breaks");
    if (r.broken) return;
    near(r.stress.normal, -fc(p, -eps), p.sigma_c, "compression envelope");
    check(r.state.D_c >= last_Dc, "D_c never decreases");
    last_Dc = r.state.D_c;
    check(r.state.D_t == 0 && r.state.D_s == 0, "compression: no tensile or shear damage");
  }
  // The residual plateau.
  const double plateau = -p.rho_c * p.sigma_c;
  if (shape == bdem::SofteningShape::linear)
    near(d.stress().normal, plateau, p.sigma_c, "compressive residual plateau (linear)");
  else
    near(d.stress().normal, plateau, p.sigma_c, "compressive residual plateau (exp)", 1e-8);
  check(d.state().D_c > 0.95, "crushed bond is heavily damaged", d.state().D_c, 0.95);
}

// Pure shear at zero normal stress: tau = G gamma, then c h(gamma).
void monotonic_shear(bdem::SofteningShape shape) {
  const P p = base(shape);
  Driver d(p, 1);
  const double G = p.alpha * p.E_b;
  const V dir = V(0.6, -0.8, 0).normalized();
  const double dg = 3.1e-7;
  // Break when 1 - D_s = h(gamma) <= tol.
  const double gb = first_true([&](double g) { return hs(p, g) <= p.break_tolerance; },
                               p.cohesion / G, 1.0);
  std::size_t expect_step = 0;
  for (std::size_t k = 1;; ++k) {
    const double g = dg * double(k);
    const auto& r = d.step(0.0, g * dir);
    if (g >= gb && expect_step == 0) expect_step = k - 1;
    if (r.broken) break;
    const double want = std::min(G * g, p.cohesion * hs(p, g));
    near(r.stress.shear.norm(), want, p.cohesion, "shear envelope");
    near(r.stress.shear.dot(dir), want, p.cohesion, "shear stress along the strain");
    check(r.stress.normal == 0, "pure shear: no normal stress");
    if (k > 200000) { check(false, "shear never broke"); return; }
  }
  check(d.breakage().mode == bdem::BondFailure::shear, "shear failure mode");
  check(d.breakage().step == expect_step, "shear breaks at the step the rule says",
        double(d.breakage().step), double(expect_step));
  check(d.breakage().phase == 1, "shear failure records the phase pair");
}

// Shear at a fixed compressive strain: the peak is c + mu_b |sigma_n|, the
// softening branch is xi c + mu(xi) |sigma_n| with
// xi = h(gamma - mu_b |sigma_n| / G) and mu(xi) = mu_r + (mu_b - mu_r) xi.
double shear_under_compression(bdem::SofteningShape shape, double eps_n) {
  const P p = base(shape);
  Driver d(p);
  const double G = p.alpha * p.E_b;
  d.step(eps_n);
  const double sn = -p.E_b * eps_n;  // compressive magnitude (elastic)
  near(d.stress().normal, -sn, p.sigma_c, "held compression");
  const double dg = 2.3e-7;
  double peak = 0;
  for (int k = 1; k <= 20000; ++k) {
    const double g = dg * k;
    const auto& r = d.step(eps_n, V(0, 0, g));
    if (r.broken) {
      check(r.stress.normal == 0, "broken: no stress");
      check(d.breakage().mode == bdem::BondFailure::shear, "shear failure under compression");
      break;
    }
    near(r.stress.normal, -sn, p.sigma_c, "normal stress unchanged by shear");
    const double xi = hs(p, g - p.mu_b * sn / G);
    const double lim = xi * p.cohesion + (p.mu_r + (p.mu_b - p.mu_r) * xi) * sn;
    const double want = std::min(G * g, lim);
    near(r.stress.shear.z(), want, p.cohesion, "Mohr-Coulomb shear envelope");
    peak = std::max(peak, r.stress.shear.z());
  }
  return peak;
}

void shear_capacity_grows_with_compression() {
  const P p = base(bdem::SofteningShape::linear);
  double prev = 0;
  for (double eps : {0.0, -1e-4, -3e-4, -6e-4}) {
    const double peak = shear_under_compression(bdem::SofteningShape::linear, eps);
    shear_under_compression(bdem::SofteningShape::exponential, eps);
    near(peak, p.cohesion + p.mu_b * (-p.E_b * eps), p.cohesion, "peak = c + mu_b |sigma_n|", 1e-3);
    check(peak > prev, "shear capacity grows with compression", peak, prev);
    prev = peak;
  }
  // With compression and the cohesion gone, residual friction mu_r remains
  // (until breakage removes the bond): just before breakage tau ~ mu_r sigma.
  P q = base(bdem::SofteningShape::exponential);
  q.break_tolerance = 1e-9;
  Driver d(q);
  d.step(-5e-4);
  const double sn = q.E_b * 5e-4;
  d.ramp({-5e-4, V(0, 9e-3, 0)}, 20000);
  check(!d.broken(), "exponential softening: not yet broken at gamma = 9e-3");
  near(d.stress().shear.norm(), q.mu_r * sn, q.cohesion, "residual friction", 1e-5);
}

// Secant unloading and reloading in tension, and the residual opening:
// a fraction beta_p of the inelastic opening kappa - f_t(kappa)/E.
void unload_reload_tension(double beta_p) {
  P p = base(bdem::SofteningShape::exponential);
  p.tension_residual_opening = beta_p;
  Driver d(p);
  const double e0 = p.sigma_t / p.E_b;
  const double kappa = 2.5e-4;
  d.ramp({kappa}, 500);
  near(d.stress().normal, ft(p, kappa), p.sigma_t, "on the envelope before unloading");
  const double ep = beta_p * (kappa - ft(p, kappa) / p.E_b);
  check(kappa - e0 > 0, "past the tensile peak");
  const double k_un = ft(p, kappa) / (kappa - ep);
  const auto Dt = d.state().D_t;
  near(Dt, 1 - k_un / p.E_b, 1.0, "D_t = loss of the unloading stiffness");
  // Unload to zero strain.
  for (const auto& r : d.ramp({0.0}, 250)) {
    const double e = r.prescribed.normal;
    const double want = e >= ep ? k_un * (e - ep) : p.E_b * (e - ep);  // w_c = 1 below ep
    near(r.stress.normal, want, p.sigma_t, beta_p > 0 ? "plastic unloading" : "secant unloading");
    check(r.state.D_t == Dt && r.state.kappa_t == kappa, "unloading freezes the history");
  }
  if (beta_p > 0) {
    // The stress-free strain is the plastic target.
    Driver q(p);
    q.ramp({kappa}, 500);
    q.ramp({ep}, 100);
    near(q.stress().normal, 0.0, p.sigma_t, "zero stress at the plastic target");
  }
  // Reload: retraces the unloading line, then continues on the envelope.
  for (const auto& r : d.ramp({4e-4}, 300)) {
    const double e = r.prescribed.normal;
    const double want = e <= kappa ? (e >= ep ? k_un * (e - ep) : p.E_b * (e - ep)) : ft(p, e);
    near(r.stress.normal, want, p.sigma_t, "reloading retraces, then meets the envelope");
  }
}

// Past the compressive peak (no hardening): the plastic part beta_p of the
// inelastic compaction kappa - f_c(kappa)/E stays, the rest is damage.
void unload_reload_compression(double beta_p) {
  P p = base(bdem::SofteningShape::linear);
  p.compression_plastic_fraction = beta_p;
  Driver d(p);
  const double kappa = 1.6e-3;
  d.ramp({-kappa}, 800);
  near(d.stress().normal, -fc(p, kappa), p.sigma_c, "compression envelope before unloading");
  const double ep = beta_p * (kappa - fc(p, kappa) / p.E_b);
  const double k_un = fc(p, kappa) / (kappa - ep);
  for (const auto& r : d.ramp({-ep}, 200)) {
    const double e = -r.prescribed.normal;  // compressive magnitude
    near(r.stress.normal, -k_un * (e - ep), p.sigma_c, "compressive unloading line");
  }
  near(d.stress().normal, 0.0, p.sigma_c, "stress-free at the compressive plastic target");
  // Into tension from the crushed state: stiffness (1 - D_c) E = k_un.
  d.step(-ep + 1e-5);
  near(d.stress().normal, k_un * 1e-5, p.sigma_c, "tension stiffness (1-D_t)(1-D_c)E after crushing");
  for (const auto& r : d.ramp({-2e-3}, 400)) {
    const double e = -r.prescribed.normal;
    const double want = e <= kappa ? -k_un * (e - ep) : -fc(p, e);
    near(r.stress.normal, want, p.sigma_c, "compressive reloading retraces, then the envelope");
  }
}

// Tension -> compression: full stiffness with w_c = 1, (1 - D_t) E with
// w_c = 0; stress continuous through zero.
void crack_closure(double w_c) {
  P p = base(bdem::SofteningShape::linear);
  p.w_c = w_c;
  Driver d(p);
  d.ramp({2e-4}, 400);
  const double Dt = d.state().D_t;
  check(Dt > 0.5, "tension damage before closure", Dt, 0.5);
  const double kc = (1 - (1 - w_c) * Dt) * p.E_b;
  const double kt = (1 - Dt) * p.E_b;
  for (const auto& r : d.ramp({-2e-4}, 400)) {
    const double e = r.prescribed.normal;
    near(r.stress.normal, e >= 0 ? kt * e : kc * e, p.sigma_t, "closure: stiffness by branch");
  }
  // Continuity at the reversal point: |sigma(+-delta)| <= E delta.
  Driver c(p);
  c.ramp({2e-4}, 400);
  c.ramp({1e-12}, 50);
  const double sp = c.stress().normal;
  c.step(-1e-12);
  const double sm = c.stress().normal;
  check(std::abs(sp - sm) <= p.E_b * 2e-12 * 1.0000001, "stress continuous across reversal", sp, sm);
  if (w_c == 1) near(-sm / 1e-12, p.E_b, p.E_b, "w_c = 1: full compressive stiffness", 1e-6);
  else near(-sm / 1e-12, (1 - Dt) * p.E_b, p.E_b, "w_c = 0: degraded compressive stiffness", 1e-6);
  // Back into tension: the secant again, damage unchanged.
  c.step(1e-4);
  near(c.stress().normal, kt * 1e-4, p.sigma_t, "reopening follows the tension secant");
  check(c.state().D_t == Dt, "closure does not heal or damage");
}

// Mixed mode: the tensile factor alone and the shear factor alone are above
// the tolerance, their product is not.
void mixed_failure() {
  P p = base(bdem::SofteningShape::linear);
  Driver d(p, 2);
  // Tension damage to 1 - D_t = 0.05.
  const double kt = first_true([&](double k) { return ft(p, k) / (p.E_b * k) <= 0.05; }, 1e-4, 1.0);
  d.ramp({kt * 1.0000001}, 200);
  const double xt = 1 - d.state().D_t;
  check(xt < 0.0501 && xt > 0.049, "tension damage set", xt, 0.05);
  d.ramp({0.0}, 50);
  d.ramp({0.0, V(1e-2, 0, 0)}, 40000);
  check(d.broken(), "damaged bond breaks in shear");
  check(d.breakage().mode == bdem::BondFailure::mixed, "mode mixed");
  check(d.breakage().phase == 2, "mixed records the phase");
  // The shear factor at breakage: 1 - D_s <= tol / (1 - D_t), and > tol.
}

// Cohesion of a softened tensile crack: with cohesion_from_strength the
// fraction of the tensile strength it still carries, f_t(kappa)/sigma_t,
// else the secant 1 - D_t (the paper's reading). Checked on the shear
// limit at zero normal stress after a tensile excursion and unloading.
void cohesion_from_strength() {
  for (bool strength : {false, true}) {
    P p = base(bdem::SofteningShape::exponential);
    p.cohesion_from_strength = strength;
    Driver d(p);
    const double kt = 4 * p.eps_t0();  // on the soft tensile branch: f_t near sigma_t, D_t large
    d.ramp({kt}, 200);
    const double h_t = ft(p, kt) / p.sigma_t, secant = 1 - d.state().D_t;
    check(h_t > 2 * secant, "the branch keeps more strength than secant stiffness", h_t, secant);
    d.ramp({0.0}, 200);
    // One trial past the limit but below gamma_0 (no cohesion softening yet).
    d.ramp({0.0, V(0.5 * p.cohesion / (p.alpha * p.E_b), 0, 0)}, 1);
    const double want = (strength ? h_t : secant) * p.cohesion;
    near(d.stress().shear.norm(), want, p.cohesion, strength ? "limit = h_t c" : "limit = (1 - D_t) c", 1e-6);
    near(d.state().C_t, strength ? 1 - h_t : d.state().D_t, 1, "C_t", 1e-12);
  }
}

// Damage variables never decrease along a cyclic path with all modes.
void damage_monotone() {
  for (auto shape : {bdem::SofteningShape::linear, bdem::SofteningShape::exponential}) {
    P p = base(shape);
    p.compression_elastic_limit = 0.6;
    p.compression_plastic_fraction = 0.5;
    p.tension_residual_opening = 0.3;
    p.residual_compaction = 2e-3;
    p.w_c = 0.5;
    Driver d(p);
    Law::State prev{};
    for (int k = 0; k < 4000 && !d.broken(); ++k) {
      const double t = k * 0.01;
      const auto& r = d.step(1.5e-4 * std::sin(t) * (1 + 0.002 * k) - 2e-4 * std::sin(0.37 * t),
                             V(4e-4 * std::sin(0.7 * t) * (1 + 0.001 * k), 1e-4 * std::cos(t), 0));
      if (r.broken) break;
      check(r.state.D_t >= prev.D_t && r.state.D_c >= prev.D_c && r.state.D_s >= prev.D_s,
            "damage never decreases");
      check(r.state.kappa_t >= prev.kappa_t && r.state.kappa_c >= prev.kappa_c &&
                r.state.kappa_s >= prev.kappa_s && r.state.slip >= prev.slip &&
                r.state.ep_t >= prev.ep_t && r.state.ep_c >= prev.ep_c,
            "history never decreases");
      check(r.dissipated >= -1e-9 * std::max(1.0, std::abs(r.work)), "dissipation >= 0", r.dissipated);
      prev = r.state;
    }
  }
}

// Shear slip is a radial return: the corrected elastic strain stays
// parallel to the trial and the stress is G times it.
void slip_direction() {
  P p = base(bdem::SofteningShape::linear);
  Driver d(p);
  d.ramp({0.0, V(3e-4, 4e-4, 0)}, 100);  // |gamma| = 5e-4 < gamma_0: elastic
  near(d.stress().shear.norm(), p.alpha * p.E_b * 5e-4, p.cohesion, "elastic shear");
  d.ramp({0.0, V(3e-4, 4e-4, 0) * 2.0}, 100);  // past gamma_0 = 6e-4: slip
  const V el = d.shear_elastic();
  check(std::abs(el.normalized().dot(V(0.6, 0.8, 0)) - 1) < 1e-12, "slip keeps the direction");
  near(d.stress().shear.norm(), p.cohesion * hs(p, 1e-3), p.cohesion, "slipped stress on envelope");
  near(d.state().slip + el.norm(), 1e-3, 1e-3, "slip + elastic = total on a monotone path");
  // Unload in shear: elastic with G from the slipped state.
  d.step(0.0, V(3e-4, 4e-4, 0) * 1.9);
  near(d.stress().shear.norm(), p.cohesion * hs(p, 1e-3) - p.alpha * p.E_b * 0.5e-4 * 1.0,
       p.cohesion, "shear unloads elastically");
}

// Cohesion is lost with the largest net shear displacement, not with the
// distance slid: slipping back (a reversal, as in an unload-reload cycle)
// leaves D_s where it was until the total shear strain exceeds its largest
// magnitude so far. Pure shear (sigma_n = 0), so kappa_s = max |gamma|.
void reversed_slip() {
  P p = base(bdem::SofteningShape::linear);  // gamma_0 = 6e-4, softening 5e-4
  Driver d(p);
  d.ramp({0.0, V(8e-4, 0, 0)}, 200);
  const double D1 = 1 - hs(p, 8e-4);
  near(d.state().D_s, D1, 1, "D_s at +8e-4");
  const double slip1 = d.state().slip;
  d.ramp({0.0, V(-8e-4, 0, 0)}, 400);  // slips the other way
  check(d.state().slip > slip1 + 1e-4, "slip path grows on the reversal", d.state().slip, slip1);
  near(d.state().D_s, D1, 1, "D_s unchanged after slipping back to -8e-4");
  near(d.state().kappa_s, 8e-4, 1e-3, "kappa_s = largest |gamma|");
  near(d.stress().shear.norm(), (1 - D1) * p.cohesion, p.cohesion, "limit at -8e-4: the cohesion left");
  d.ramp({0.0, V(8e-4, 0, 0)}, 400);
  near(d.state().D_s, D1, 1, "D_s unchanged after slipping forth to +8e-4");
  d.ramp({0.0, V(9e-4, 0, 0)}, 50);  // past the largest: softening resumes
  near(d.state().D_s, 1 - hs(p, 9e-4), 1, "D_s at +9e-4 on the monotonic envelope");
  // Sideways: a total shear of the same magnitude in another direction
  // is no new damage either; a larger one is.
  d.ramp({0.0, V(0, 9e-4, 0)}, 400);
  near(d.state().D_s, 1 - hs(p, 9e-4), 1, "D_s at the same |gamma| sideways");
}

// Hardening (elastic limit 0.6 sigma_c): the parabola from the limit with
// the elastic slope, peak sigma_c at eps_c0 = (2 - 0.6) sigma_c / E;
// unloading from the hardening range is elastic (D_c = 0) to the plastic
// compaction kappa - f/E; from the softening range the plastic compaction
// grows by a fraction of the inelastic strain added past the peak.
void compressive_hardening() {
  P p = base(bdem::SofteningShape::linear);  // sigma_c 30 MPa, E 30 GPa
  p.compression_elastic_limit = 0.6;
  p.compression_plastic_fraction = 0.4;
  const double E = p.E_b, sc = p.sigma_c, ee = 0.6 * sc / E, e0 = 1.4 * sc / E;
  auto env = [&](double k) {
    if (k <= ee) return E * k;
    if (k <= e0) {
      const double x = (k - ee) / (e0 - ee);
      return 0.6 * sc + 0.4 * sc * x * (2 - x);
    }
    return sc * (p.rho_c + (1 - p.rho_c) * soft(p, k - e0, p.compression_softening));
  };
  near(p.eps_c0(), e0, e0, "peak strain of the hardening parabola");
  Driver d(p);
  for (const auto& r : d.ramp({-1.2e-3}, 600))
    near(r.stress.normal, -env(-r.prescribed.normal), sc, "hardening envelope");
  // Tangent continuity at the elastic limit: the slope just past it is E.
  near(env(ee + 1e-9) - env(ee), E * 1e-9, sc * 1e-9, "hardening leaves the elastic line at its slope", 1e-5);
  const double k1 = 1.2e-3, ep1 = k1 - env(k1) / E;
  near(d.state().ep_c, ep1, 1e-3, "hardening compaction is plastic");
  // The books: all the hardening dissipation is plastic work, the integral
  // of f dep = f (1 - f'/E) dk from the elastic limit (midpoint rule here,
  // the law's own rectangles on its 600 steps: within 1 %).
  double wp = 0;
  for (int i = 0; i < 100000; ++i) {
    const double a = ee + (k1 - ee) * i / 1e5, c = ee + (k1 - ee) * (i + 1) / 1e5;
    wp += env(0.5 * (a + c)) * ((c - env(c) / E) - (a - env(a) / E));
  }
  near(d.state().plastic_work, wp, wp, "plastic work of the hardening compaction", 1e-2);
  near(d.dissipated(), wp, wp, "hardening dissipates by plasticity only", 1e-2);
  check(d.state().slip_work == 0, "no slip work without shear");
  check(d.state().D_c == 0, "no damage in the hardening range", d.state().D_c, 0);
  for (const auto& r : d.ramp({-ep1}, 200))
    near(r.stress.normal, E * (r.prescribed.normal + ep1), sc, "elastic unloading from hardening");
  near(d.stress().normal, 0.0, sc, "stress-free at the plastic compaction");
  // Reloading retraces the elastic line and meets the envelope at k1.
  for (const auto& r : d.ramp({-k1}, 200))
    near(r.stress.normal, E * (r.prescribed.normal + ep1), sc, "elastic reloading");
  // Past the peak: the split.
  const double k2 = 2.0e-3;
  d.ramp({-k2}, 400);
  near(d.stress().normal, -env(k2), sc, "softening envelope after hardening");
  const double peak = e0 - sc / E;
  const double ep2 = peak + 0.4 * ((k2 - env(k2) / E) - peak);
  near(d.state().ep_c, ep2, 1e-3, "softening compaction: plastic fraction of the inelastic strain");
  near(d.state().D_c, 1 - env(k2) / (E * (k2 - ep2)), 1, "D_c: loss of unloading stiffness");
  const double k_un = env(k2) / (k2 - ep2);
  for (const auto& r : d.ramp({-ep2}, 200))
    near(r.stress.normal, k_un * (r.prescribed.normal + ep2), sc, "damaged unloading to the plastic compaction");
  near(d.stress().normal, 0.0, sc, "stress-free at the plastic compaction after softening");
  // Into tension from the compacted state: the tensile envelope strain is
  // measured from the compaction; stiffness (1 - D_c) E.
  d.step(-ep2 + 2e-5);
  near(d.stress().normal, k_un * 2e-5, sc, "tension after crushing: (1 - D_c) E from the compaction");
}

// The residual fades with compaction past the peak: with residual_compaction
// > 0 the envelope sigma_c (rho exp(-x/scale) + (1 - rho) s(x)) goes on
// falling after the softening branch has ended.
void residual_fades() {
  P p = base(bdem::SofteningShape::linear);
  p.residual_compaction = 2e-3;
  const double e0 = p.sigma_c / p.E_b;
  Driver d(p);
  for (const auto& r : d.ramp({-8e-3}, 4000)) {
    const double k = -r.prescribed.normal;
    const double want = k <= e0 ? p.E_b * k
                                : p.sigma_c * (p.rho_c * std::exp(-(k - e0) / 2e-3) +
                                               (1 - p.rho_c) * soft(p, k - e0, p.compression_softening));
    near(r.stress.normal, -want, p.sigma_c, "fading residual");
  }
  check(-d.stress().normal < 0.1 * p.rho_c * p.sigma_c, "the residual is mostly gone at 8e-3",
        -d.stress().normal, p.rho_c * p.sigma_c);
  check(!d.broken(), "compression alone never breaks a bond");
  // The damage-only plateau, for comparison, stays.
  Driver q(base(bdem::SofteningShape::linear));
  q.ramp({-8e-3}, 4000);
  near(-q.stress().normal, p.rho_c * p.sigma_c, p.sigma_c, "the plateau without fading");
}

// Crack faces: a bond broken in tension keeps its pair; the faces are open
// (nothing carried, shear forgotten) above the residual opening, and carry
// the bond's compressive branch and friction mu_r below it. Without crack
// faces the same history leaves nothing.
void crack_faces() {
  P p = base(bdem::SofteningShape::linear);
  p.crack_faces = true;
  p.tension_residual_opening = 0.3;
  Driver d(p);
  d.ramp({2e-3}, 2000);
  check(d.broken() && d.crack_face(), "broken, with crack faces");
  check(d.breakage().mode == bdem::BondFailure::tension, "tensile breakage");
  const double kappa = d.state().kappa_t;
  const double open = 0.3 * (kappa - ft(p, kappa) / p.E_b);
  near(d.state().ep_t, open, 1e-3, "residual opening at breakage");
  check(d.stress().normal == 0, "an open crack carries nothing");
  double worst = 0;
  for (const auto& r : d.ramp({open + 1e-9}, 300)) worst = std::max(worst, std::abs(r.stress.normal));
  check(worst == 0, "nothing carried until the faces meet", worst, 0);
  // Closed: the bond's compressive stiffness (w_c = 1) from the opening.
  for (const auto& r : d.ramp({open - 4e-4}, 100))
    near(r.stress.normal, std::min(0.0, p.E_b * (r.prescribed.normal - open)), p.sigma_c,
         "closed face: E (eps - opening)");
  // Friction: shear while closed slides at mu_r |sigma_n|, no cohesion.
  const double sn = p.E_b * 4e-4;
  d.ramp({open - 4e-4, V(0, 3e-3, 0)}, 3000);
  near(d.stress().shear.norm(), p.mu_r * sn, p.sigma_c, "crack-face friction mu_r |sigma_n|");
  check(d.stress().damage == 1, "a crack face reports full damage");
  // Reopened: nothing, and the shear displacement is forgotten.
  d.step(open + 1e-5, V(0, 3e-3, 0));
  check(d.stress().normal == 0 && d.stress().shear.norm() == 0, "reopened: nothing carried");
  check(d.shear_elastic().norm() == 0, "reopened: shear displacement forgotten");
  // Closing again in one step: the shear starts from the step's increment.
  d.step(open - 1e-4, V(1e-5, 3e-3, 0));
  near(d.stress().normal, p.E_b * -1e-4, p.sigma_c, "closes again");
  near(d.stress().shear.norm(), p.alpha * p.E_b * 1e-5, p.sigma_c, "fresh shear on closure");
  check(d.dissipated() >= 0, "dissipation >= 0 through breakage and faces", d.dissipated());
  // Without crack faces the same path carries nothing after breakage.
  P q = p;
  q.crack_faces = false;
  Driver g(q);
  g.ramp({2e-3}, 2000);
  g.ramp({open - 4e-4}, 100);
  check(g.broken() && !g.crack_face() && g.stress().normal == 0, "without faces: nothing");
  // A bond failing in shear under compression stays closed: it carries its
  // compression on the breaking step and after.
  P r = p;
  r.break_tolerance = 1e-2;
  Driver h(r);
  h.step(-4e-4);
  for (int k = 1; k <= 4000 && !h.broken(); ++k) h.step(-4e-4, V(k * 2e-6, 0, 0));
  check(h.broken() && h.breakage().mode == bdem::BondFailure::shear, "shear failure under compression");
  near(h.stress().normal, -r.E_b * 4e-4, r.sigma_c, "the compression goes on through breakage");
  near(h.stress().shear.norm(), r.mu_r * r.E_b * 4e-4, r.sigma_c, "and so does friction");
}
}  // namespace

int main() {
  for (auto shape : {bdem::SofteningShape::linear, bdem::SofteningShape::exponential}) {
    monotonic_tension(shape);
    monotonic_compression(shape);
    monotonic_shear(shape);
  }
  shear_capacity_grows_with_compression();
  unload_reload_tension(0.0);
  unload_reload_tension(0.4);
  unload_reload_compression(0.0);
  unload_reload_compression(0.3);
  crack_closure(1.0);
  crack_closure(0.0);
  mixed_failure();
  damage_monotone();
  slip_direction();
  reversed_slip();
  compressive_hardening();
  residual_fades();
  crack_faces();
  cohesion_from_strength();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
