// VTK output (io/vtk.hpp): a small bonded sample (two phases, a 3x3x2
// mortar lattice and two touching aggregates) runs a few steps, two bonds
// are broken by hand, and the particle, bond, broken-bond and contact
// files and a .pvd series are written and read back by scanning the XML:
// piece sizes, array names and value counts, cells, and values against
// the stores (9 significant digits). Invalid input and a missing
// directory throw bdem::Error naming the path, and a failed write leaves
// the previous file in place with no temporary behind.
//
// The files stay in <build>/tests/vtk_output_files/ (or argv[1]) for
// scripts/render_vtk.py.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/io/vtk.hpp>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace bdem;
namespace fs = std::filesystem;
using Vec = Vec3<double>;

// ---- a minimal reader of the files written here (not a general XML parser)
struct Array {
  std::string type;
  int components = 1;
  std::vector<double> values;
};
struct Vtu {
  long points = -1, cells = -1;
  std::map<std::string, Array> arrays;  // point, cell and "Points" arrays by name
  std::map<std::string, std::vector<std::string>> strings;  // FieldData
  std::string point_data_tag, cell_data_tag;
};

static std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

static std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto at = tag.find(key);
  if (at == std::string::npos) return {};
  const auto start = at + key.size();
  return tag.substr(start, tag.find('"', start) - start);
}

static Vtu read_vtu(const fs::path& p) {
  const std::string text = slurp(p);
  Vtu v;
  CHECK(check::contains(text, "<VTKFile type=\"UnstructuredGrid\""));
  CHECK(check::contains(text, "</VTKFile>"));
  const auto piece = text.find("<Piece ");
  if (piece == std::string::npos) {
    check::fail(__FILE__, __LINE__, p.string() + ": no Piece");
    return v;
  }
  const std::string ptag = text.substr(piece, text.find('>', piece) - piece);
  v.points = std::stol(attribute(ptag, "NumberOfPoints"));
  v.cells = std::stol(attribute(ptag, "NumberOfCells"));
  for (const char* section : {"PointData", "CellData"}) {
    const auto at = text.find(std::string("<") + section);
    if (at != std::string::npos)
      (section[0] == 'P' ? v.point_data_tag : v.cell_data_tag) =
          text.substr(at, text.find('>', at) - at);
  }
  for (const std::string open : {"<DataArray ", "<Array "}) {
    const std::string close = open == "<Array " ? "</Array>" : "</DataArray>";
    for (auto at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const auto tag_end = text.find('>', at);
      const std::string tag = text.substr(at, tag_end - at);
      const auto body_end = text.find(close, tag_end);
      std::istringstream body(text.substr(tag_end + 1, body_end - tag_end - 1));
      const std::string name = attribute(tag, "Name");
      if (attribute(tag, "type") == "String") {
        std::vector<std::string> out(1);
        for (int c; body >> c;)
          if (c == 0) out.emplace_back(); else out.back() += char(c);
        out.pop_back();
        v.strings[name] = out;
        continue;
      }
      Array a;
      a.type = attribute(tag, "type");
      const std::string nc = attribute(tag, "NumberOfComponents");
      a.components = nc.empty() ? 1 : std::stoi(nc);
      for (std::string word; body >> word;) a.values.push_back(std::strtod(word.c_str(), nullptr));
      CHECK(!v.arrays.count(name));
      v.arrays[name] = a;
    }
  }
  return v;
}

// 9 significant digits in the file.
static bool same(double file, double store) {
  return std::abs(file - store) <= 1e-8 * std::max(std::abs(file), std::abs(store));
}

static const Array& array(const Vtu& v, const std::string& name, std::size_t count,
                          int components = 1) {
  static const Array none;
  const auto it = v.arrays.find(name);
  if (it == v.arrays.end()) {
    check::fail(__FILE__, __LINE__, "no array " + name);
    return none;
  }
  CHECK(it->second.components == components);
  if (it->second.values.size() != count * std::size_t(components))
    check::fail(__FILE__, __LINE__,
                bdem::detail::concat(name, ": ", it->second.values.size(), " values, expected ",
                                     count * components));
  return it->second;
}

static void check_cells(const Vtu& v, std::size_t cells, int nodes) {
  const auto& types = array(v, "types", cells);
  const auto& offsets = array(v, "offsets", cells);
  array(v, "connectivity", cells * nodes);
  for (std::size_t c = 0; c < types.values.size(); ++c) {
    CHECK(types.values[c] == (nodes == 1 ? 1 : 3));  // VTK_VERTEX, VTK_LINE
    CHECK(offsets.values[c] == double((c + 1) * nodes));
  }
}

static void check_points(const Vtu& v, const std::vector<Vec>& expected) {
  const auto& p = array(v, "Points", expected.size(), 3);
  bool ok = p.values.size() == 3 * expected.size();
  for (std::size_t k = 0; ok && k < expected.size(); ++k)
    for (int c = 0; c < 3; ++c) ok = ok && same(p.values[3 * k + c], expected[k][c]);
  CHECK(ok);
}

static bool no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tmp") return false;
  return true;
}

// CHECK_THROWS_WITH takes parts of one type; these C strings stay alive
// to the end of the test (a temporary std::string would not).
static const char* kept(std::string s) {
  static std::deque<std::string> keep;  // stable addresses
  keep.push_back(std::move(s));
  return keep.back().c_str();
}

// ---- the sample
static fixtures::ElasticTable two_phase_table() {
  fixtures::ElasticTable t({"aggregate", "mortar"});
  t.set_no_bond(0, 0);
  t.set_bond(0, 1, {1e9, 0.3});
  t.set_bond(1, 1, {1e9, 0.3});
  t.set_contact_all({1e9, 0.5, 0.5});
  return t;
}

static ParticleStore<double> sample() {
  const double r = 1e-3, R = 2e-3;
  ParticleStore<double> p;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) p.add(Vec(2 * r * x, 2 * r * y, 2 * r * z), r, 2400, 1);
  p.add(Vec(0.02, 0, 0), R, 2400, 0);
  p.add(Vec(0.02 + 1.9 * R, 0, 0), R, 2400, 0);  // overlapping, never bonded
  p.velocity[4] = Vec(0.01, 0.02, -0.005);
  p.spin[4] = Vec(0, 0, 3);
  return p;
}

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::current_path() / "vtk_output_files";
  fs::remove_all(dir);
  fs::create_directories(dir);

  Simulation<fixtures::ElasticModel> sim(sample(), two_phase_table());
  const std::size_t created = sim.create_bonds(BondingRule<double>{});
  const std::size_t n = sim.particles().size();
  std::printf("sample: %zu particles, %zu bonds\n", n, created);
  CHECK(created == 33);  // 3x3x2 lattice: 12 + 12 + 9 nearest-neighbour bonds
  const std::vector<Index> initial = bond_counts(n, sim.bonds());
  const std::vector<std::string> names = pair_names(sim.table());
  CHECK(names.size() == 3 && names[2] == "mortar-mortar");

  PvdSeries series(dir / "particles.pvd");
  write_particles_vtu(dir / "particles_0.vtu", sim.particles());
  series.add(sim.time(), "particles_0.vtu");
  sim.run(20);
  const auto& P = sim.particles();

  // Break bonds 0 (tension) and 1 (shear) by hand, as the engine does.
  auto bonds = sim.bonds();
  std::vector<std::uint8_t> remove(bonds.size(), 0);
  for (std::size_t b : {0, 1}) {
    const Vec at = P.position[bonds.i[b]] + bonds.branch_i[b] *
                                                (P.position[bonds.j[b]] - P.position[bonds.i[b]]);
    BrokenBond<double> k;
    k.i = bonds.i[b];
    k.j = bonds.j[b];
    k.pair = bonds.pair[b];
    k.mode = b == 0 ? BondFailure::tension : BondFailure::shear;
    k.step = sim.step_count();
    k.time = sim.time();
    k.position = at;
    k.normal_strain = 1.25e-4 * double(b + 1);
    k.shear_strain = 3.5e-5 * double(b + 1);
    bonds.broken.push_back(k);
    remove[b] = 1;
  }
  bonds.compact(remove);
  const std::size_t m = bonds.size();
  CHECK(m == created - 2);

  const std::vector<double> damage = particle_damage(bonds, initial);
  std::vector<std::uint8_t> crack(m);
  for (std::size_t b = 0; b < m; ++b) crack[b] = std::uint8_t(b % 3);

  write_particles_vtu(dir / "particles.vtu", P, damage);
  write_particles_vtu(dir / "particles_1.vtu", P, damage);
  series.add(sim.time(), "particles_1.vtu");
  series.write();
  write_bonds_vtu(dir / "bonds.vtu", P, bonds, crack, names);
  write_broken_bonds_vtu(dir / "broken.vtu", bonds.broken, names);
  write_contacts_vtu(dir / "contacts.vtu", P, sim.contacts());
  CHECK(no_temporaries(dir));

  // Particles.
  {
    const Vtu v = read_vtu(dir / "particles.vtu");
    CHECK(v.points == long(n) && v.cells == long(n));
    CHECK(check::contains(v.point_data_tag, "Scalars=\"radius\""));
    check_points(v, P.position);
    check_cells(v, n, 1);
    const auto& radius = array(v, "radius", n);
    const auto& phase = array(v, "phase", n);
    const auto& velocity = array(v, "velocity", n, 3);
    const auto& dmg = array(v, "damage", n);
    array(v, "spin", n, 3);
    array(v, "id", n);
    bool ok = true;
    for (std::size_t p = 0; ok && p < n; ++p) {
      ok = same(radius.values[p], P.radius[p]) && phase.values[p] == P.phase[p] &&
           same(dmg.values[p], damage[p]);
      for (int c = 0; c < 3; ++c) ok = ok && same(velocity.values[3 * p + c], P.velocity[p][c]);
    }
    CHECK(ok);
    CHECK(velocity.values[3 * 4 + 0] != 0.0);  // the pushed particle moves
    // Damage: broken bonds / initial bonds, by hand.
    for (std::size_t p = 0; p < n; ++p) {
      int lost = 0;
      for (const auto& k : bonds.broken) lost += (k.i == p) + (k.j == p);
      const double expected = initial[p] ? double(lost) / initial[p] : 0.0;
      CHECK_NEAR(damage[p], expected, 1e-15);
    }
    CHECK(damage[bonds.broken[0].i] > 0);
    CHECK(damage[n - 1] == 0.0);  // an aggregate without bonds
    // Without the damage argument the array is left out.
    const Vtu first = read_vtu(dir / "particles_0.vtu");
    CHECK(!first.arrays.count("damage"));
  }

  // Intact bonds.
  {
    const Vtu v = read_vtu(dir / "bonds.vtu");
    CHECK(v.points == long(n) && v.cells == long(m));
    check_points(v, P.position);
    check_cells(v, m, 2);
    const auto& conn = array(v, "connectivity", 2 * m);
    const auto& force = array(v, "normal_force", m);
    const auto& dmg = array(v, "damage", m);
    const auto& pair = array(v, "phase_pair", m);
    const auto& cs = array(v, "crack_state", m);
    const auto& strain = array(v, "normal_strain", m);
    CHECK(cs.type == "UInt8");
    bool ok = conn.values.size() == 2 * m && force.values.size() == m;
    double largest = 0;
    for (std::size_t b = 0; ok && b < m; ++b) {
      const double l = (P.position[bonds.j[b]] - P.position[bonds.i[b]]).norm();
      ok = conn.values[2 * b] == bonds.i[b] && conn.values[2 * b + 1] == bonds.j[b] &&
           same(force.values[b], bonds.normal_force[b]) && dmg.values[b] == bonds.damage[b] &&
           pair.values[b] == bonds.pair[b] && cs.values[b] == crack[b] &&
           same(strain.values[b], (l - bonds.length0[b]) / bonds.length0[b]);
      largest = std::max(largest, std::abs(bonds.normal_force[b]));
    }
    CHECK(ok);
    std::printf("bonds: largest |normal force| %.6g N\n", largest);
    CHECK(largest > 0);
    CHECK(v.strings.count("phase_pair_names") && v.strings.at("phase_pair_names") == names);
  }

  // Broken bonds.
  {
    const Vtu v = read_vtu(dir / "broken.vtu");
    CHECK(v.points == 2 && v.cells == 2);
    check_cells(v, 2, 1);
    std::vector<Vec> at;
    for (const auto& k : bonds.broken) at.push_back(k.position);
    check_points(v, at);
    const auto& mode = array(v, "mode", 2);
    const auto& pair = array(v, "phase_pair", 2);
    const auto& en = array(v, "normal_strain", 2);
    const auto& es = array(v, "shear_strain", 2);
    const auto& step = array(v, "step", 2);
    array(v, "time", 2);
    array(v, "i", 2);
    array(v, "j", 2);
    if (mode.values.size() == 2 && en.values.size() == 2 && step.values.size() == 2) {
      CHECK(mode.values[0] == 1 && mode.values[1] == 2);
      CHECK(pair.values[0] == 2);  // mortar-mortar
      CHECK(en.values[0] == 1.25e-4 && en.values[1] == 2.5e-4);
      CHECK(es.values[1] == 7e-5);
      CHECK(step.values[0] == 20);
    }
    CHECK(v.strings.count("phase_pair_names") && v.strings.at("phase_pair_names") == names);
  }

  // No broken bonds yet: an empty but valid file.
  {
    write_broken_bonds_vtu(dir / "broken_none.vtu", std::vector<BrokenBond<double>>{}, names);
    const Vtu v = read_vtu(dir / "broken_none.vtu");
    CHECK(v.points == 0 && v.cells == 0);
    array(v, "mode", 0);
    check_cells(v, 0, 1);
  }

  // Contacts: only the touching aggregate pair, not the bonded lattice pairs.
  {
    const auto& C = sim.contacts();
    const Vtu v = read_vtu(dir / "contacts.vtu");
    std::printf("contacts: %zu candidates, %zu touching, file has %ld lines\n", C.size(),
                C.active(), v.cells);
    CHECK(C.size() > C.active());
    CHECK(C.active() == 1);
    CHECK(v.cells == long(C.active()) && v.points == long(n));
    check_cells(v, C.active(), 2);
    const auto& conn = array(v, "connectivity", 2);
    const auto& force = array(v, "normal_force", 1);
    if (conn.values.size() == 2 && force.values.size() == 1) {
      CHECK(conn.values[0] == n - 2 && conn.values[1] == n - 1);
      for (std::size_t c = 0; c < C.size(); ++c)
        if (C.touching[c]) CHECK(same(force.values[0], C.normal_force[c]));
      CHECK(force.values[0] > 0);
    }
  }

  // The series: both files with their times, in order.
  {
    const std::string pvd = slurp(dir / "particles.pvd");
    std::printf("particles.pvd:\n%s", pvd.c_str());
    CHECK(check::contains(pvd, "<VTKFile type=\"Collection\""));
    CHECK(check::contains(pvd, "timestep=\"0\" group=\"\" part=\"0\" file=\"particles_0.vtu\""));
    CHECK(check::contains(pvd, "file=\"particles_1.vtu\""));
    const auto at = pvd.find("file=\"particles_1.vtu\"");
    const auto ts = pvd.rfind("timestep=\"", at);
    CHECK(std::strtod(pvd.c_str() + ts + 10, nullptr) == sim.time());  // 17 digits
    CHECK_THROWS_WITH(series.add(sim.time(), "again.vtu"), "particles.pvd", "previous time");
    CHECK_THROWS_WITH(series.add(std::nan(""), "nan.vtu"), "particles.pvd", "finite");
  }

  // Float scalars write Float32 arrays.
  {
    ParticleStore<float> pf;
    pf.add(Vec3<float>(1, 2, 3), 0.5f, 2400, 0);
    write_particles_vtu(dir / "float.vtu", pf, std::vector<float>{0.25f});
    const Vtu v = read_vtu(dir / "float.vtu");
    CHECK(array(v, "radius", 1).type == "Float32");
    CHECK(array(v, "damage", 1).values.at(0) == 0.25);
  }

  // Errors name the path; a failed write leaves the old file and no temporary.
  {
    const fs::path missing = dir / "no_such_dir" / "particles.vtu";
    CHECK_THROWS_WITH(write_particles_vtu(missing, P, damage), kept(missing.string()));
    CHECK_THROWS_WITH(write_bonds_vtu(dir / "no_such_dir" / "b.vtu", P, bonds), "no_such_dir/b.vtu");
    CHECK_THROWS_WITH(write_broken_bonds_vtu(dir / "no_such_dir" / "k.vtu", bonds.broken),
                      "no_such_dir/k.vtu");
    CHECK_THROWS_WITH(write_contacts_vtu(dir / "no_such_dir" / "c.vtu", P, sim.contacts()),
                      "no_such_dir/c.vtu");
    PvdSeries bad(dir / "no_such_dir" / "s.pvd");
    bad.add(0, "a.vtu");
    CHECK_THROWS_WITH(bad.write(), "no_such_dir/s.pvd");

    const fs::path target = dir / "particles.vtu";
    const std::string before = slurp(target);
    const std::string has = "damage has " + std::to_string(n - 1),
                      expected = "expected " + std::to_string(n);
    CHECK_THROWS_WITH(write_particles_vtu(target, P, std::vector<double>(n - 1)), target.string(),
                      has, expected);
    ParticleStore<double> broken_state = P;
    broken_state.velocity[3].y() = std::nan("");
    const std::string t = target.string();
    CHECK_THROWS_WITH(write_particles_vtu(target, broken_state, damage), t, std::string("velocity[3]"),
                      std::string("finite"));
    CHECK(slurp(target) == before);
    CHECK(no_temporaries(dir));

    CHECK_THROWS_WITH(write_bonds_vtu(dir / "b.vtu", P, bonds, std::vector<std::uint8_t>(m + 1)),
                      "b.vtu", "crack_state");
    const std::vector<std::string> two_names{names[0], names[1]};
    CHECK_THROWS_WITH(write_bonds_vtu(dir / "b.vtu", P, bonds, {}, two_names), "b.vtu",
                      "phase_pair = 2", "2 pair names");
    CHECK_THROWS_WITH(write_broken_bonds_vtu(dir / "k.vtu", bonds.broken, two_names), "k.vtu",
                      "broken bond 0 phase_pair = 2");
    auto stray = bonds;
    stray.j[0] = Index(n);
    CHECK_THROWS_WITH(write_bonds_vtu(dir / "b.vtu", P, stray), "b.vtu", "bond 0 particle index");
    std::vector<Index> too_few = initial;
    too_few[bonds.i[0]] = 0;
    CHECK_THROWS_WITH(particle_damage(bonds, too_few), "initial bond count of particle");
    CHECK(!fs::exists(dir / "b.vtu") && !fs::exists(dir / "k.vtu"));
  }

  std::printf("files in %s\n", dir.string().c_str());
  return check::report("test_vtk_output");
}
