#pragma once
// A bdem packing and its bonds as a LAMMPS data file (read_data), for
//   atom_style hybrid sphere bond
//   read_data  sample.data
//
// Layout (LAMMPS read_data doc, "Format of the body of a data file"):
//
//   bdem packing: 3296 spheres, 15020 bonds; atom_style ...; columns: ...   <- title, skipped
//
//   3296 atoms
//   15020 bonds
//   2 atom types # 1=aggregate 2=mortar
//   3 bond types # 1=aggregate-aggregate 2=aggregate-mortar 3=mortar-mortar
//
//   -0.02 0.02 xlo xhi
//   -0.02 0.02 ylo yhi
//   0 0.08 zlo zhi
//
//   Atoms # hybrid
//
//   1 2 0.0012 -0.0098 0.05 0.0022 2400 0
//   ...
//
//   Bonds
//
//   1 3 1 17
//   ...
//
// Atoms columns, from the read_data doc for atom_style hybrid: "atom-ID
// atom-type x y z sub-style1-fields sub-style2-fields ..." where each
// sub-style adds the fields of its own line that hybrid does not already
// have: sphere adds "diameter density" (its own line is atom-ID atom-type
// diameter density x y z), bond adds "molecule-ID" (atom-ID molecule-ID
// atom-type x y z). So: atom-ID atom-type x y z diameter density molecule-ID.
// Bonds columns: bond-ID bond-type atom1 atom2.
//
// Why hybrid sphere bond: atom_style bond has no per-atom diameter or
// density (one mass per type, no radius), which a polydisperse packing
// needs; sphere has no bonds. The hybrid of the two is the stock way to
// have both (BPM's bpm/sphere would do too, but needs that package).
//
// Numbering: atom-ID = packing index + 1 (file order), atom type = phase
// index + 1 (phase_names order), bond-ID = position in the bond list + 1,
// bond type = the phase-pair index + 1, the pair index being the
// symmetric triangular one of PhaseTable::pair over the packing's phase
// names: for aggregate mortar, 1 = aggregate-aggregate, 2 =
// aggregate-mortar (ITZ), 3 = mortar-mortar. Every pair is declared
// ("bond types" = n (n + 1) / 2), also unbonded ones: the type numbers
// stay the same whatever the bond list holds. Trailing comments on the
// type count lines name the types (read_data ignores text after '#'), the
// title line (always skipped) names the Atoms columns, and the Atoms line
// carries only "# hybrid", the style hint write_data itself writes.
// molecule-ID is options.molecule_id for every atom (0: none).
// Numbers are written with 17 significant digits (round trip bit for bit),
// in the packing's units (m): use LAMMPS 'units si'. Density is per phase
// (options.density, kg/m^3), so LAMMPS computes each sphere's mass.
//
// The box: the bounding box of the packing's domain and of every sphere
// (x +- r), widened by options.box_margin times its largest edge on each
// side, so every atom lies inside (read_data drops atoms outside the box).
//
// The bonds are 0-based packing indices (i, j), i != j, e.g. a
// Simulation's bonds().i / bonds().j when its particles are still in the
// packing's order (bond_pairs() below copies them). After
// reorder_particles() (or to write a deformed state) take the simulation's
// own particles, in their order, with packing_from_particles():
//   auto p = bdem::packing_from_particles(sim.particles(), names, packing.domain);
//   bdem::write_lammps_data("s.data", p, bdem::bond_pairs(sim.bonds()), opts);
// With `names` the table's phase names in order, each bond's type is its
// store's `pair` + 1.
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/packing.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace bdem {

template <class S = double>
struct LammpsDataOptions {
  std::vector<S> density = {S(2400)};  // kg/m^3, one per phase or one for all
  S box_margin = S(0.01);              // fraction of the largest box edge added on each side
  long molecule_id = 0;                // for every atom (0: not in a molecule)
};

// Bond type (1-based) of the phase pair {a, b} among n phases: the
// triangular index of PhaseTable::pair, plus one.
inline std::size_t lammps_bond_type(std::size_t a, std::size_t b, std::size_t n) {
  if (a > b) std::swap(a, b);
  return a * n - a * (a - 1) / 2 + (b - a) + 1;
}

// The (i, j) columns of a bond store (Simulation::bonds()).
template <class Store>
std::vector<std::pair<Index, Index>> bond_pairs(const Store& bonds) {
  std::vector<std::pair<Index, Index>> out;
  out.reserve(bonds.size());
  for (std::size_t k = 0; k < bonds.size(); ++k) out.emplace_back(bonds.i[k], bonds.j[k]);
  return out;
}

// A packing of the particles' current positions, radii and phases (the
// ParticleStore's phase ids index `phase_names`).
template <class S>
Packing<S> packing_from_particles(const ParticleStore<S>& particles,
                                  std::vector<std::string> phase_names, DomainSpec<S> domain = {}) {
  Packing<S> p;
  p.phase_names = std::move(phase_names);
  p.domain = std::move(domain);
  for (std::size_t k = 0; k < particles.size(); ++k)
    p.add(particles.position[k], particles.radius[k], particles.phase[k]);
  return p;
}

template <class S>
void write_lammps_data(std::ostream& out, const Packing<S>& p,
                       const std::vector<std::pair<Index, Index>>& bonds,
                       const LammpsDataOptions<S>& options = {}) {
  using detail::concat;
  const std::size_t n = p.size(), nph = p.phase_names.size();
  require(nph >= 1, "lammps data phase count", nph, "must be >= 1");
  require(p.position.size() == n && p.phase.size() == n, "lammps data column sizes",
          p.position.size(), concat("must all equal the radius count ", n));
  require(options.density.size() == 1 || options.density.size() == nph, "lammps data density count",
          options.density.size(), concat("must be 1 or the phase count (", nph, ")"));
  for (const S rho : options.density) require_positive(rho, "lammps data density");
  require(std::isfinite(double(options.box_margin)) && options.box_margin >= S(0),
          "lammps data box_margin", options.box_margin, "must be finite and >= 0");
  require(n > 0, "lammps data atom count", n, "must be >= 1");

  Vec3<S> lo = Vec3<S>::Constant(std::numeric_limits<S>::max());
  Vec3<S> hi = Vec3<S>::Constant(std::numeric_limits<S>::lowest());
  if (!p.domain.kind.empty()) {
    const auto d = make_domain(p.domain);
    lo = d->lower();
    hi = d->upper();
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c)
      require(std::isfinite(double(p.position[k][c])), concat("lammps data particle ", k, " position"),
              p.position[k][c], "must be finite");
    require(std::isfinite(double(p.radius[k])) && p.radius[k] > S(0),
            concat("lammps data particle ", k, " radius"), p.radius[k], "must be finite and > 0");
    require(p.phase[k] < nph, concat("lammps data particle ", k, " phase"), p.phase[k],
            concat("must be < the phase count (", nph, ")"));
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p.position[k][c] - p.radius[k]);
      hi[c] = std::max(hi[c], p.position[k][c] + p.radius[k]);
    }
  }
  const S margin = options.box_margin * (hi - lo).maxCoeff();
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const auto [a, b] = bonds[k];
    require(a < n && b < n, concat("lammps data bond ", k, " particle"), std::max(a, b),
            concat("must be < the particle count (", n, ")"));
    require(a != b, concat("lammps data bond ", k, " particles"), a, "must be two different particles");
  }

  const std::size_t types = nph * (nph + 1) / 2;
  std::string names, pair_names;
  for (std::size_t a = 0; a < nph; ++a) {
    names += concat(a ? " " : "", a + 1, "=", p.phase_names[a]);
    for (std::size_t b = a; b < nph; ++b)
      pair_names += concat(pair_names.empty() ? "" : " ", lammps_bond_type(a, b, nph), "=",
                           p.phase_names[a], "-", p.phase_names[b]);
  }
  std::string text;
  text.reserve(512 + n * 110 + bonds.size() * 40);
  text += concat("bdem packing: ", n, " spheres, ", bonds.size(), " bonds; atom_style hybrid sphere bond, units si; "
                 "columns: atom-ID atom-type x y z diameter density molecule-ID\n\n");
  text += concat(n, " atoms\n", bonds.size(), " bonds\n", nph, " atom types # ", names, "\n", types,
                 " bond types # ", pair_names, "\n\n");
  const char* axis[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c)
    text += concat(format_number(double(lo[c] - margin)), " ", format_number(double(hi[c] + margin)),
                   " ", axis[c], "lo ", axis[c], "hi\n");
  text += "\nAtoms # hybrid\n\n";
  const std::string mol = std::to_string(options.molecule_id);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& x = p.position[k];
    const S rho = options.density.size() == 1 ? options.density[0] : options.density[p.phase[k]];
    text += std::to_string(k + 1);
    text += ' ';
    text += std::to_string(p.phase[k] + 1);
    for (int c = 0; c < 3; ++c) {
      text += ' ';
      text += format_number(double(x[c]));
    }
    text += ' ';
    text += format_number(double(2 * p.radius[k]));
    text += ' ';
    text += format_number(double(rho));
    text += ' ';
    text += mol;
    text += '\n';
    if (text.size() > (1u << 20)) {
      out << text;
      text.clear();
    }
  }
  if (!bonds.empty()) {
    text += "\nBonds\n\n";
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      const auto [a, b] = bonds[k];
      text += concat(k + 1, " ", lammps_bond_type(p.phase[a], p.phase[b], nph), " ", a + 1, " ",
                     b + 1, "\n");
      if (text.size() > (1u << 20)) {
        out << text;
        text.clear();
      }
    }
  }
  out << text;
  if (!out) throw Error("lammps data: write failed");
}

template <class S>
void write_lammps_data(const std::string& path, const Packing<S>& p,
                       const std::vector<std::pair<Index, Index>>& bonds,
                       const LammpsDataOptions<S>& options = {}) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(detail::concat(path, ": cannot open for writing"));
  write_lammps_data(out, p, bonds, options);
  out.close();
  if (!out) throw Error(detail::concat(path, ": write failed"));
}

}  // namespace bdem
