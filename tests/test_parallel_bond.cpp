// ParallelBond (elastic-brittle, PFC style) against closed forms through the
// single-bond driver: linear elasticity, tensile and shear breakage at the
// step the strengths say, shear strength growing with compression,
// compression never breaking, lossless unload/reload.
#include <bdem/laws/parallel_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <cmath>
#include <cstdio>

using Law = bdem::ParallelBond<double>;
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

Law::Params base() {
  Law::Params p;
  p.young = 20e9;
  p.kratio = 2.0;  // G = 10 GPa
  p.tensile_strength = 2e6;
  p.cohesion = 5e6;
  p.set_friction_angle(std::atan(0.5));
  return p;
}

void tension() {
  const auto p = base();
  Driver d(p, 4);
  const double de = 1.3e-7;  // sigma_t / E = 1e-4 is not a multiple
  std::size_t expect = 0;
  for (std::size_t k = 1; k < 10000; ++k) {
    const double e = de * double(k);
    if (expect == 0 && p.young * e > p.tensile_strength) expect = k - 1;
    const auto& r = d.step(e);
    if (r.broken) break;
    near(r.stress.normal, p.young * e, p.tensile_strength, "linear tension");
    check(r.damage == 0, "no damage before breakage");
  }
  check(d.broken() && d.breakage().mode == bdem::BondFailure::tension, "tensile failure");
  check(d.breakage().step == expect, "breaks at sigma > sigma_t", double(d.breakage().step),
        double(expect));
  check(d.breakage().phase == 4, "phase recorded");
  d.step(0.0);
  check(d.stress().normal == 0 && d.stress().damage == 1, "broken carries nothing");
  near(d.dissipated(), d.work(), 1.0, "all work dissipated at breakage");
  check(d.dissipated() > 0, "breakage dissipates");
}

void compression_never_breaks() {
  Driver d(base());
  for (const auto& r : d.ramp({-0.05}, 1000)) {
    check(!r.broken, "compression never breaks a parallel bond");
    near(r.stress.normal, base().young * r.prescribed.normal, 1e6, "linear compression");
  }
}

double shear_peak(double eps_n) {
  const auto p = base();
  Driver d(p, 7);
  d.step(eps_n);
  const double sn = p.young * eps_n;
  const double tc = std::max(0.0, p.cohesion - sn * p.friction_coefficient);
  const double G = p.young / p.kratio;
  const double dg = 1.1e-7;
  std::size_t expect = 0;
  double peak = 0;
  const V dir = V(1, 2, 2) / 3.0;
  for (std::size_t k = 1; k < 100000; ++k) {
    const double g = dg * double(k);
    if (expect == 0 && G * g > tc) expect = k;  // step 0 was the normal one
    const auto& r = d.step(eps_n, g * dir);
    if (r.broken) break;
    near(r.stress.shear.norm(), G * g, p.cohesion, "linear shear");
    near(r.stress.normal, sn, p.cohesion, "normal unchanged");
    peak = r.stress.shear.norm();
  }
  check(d.broken() && d.breakage().mode == bdem::BondFailure::shear, "shear failure");
  check(d.breakage().step == expect, "shear breaks at |tau| > c - sigma tan(phi)",
        double(d.breakage().step), double(expect));
  check(peak <= tc && tc - peak <= G * dg * 1.000001, "peak shear = strength (within one step)", peak, tc);
  return peak;
}

void shear_grows_with_compression() {
  double prev = 0;
  for (double e : {1e-5, 0.0, -1e-4, -5e-4}) {
    const double pk = shear_peak(e);
    check(pk > prev, "shear strength grows with compression", pk, prev);
    prev = pk;
  }
}

void lossless_cycles() {
  Driver d(base());
  for (int c = 0; c < 5; ++c) {
    d.ramp({8e-5, V(1e-4, 0, 0)}, 50);
    d.ramp({-3e-4, V(-1e-4, 2e-4, 0)}, 50);
  }
  d.ramp({0.0, V::Zero()}, 50);
  check(!d.broken(), "cycles inside the strength do not break");
  check(std::abs(d.dissipated()) < 1e-9 * 1e3, "elastic cycles dissipate nothing", d.dissipated());
  check(d.stored() < 1e-20, "back at the origin stores nothing", d.stored());
}
}  // namespace

int main() {
  tension();
  compression_never_breaks();
  shear_grows_with_compression();
  lossless_cycles();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
