// Plain sphere lists as YADE's export.text writes them (io/plain_spheres.hpp):
//  - a bdem packing written as bare 'x y z r' lines (comments, a blank line,
//    tabs, Windows endings) reads back bit for bit, phases by radius threshold;
//  - a 5th column gives the phase (phase_base 1); a file in mm with scale 1e-3;
//  - the domain inferred (cylinder, prism) holds every sphere, stated in the comments;
//  - malformed lines and bad options are refused with bdem::Error naming the
//    file, the line and the bad value.
#include "check.hpp"

#include <bdem/io/plain_spheres.hpp>
#include <bdem/packing/random.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {

using Packing = bdem::Packing<double>;
using Options = bdem::PlainSpheresOptions<double>;
namespace fs = std::filesystem;

// A cylinder sample: aggregates r in [3, 5] mm, mortar r in [0.8, 2] mm.
Packing sample() {
  Packing p;
  p.domain = bdem::DomainSpec<double>::cylinder(0.04, 0.08);
  p.phase_names = {"aggregate", "mortar"};
  bdem::PackingRandom rng(7);
  for (int k = 0; k < 400; ++k) {
    const bool agg = k % 5 == 0;
    const double r = agg ? rng.uniform(3e-3, 5e-3) : rng.uniform(0.8e-3, 2e-3);
    double x, y;
    do {
      x = rng.uniform(-0.02 + r, 0.02 - r);
      y = rng.uniform(-0.02 + r, 0.02 - r);
    } while (x * x + y * y > (0.02 - r) * (0.02 - r));
    p.add({x, y, rng.uniform(r, 0.08 - r)}, r, bdem::PhaseId(agg ? 0 : 1));
  }
  return p;
}

// Bare lines, as export.text writes them; `fifth` adds phase + base; `unit` scales.
std::string plain_text(const Packing& p, bool fifth, long base = 0, double unit = 1) {
  std::string t = "#format x_y_z_r\n\n";
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& x = p.position[k];
    t += bdem::format_number(x[0] * unit) + " " + bdem::format_number(x[1] * unit) + "\t" +
         bdem::format_number(x[2] * unit) + "  " + bdem::format_number(p.radius[k] * unit);
    if (fifth) t += " " + std::to_string(p.phase[k] + base);
    t += k % 7 == 0 ? "\r\n" : "\n";
    if (k == 100) t += "# a comment among the spheres\n   \n";
  }
  return t;
}

Packing read(const std::string& text, const Options& o = {}, const std::string& name = "p.txt") {
  std::istringstream in(text);
  return bdem::read_plain_spheres<double>(in, o, name);
}

bool has_comment(const Packing& p, const std::string& part) {
  for (const auto& c : p.comments)
    if (check::contains(c, part)) return true;
  return false;
}

}  // namespace

int main() {
  const Packing ref = sample();
  const fs::path dir = fs::temp_directory_path() / ("bdem_plain_spheres_" + std::to_string(::getpid()));
  fs::create_directories(dir);

  // Round trip through a file, phases by radius threshold, domain as given.
  {
    const fs::path f = dir / "export.txt";
    std::ofstream(f, std::ios::binary) << plain_text(ref, false);
    Options o;
    o.aggregate_radius = 2.5e-3;
    o.domain = ref.domain;
    const Packing p = bdem::read_plain_spheres<double>(f.string(), o);
    CHECK(p.size() == ref.size());
    CHECK(p.position == ref.position);
    CHECK(p.radius == ref.radius);
    CHECK(p.phase == ref.phase);
    CHECK(p.phase_names == ref.phase_names);
    CHECK(p.domain == ref.domain);
    CHECK(p.units == "m" && p.seed == 0);
    CHECK(has_comment(p, "plain spheres from " + f.string()));
    CHECK(has_comment(p, "domain as given"));
    // All one phase (the default: mortar).
    const Packing q = bdem::read_plain_spheres<double>(f.string());
    bool all_mortar = true;
    for (auto ph : q.phase) all_mortar = all_mortar && ph == 1;
    CHECK(all_mortar);
  }

  // Phase from the 5th column, ids counted from 1.
  {
    Options o;
    o.phase_base = 1;
    o.domain = ref.domain;
    const Packing p = read(plain_text(ref, true, 1), o);
    CHECK(p.phase == ref.phase);
    CHECK(p.position == ref.position);
    // Ignored on request: then the threshold (none here: all mortar).
    o.use_fifth_column = false;
    const Packing q = read(plain_text(ref, true, 1), o);
    CHECK(q.phase == std::vector<bdem::PhaseId>(ref.size(), 1));
  }

  // A file in mm, scale 1e-3; the threshold is in m after scaling.
  {
    Options o;
    o.scale = 1e-3;
    o.aggregate_radius = 2.5e-3;
    o.domain = ref.domain;
    const Packing p = read(plain_text(ref, false, 0, 1e3), o);
    CHECK(p.size() == ref.size());
    double worst = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(p.position[k][c] - ref.position[k][c]) / 0.04);
      worst = std::max(worst, std::abs(p.radius[k] - ref.radius[k]) / ref.radius[k]);
    }
    CHECK(worst < 1e-12);
    CHECK(p.phase == ref.phase);
    CHECK(has_comment(p, "scale 0.001"));
  }

  // Inferred domains hold every sphere; the shift is stated and undoes.
  for (auto kind : {bdem::PlainDomain::cylinder, bdem::PlainDomain::prism}) {
    Packing moved = ref;
    for (auto& x : moved.position) x += bdem::Vec3<double>(0.5, -0.25, -0.04);  // centred at z = 0
    Options o;
    o.infer = kind;
    const Packing p = read(plain_text(moved, false), o);
    CHECK(p.domain.kind == (kind == bdem::PlainDomain::cylinder ? "cylinder" : "prism"));
    CHECK(has_comment(p, "domain inferred from the spheres (" + p.domain.kind + ")"));
    CHECK(has_comment(p, "shifted by"));
    const auto d = bdem::make_domain(p.domain);
    double worst = 1;
    for (std::size_t k = 0; k < p.size(); ++k)
      worst = std::min(worst, d->clearance(p.position[k]) - p.radius[k]);
    CHECK(worst > -1e-14);  // every sphere inside
    CHECK(worst < 1e-14);   // and the domain is tight: one sphere touches a wall
    if (kind == bdem::PlainDomain::cylinder) {
      // Centred on the x-y bounding box's centre, not the smallest circle:
      // a little wider than the sample's own cylinder.
      CHECK(p.domain.get("diameter") > 0.039 && p.domain.get("diameter") <= 0.04 * 1.05);
      CHECK(p.domain.get("height") <= 0.08 + 1e-12);
    }
    const bdem::Vec3<double> shift = p.position[0] - moved.position[0];
    double off = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      off = std::max(off, (p.position[k] - moved.position[k] - shift).norm());
    CHECK(off < 1e-15);
  }

  // Malformed lines: refused naming the file, the line and the value.
  {
    const std::string ok = "# head\n0 0 0.01 0.002\n";
    CHECK_THROWS_WITH(read(ok + "0 0 abc 0.001\n"), "p.txt:3:", "column 3 (z)", "'abc'",
                      "finite number");
    CHECK_THROWS_WITH(read(ok + "0 0 nan 0.001\n"), "p.txt:3:", "'nan'");
    CHECK_THROWS_WITH(read(ok + "0.01 0 0.01 0\n"), "p.txt:3:", "column 4 (r) = '0'", "radius > 0");
    CHECK_THROWS_WITH(read(ok + "0.01 0 0.01 -1e-3\n"), "p.txt:3:", "'-1e-3'");
    CHECK_THROWS_WITH(read(ok + "0.01 0 0.01\n"), "p.txt:3:", "found 3", "'0.01 0 0.01'");
    CHECK_THROWS_WITH(read(ok + "0.01 0 0.01 1e-3 0 7\n"), "p.txt:3:", "found 6");
    CHECK_THROWS_WITH(read(ok + "0.01 0 0.01 1e-3 1\n"), "p.txt:3:", "found 5 columns",
                      "expected 4 as on line 2");
    CHECK_THROWS_WITH(read("0 0 0.01 0.002 0\n0.01 0 0.01 1e-3 2\n"), "p.txt:2:",
                      "column 5 (phase) = 2", "expected 0..1");
    CHECK_THROWS_WITH(read("0 0 0.01 0.002 0\n0.01 0 0.01 1e-3 1.5\n"), "p.txt:2:",
                      "column 5 (phase) = '1.5'", "integer");
    Options base1;
    base1.phase_base = 1;
    CHECK_THROWS_WITH(read("0 0 0.01 0.002 0\n", base1), "p.txt:1:", "column 5 (phase) = 0",
                      "expected 1..2");
    CHECK_THROWS_WITH(read(ok + "\n0 0 0.01 0.003\n"), "p.txt:4:", "same centre as sphere 1",
                      "line 2");
    CHECK_THROWS_WITH(read("# only comments\n\n"), "p.txt", "no sphere lines");
    CHECK_THROWS_WITH(read(std::string("0 0 0.01 0.002\n0 0\0 1 1\n", 24)), "p.txt:2:", "NUL");
    Options mm;
    mm.scale = 1e300;
    CHECK_THROWS_WITH(read("0 0 1e10 1\n", mm), "p.txt:1:", "scale", "scalar type");
    CHECK_THROWS_WITH(bdem::read_plain_spheres<double>((dir / "missing.txt").string()),
                      "missing.txt", "cannot open");
  }

  // Bad options: named with the value.
  {
    Options o;
    o.scale = 0;
    CHECK_THROWS_WITH(read("0 0 0 1\n", o), "plain spheres scale = 0");
    o = {};
    o.aggregate_radius = 1e-3;
    o.coarse_phase = "stone";
    CHECK_THROWS_WITH(read("0 0 0 1\n", o), "coarse_phase = stone", "aggregate, mortar");
    o = {};
    o.phase_names = {"mortar", "mortar"};
    CHECK_THROWS_WITH(read("0 0 0 1\n", o), "phase name = mortar", "twice");
    o = {};
    o.domain = bdem::DomainSpec<double>{"sphere", {}};
    CHECK_THROWS_WITH(read("0 0 0 1\n", o), "sphere");
  }

  fs::remove_all(dir);
  return check::report("test_plain_spheres");
}
