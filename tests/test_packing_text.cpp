// The plain-text packing format (io/packing_text.hpp):
//  - write -> read -> write gives identical bytes, and every double comes
//    back bit for bit (awkward values included);
//  - the file is what YADE's ymport.text reads: '#' header lines, no blank
//    line, no header line starting with the word "#format", particle lines
//    of five columns whose first four are x y z r;
//  - malformed input is refused with bdem::Error naming the source, the
//    line number and what was expected; unknown phase names are refused
//    when the packing is mapped onto a phase table.
#include "check.hpp"

#include <bdem/io/packing_text.hpp>
#include <bdem/packing/packing.hpp>
#include <bdem/packing/random.hpp>

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <sstream>
#include <string>

namespace {

using Packing = bdem::Packing<double>;

std::string text_of(const Packing& p) {
  std::ostringstream out;
  bdem::write_packing_text(out, p);
  return out.str();
}

Packing read(const std::string& text, const std::string& name = "test.txt") {
  std::istringstream in(text);
  return bdem::read_packing_text<double>(in, name);
}

Packing sample() {
  Packing p;
  p.domain = bdem::DomainSpec<double>::cylinder(0.04, 0.08);
  p.phase_names = {"aggregate", "mortar", "steel"};
  p.seed = 18446744073709551615ull;  // the largest seed
  p.settings = {{"aggregate_volume_fraction", "0.375"}, {"note", "free text, with spaces"},
                {"empty", ""}};
  p.comments = {"made by test_packing_text"};
  bdem::PackingRandom rng(42);
  const double awkward[] = {0.1,
                            1.0 / 3.0,
                            -2.5e-300,
                            std::numeric_limits<double>::denorm_min(),
                            std::nextafter(1.0, 2.0),
                            -0.0,
                            1e300,
                            123456789.123456789};
  for (int k = 0; k < 8; ++k)
    p.add({awkward[k], awkward[(k + 3) % 8], rng.uniform(-0.02, 0.02)},
          std::abs(awkward[(k + 5) % 8]) + 1e-3, bdem::PhaseId(k % 3));
  for (int k = 0; k < 500; ++k)
    p.add({rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02), rng.uniform(0.0, 0.08)},
          rng.uniform(0.8e-3, 5e-3), bdem::PhaseId(rng.next() % 3));
  return p;
}

// The text with line `number` (1-based) replaced.
std::string with_line(const std::string& text, int number, const std::string& replacement) {
  std::istringstream in(text);
  std::string line, out;
  int k = 0;
  while (std::getline(in, line)) {
    ++k;
    if (k == number) {
      if (replacement == "<delete>") continue;
      out += replacement + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

std::string line_at(const std::string& text, int number) {
  std::istringstream in(text);
  std::string line;
  for (int k = 0; k < number; ++k) std::getline(in, line);
  return line;
}

int find_line(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  int k = 0;
  while (std::getline(in, line)) {
    ++k;
    if (line.rfind(prefix, 0) == 0) return k;
  }
  return -1;
}

}  // namespace

int main() {
  const Packing p = sample();
  const std::string t1 = text_of(p);

  // Round trip.
  {
    const Packing q = read(t1);
    CHECK(q == p);  // every field, every double bit for bit
    bool bits = true;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        bits &= std::signbit(q.position[i][k]) == std::signbit(p.position[i][k]) &&
                q.position[i][k] == p.position[i][k];
      bits &= q.radius[i] == p.radius[i];
    }
    CHECK(bits);
    const std::string t2 = text_of(q);
    CHECK(t2 == t1);
    CHECK(text_of(read(t2)) == t1);
    std::printf("round trip: %zu particles, %zu bytes, identical\n", p.size(), t1.size());
    // Through a file as well.
    const std::string path = "test_packing_text_roundtrip.txt";
    bdem::write_packing_text(path, p);
    const Packing f = bdem::read_packing_text<double>(path);
    CHECK(text_of(f) == t1);
    std::remove(path.c_str());
  }

  // What other DEM codes read: YADE's ymport.text skips lines whose first
  // character is '#' (a first word "#format" would switch its format) and
  // reads x y z r from the first four columns of the others.
  {
    std::istringstream in(t1);
    std::string line;
    std::size_t header = 0, body = 0, bad = 0;
    bool in_body = false;
    while (std::getline(in, line)) {
      if (line.empty()) ++bad;
      else if (line[0] == '#') {
        ++header;
        bad += in_body;
        bad += line.rfind("#format", 0) == 0;
      } else {
        in_body = true;
        ++body;
        std::istringstream ls(line);
        double v[4];
        int ph;
        std::string extra;
        if (!(ls >> v[0] >> v[1] >> v[2] >> v[3] >> ph) || (ls >> extra)) ++bad;
        // '%.17g': at most 17 significant digits, no locale comma.
        if (line.find(',') != std::string::npos) ++bad;
      }
    }
    CHECK(bad == 0);
    CHECK(body == p.size());
    CHECK(header >= 7);
    CHECK(t1.rfind("# bdem-packing-text 1\n", 0) == 0);
    CHECK(t1.back() == '\n');
    CHECK(check::contains(t1, "\n# domain: cylinder diameter 0.040000000000000001 height 0.080000000000000002\n"));
    CHECK(check::contains(t1, "\n# phases: aggregate mortar steel\n"));
    CHECK(check::contains(t1, "\n# particles: 508\n"));
    CHECK(bdem::format_number(0.1) == "0.10000000000000001");
    CHECK(bdem::format_number(1e300) == "1.0000000000000001e+300");
  }

  // Malformed input: the error names the source, the line and what was expected.
  {
    const int first = find_line(t1, "# particles:") + 1;  // first particle line
    const std::string src = "test.txt:";
    std::deque<std::string> keep;  // "test.txt:<line>:" prefixes, as C strings for CHECK_THROWS_WITH
    auto L = [&](int k) { return keep.emplace_back(src + std::to_string(k) + ":").c_str(); };
    CHECK_THROWS_WITH(read(with_line(t1, first, "0.1 0.2 0.3 0.001")), L(first),
                      "expected 5 columns 'x y z r phase', found 4");
    CHECK_THROWS_WITH(read(with_line(t1, first + 2, "0.1 0.2 0.3 0.001 1 7")), L(first + 2),
                      "expected 5 columns", "found 6");
    CHECK_THROWS_WITH(read(with_line(t1, first + 3, "0.1 abc 0.3 0.001 1")), L(first + 3),
                      "column 2 (y)", "'abc'", "expected a finite number");
    CHECK_THROWS_WITH(read(with_line(t1, first + 4, "0.1 0.2 nan 0.001 1")), L(first + 4),
                      "column 3 (z)", "expected a finite number");
    CHECK_THROWS_WITH(read(with_line(t1, first + 5, "0.1 0.2 0.3 -0.001 1")), L(first + 5),
                      "column 4 (r)", "expected a radius > 0");
    CHECK_THROWS_WITH(read(with_line(t1, first + 6, "0.1 0.2 0.3 0.001 3")), L(first + 6),
                      "column 5 (phase) = 3", "expected a phase index 0..2");
    CHECK_THROWS_WITH(read(with_line(t1, first + 7, "0.1 0.2 0.3 0.001 mortar")), L(first + 7),
                      "column 5 (phase)", "'mortar'", "expected a phase index");
    CHECK_THROWS_WITH(read(with_line(t1, first + 8, "0.1,0.2,0.3,0.001,1")), L(first + 8),
                      "expected 5 columns");
    CHECK_THROWS_WITH(read(with_line(t1, first + 9, "")), L(first + 9), "blank line");
    CHECK_THROWS_WITH(read(with_line(t1, 1, "# some other format")), L(1),
                      "expected '# bdem-packing-text <version>'");
    CHECK_THROWS_WITH(read(with_line(t1, 1, "# bdem-packing-text 2")), L(1),
                      "format version 2 is not supported");
    const int units = find_line(t1, "# units:");
    CHECK_THROWS_WITH(read(with_line(t1, units, "# units: mm")), L(units), "expected 'm'");
    const int domain = find_line(t1, "# domain:");
    CHECK_THROWS_WITH(read(with_line(t1, domain, "# domain: sphere diameter 0.04")), L(domain),
                      "domain kind = sphere", "unknown");
    CHECK_THROWS_WITH(read(with_line(t1, domain, "# domain: cylinder diameter 0.04 height")),
                      L(domain), "expected '<kind> <name> <value> ...'");
    CHECK_THROWS_WITH(read(with_line(t1, domain, "# domain: cylinder diameter -0.04 height 0.08")),
                      L(domain), "cylinder diameter");
    const int phases = find_line(t1, "# phases:");
    CHECK_THROWS_WITH(read(with_line(t1, phases, "# phases: aggregate mortar aggregate")),
                      L(phases), "'aggregate' is given twice");
    const int seed = find_line(t1, "# seed:");
    CHECK_THROWS_WITH(read(with_line(t1, seed, "# seed: -1")), L(seed), "expected an unsigned integer");
    CHECK_THROWS_WITH(read(with_line(t1, seed, "# sead: 1")), L(seed), "unknown header line");
    CHECK_THROWS_WITH(read(with_line(t1, seed, "<delete>")), L(first - 1),
                      "particle line before the '# seed: ...' header line");
    const int count = find_line(t1, "# particles:");
    CHECK_THROWS_WITH(read(with_line(t1, count, "# particles: 509")), L(count),
                      "'# particles: 509' but the file has 508 particle lines");
    CHECK_THROWS_WITH(read(""), "test.txt", "empty");
    CHECK_THROWS_WITH(bdem::read_packing_text<double>(std::string("/nonexistent/dir/p.txt")),
                      "/nonexistent/dir/p.txt", "cannot open");
    // Comments among the particles are allowed (YADE skips them too), CRLF is read.
    std::string crlf;
    for (char ch : t1) {
      if (ch == '\n') crlf += '\r';
      crlf += ch;
    }
    CHECK(read(crlf) == p);
    const std::string with_remark = with_line(t1, first + 1, line_at(t1, first + 1) + "\n# a remark");
    CHECK(read(with_remark) == p);
  }

  // Writing refuses what the format cannot hold.
  {
    Packing bad = p;
    bad.phase_names[1] = "mortar paste";
    CHECK_THROWS_WITH(text_of(bad), "phase name", "one word");
    bad = p;
    bad.phase[3] = 3;
    CHECK_THROWS_WITH(text_of(bad), "particle 3 phase", "must be < the phase count (3)");
    bad = p;
    bad.radius[2] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(text_of(bad), "particle 2 radius", "finite");
  }

  // Unknown phase names: refused when mapped onto a phase table.
  {
    const auto table = bdem::bonding_topology({"aggregate", "mortar"});
    CHECK_THROWS_WITH(bdem::to_particle_store(p, table, std::vector<double>{2400.0}),
                      "phase name = steel", "unknown", "aggregate, mortar");
    CHECK_THROWS_WITH(p.phase_id("fibre"), "phase name = fibre", "unknown");
    CHECK_THROWS_WITH(bdem::bonding_topology({"aggregate", "paste"}), "phase name = mortar",
                      "unknown");
    Packing two = p;
    for (auto& r : two.radius) r = 1e-3;  // sample() has absurd radii (1e300) for the text tests
    const auto table3 = bdem::bonding_topology(two.phase_names);
    const auto particles = bdem::to_particle_store(two, table3, std::vector<double>{2650, 2200, 7850});
    CHECK(particles.size() == two.size());
    CHECK(table3.bonded(table3.pair(1, 2)) && !table3.bonded(table3.pair(0, 2)) &&
          !table3.bonded(table3.pair(0, 0)) && table3.bonded(table3.pair(0, 1)));
  }
  return check::report("test_packing_text");
}
