// The compression rig on a small elastic bonded cylinder through a full
// load-unload-reload cycle (MODEL.md 3-4):
//  * the energy books close within 2 % of the external work,
//  * the platen force equals the force carried by the bonds and contacts
//    through the mid-height plane within 2 % (quasi-static),
//  * unloading stops at the minimum stress and reloading starts there,
//  * cycles recomputed here from the curve rows equal analyse_cycles.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/rig/crack_history.hpp>
#include <bdem/rig/cycles.hpp>

using namespace bdem;
using Vec = Vec3<double>;
using Sim = Simulation<fixtures::ElasticModel>;

int main() {
  const double r = 1e-3, young = 10e9, alpha = 0.5;
  // Simple cubic lattice inside a cylinder of radius 5 r, height 24 r.
  const ParticleStore<double> p = fixtures::lattice_cylinder(r, 5, 12);
  SimulationSettings<double> settings;
  settings.local_damping = 0.3;
  Sim sim(p, fixtures::one_phase_table(young, alpha), settings);
  const auto nb = sim.create_bonds({0.05, 1.0});
  std::printf("sample: %zu particles, %zu bonds\n", p.size(), nb);

  const double sigma_min = 2e5;
  Protocol protocol;
  protocol.segments = {{SegmentKind::load_to_strain, 2e-4},
                       {SegmentKind::unload_to_stress, sigma_min},
                       {SegmentKind::load_to_strain, 3e-4}};
  RigSettings<double> rs;
  rs.strain_rate = 0.2;
  CompressionRig<Sim> rig(sim, protocol, rs, {young, 0.5, 0.3});
  BrokenBondCounter counter(sim.table().pair_count());

  std::vector<CurveRow> rows;
  double worst_plane = 0;
  int plane_samples = 0;
  const double mid = 0.5 * (rig.top().position() + rig.bottom().position());
  while (!rig.finished()) {
    sim.step();
    if (sim.step_count() % 20 == 0 || rig.segment_changed()) rows.push_back(sample_curve(sim, rig, counter));
    // Force through the mid-height plane, on the upper part, during loading.
    if (sim.step_count() % 500 == 0 && rig.segment() == 0 && rig.strain() > 5e-5) {
      const auto& q = sim.particles();
      const auto& B = sim.bonds();
      double carried = 0;
      for (std::size_t k = 0; k < B.size(); ++k) {
        const Index i = B.i[k], j = B.j[k];
        const bool i_low = q.position[i].z() < mid, j_low = q.position[j].z() < mid;
        if (i_low == j_low) continue;
        const Vec n = (q.position[j] - q.position[i]).normalized();
        const Vec tau = alpha * young * B.shear_displacement[k] / B.length0[k];
        const Vec force_j = -(B.normal_force[k] * n + B.area[k] * tau);  // on j from i
        carried += i_low ? force_j.z() : -force_j.z();
      }
      const double platen = rig.top().force();
      worst_plane = std::max(worst_plane, std::abs(carried - platen) / platen);
      ++plane_samples;
    }
  }
  std::printf("steps %llu, rows %zu, plane samples %d, worst plane mismatch %.3g %%\n",
              (unsigned long long)sim.step_count(), rows.size(), plane_samples, 100 * worst_plane);
  CHECK(plane_samples >= 3);
  CHECK(worst_plane < 0.02);

  // Energy books.
  const auto& last = rows.back();
  std::printf("energy: external %.6g J, bond %.6g, contact %.6g, kinetic %.3g, damping %.6g, "
              "friction %.3g, damage %.3g, error %.3g (%.3g %%)\n",
              last.external_work, last.bond_stored, last.contact_stored, last.kinetic,
              last.damping_dissipated, last.friction_dissipated, last.damage_dissipated,
              last.balance_error, 100 * last.balance_error / last.external_work);
  CHECK(last.external_work > 0);
  CHECK(std::abs(last.balance_error) < 0.02 * last.external_work);
  for (const auto& row : rows) CHECK(std::abs(row.balance_error) <= 0.02 * std::max(row.external_work, 1e-3 * last.external_work));

  // Unloading stops at sigma_min; reloading starts there.
  std::size_t first_reload = 0;
  while (first_reload < rows.size() && rows[first_reload].segment < 2) ++first_reload;
  CHECK(first_reload < rows.size());
  CHECK(rows[first_reload].stress <= sigma_min);
  CHECK(rows[first_reload - 1].segment == 1 && rows[first_reload - 1].stress > sigma_min);
  CHECK(rows[first_reload].stress > 0.5 * sigma_min);  // stopped at, not far below, sigma_min

  // Cycles, recomputed here from the rows.
  const auto cycles = analyse_cycles(rows);
  std::printf("cycles found: %zu\n", cycles.size());
  CHECK(cycles.size() == 1);
  if (!cycles.empty()) {
    std::size_t turn = 0;
    while (rows[turn].segment == 0) ++turn;
    const double eps_un = rows[turn].strain, sig_un = rows[turn].stress;
    const double eps_p = rows[first_reload].strain, sig_p = rows[first_reload].stress;
    const auto& c = cycles[0];
    CHECK(c.eps_un == eps_un && c.sigma_un == sig_un && c.eps_p == eps_p);
    CHECK_REL(c.E_un, (sig_un - sig_p) / (eps_un - eps_p), 1e-12);
    std::printf("cycle 1: eps_un %.4g sigma_un %.4g MPa eps_p %.4g E_un %.4g GPa E_re %.4g GPa loop %.3g J/m3\n",
                c.eps_un, c.sigma_un / 1e6, c.eps_p, c.E_un / 1e9, c.E_re / 1e9, c.loop_energy);
    // Elastic sample: unloading and reloading moduli equal the loading one,
    // nearly no permanent strain, a closed loop of (almost) no area.
    const double E_load = rows[turn].stress / rows[turn].strain;
    CHECK_REL(c.E_un, E_load, 0.05);
    CHECK_REL(c.E_re, E_load, 0.05);
    // eps_p is the strain at sigma_min: elastic there, no permanent part.
    CHECK(std::abs(c.eps_p - c.sigma_p / E_load) < 0.05 * c.eps_un);
    CHECK(std::abs(c.loop_energy) < 0.05 * 0.5 * c.sigma_un * c.eps_un);
  }
  CHECK(sim.bonds().size() == nb);
  CrackHistory cracks;
  cracks.update(sim.bonds(), sim.step_count(), rig.cycle(), rig.strain());
  CHECK(cracks.events().empty());
  return check::report("compression_rig");
}
