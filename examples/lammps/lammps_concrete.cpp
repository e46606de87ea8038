// lammps_concrete: the concrete model (bdem/cyclic bonds, aggregate and
// mortar, ITZ and MM bond types) under the YADE-style end-layer strainer of
// docs/PEERS.md, written as a LAMMPS input for lmp_bdem and, with --bdem,
// run in bdem's engine on the same set-up, both writing the same curve.csv.
//
//   lammps_concrete --config CFG.json --out DIR [--bdem DIR] [--max-strain E]
//                   [--output-every N] [--threads N] [--diameter D --height H]
//
// --diameter/--height: the config's packing preset generated at this size.
// A cyclic protocol in the parameter file (load to each strain, unload to
// sigma_min) is followed by both codes; --max-strain cuts it there
// (default: monotonic files 4e-3, cyclic files their last strain).
//
// 1. The parameter file's sample and model; contacts between unbonded
//    particles are switched off in both codes (LAMMPS runs pair_style zero;
//    docs/LAMMPS.md says why).
// 2. bdem's engine with the strainer boundary (benchmarks/peers/cpm_uniaxial.hpp).
// 3. DIR/sample.data and DIR/in.uniaxial.
// 4. With --bdem: bdem's run of the same set-up, DIR/curve.csv.
#include "cpm_uniaxial.hpp"
#include "law_fields.hpp"
#include "uniaxial_deck.hpp"

#include <bdem/concrete.hpp>
#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/io/lammps_data.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <omp.h>
#include <string>
#include <utility>

namespace fs = std::filesystem;
using namespace bdem;

// The parameter file's protocol as the strainer's: its unloading points
// and sigma_min, and its last strain unless --max-strain was given (which
// drops the cycles beyond it).
void strainer_protocol(const Protocol& protocol, bool max_given, peers::UniaxialSettings& s) {
  const auto& g = protocol.segments;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g[k].kind == SegmentKind::unload_to_stress) continue;
    if (g[k].kind != SegmentKind::load_to_strain)
      throw Error(std::string("the LAMMPS deck strains in load and unload segments only; the protocol has ") +
                  to_string(g[k].kind));
    if (k + 1 == g.size()) {
      if (!max_given && !s.unload_strains.empty()) s.max_strain = g[k].target;
    } else if (!max_given || g[k].target < s.max_strain) {
      s.unload_strains.push_back(g[k].target);
      s.unload_stress = g[k + 1].target;
    }
  }
}

int main(int argc, char** argv) try {
  // 1. Options, parameter file, sample, model.
  std::string config, out, bdem_out;
  peers::UniaxialSettings s;
  s.output_every = 100;
  s.max_strain = 4e-3;
  int threads = 1;
  bool max_given = false;
  double diameter = 0, height = 0;  // > 0: a generated cylinder of this size instead
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k], v = argv[k + 1];
    if (a == "--config") config = v;
    else if (a == "--out") out = v;
    else if (a == "--bdem") bdem_out = v;
    else if (a == "--max-strain") {
      s.max_strain = std::stod(v);
      max_given = true;
    }
    else if (a == "--output-every") s.output_every = std::stoull(v);
    else if (a == "--threads") threads = std::stoi(v);
    else if (a == "--diameter") diameter = std::stod(v);
    else if (a == "--height") height = std::stod(v);
    else throw Error("unknown option " + a);
  }
  if (config.empty() || out.empty() || argc % 2 == 0)
    throw Error("usage: lammps_concrete --config CFG.json --out DIR [--bdem DIR] [--max-strain E] "
                "[--output-every N] [--threads N] [--diameter D --height H]");
  CompressionRunConfig cfg;
  read_compression_config(config, cfg);
  if (diameter > 0 && height > 0) {
    cfg.packing_file.clear();
    cfg.packing_diameter = diameter;
    cfg.packing_height = height;
  }
  const auto packing = load_packing(cfg, true);
  ConcreteParameters model = cfg.model;
  model.contact.young = 1.0;  // no contact force to speak of (1 Pa)
  s.strain_rate = cfg.run.strain_rate;
  s.damping = cfg.run.damping;
  s.stop_ratio = 0.01;        // run to max_strain
  strainer_protocol(cfg.protocol, max_given, s);

  // 2. bdem's engine with the strainer.
  SimulationSettings<double> ss;
  ss.local_damping = s.damping;
  peers::UniaxialRunOf<ConcreteSimulation> run;
  run.sim = std::make_unique<ConcreteSimulation>(concrete_particles(packing, model), make_concrete_table(model), ss);
  run.bonds0 = run.sim->create_bonds(model.bonding);
  run.area = peers::packing_area(packing, 0);
  run.strainer = std::make_unique<peers::StrainerBoundary<ConcreteSimulation>>(*run.sim, s, run.area);
  run.dt = cfg.run.time_step_safety * run.sim->critical_time_step();
  run.sim->set_time_step(run.dt);
  fs::create_directories(out);

  // 3. The LAMMPS side: data file and deck.
  LammpsDataOptions<double> data;
  data.density = {model.aggregate_density, model.mortar_density};
  {
    std::ofstream f(fs::path(out) / "sample.data");
    write_lammps_data(f, packing_from_particles(run.sim->particles(), {"aggregate", "mortar"}, packing.domain),
                      bond_pairs(run.sim->bonds()), data);
  }
  using Law = CyclicDamageBond<double>;
  const std::string coeffs = "bond_style bdem/cyclic lambda_b " + lammps::number_word(model.bonding.lambda_b) +
                             "\nbond_coeff 1 " + lammps::field_words<Law>(model.mortar) +  // (no AA bond)
                             "\nbond_coeff 2 " + lammps::field_words<Law>(model.itz) +
                             "\nbond_coeff 3 " + lammps::field_words<Law>(model.mortar) + "\n";
  lammps::write_uniaxial_deck(fs::path(out) / "in.uniaxial", run, s, coeffs, "lammps_concrete " + config);
  std::printf("wrote %s/sample.data and in.uniaxial: %zu particles, %zu bonds, dt %.6g s\n", out.c_str(),
              packing.size(), run.bonds0, run.dt);
  if (bdem_out.empty()) return 0;

  // 4. bdem's run of the same set-up.
  omp_set_num_threads(threads);
  fs::create_directories(bdem_out);
  std::FILE* f = std::fopen((fs::path(bdem_out) / "curve.csv").c_str(), "w");
  if (!f) throw Error("cannot write " + bdem_out + "/curve.csv");
  std::fprintf(f, "%s\n", lammps::uniaxial_curve_header);
  const auto res = peers::run_uniaxial(run, s, [&](const peers::PeerRow& r) {
    std::fprintf(f, "%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,%llu,%zu\n", (unsigned long long)r.step, r.time,
                 r.strain, r.stress, r.stress_top, r.stress_bottom, (unsigned long long)r.bonds,
                 (unsigned long long)r.damaged_bonds, std::as_const(*run.sim).bonds().broken.size());
  });
  std::fclose(f);
  std::printf("bdem: %llu steps in %.1f s, peak %.3f MPa at %.4e\n", (unsigned long long)res.steps, res.wall,
              res.peak / 1e6, res.strain_at_peak);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "lammps_concrete: %s\n", e.what());
  return 1;
}
