// lammps_cpm_deck: the YADE-style uniaxial compression of docs/PEERS.md as
// a LAMMPS input for lmp_bdem, on the same packing, bonds and boundary as
// bdem_cpm_compression (benchmarks/peers/cpm_uniaxial.hpp).
//
//   lammps_cpm_deck --packing FILE --out DIR [--strain-rate R] [--damping D]
//                   [--dt S] [--max-strain E] [--output-every N]
//
// 1. Build bdem's run of the set-up (Eq. 1 bonds, end sets, time step).
// 2. Write DIR/sample.data: the packing and its bonds (io/lammps_data.hpp).
// 3. Write DIR/in.uniaxial: bond_style bdem/cpm with the run's parameters,
//    the end sets as groups with their axial force blocked and speed set
//    after a first step at rest, nve/sphere with bdem's local damping, and
//    DIR/curve.csv with bdem_cpm_compression's columns.
#include "cpm_uniaxial.hpp"
#include "law_fields.hpp"
#include "uniaxial_deck.hpp"

#include <bdem/io/lammps_data.hpp>
#include <bdem/io/packing_text.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

int main(int argc, char** argv) try {
  // 1. The options and bdem's own run of the set-up.
  std::string packing_file, out;
  bdem::peers::UniaxialSettings s;
  s.output_every = 20;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k], v = argv[k + 1];
    if (a == "--packing") packing_file = v;
    else if (a == "--out") out = v;
    else if (a == "--strain-rate") s.strain_rate = std::stod(v);
    else if (a == "--damping") s.damping = std::stod(v);
    else if (a == "--dt") s.dt = std::stod(v);
    else if (a == "--max-strain") s.max_strain = std::stod(v);
    else if (a == "--output-every") s.output_every = std::stoull(v);
    else throw bdem::Error("unknown option " + a);
  }
  if (packing_file.empty() || out.empty() || argc % 2 == 0)
    throw bdem::Error("usage: lammps_cpm_deck --packing FILE --out DIR [--strain-rate R] [--damping D] "
                      "[--dt S] [--max-strain E] [--output-every N]");
  const auto packing = bdem::read_packing_text<double>(packing_file);
  auto run = bdem::peers::make_uniaxial_run(packing, s);
  const auto& sim = *run.sim;
  const auto& bonds = sim.bonds();
  fs::create_directories(out);

  // 2. The sample: one phase, every particle of the CPM density.
  bdem::LammpsDataOptions<double> data;
  data.density = {s.density};
  const auto one_phase = bdem::packing_from_particles(sim.particles(), {"cpm"}, packing.domain);
  {
    std::ofstream f(fs::path(out) / "sample.data");
    bdem::write_lammps_data(f, one_phase, bdem::bond_pairs(bonds), data);
  }
  bdem::lammps::write_uniaxial_deck(
      fs::path(out) / "in.uniaxial", run, s,
      "bond_style bdem/cpm\nbond_coeff 1 " + bdem::lammps::field_words<bdem::CpmBond<double>>(s.bond) + "\n",
      "lammps_cpm_deck " + packing_file);
  std::printf("wrote %s/sample.data and in.uniaxial: %zu spheres, %zu bonds, dt %.6g s, %llu steps\n",
              out.c_str(), packing.size(), bonds.size(), run.dt,
              (unsigned long long)std::ceil(s.max_strain / (s.strain_rate * run.dt)));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "lammps_cpm_deck: %s\n", e.what());
  return 1;
}
