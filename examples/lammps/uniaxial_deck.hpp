#pragma once
// The LAMMPS input of the YADE-style uniaxial strainer (docs/PEERS.md) for
// lmp_bdem, from bdem's own run of the set-up (benchmarks/peers/
// cpm_uniaxial.hpp), so that both codes strain the same end sets the same
// way and write the same curve columns:
//   * the end sets as groups, their axial force not integrated (setforce,
//     whose removed force is the measured one), a first step at rest, then
//     the strainer's speeds (ends +-v/2, the interior a linear profile);
//   * nve/sphere with bdem's local damping after the setforce fixes;
//   * curve.csv every output_every steps: strain of the reference
//     particles, stress = (top - bottom) / 2A, the bond counts (rows
//     computed, damaged, broken so far);
//   * cycles (UniaxialSettings::unload_strains): one run per segment,
//     ended by `fix halt` checked every step as bdem's strainer checks
//     it (strain reached, then stress down to unload_stress), the end
//     speeds reversed between runs.
#include "cpm_uniaxial.hpp"
#include "law_fields.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bdem::lammps {

inline constexpr const char* uniaxial_curve_header =
    "step,time,strain,stress,stress_top,stress_bottom,bonds,damaged_bonds,broken";

// `bond_lines`: the bond_style and bond_coeff commands of the law.
template <class Sim>
void write_uniaxial_deck(const std::filesystem::path& file, const peers::UniaxialRunOf<Sim>& run,
                         const peers::UniaxialSettings& s, const std::string& bond_lines,
                         const std::string& title) {
  const auto& sim = *run.sim;
  const auto& st = *run.strainer;
  const auto& bonds = sim.bonds();
  double longest = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b) longest = std::max(longest, bonds.length0[b]);
  auto ids = [](const std::vector<Index>& set) {
    std::string text;
    for (Index k : set) text += " " + std::to_string(k + 1);
    return text;
  };
  const auto& p = sim.particles();
  const double zb = p.position[st.bottom_reference()].z(), zt = p.position[st.top_reference()].z();
  const double v = st.speed();
  const auto steps = std::uint64_t(std::ceil(s.max_strain / (s.strain_rate * run.dt)));
  std::ostringstream d;
  d.precision(17);
  d << "# " << title << ": " << p.size() << " spheres, " << bonds.size() << " bonds; lmp_bdem -in "
    << file.filename().string() << "\n"
    << "units si\natom_style hybrid sphere bond\natom_modify map array\nboundary m m m\nnewton on\n"
    << "comm_modify vel yes cutoff " << 1.5 * longest << "\n"
    << "read_data sample.data\n"
    << "pair_style zero " << 0.5 * longest << " nocoeff\npair_coeff * *\n"
    << "neighbor " << 0.1 * longest << " bin\n"
    << bond_lines << "group bottom id" << ids(st.bottom()) << "\n"
    << "group top id" << ids(st.top()) << "\n"
    << "group ends union bottom top\ngroup inner subtract all ends\n"
    << "timestep " << run.dt << "\n"
    << "fix integrate all nve/sphere\n"
    << "fix bsf bottom setforce NULL NULL 0.0\nfix tsf top setforce NULL NULL 0.0\n"
    << "fix damp all bdem/damping " << s.damping << "\n"
    << "compute bonds all bdem/bonds\n"
    << "# the first step at rest, then the strainer's speeds\n"
    << "run 0 post no\n"
    << "variable vz atom " << v / 2 << "-(z-(" << zb << "))/(" << zt - zb << ")*" << v << "\n"
    << "velocity inner set NULL NULL v_vz units box\n"
    << "velocity bottom set NULL NULL " << v / 2 << " units box\n"
    << "velocity top set NULL NULL " << -v / 2 << " units box\n"
    << "variable step equal step\nvariable time equal time\n"
    << "variable strain equal -((z[" << st.top_reference() + 1 << "]-z[" << st.bottom_reference() + 1
    << "])/" << st.length0() << "-1)\n"
    << "variable stress_top equal f_tsf[3]/" << run.area << "\n"
    << "variable stress_bottom equal -f_bsf[3]/" << run.area << "\n"
    << "variable stress equal 0.5*(v_stress_top+v_stress_bottom)\n"
    << "variable bonds equal c_bonds[1]\nvariable damaged equal c_bonds[2]\nvariable broken equal c_bonds[3]\n"
    << "fix curve all print " << s.output_every
    << " \"${step},${time},${strain},${stress},${stress_top},${stress_bottom},${bonds},${damaged},${broken}\""
    << " file curve.csv screen no title \"" << uniaxial_curve_header << "\"\n"
    << "thermo " << 50 * s.output_every << "\nthermo_style custom step v_strain v_stress v_bonds v_damaged\n";
  if (s.unload_strains.empty()) {
    d << "run " << steps << "\n";
  } else {
    // Each segment ends at its halt; the bound only guards a segment that
    // never ends (an unloading whose stress stays above unload_stress).
    auto ends = [&](double speed) {
      d << "velocity bottom set NULL NULL " << speed / 2 << " units box\n"
        << "velocity top set NULL NULL " << -speed / 2 << " units box\n";
    };
    auto segment = [&](const std::string& condition) {
      d << "fix segment all halt 1 " << condition << " error continue message no\n"
        << "run " << 4 * steps << "\nunfix segment\n";
    };
    for (double e : s.unload_strains) {
      d << "# load to " << e << ", unload to " << s.unload_stress << " Pa\n";
      segment("v_strain >= " + lammps::number_word(e));
      ends(-v);
      segment("v_stress <= " + lammps::number_word(s.unload_stress));
      ends(v);
    }
    d << "# load to " << s.max_strain << "\n";
    segment("v_strain >= " + lammps::number_word(s.max_strain));
  }
  std::ofstream(file) << d.str();
}

}  // namespace bdem::lammps
