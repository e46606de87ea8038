// Direct tension in the rig (glued platens, rig/compression_rig.hpp) on a
// small elastic bonded cylinder (simple cubic lattice, 12 layers):
//  * the glued particles (one end layer each) follow their platen to
//    round-off, without rotating, at every step;
//  * the stress and strain are negative (compression positive) and the
//    tensile slope equals the slope of a compression test of the same
//    sample between the same glued platens (1 %), and that of a compression
//    test between ordinary (contact) platens measured on a gauge length
//    inside the sample (3 %; the platen strain of that test also holds the
//    platen contacts' compliance and is lower, printed);
//  * the energy books close (2 %) with the glue's work;
//  * a tension-compression reversal passes through the origin on the same
//    line (elastic: no crack to close);
//  * repeated cycles to one strain (Protocol::repeated) give as many
//    closed cycles, each unloaded from the same strain.
// The softening sample (f_t, G_F, crack closure) is in
// test_tension_softening.cpp.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/rig/cycles.hpp>
#include <bdem/rig/tension.hpp>

#include <cmath>
#include <map>

using namespace bdem;
using Sim = Simulation<fixtures::ElasticModel>;

namespace {

const double r = 1e-3, young = 10e9, alpha = 0.5;

struct Run {
  std::vector<CurveRow> rows;
  std::vector<double> gauge;   // gauge strain at each row (compression positive)
  double worst_follow = 0;     // largest |x - target| of a glued particle [m]
  double worst_spin = 0;       // largest |spin| of a glued particle
  std::size_t glued_bottom = 0, glued_top = 0, layer = 0;
  bool glued = false;
};

// `protocol` on the lattice cylinder; glue_ends for a compression test
// between glued platens.
Run run(const Protocol& protocol, bool glue_ends) {
  const ParticleStore<double> p = fixtures::lattice_cylinder(r, 5, 12);
  SimulationSettings<double> settings;
  settings.local_damping = 0.3;
  Sim sim(p, fixtures::one_phase_table(young, alpha), settings);
  sim.create_bonds({0.05, 1.0});
  RigSettings<double> rs;
  rs.strain_rate = 0.2;
  rs.glue_ends = glue_ends;
  CompressionRig<Sim> rig(sim, protocol, rs, {young, 0.5, 0.3});
  BrokenBondCounter counter(sim.table().pair_count());
  Run out;
  out.glued = rig.glued();
  out.glued_bottom = rig.bottom_glue().size();
  out.glued_top = rig.top_glue().size();
  // Gauge: the layers 2 and 9 (of 0..11), inside the sample.
  std::vector<Index> low, high;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int c = int(std::lround((p.position[k].z() - r) / (2 * r)));
    if (c == 0) ++out.layer;
    if (c == 2) low.push_back(Index(k));
    if (c == 9) high.push_back(Index(k));
  }
  auto mean_z = [&](const std::vector<Index>& set) {
    double z = 0;
    for (const Index k : set) z += sim.particles().position[k].z();
    return z / double(set.size());
  };
  const double gauge0 = mean_z(high) - mean_z(low);
  const double top0 = rig.top().position();
  auto record = [&] {
    out.rows.push_back(sample_curve(sim, rig, counter));
    out.gauge.push_back((gauge0 - (mean_z(high) - mean_z(low))) / gauge0);
  };
  record();
  while (!rig.finished()) {
    sim.step();
    if (rig.glued()) {
      const auto& x = sim.particles().position;
      const auto& w = sim.particles().spin;
      for (const auto* g : {&rig.bottom_glue(), &rig.top_glue()}) {
        const double z = g == &rig.top_glue() ? rig.top().position() : rig.bottom().position();
        for (std::size_t m = 0; m < g->size(); ++m) {
          const Index k = g->particles()[m];
          out.worst_follow = std::max(out.worst_follow, (x[k] - g->target(m, z)).norm());
          out.worst_spin = std::max(out.worst_spin, w[k].norm());
        }
      }
      // The top layer moved with the platen: its displacement is the platen's.
      const Index k = rig.top_glue().particles()[0];
      out.worst_follow = std::max(out.worst_follow,
                                  std::abs((x[k].z() - p.position[k].z()) - (rig.top().position() - top0)));
    }
    if (sim.step_count() % 20 == 0 || rig.segment_changed()) record();
  }
  record();
  return out;
}

// Least-squares slope of stress over `strain` for the rows of `segment`
// with |strain| in [lo, hi].
double slope(const Run& run, std::size_t segment, double lo, double hi, bool gauge) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const auto& row = run.rows[k];
    const double e = gauge ? run.gauge[k] : row.strain;
    if (row.segment != segment || std::abs(row.strain) < lo || std::abs(row.strain) > hi) continue;
    sx += e; sy += row.stress; sxx += e * e; sxy += e * row.stress;
    ++n;
  }
  CHECK(n >= 10);
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void tension_against_compression() {
  const double eps = 2e-4;
  const Run pull = run(Protocol::direct_tension(eps), false);
  const Run glued_push = run(Protocol::monotonic(eps), true);
  const Run push = run(Protocol::monotonic(eps), false);
  std::printf("glued: %zu bottom, %zu top (one layer: %zu); worst follow %.3g m, worst spin %.3g rad/s\n",
              pull.glued_bottom, pull.glued_top, pull.layer, pull.worst_follow, pull.worst_spin);
  CHECK(pull.glued && glued_push.glued && !push.glued);
  // One mean radius from the end faces: exactly the end layers.
  CHECK(pull.glued_bottom == pull.layer && pull.glued_top == pull.layer);
  CHECK(pull.worst_follow < 1e-15);
  CHECK(pull.worst_spin == 0);
  CHECK(glued_push.worst_follow < 1e-15);

  // Tension: negative strain and stress, the end at -eps.
  const auto& last = pull.rows.back();
  CHECK(last.strain <= -eps && last.strain > -1.01 * eps);
  CHECK(last.stress < 0);
  for (const auto& row : pull.rows) CHECK(row.stress <= 1e-3 * std::abs(last.stress));

  const double E_pull = slope(pull, 0, 0.3 * eps, 0.95 * eps, false);
  const double E_glued_push = slope(glued_push, 0, 0.3 * eps, 0.95 * eps, false);
  const double E_push = slope(push, 0, 0.3 * eps, 0.95 * eps, false);
  const double G_pull = slope(pull, 0, 0.3 * eps, 0.95 * eps, true);
  const double G_push = slope(push, 0, 0.3 * eps, 0.95 * eps, true);
  std::printf("platen-strain slopes: tension %.5g GPa, glued compression %.5g GPa, compression %.5g GPa\n",
              E_pull / 1e9, E_glued_push / 1e9, E_push / 1e9);
  std::printf("gauge-strain slopes: tension %.5g GPa, compression %.5g GPa\n", G_pull / 1e9, G_push / 1e9);
  CHECK(E_pull > 0);
  CHECK_REL(E_pull, E_glued_push, 0.01);
  CHECK_REL(G_pull, G_push, 0.03);
  CHECK(E_push < E_pull);  // (the platen contacts' compliance)

  // The rows' tensile view.
  const TensionResponse t = tension_response(pull.rows, Protocol::direct_tension(eps), 24 * r);
  std::printf("tension response: f_t %.4g MPa at %.4g, E_t %.5g GPa, work %.4g J/m2, softened %d\n",
              t.f_t / 1e6, t.eps_t_peak, t.E_t / 1e9, t.G_F, int(t.softened));
  CHECK_REL(t.f_t, -last.stress, 0.02);
  CHECK_REL(t.E_t, E_pull, 0.03);
  CHECK(!t.softened);  // (elastic: the stress never falls)
  // The work up to the end: about the elastic energy H0 sigma eps / 2.
  CHECK_REL(t.G_F, 0.5 * 24 * r * t.f_t * eps, 0.05);

  // Energy books, with the glue's work.
  std::printf("energy: external %.6g J, error %.3g J\n", last.external_work, last.balance_error);
  CHECK(last.external_work > 0);
  for (const auto& row : pull.rows)
    CHECK(std::abs(row.balance_error) <= 0.02 * std::max(row.external_work, 1e-3 * last.external_work));
  CHECK_REL(last.external_work, last.bond_stored + last.damping_dissipated + last.kinetic +
                                    last.contact_stored + last.friction_dissipated, 0.02);
}

void reversal() {
  const double eps_t = 1e-4, eps_c = 1e-4;
  const Run rev = run(Protocol::tension_compression(eps_t, eps_c), false);
  CHECK(rev.glued);
  CHECK(rev.worst_follow < 1e-15);
  double most_tensile = 0;
  std::size_t crossed = 0;
  for (std::size_t k = 1; k < rev.rows.size(); ++k) {
    most_tensile = std::min(most_tensile, rev.rows[k].strain);
    if (rev.rows[k - 1].strain < 0 && rev.rows[k].strain >= 0) crossed = k;
  }
  CHECK(most_tensile <= -0.99 * eps_t);  // (the turning row: one step back)
  CHECK(crossed > 0);
  const auto& last = rev.rows.back();
  CHECK(last.strain >= eps_c && last.stress > 0);
  // One line through the origin: the compression slope is the tension slope.
  const double E_t = slope(rev, 0, 0.3 * eps_t, 0.95 * eps_t, false);
  const double E_c = slope(rev, 1, 0.3 * eps_c, 0.95 * eps_c, false);
  std::printf("reversal: tension slope %.5g GPa, compression slope %.5g GPa\n", E_t / 1e9, E_c / 1e9);
  CHECK_REL(E_c, E_t, 0.02);
  if (crossed > 0) CHECK(std::abs(rev.rows[crossed].stress) < 0.1 * last.stress);
}

void repeated_cycles() {
  const double eps = 1e-4, sigma_min = 1e5;
  const std::size_t cycles = 3;
  const Run rep = run(Protocol::repeated(eps / 0.8, 0.8, cycles, sigma_min), false);
  const auto c = analyse_cycles(rep.rows);
  std::printf("repeated: %zu cycles found\n", c.size());
  CHECK(c.size() == cycles);
  for (const auto& k : c) {
    std::printf("  cycle %zu: eps_un %.5g sigma_un %.4g MPa eps_p %.3g E_un %.4g GPa E_re %.4g GPa\n",
                k.cycle, k.eps_un, k.sigma_un / 1e6, k.eps_p, k.E_un / 1e9, k.E_re / 1e9);
    CHECK(k.eps_un >= 0.99 * eps && k.eps_un < 1.01 * eps);
    CHECK(k.sigma_p <= sigma_min);
    CHECK(std::isfinite(k.E_re));
    CHECK_REL(k.sigma_un, c[0].sigma_un, 0.02);  // elastic: every cycle the same
    CHECK_REL(k.sigma_re, k.sigma_un, 0.02);     // (and the reload meets the unloading point)
  }
  CHECK(!rep.glued);
}

}  // namespace

int main() {
  tension_against_compression();
  reversal();
  repeated_cycles();
  return check::report("test_direct_tension");
}
