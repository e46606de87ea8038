// CpmBond (YADE's CpmMat + Law2_ScGeom_CpmPhys_Cpm, shared/reference/yade-cpm.md)
// against closed forms: exponential and linear tensile damage, secant
// unloading, omega acting in tension only (full stiffness in compression
// even when omega ~ 1), the damaged Mohr-Coulomb cap, perfect shear
// plasticity, removal only above omegaThreshold in tension, the optional
// compressive softening branch and the shear contribution to eps_eq.
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <cmath>
#include <cstdio>

using Law = bdem::CpmBond<double>;
using Driver = bdem::SingleBondDriver<Law>;
using V = bdem::Vec3<double>;

namespace {
int failures = 0, checks = 0;
void check(bool ok, const char* what, double got = 0, double want = 0) {
  ++checks;
  if (!ok && ++failures < 40) std::printf("FAIL %s: got %.17g want %.17g\n", what, got, want);
}
void near(double got, double want, double scale, const char* what, double tol = 1e-9) {
  check(std::abs(got - want) <= tol * std::max(std::abs(want), scale), what, got, want);
}

// YADE uniax.py defaults.
Law::Params yade() { return Law::Params{}; }

double envelope(const Law::Params& p, double k) {
  const double e0 = p.epsCrackOnset, ef = p.relDuctility * e0, E = p.young;
  if (k <= e0) return E * k;
  if (p.damLaw == 1) return E * e0 * std::exp(-(k - e0) / ef);
  const double w = std::min(1.0, (1 - e0 / k) / (1 - e0 / ef));
  return (1 - w) * E * k;
}

void tension(int damLaw) {
  auto p = yade();
  p.damLaw = damLaw;
  Driver d(p);
  for (const auto& r : d.ramp({6e-3}, 6000)) {  // 60 eps0, past epsFracture = 30 eps0
    near(r.stress.normal, envelope(p, r.prescribed.normal), 1e6, "CPM tension envelope");
    check(!r.broken, "omegaThreshold = 1 never removes");
  }
  if (damLaw == 0) check(d.state().omega == 1.0, "linear law: omega = 1 past epsFracture");
  else check(d.state().omega < 1.0, "exponential law: omega < 1");
  // Secant unloading and reloading.
  Driver u(p);
  const double k = 8e-4;
  u.ramp({k}, 800);
  const double sec = envelope(p, k) / k;
  for (const auto& r : u.ramp({1e-5}, 100)) near(r.stress.normal, sec * r.prescribed.normal, 1e6, "CPM secant unloading");
  for (const auto& r : u.ramp({k}, 100)) near(r.stress.normal, sec * r.prescribed.normal, 1e6, "CPM reloading");
  // Compression after damage: full stiffness, independent of omega.
  for (const auto& r : u.ramp({-1e-3}, 200))
    if (r.prescribed.normal < 0) near(r.stress.normal, p.young * r.prescribed.normal, 1e6, "omega only in tension");
  // Nearly fully damaged bond still carries full compression.
  Driver w(p);
  w.ramp({6e-3}, 600);
  check(w.state().omega > 0.99, "omega ~ 1", w.state().omega);
  w.step(-1e-4);
  near(w.stress().normal, -p.young * 1e-4, 1e6, "damaged bond: full compression");
}

void compression_unlimited() {
  Driver d(yade());
  for (const auto& r : d.ramp({-0.02}, 200)) {
    near(r.stress.normal, yade().young * r.prescribed.normal, 1e6, "linear compression (epsSoft off)");
    check(r.state.omega == 0, "compression does not damage");
  }
}

void shear_cap() {
  const auto p = yade();
  const double G = p.poisson * p.young;
  for (double en : {0.0, -1e-4, -4e-4}) {
    Driver d(p);
    d.step(en);
    const double sn = p.young * en;
    const double cap = p.sigmaT - sn * p.tanFrictionAngle;
    for (const auto& r : d.ramp({en, V(0, 0, 2e-3)}, 2000)) {
      const double g = r.prescribed.shear.z();
      near(r.stress.shear.z(), std::min(G * g, cap), 1e6, "CPM Mohr-Coulomb cap (perfectly plastic)");
    }
  }
  // Damage reduces the cohesion: cap = c (1 - omega) - sigmaN tanPhi in tension.
  Driver d(p);
  d.ramp({1.5e-4}, 300);
  const double om = d.state().omega;
  const double sn = d.stress().normal;
  check(om > 0.2 && sn > 0, "damaged bond in tension", om);
  d.ramp({1.5e-4, V(1e-3, 0, 0)}, 500);
  near(d.stress().shear.norm(), std::max(0.0, p.sigmaT * (1 - om) - sn * p.tanFrictionAngle), 1e6,
       "damaged cap in tension");
  // Unloading in shear is elastic with G (the excess went to epsTPl).
  const double t0 = d.stress().shear.x();
  d.step(1.5e-4, V(1e-3 - 1e-6, 0, 0));
  near(d.stress().shear.x(), t0 - G * 1e-6, 1e6, "shear unloads elastically");
  check(d.state().omega == om, "shear slip does not feed damage with xi = 0");
}

void removal() {
  auto p = yade();
  p.omegaThreshold = 0.5;
  Driver d(p, 5);
  const double de = 1.7e-7;
  std::size_t expect = 0;
  for (std::size_t k = 1; k < 100000 && !d.broken(); ++k) {
    const double e = de * double(k);
    if (expect == 0 && Law::damage_function(p, e) > 0.5) expect = k - 1;
    d.step(e);
  }
  check(d.broken() && d.breakage().mode == bdem::BondFailure::tension, "removed in tension");
  check(d.breakage().step == expect, "removed when omega > omegaThreshold", double(d.breakage().step),
        double(expect));
  check(d.breakage().phase == 5, "phase recorded");
  // Above the threshold but in compression: kept.
  Driver c(p);
  c.ramp({3e-4}, 300);  // omega(3 eps0) < 0.5?
  const double om = c.state().omega;
  auto q = p;
  q.omegaThreshold = om * 0.999;
  Driver e(q);
  e.ramp({3e-4}, 300);  // stays while... reaches omega > threshold at the last step
  check(e.broken(), "removed once omega exceeds a lower threshold");
  Driver f(q);
  f.ramp({-1e-4}, 10);
  check(!f.broken(), "compression never removes");
}

void compressive_softening() {
  auto p = yade();
  p.epsSoft = -2e-3;
  p.relKnSoft = 0.25;
  Driver d(p);
  auto bilinear = [&](double e) {
    return e >= p.epsSoft ? p.young * e : p.young * (p.epsSoft + p.relKnSoft * (e - p.epsSoft));
  };
  for (const auto& r : d.ramp({-5e-3}, 500)) near(r.stress.normal, bilinear(r.prescribed.normal), 1e6, "epsSoft bilinear");
  const double epl = d.state().epsNPl;
  near(epl, -5e-3 - bilinear(-5e-3) / p.young, 1e-3, "plastic normal strain");
  for (const auto& r : d.ramp({-3e-3}, 100)) near(r.stress.normal, p.young * (r.prescribed.normal - epl), 1e6, "elastic unloading from epsNPl");
  check(d.dissipated() > 0, "compressive plasticity dissipates");
}

void shear_contribution() {
  auto p = yade();
  p.equivStrainShearContrib = 0.5;
  p.sigmaT = 1e9;  // keep shear elastic
  Driver d(p);
  d.ramp({0.0, V(0, 8e-4, 0)}, 400);
  near(d.state().kappaD, 0.5 * 8e-4, 1e-4, "eps_eq = xi |epsT|");
  near(d.state().omega, Law::damage_function(p, 4e-4), 1.0, "omega from the shear strain");
}
}  // namespace

int main() {
  tension(1);
  tension(0);
  compression_unlimited();
  shear_cap();
  removal();
  compressive_softening();
  shear_contribution();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
