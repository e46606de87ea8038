// End caps (ConcreteParameters::caps): which particles become caps, what
// their bonds are, the refused settings, and what they are for: a capped
// sample does not fail in the loose layer under a platen.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/calibrate/targets.hpp>
#include <bdem/concrete.hpp>
#include <bdem/rig/compression_test.hpp>

#include <algorithm>
#include <limits>

using namespace bdem;

namespace {

ConcreteParameters small_sample_model() {
  ConcreteParameters p = fixtures::small_sample_concrete();
  p.itz.sigma_t *= 0.7;
  p.itz.cohesion *= 0.7;
  return p;
}

void check_cap_bond(const CyclicDamageBond<double>::Params& cap, const CyclicDamageBond<double>::Params& bulk,
                    double factor) {
  CHECK_REL(cap.sigma_t, factor * bulk.sigma_t, 1e-15);
  CHECK_REL(cap.sigma_c, factor * bulk.sigma_c, 1e-15);
  CHECK_REL(cap.cohesion, factor * bulk.cohesion, 1e-15);
  // Stiffness, friction and softening are the bulk bond's.
  CHECK(cap.E_b == bulk.E_b && cap.alpha == bulk.alpha && cap.mu_b == bulk.mu_b && cap.mu_r == bulk.mu_r);
  CHECK(cap.tension_softening == bulk.tension_softening && cap.shear_softening == bulk.shear_softening &&
        cap.compression_softening == bulk.compression_softening && cap.rho_c == bulk.rho_c);
}

}  // namespace

int main() {
  const auto packing = fixtures::small_concrete_packing(0.02, 0.04, 4e-3, 6e-3, 0.55);
  const PhaseId aggregate = packing.phase_id("aggregate");
  double z_low = std::numeric_limits<double>::infinity(), z_high = -z_low;
  for (std::size_t k = 0; k < packing.size(); ++k) {
    z_low = std::min(z_low, packing.position[k].z() - packing.radius[k]);
    z_high = std::max(z_high, packing.position[k].z() + packing.radius[k]);
  }
  std::printf("sample: %zu particles, z %.4g .. %.4g m\n", packing.size(), z_low, z_high);

  ConcreteParameters model = small_sample_model();

  {  // No caps: two phases, the packing's own.
    const auto table = make_concrete_table(model);
    CHECK(table.phase_count() == 2);
    const auto particles = concrete_particles(packing, model);
    for (std::size_t k = 0; k < packing.size(); ++k)
      CHECK(particles.phase[k] == (packing.phase[k] == aggregate ? PhaseId(0) : PhaseId(1)));
  }

  model.caps.depth = 5e-3;
  model.caps.strength_factor = 2.5;
  {  // Caps: exactly the mortar particles with the centre within depth of an end face.
    const auto particles = concrete_particles(packing, model);
    std::size_t caps = 0, cap_aggregates = 0;
    for (std::size_t k = 0; k < packing.size(); ++k) {
      const double z = packing.position[k].z();
      const bool near_end = z - z_low <= model.caps.depth || z_high - z <= model.caps.depth;
      const bool mortar = packing.phase[k] != aggregate;
      const PhaseId expected = !mortar ? PhaseId(0) : (near_end ? concrete_cap_phase : PhaseId(1));
      CHECK(particles.phase[k] == expected);
      const double r = packing.radius[k], rho = mortar ? model.mortar_density : model.aggregate_density;
      CHECK_REL(particles.mass[k], 4.0 / 3.0 * pi<double> * r * r * r * rho, 1e-14);
      caps += particles.phase[k] == concrete_cap_phase;
      cap_aggregates += near_end && !mortar;
    }
    std::printf("caps: %zu particles (and %zu aggregates near the ends, not caps)\n", caps, cap_aggregates);
    CHECK(caps > 0);
    CHECK(caps < packing.size() / 2);

    const auto table = make_concrete_table(model);
    CHECK(table.phase_count() == 3);
    CHECK(table.name(concrete_cap_phase) == "cap");
    CHECK(!table.bonded(table.pair(0, 0)));
    check_cap_bond(table.bond(table.pair(concrete_cap_phase, concrete_cap_phase)), model.mortar, 2.5);
    check_cap_bond(table.bond(table.pair(1, concrete_cap_phase)), model.mortar, 2.5);
    check_cap_bond(table.bond(table.pair(0, concrete_cap_phase)), model.itz, 2.5);
    // The bulk bonds are untouched.
    CHECK(table.bond(table.pair(1, 1)).sigma_t == model.mortar.sigma_t);
    CHECK(table.bond(table.pair(0, 1)).cohesion == model.itz.cohesion);
  }

  {  // Refused settings name the key and say why.
    ConcreteParameters bad = model;
    bad.caps.depth = -1e-3;
    CHECK_THROWS_WITH(make_concrete_table(bad), "caps depth");
    bad = model;
    bad.caps.strength_factor = 0.5;
    CHECK_THROWS_WITH(make_concrete_table(bad), "caps strength_factor", ">= 1");
    bad.caps.strength_factor = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(make_concrete_table(bad), "caps strength_factor");
    bad = model;
    bad.caps.depth = 0.5 * (z_high - z_low);
    CHECK_THROWS_WITH(concrete_particles(packing, bad), "caps depth", "leave a sample between them");
  }

  {  // What caps are for. Without them this sample fails in the loose layer
     // on a platen; with them it fails between the caps, at a higher peak,
     // and the cap bonds hold.
    CompressionTestSettings ts;
    ts.strain_rate = 2.0;
    ts.output_every = 50;
    struct Outcome {
      double f_c = 0;
      std::size_t breaks = 0, near_ends = 0, cap_bonds = 0;
    };
    auto run = [&](const ConcreteParameters& p) {
      auto test = make_concrete_test(packing, p, Protocol::monotonic(3e-3), ts);
      const auto rows = run_protocol(test, ts.output_every);
      const auto& table = test.sim->table();
      Outcome o;
      o.f_c = monotonic_response(rows).f_c;
      for (const auto& b : test.sim->bonds().broken) {
        ++o.breaks;
        const double z = b.position.z();
        o.near_ends += z - z_low <= model.caps.depth || z_high - z <= model.caps.depth;
        if (table.phase_count() == 3)
          o.cap_bonds += b.pair == table.pair(0, concrete_cap_phase) || b.pair == table.pair(1, concrete_cap_phase) ||
                         b.pair == table.pair(concrete_cap_phase, concrete_cap_phase);
      }
      std::printf("  %s: f_c %.2f MPa, %zu bonds broken, %zu within %.3g m of an end face, %zu cap bonds\n",
                  table.phase_count() == 3 ? "caps" : "no caps", o.f_c / 1e6, o.breaks, o.near_ends,
                  model.caps.depth, o.cap_bonds);
      return o;
    };
    ConcreteParameters plain = model, capped = model;
    plain.caps.depth = 0;
    capped.caps.strength_factor = 10;
    const Outcome a = run(plain), b = run(capped);
    CHECK(a.breaks > 0 && b.breaks > 0);
    CHECK(a.near_ends * 3 > a.breaks);     // fails at an end (the end zones are a quarter of the height)
    CHECK(b.near_ends * 20 < b.breaks);    // fails between the caps
    CHECK(b.cap_bonds * 100 < b.breaks);
    CHECK(b.f_c > 1.1 * a.f_c);
  }
  return check::report("test_end_caps");
}
