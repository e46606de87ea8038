// Direct tension of a small capped concrete cylinder (the cyclic damage
// bond law, glued platens): the stress peaks at a tensile strength f_t of
// a few MPa and falls to nearly zero; the fracture energy G_F
// (rig/tension.hpp) is positive and finite and equals the platens' work in
// the energy books up to the same point (3 %) divided by A0; the books
// close. Then a tension-compression reversal of the same sample: pulled
// past the peak and compressed, the cracked sample carries almost nothing
// (under 15 % of f_t) while the crack is open and bears again once the
// crack has closed: a compressive slope (over 25-60 % of the compression
// strain) above 40 % of E_t and a stress above 2 f_t at the end (the
// cyclic law of 2026-12 gives about 55 % of E_t and 2.2 f_t, that before
// it 85 % and 4 f_t).
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/tension.hpp>

#include <cmath>

using namespace bdem;

namespace {

// The external work (energy books) at tensile strain eps_t on the first pull.
double work_at(const std::vector<CurveRow>& rows, double eps_t) {
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (-rows[k - 1].strain < eps_t && -rows[k].strain >= eps_t) {
      const double u = (eps_t + rows[k - 1].strain) / (rows[k - 1].strain - rows[k].strain);
      return rows[k - 1].external_work + u * (rows[k].external_work - rows[k - 1].external_work);
    }
  return NAN;
}

}  // namespace

int main() {
  const auto packing = fixtures::small_concrete_packing(0.02, 0.04, 4e-3, 6e-3, 0.55);
  ConcreteParameters model = fixtures::small_sample_concrete();
  model.caps.depth = 5e-3;
  CompressionTestSettings ts;
  ts.strain_rate = 2.0;
  ts.output_every = 50;

  TensionResponse t;
  {
    const Protocol protocol = Protocol::direct_tension(6e-3);
    auto test = make_concrete_test(packing, model, protocol, ts);
    const auto rows = run_protocol(test, ts.output_every);
    const auto& rig = *test.rig;
    t = tension_response(rows, protocol, rig.height0());
    std::printf("sample: %zu particles, %zu bonds, glued %zu + %zu; %zu rows, %zu bonds broken\n",
                packing.size(), test.bonds0, rig.bottom_glue().size(), rig.top_glue().size(), rows.size(),
                test.sim->bonds().broken.size());
    std::printf("f_t %.4g MPa at eps_t %.4g, E_t %.4g GPa, G_F %.4g N/m (post-peak %.4g), softened %d at %.4g\n",
                t.f_t / 1e6, t.eps_t_peak, t.E_t / 1e9, t.G_F, t.G_F_post_peak, int(t.softened), t.eps_t_end);
    CHECK(rig.glued());
    CHECK(t.f_t > 1e6 && t.f_t < 10e6);
    CHECK(t.eps_t_peak > 0 && t.eps_t_peak < 1e-3);
    CHECK(t.E_t > 5e9 && t.E_t < 60e9);
    CHECK(t.softened);
    CHECK(std::isfinite(t.G_F) && t.G_F > 0 && t.G_F < 1e4);
    CHECK(t.G_F_post_peak > 0 && t.G_F_post_peak < t.G_F);
    // The work up to the peak is more than the linear elastic energy to it.
    CHECK(t.G_F - t.G_F_post_peak > 0.5 * t.f_t * t.eps_t_peak * rig.height0());
    CHECK(!test.sim->bonds().broken.empty());
    // The peak, then (nearly) nothing: the last tenth of the pull carries
    // under 5 % of f_t.
    for (std::size_t k = rows.size() - rows.size() / 10; k < rows.size(); ++k)
      CHECK(std::abs(rows[k].stress) < 0.05 * t.f_t);
    // G_F A0 is the platens' work in the energy books to the same point.
    const double W = work_at(rows, t.eps_t_end);
    std::printf("platens' work to eps_t %.4g: %.5g J; G_F A0 = %.5g J\n", t.eps_t_end, W, t.G_F * rig.area0());
    CHECK_REL(t.G_F * rig.area0(), W, 0.03);
    const auto& last = rows.back();
    std::printf("energy: external %.5g J, damage %.5g, damping %.5g, friction %.3g, stored %.3g, error %.3g\n",
                last.external_work, last.damage_dissipated, last.damping_dissipated, last.friction_dissipated,
                last.bond_stored + last.contact_stored, last.balance_error);
    CHECK(std::abs(last.balance_error) < 0.02 * last.external_work);
    // A crack between the caps: few broken bonds within the caps' depth of an end.
    double z_low = 1e9, z_high = -1e9;
    for (std::size_t k = 0; k < packing.size(); ++k) {
      z_low = std::min(z_low, packing.position[k].z() - packing.radius[k]);
      z_high = std::max(z_high, packing.position[k].z() + packing.radius[k]);
    }
    std::size_t in_caps = 0;
    for (const auto& b : test.sim->bonds().broken)
      in_caps += b.position.z() - z_low <= model.caps.depth || z_high - b.position.z() <= model.caps.depth;
    std::printf("broken bonds within the caps: %zu of %zu\n", in_caps, test.sim->bonds().broken.size());
    CHECK(in_caps * 5 < test.sim->bonds().broken.size());
  }

  {  // Tension, then compression: the crack closes.
    const double pull = 1.5e-3, push = 1.1e-3;
    const Protocol protocol = Protocol::tension_compression(pull, push);
    auto test = make_concrete_test(packing, model, protocol, ts);
    const auto rows = run_protocol(test, ts.output_every);
    double open_max = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const auto& r : rows) {
      if (r.segment != 1) continue;
      if (r.strain > -0.8 * pull && r.strain < -0.2 * pull) open_max = std::max(open_max, std::abs(r.stress));
      if (r.strain > 0.25 * push && r.strain < 0.6 * push) {
        sx += r.strain; sy += r.stress; sxx += r.strain * r.strain; sxy += r.strain * r.stress;
        ++n;
      }
    }
    const double E_closed = n >= 3 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : NAN;
    std::printf("reversal: while open (strain %.3g .. %.3g) |stress| <= %.4g MPa; closed: slope %.4g GPa "
                "(E_t %.4g GPa), end stress %.4g MPa at %.4g\n",
                -0.8 * pull, -0.2 * pull, open_max / 1e6, E_closed / 1e9, t.E_t / 1e9, rows.back().stress / 1e6,
                rows.back().strain);
    CHECK(n >= 3);
    CHECK(open_max < 0.15 * t.f_t);
    CHECK(E_closed > 0.4 * t.E_t);
    CHECK(rows.back().strain >= push && rows.back().stress > 2 * t.f_t);
  }
  return check::report("test_tension_softening");
}
