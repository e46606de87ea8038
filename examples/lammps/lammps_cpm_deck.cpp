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
  const auto& st = *run.strainer;
  fs::create_directories(out);

  // 2. The sample: one phase, every particle of the CPM density.
  bdem::LammpsDataOptions<double> data;
  data.density = {s.density};
  const auto one_phase = bdem::packing_from_particles(sim.particles(), {"cpm"}, packing.domain);
  {
    std::ofstream f(fs::path(out) / "sample.data");
    bdem::write_lammps_data(f, one_phase, bdem::bond_pairs(bonds), data);
  }
  double longest = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b) longest = std::max(longest, bonds.length0[b]);

  // 3. The input deck.
  auto ids = [](const std::vector<bdem::Index>& set) {
    std::string text;
    for (bdem::Index k : set) text += " " + std::to_string(k + 1);
    return text;
  };
  const auto& p = sim.particles();
  const double zb = p.position[st.bottom_reference()].z(), zt = p.position[st.top_reference()].z();
  const auto steps = std::uint64_t(std::ceil(s.max_strain / (s.strain_rate * run.dt)));
  std::ostringstream d;
  d.precision(17);
  d << "# lammps_cpm_deck: " << packing.size() << " spheres, " << bonds.size()
    << " bonds; run with lmp_bdem -in in.uniaxial\n"
    << "units si\natom_style hybrid sphere bond\natom_modify map array\nboundary m m m\nnewton on\n"
    << "comm_modify vel yes cutoff " << 1.5 * longest << "\n"
    << "read_data sample.data\n"
    << "pair_style zero " << 0.5 * longest << " nocoeff\npair_coeff * *\n"
    << "neighbor " << 0.1 * longest << " bin\n"
    << "bond_style bdem/cpm\n"
    << "bond_coeff 1 " << bdem::lammps::field_words<bdem::CpmBond<double>>(s.bond) << "\n"
    << "group bottom id" << ids(st.bottom()) << "\n"
    << "group top id" << ids(st.top()) << "\n"
    << "group ends union bottom top\ngroup inner subtract all ends\n"
    << "timestep " << run.dt << "\n"
    << "fix integrate all nve/sphere\n"
    << "fix bsf bottom setforce NULL NULL 0.0\nfix tsf top setforce NULL NULL 0.0\n"
    << "fix damp all bdem/damping " << s.damping << "\n"
    << "compute bonds all bdem/bonds\n"
    << "# the first step at rest, then the strainer's speeds\n"
    << "run 0 post no\n"
    << "variable vz atom " << st.speed() / 2 << "-(z-(" << zb << "))/(" << zt - zb << ")*" << st.speed()
    << "\n"
    << "velocity inner set NULL NULL v_vz units box\n"
    << "velocity bottom set NULL NULL " << st.speed() / 2 << " units box\n"
    << "velocity top set NULL NULL " << -st.speed() / 2 << " units box\n"
    << "variable step equal step\nvariable time equal time\n"
    << "variable strain equal -((z[" << st.top_reference() + 1 << "]-z[" << st.bottom_reference() + 1
    << "])/" << st.length0() << "-1)\n"
    << "variable stress_top equal f_tsf[3]/" << run.area << "\n"
    << "variable stress_bottom equal -f_bsf[3]/" << run.area << "\n"
    << "variable stress equal 0.5*(v_stress_top+v_stress_bottom)\n"
    << "variable bonds equal c_bonds[1]\nvariable damaged equal c_bonds[2]\n"
    << "fix curve all print " << s.output_every
    << " \"${step},${time},${strain},${stress},${stress_top},${stress_bottom},${bonds},${damaged}\""
    << " file curve.csv screen no title \"step,time,strain,stress,stress_top,stress_bottom,bonds,"
       "damaged_bonds\"\n"
    << "thermo " << 50 * s.output_every << "\nthermo_style custom step v_strain v_stress v_bonds v_damaged\n"
    << "run " << steps << "\n";
  std::ofstream(fs::path(out) / "in.uniaxial") << d.str();
  std::printf("wrote %s/sample.data and in.uniaxial: %zu spheres, %zu bonds, dt %.6g s, %llu steps\n",
              out.c_str(), packing.size(), bonds.size(), run.dt, (unsigned long long)steps);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "lammps_cpm_deck: %s\n", e.what());
  return 1;
}
