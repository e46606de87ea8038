// The LAMMPS data file writer (io/lammps_data.hpp), read back by a small
// independent parser of read_data's format:
//  - the header counts equal the Atoms / Bonds line counts, the type counts
//    are phases and phase pairs;
//  - atom and bond ids are 1-based and contiguous, every bond's atoms exist;
//  - a bond's type is its phase pair (= the BondStore's pair + 1 when the
//    phase names are the table's, bonds from create_bonds, Eq. 1);
//  - x y z, diameter and density round-trip to 1e-12 relative, every atom
//    is inside the box;
//  - bad input (bond to a missing particle, density count) is refused.
#include "check.hpp"

#include <bdem/core/bonds.hpp>
#include <bdem/io/lammps_data.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/packing/random.hpp>
#include <bdem/search/brute_force.hpp>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Packing = bdem::Packing<double>;

Packing sample() {
  Packing p;
  p.domain = bdem::DomainSpec<double>::cylinder(0.02, 0.03);
  p.phase_names = {"aggregate", "mortar", "steel"};
  bdem::PackingRandom rng(3);
  for (int k = 0; k < 300; ++k) {
    const double r = rng.uniform(0.7e-3, 1.6e-3);
    double x, y;
    do {
      x = rng.uniform(-0.01, 0.01);
      y = rng.uniform(-0.01, 0.01);
    } while (x * x + y * y > 0.01 * 0.01);
    p.add({x, y, rng.uniform(0.0, 0.03)}, r, bdem::PhaseId(k % 7 == 0 ? 2 : k % 3 == 0 ? 0 : 1));
  }
  return p;
}

struct Atom {
  long id, type, mol;
  double x[3], d, rho;
};
struct Bond {
  long id, type, a, b;
};
struct Data {
  std::map<std::string, long> counts;  // "atoms", "bonds", "atom types", "bond types"
  double lo[3], hi[3];
  std::vector<Atom> atoms;
  std::vector<Bond> bonds;
  std::string atoms_keyword_line;
};

std::string strip(std::string s) {
  if (auto h = s.find('#'); h != std::string::npos) s.erase(h);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

// read_data's layout: title, header lines, then sections "Atoms" / "Bonds".
Data parse(const std::string& text) {
  Data d{};
  std::istringstream in(text);
  std::string line, section;
  std::getline(in, line);  // title
  while (std::getline(in, line)) {
    const std::string s = strip(line);
    if (s.empty()) continue;
    if (s == "Atoms" || s == "Bonds") {
      section = s;
      if (s == "Atoms") d.atoms_keyword_line = line;
      continue;
    }
    std::istringstream f(s);
    if (section.empty()) {
      double a, b;
      std::string w1, w2;
      f >> a;
      f >> w1;
      if (w1 == "atoms" || w1 == "bonds") {
        d.counts[w1] = long(a);
      } else if (f >> w2, w2 == "types") {
        d.counts[w1 + " types"] = long(a);
      } else {
        b = std::stod(w1);
        const int c = w2 == "xlo" ? 0 : w2 == "ylo" ? 1 : w2 == "zlo" ? 2 : -1;
        CHECK(c >= 0);
        if (c >= 0) {
          d.lo[c] = a;
          d.hi[c] = b;
        }
      }
    } else if (section == "Atoms") {
      Atom a{};
      f >> a.id >> a.type >> a.x[0] >> a.x[1] >> a.x[2] >> a.d >> a.rho >> a.mol;
      std::string extra;
      CHECK(!f.fail() && !(f >> extra));
      d.atoms.push_back(a);
    } else {
      Bond b{};
      f >> b.id >> b.type >> b.a >> b.b;
      std::string extra;
      CHECK(!f.fail() && !(f >> extra));
      d.bonds.push_back(b);
    }
  }
  return d;
}

}  // namespace

int main() {
  const Packing p = sample();
  const auto table = bdem::bonding_topology(p.phase_names);
  const auto particles = bdem::to_particle_store(p, table, std::vector<double>{2400.0});
  bdem::BondStore<double, bdem::BondTopology> store;
  bdem::BruteForceSearch<double> search;
  bdem::create_bonds(particles, table, bdem::BondingRule<double>{0.1, 1.0}, search, store);
  CHECK(store.size() > 100);
  const auto pairs = bdem::bond_pairs(store);
  CHECK(pairs.size() == store.size());

  bdem::LammpsDataOptions<double> o;
  o.density = {2700.0, 2200.0, 7850.0};
  std::ostringstream out;
  bdem::write_lammps_data(out, p, pairs, o);
  const Data d = parse(out.str());

  // Header counts = section line counts; types = phases and phase pairs.
  CHECK(d.counts.at("atoms") == long(d.atoms.size()));
  CHECK(d.counts.at("bonds") == long(d.bonds.size()));
  CHECK(d.atoms.size() == p.size());
  CHECK(d.bonds.size() == store.size());
  CHECK(d.counts.at("atom types") == 3);
  CHECK(d.counts.at("bond types") == 6);
  CHECK(check::contains(d.atoms_keyword_line, "# hybrid"));
  CHECK(check::contains(out.str(), "3 atom types # 1=aggregate 2=mortar 3=steel"));
  CHECK(check::contains(out.str(), "2=aggregate-mortar"));

  // Ids 1-based and contiguous; atoms round-trip; inside the box.
  double worst = 0;
  bool ids = true, inside = true, types = true;
  for (std::size_t k = 0; k < d.atoms.size(); ++k) {
    const Atom& a = d.atoms[k];
    ids = ids && a.id == long(k) + 1;
    types = types && a.type == long(p.phase[k]) + 1 && a.mol == 0;
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(a.x[c] - p.position[k][c]) / 0.01);
      inside = inside && a.x[c] - a.d / 2 >= d.lo[c] && a.x[c] + a.d / 2 <= d.hi[c];
    }
    worst = std::max(worst, std::abs(a.d - 2 * p.radius[k]) / (2 * p.radius[k]));
    worst = std::max(worst, std::abs(a.rho - o.density[p.phase[k]]) / o.density[p.phase[k]]);
  }
  CHECK(ids);
  CHECK(types);
  CHECK(inside);
  CHECK(worst <= 1e-12);
  CHECK(d.lo[2] < 0 && d.hi[2] > 0.03 && d.lo[0] < -0.01 && d.hi[0] > 0.01);  // domain + margin

  // Bonds: ids contiguous, atoms exist, type = phase pair = store pair + 1.
  bool bond_ids = true, exist = true, pair_type = true, store_type = true;
  for (std::size_t k = 0; k < d.bonds.size(); ++k) {
    const Bond& b = d.bonds[k];
    bond_ids = bond_ids && b.id == long(k) + 1;
    exist = exist && b.a >= 1 && b.b >= 1 && b.a <= long(p.size()) && b.b <= long(p.size()) &&
            b.a != b.b;
    if (!exist) break;
    const long ta = d.atoms[std::size_t(b.a - 1)].type, tb = d.atoms[std::size_t(b.b - 1)].type;
    pair_type = pair_type && b.type == long(bdem::lammps_bond_type(std::size_t(ta - 1),
                                                                  std::size_t(tb - 1), 3));
    store_type = store_type && b.type == long(store.pair[k]) + 1 &&
                 b.a == long(store.i[k]) + 1 && b.b == long(store.j[k]) + 1;
  }
  CHECK(bond_ids);
  CHECK(exist);
  CHECK(pair_type);
  CHECK(store_type);
  // The triangular numbering by hand: aa ag as gg gs ss.
  CHECK(bdem::lammps_bond_type(0, 0, 3) == 1 && bdem::lammps_bond_type(1, 0, 3) == 2 &&
        bdem::lammps_bond_type(0, 2, 3) == 3 && bdem::lammps_bond_type(1, 1, 3) == 4 &&
        bdem::lammps_bond_type(2, 1, 3) == 5 && bdem::lammps_bond_type(2, 2, 3) == 6);
  // No aggregate-aggregate bond (the topology does not bond it).
  bool no_aa = true;
  for (const auto& b : d.bonds) no_aa = no_aa && b.type != 1;
  CHECK(no_aa);

  // From particles (packing_from_particles): the same file.
  {
    const Packing q = bdem::packing_from_particles(particles, p.phase_names, p.domain);
    std::ostringstream again;
    bdem::write_lammps_data(again, q, pairs, o);
    CHECK(again.str() == out.str());
  }
  // Without bonds: no Bonds section, count 0.
  {
    std::ostringstream none;
    bdem::write_lammps_data(none, p, {}, o);
    const Data e = parse(none.str());
    CHECK(e.counts.at("bonds") == 0 && e.bonds.empty() && e.atoms.size() == p.size());
    CHECK(!check::contains(none.str(), "\nBonds"));
  }

  // Bad input.
  {
    std::ostringstream sink;
    CHECK_THROWS_WITH(bdem::write_lammps_data(sink, p, {{0, 300}}, o), "lammps data bond 0 particle",
                      "300", "particle count (300)");
    CHECK_THROWS_WITH(bdem::write_lammps_data(sink, p, {{4, 4}}, o), "bond 0", "different");
    bdem::LammpsDataOptions<double> two;
    two.density = {1.0, 2.0};
    CHECK_THROWS_WITH(bdem::write_lammps_data(sink, p, pairs, two), "density count = 2",
                      "phase count (3)");
    two.density = {-1.0};
    CHECK_THROWS_WITH(bdem::write_lammps_data(sink, p, pairs, two), "lammps data density = -1");
  }
  return check::report("test_lammps_data");
}
