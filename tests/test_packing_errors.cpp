// Bad input to the packing generator gets a clear bdem::Error naming the
// field and the value: infeasible volume fractions, aggregates (or mortar)
// larger than the domain, negative or inverted size ranges, a grading table
// that is not monotone, unknown domains, bad densification knobs, a target
// the mix cannot reach (jamming, with the measured fraction), and a header
// that lacks the generator settings.
#include "check.hpp"

#include <bdem/packing/generator.hpp>

#include <cstdio>

int main() {
  using Settings = bdem::PackingSettings<double>;
  const Settings good = bdem::default_packing_settings<double>();
  CHECK((good.validate(), true));
  CHECK((bdem::paper_packing_settings<double>().validate(), true));

  // Infeasible volume fractions.
  {
    Settings s = good;
    s.aggregate_fraction = 0.65;
    s.solid_fraction = 0.62;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "target solid fraction",
                      "must exceed the aggregate volume fraction", "infeasible volume fractions");
    s = good;
    s.solid_fraction = 0.8;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "target solid fraction = 0.8", "0.7405");
    s.solid_fraction = -0.1;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "target solid fraction", "(0, 0.7405]");
    s = good;
    s.aggregate_fraction = -0.2;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "aggregate volume fraction = -0.2", "[0, 1)");
    s.aggregate_fraction = 1.0;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "aggregate volume fraction = 1", "[0, 1)");
  }

  // Aggregate (or mortar) larger than the domain.
  {
    Settings s = good;
    s.grading = bdem::GradingCurve<double>::fuller(20e-3, 45e-3);
    CHECK_THROWS_WITH(bdem::generate_packing(s), "largest aggregate diameter = 0.04499",
                      "is larger than the domain (largest sphere that fits: 0.04");
    s = good;
    s.domain = bdem::DomainSpec<double>::prism(0.1, 0.1, 8e-3);
    CHECK_THROWS_WITH(bdem::generate_packing(s), "largest aggregate diameter",
                      "larger than the domain", "0.008");
    s = good;
    s.mortar = {1e-3, 25e-3};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "largest mortar diameter",
                      "larger than the domain");
  }

  // Negative or inverted size ranges; grading table not monotone.
  {
    Settings s = good;
    s.mortar = {1.6e-3, 0.8e-3};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "mortar size range r_max", "inverted");
    s.mortar = {-0.8e-3, 1.6e-3};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "mortar size range r_min", "> 0");
    s = good;
    s.grading.sieve = {5e-3, 8e-3, 7e-3, 10e-3};
    s.grading.passing = {0, 0.4, 0.6, 1};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "aggregate grading curve sieve[2]",
                      "strictly increasing");
    s.grading.sieve = {5e-3, 6e-3, 8e-3, 10e-3};
    s.grading.passing = {0, 0.6, 0.4, 1};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "aggregate grading curve passing[2] = 0.4",
                      "not monotone");
    s.grading.sieve = {-5e-3, 6e-3, 8e-3, 10e-3};
    s.grading.passing = {0, 0.4, 0.6, 1};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "sieve[0]", "> 0");
  }

  // Domains.
  {
    Settings s = good;
    s.domain = {"sphere", {{"diameter", 0.05}}};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "domain kind = sphere", "unknown");
    s.domain = {"cylinder", {{"diameter", 0.05}}};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "domain cylinder", "'height' is missing");
    s.domain = {"cylinder", {{"diameter", 0.05}, {"height", 0.1}, {"radius", 0.02}}};
    CHECK_THROWS_WITH(bdem::generate_packing(s), "unknown parameter 'radius'");
    s.domain = bdem::DomainSpec<double>::cylinder(-0.05, 0.1);
    CHECK_THROWS_WITH(bdem::generate_packing(s), "cylinder diameter", "> 0");
    s.domain = bdem::DomainSpec<double>::prism(0.05, 0.0, 0.1);
    CHECK_THROWS_WITH(bdem::generate_packing(s), "prism length_y", "> 0");
  }

  // Densification knobs.
  {
    Settings s = good;
    s.densify.placement_fraction = 0.5;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "densify placement_fraction", "(0, 0.35]");
    s = good;
    s.densify.momentum = 1.0;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "densify momentum", "[0, 1)");
    s = good;
    s.densify.step = 0;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "densify step", "(0, 1]");
  }

  // A target the mix cannot reach: near-monodisperse spheres jam well
  // below 0.70; the error says how far densification got.
  {
    Settings s;
    s.domain = bdem::DomainSpec<double>::prism(12e-3, 12e-3, 12e-3);
    s.aggregate_fraction = 0;
    s.mortar = {0.8e-3, 0.85e-3};
    s.solid_fraction = 0.70;
    s.densify.max_iterations = 40000;
    s.densify.stall_iterations = 1000;
    CHECK_THROWS_WITH(bdem::generate_packing(s), "packing densification",
                      "jams below the target solid fraction 0.7", "the radii reached",
                      "lower the solid fraction");
  }

  // Settings from a header that lacks them.
  {
    bdem::Packing<double> p;
    p.domain = good.domain;
    p.phase_names = {"aggregate", "mortar"};
    CHECK_THROWS_WITH(bdem::packing_settings_from_header(p), "packing setting",
                      "missing from the header");
    p.settings = bdem::packing_settings_to_header(good);
    CHECK((bdem::packing_settings_from_header(p).solid_fraction == good.solid_fraction));
    for (auto& [k, v] : p.settings)
      if (k == "solid_fraction") v = "0.6x";
    CHECK_THROWS_WITH(bdem::packing_settings_from_header(p), "solid_fraction", "'0.6x'",
                      "not a number");
  }
  return check::report("test_packing_errors");
}
