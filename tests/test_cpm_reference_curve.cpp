// bdem's CPM-equivalent bond law (laws/cpm_bond.hpp) on a fixed packing
// reproduces the reference curves recorded from the YADE comparison
// (docs/PEERS.md; files and provenance in tests/data/cpm_reference/):
//
//  * against YADE 2023.02a (CpmMat, UniaxialStrainer, avoidGranularRatcheting
//    off: the same kinematics as bdem's), the bounds: initial modulus
//    within 3 %, peak stress within 5 %;
//  * against bdem's own recorded curve, a regression bound: modulus within
//    0.5 %, peak within 1 %, strain at peak within 3 %, and every pre-peak
//    row within 0.5 % of the peak;
//  * bdem's pair kinematics, the side of benchmarks/peers/
//    yade_kinematics_check.py that the comparison relies on.
//
// The run: 696 equal spheres (r = 1 mm) in a 15 x 30 mm cylinder, bonded
// with gamma = 0.5, compressed at 2.5 /s under the UniaxialStrainer boundary
// conditions (benchmarks/peers/cpm_uniaxial.hpp), the recorded time step.
// Under AddressSanitizer (the debug preset, ~4 min for the whole curve)
// only the first 1100 steps run: E0 (fitted over 10-40 % of the recorded
// peak) and the rows are checked, the peak is not.
#include "check.hpp"

#include "../benchmarks/peers/cpm_uniaxial.hpp"

#include <bdem/io/csv.hpp>
#include <bdem/io/packing_text.hpp>

#include <cstdio>
#include <filesystem>
#if defined(_OPENMP)
#include <omp.h>
#endif
#include <sstream>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define BDEM_TEST_SHORT 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BDEM_TEST_SHORT 1
#endif
#endif

namespace {

namespace fs = std::filesystem;
using namespace bdem::peers;

const fs::path data_dir = fs::path(__FILE__).parent_path() / "data" / "cpm_reference";

struct Row {
  std::uint64_t step = 0;
  double strain = 0, stress = 0;
};

struct Curve {
  std::vector<Row> rows;
  std::vector<std::string> comments;
};

Curve read_curve(const fs::path& path) {
  const auto t = bdem::read_csv(path);
  Curve c;
  c.comments = t.comments();
  const auto& step = t.column("step");
  const auto& strain = t.column("strain");
  const auto& stress = t.column("stress");
  for (std::size_t k = 0; k < t.rows(); ++k) c.rows.push_back({std::uint64_t(step[k]), strain[k], stress[k]});
  return c;
}

// The value after `key` in the comment line starting with `line_start`.
double comment_value(const Curve& c, const std::string& line_start, const std::string& key) {
  for (const auto& line : c.comments) {
    if (line.rfind(line_start, 0) != 0) continue;
    std::istringstream in(line);
    std::string word;
    while (in >> word)
      if (word == key && in >> word) {
        double v;
        if (bdem::parse_number(word, v)) return v;
      }
  }
  throw bdem::Error("reference curve: no '" + key + "' in a '" + line_start + "' comment line");
}

// bdem's side of benchmarks/peers/yade_kinematics_check.py: a bonded pair at
// d = 1.4 (r1 + r2), sphere 2 moved tangentially (velocity v, or spin w
// normal to the bond) at constant rate for `steps` steps; returns |u_s| / L0.
double pair_shear_strain(bool rotation) {
  const double r = 1e-3, d = 1.4 * 2 * r, dt = 1e-7;
  bdem::ParticleStore<double> p;
  p.add(bdem::Vec3<double>(0, 0, 0), r, 4800, 0);
  p.add(bdem::Vec3<double>(d, 0, 0), r, 4800, 0);
  UniaxialSettings s;
  CpmSimulation sim(std::move(p), cpm_table(s));
  sim.create_bonds(bdem::BondingRule<double>{0.5, 1.0});
  sim.set_time_step(dt);
  // Forces and torques cancelled: the motion stays as imposed.
  sim.add_boundary([](CpmSimulation& sm) {
    for (auto& f : sm.particles().force) f.setZero();
    for (auto& t : sm.particles().torque) t.setZero();
  });
  sim.step();  // at rest (as the YADE check's first step)
  if (rotation) sim.particles().spin[1] = bdem::Vec3<double>(0, 0, 1.0);
  else sim.particles().velocity[1] = bdem::Vec3<double>(0, 1e-3, 0);
  for (int k = 0; k < 100; ++k) sim.step();
  return sim.bonds().shear_displacement[0].norm() / sim.bonds().length0[0];
}

}  // namespace

int main() {
#if defined(_OPENMP)
  omp_set_num_threads(1);  // a small sample: one thread (the forces do not depend on it)
#endif
  try {
    // The kinematics the comparison relies on (docs/PEERS.md): the relative
    // displacement of the contact point, arms to the point at d / 2 (YADE:
    // avoidGranularRatcheting = False; its default scales both by
    // (r1 + r2) / d, measured by yade_kinematics_check.py).
    {
      const double d = 2.8e-3, dt = 1e-7;
      const double trans = pair_shear_strain(false), rot = pair_shear_strain(true);
      std::printf("pair kinematics: translation %.6e (expected %.6e), rotation %.6e (expected %.6e)\n", trans,
                  1e-3 * 100 * dt / d, rot, 1.0 * 100 * dt * (d / 2) / d);
      CHECK_REL(trans, 1e-3 * 100 * dt / d, 1e-6);
      CHECK_REL(rot, 1.0 * 100 * dt * (d / 2) / d, 1e-6);
    }
    const auto packing = bdem::read_packing_text<double>((data_dir / "packing.txt").string());
    const Curve yade = read_curve(data_dir / "yade_curve.csv");
    const Curve ref = read_curve(data_dir / "bdem_curve.csv");

    UniaxialSettings s;
    s.strain_rate = comment_value(ref, "dt ", "strain_rate");
    s.dt = comment_value(ref, "dt ", "dt");
    s.output_every = 20;
    CHECK_REL(comment_value(yade, "dt ", "dt"), s.dt, 1e-15);
    CHECK_REL(comment_value(yade, "dt ", "strain_rate"), s.strain_rate, 1e-15);

    auto run = make_uniaxial_run(packing, s);
    std::printf("sample: %zu particles, %zu bonds, ends %zu + %zu, dt %.6g s, strain rate %g /s\n",
                run.sim->particles().size(), run.bonds0, run.strainer->bottom_count(),
                run.strainer->top_count(), run.dt, s.strain_rate);
    // The same sample as in both recordings.
    CHECK(double(run.bonds0) == comment_value(yade, "particles ", "bonds"));
    CHECK(double(run.bonds0) == comment_value(ref, "particles ", "bonds"));
    CHECK(double(run.strainer->bottom_count()) == comment_value(yade, "particles ", "ends"));
    CHECK_REL(run.strainer->length0(), comment_value(yade, "particles ", "L0"), 1e-15);

#if defined(BDEM_TEST_SHORT)
    const bool short_run = true;
#else
    const bool short_run = false;
#endif
    const auto b = summarise(ref.rows);
    const auto y = summarise(yade.rows);
    if (short_run) {
      s.max_steps = 1100;
      std::printf("sanitizer build: the first %llu steps only (no peak checks)\n",
                  (unsigned long long)s.max_steps);
    }
    const auto res = run_uniaxial(run, s);
    CHECK(short_run || res.stopped_after_peak);
    std::vector<Row> rows;
    for (const auto& r : res.rows) rows.push_back({r.step, r.strain, r.stress});
    auto got = summarise(rows, short_run ? b.peak : 0.0);
    // Like for like: on a cut curve the references are fitted over the same window.
    const auto y_fit = short_run ? summarise(yade.rows, b.peak) : y;
    std::printf("bdem now:      E0 %.4f GPa, peak %.4f MPa at strain %.4e (%llu steps)\n", got.modulus / 1e9,
                got.peak / 1e6, got.strain_at_peak, (unsigned long long)res.steps);
    std::printf("bdem recorded: E0 %.4f GPa, peak %.4f MPa at strain %.4e\n", b.modulus / 1e9, b.peak / 1e6,
                b.strain_at_peak);
    std::printf("YADE recorded: E0 %.4f GPa, peak %.4f MPa at strain %.4e\n", y.modulus / 1e9, y.peak / 1e6,
                y.strain_at_peak);
    CHECK(got.modulus_points >= 5);

    // Same physics, same answer (the bounds).
    CHECK_REL(got.modulus, y_fit.modulus, 0.03);
    if (!short_run) CHECK_REL(got.peak, y.peak, 0.05);

    // Regression against bdem's own recording.
    CHECK_REL(got.modulus, b.modulus, 0.005);
    if (!short_run) {
      CHECK_REL(got.peak, b.peak, 0.01);
      CHECK_REL(got.strain_at_peak, b.strain_at_peak, 0.03);
    }
    std::size_t compared = 0;
    double worst = 0;
    for (const auto& r : rows) {
      if (r.strain > b.strain_at_peak) break;  // pre-peak rows (all of a short run)
      for (const auto& q : ref.rows)
        if (q.step == r.step) {
          worst = std::max(worst, std::abs(r.stress - q.stress) / b.peak);
          ++compared;
          break;
        }
    }
    std::printf("pre-peak rows compared with the recording: %zu, largest difference %.3g of the peak\n",
                compared, worst);
    CHECK(compared >= (short_run ? 50u : 150u));
    CHECK(worst <= 0.005);
  } catch (const bdem::Error& e) {
    check::fail(__FILE__, __LINE__, e.what());
  }
  return check::report("test_cpm_reference_curve");
}
