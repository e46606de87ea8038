// Parameter validation of every bond law: each parameter outside its domain
// throws bdem::Error whose message names the context, the parameter and the
// value; the defaults are valid; the phase table and the single-bond driver
// validate on entry.
#include <bdem/core/phase_table.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/parallel_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

namespace {
int failures = 0, checks = 0;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// `mutate` breaks one parameter; validation must throw naming `field`.
template <class Params>
void rejects(const char* field, std::function<void(Params&)> mutate) {
  ++checks;
  Params p;
  mutate(p);
  try {
    p.validate("bond MM");
  } catch (const bdem::Error& e) {
    const std::string w = e.what();
    if (w.find(field) == std::string::npos || w.find("bond MM") == std::string::npos) {
      ++failures;
      std::printf("FAIL %s: message does not name it: %s\n", field, w.c_str());
    }
    return;
  } catch (...) {
    ++failures;
    std::printf("FAIL %s: threw something other than bdem::Error\n", field);
    return;
  }
  ++failures;
  std::printf("FAIL %s: out-of-domain value accepted\n", field);
}

template <class F>
void throws(const char* what, F f) {
  ++checks;
  try {
    f();
  } catch (const bdem::Error&) {
    return;
  }
  ++failures;
  std::printf("FAIL %s: did not throw bdem::Error\n", what);
}

template <class Params>
void accepts(const char* what, std::function<void(Params&)> mutate) {
  ++checks;
  Params p;
  mutate(p);
  try {
    p.validate("ok");
  } catch (const bdem::Error& e) {
    ++failures;
    std::printf("FAIL %s: valid parameters rejected: %s\n", what, e.what());
  }
}

void cyclic() {
  using P = bdem::CyclicDamageBond<double>::Params;
  accepts<P>("defaults", [](P&) {});
  accepts<P>("edge values", [](P& p) { p.rho_c = 0; p.w_c = 0; p.mu_r = p.mu_b; p.compression_plastic_fraction = 1; p.tension_residual_opening = 0.99; p.compression_elastic_limit = 1e-3; p.break_tolerance = 0; });
  for (double v : {-1.0, 0.0, nan, inf}) {
    rejects<P>("E_b", [v](P& p) { p.E_b = v; });
    rejects<P>("alpha", [v](P& p) { p.alpha = v; });
    rejects<P>("sigma_t", [v](P& p) { p.sigma_t = v; });
    rejects<P>("tension_softening", [v](P& p) { p.tension_softening = v; });
    rejects<P>("sigma_c", [v](P& p) { p.sigma_c = v; });
    rejects<P>("compression_softening", [v](P& p) { p.compression_softening = v; });
    rejects<P>("shear_softening", [v](P& p) { p.shear_softening = v; });
    rejects<P>("cohesion", [v](P& p) { p.cohesion = v; });
  }
  rejects<P>("rho_c", [](P& p) { p.rho_c = 1.1; });  // residual above strength
  rejects<P>("rho_c", [](P& p) { p.rho_c = -0.1; });
  rejects<P>("mu_b", [](P& p) { p.mu_b = -0.1; });
  rejects<P>("mu_r", [](P& p) { p.mu_r = -0.1; });
  rejects<P>("mu_r", [](P& p) { p.mu_b = 0.5; p.mu_r = 0.6; });  // residual above bond friction
  rejects<P>("w_c", [](P& p) { p.w_c = -0.01; });
  rejects<P>("w_c", [](P& p) { p.w_c = 1.01; });
  rejects<P>("w_c", [](P& p) { p.w_c = nan; });
  rejects<P>("compression_elastic_limit", [](P& p) { p.compression_elastic_limit = 0; });
  rejects<P>("compression_elastic_limit", [](P& p) { p.compression_elastic_limit = 1.1; });
  rejects<P>("compression_plastic_fraction", [](P& p) { p.compression_plastic_fraction = -0.1; });
  rejects<P>("compression_plastic_fraction", [](P& p) { p.compression_plastic_fraction = 1.1; });
  rejects<P>("tension_residual_opening", [](P& p) { p.tension_residual_opening = 1.0; });
  rejects<P>("tension_residual_opening", [](P& p) { p.tension_residual_opening = -0.1; });
  rejects<P>("residual_compaction", [](P& p) { p.residual_compaction = -1e-3; });
  rejects<P>("break_tolerance", [](P& p) { p.break_tolerance = -1e-6; });
  rejects<P>("break_tolerance", [](P& p) { p.break_tolerance = 1.0; });
  rejects<P>("softening", [](P& p) { p.softening = bdem::SofteningShape(7); });
}

void parallel() {
  using P = bdem::ParallelBond<double>::Params;
  accepts<P>("defaults", [](P&) {});
  for (double v : {-1.0, 0.0, nan, inf}) {
    rejects<P>("young", [v](P& p) { p.young = v; });
    rejects<P>("kratio", [v](P& p) { p.kratio = v; });
    rejects<P>("tensile_strength", [v](P& p) { p.tensile_strength = v; });
    rejects<P>("cohesion", [v](P& p) { p.cohesion = v; });
  }
  rejects<P>("friction_coefficient", [](P& p) { p.friction_coefficient = -0.1; });
  rejects<P>("friction_coefficient", [](P& p) { p.friction_coefficient = nan; });
  throws("ParallelBond friction angle < 0", [] { P p; p.set_friction_angle(-0.1); });
  throws("ParallelBond friction angle >= pi/2", [] { P p; p.set_friction_angle(2.0); });
}

void cpm() {
  using P = bdem::CpmBond<double>::Params;
  accepts<P>("defaults (uniax.py)", [](P&) {});
  accepts<P>("linear damLaw", [](P& p) { p.damLaw = 0; });
  accepts<P>("epsSoft on", [](P& p) { p.epsSoft = -3e-3; p.relKnSoft = 0.25; });
  for (double v : {-1.0, 0.0, nan}) {
    rejects<P>("young", [v](P& p) { p.young = v; });
    rejects<P>("poisson", [v](P& p) { p.poisson = v; });
    rejects<P>("epsCrackOnset", [v](P& p) { p.epsCrackOnset = v; });
    rejects<P>("relDuctility", [v](P& p) { p.relDuctility = v; });
    rejects<P>("omegaThreshold", [v](P& p) { p.omegaThreshold = v; });
  }
  rejects<P>("sigmaT", [](P& p) { p.sigmaT = -1; });
  rejects<P>("tanFrictionAngle", [](P& p) { p.tanFrictionAngle = -0.1; });
  rejects<P>("relDuctility", [](P& p) { p.damLaw = 0; p.relDuctility = 0.9; });
  rejects<P>("damLaw", [](P& p) { p.damLaw = 2; });
  rejects<P>("epsSoft", [](P& p) { p.epsSoft = nan; });
  rejects<P>("relKnSoft", [](P& p) { p.epsSoft = -1e-3; p.relKnSoft = 0; });
  rejects<P>("relKnSoft", [](P& p) { p.epsSoft = -1e-3; p.relKnSoft = 1.5; });
  rejects<P>("equivStrainShearContrib", [](P& p) { p.equivStrainShearContrib = -1; });
  throws("CpmBond frictionAngle", [] { P p; p.set_frictionAngle(-0.5); });
}

void entry_points() {
  using L = bdem::CyclicDamageBond<double>;
  L::Params bad;
  bad.w_c = 2;
  throws("driver validates", [&] { bdem::SingleBondDriver<L> d(bad); });
  bdem::PhaseTable<L::Params, int> table({"mortar", "aggregate"});
  ++checks;
  try {
    table.set_bond(0, 1, bad);
    ++failures;
    std::puts("FAIL phase table accepted invalid bond parameters");
  } catch (const bdem::Error& e) {
    const std::string w = e.what();
    if (w.find("mortar-aggregate") == std::string::npos || w.find("w_c") == std::string::npos) {
      ++failures;
      std::printf("FAIL phase table message: %s\n", w.c_str());
    }
  }
}
}  // namespace

int main() {
  cyclic();
  parallel();
  cpm();
  entry_points();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
