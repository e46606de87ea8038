// Loading protocols (MODEL.md 4): the cyclic generator, the text form read
// back exactly, units and comments. Malformed files are in
// test_input_protocol.cpp; the rig following a protocol is in
// test_compression_rig.cpp.
#include <bdem/rig/protocol.hpp>

#include "check.hpp"

#include <sstream>

using bdem::Protocol;
using bdem::Segment;
using bdem::SegmentKind;

namespace {

Protocol parse(const std::string& text) {
  std::istringstream in(text);
  return Protocol::parse(in, "test");
}

void cyclic_generator() {
  const double eps_c = 0.0022;
  const std::vector<double> multiples{0.5, 1.0, 1.5, 2.0};
  const Protocol p = Protocol::cyclic(eps_c, multiples, 0.5e6);
  // load, unload, load, unload, load, unload, load: the last is not unloaded.
  CHECK(p.segments.size() == 2 * multiples.size() - 1);
  for (std::size_t k = 0; k < multiples.size(); ++k) {
    const Segment& load = p.segments[2 * k];
    CHECK(load.kind == SegmentKind::load_to_strain);
    CHECK_NEAR(load.target, multiples[k] * eps_c, 1e-18);
    if (k + 1 < multiples.size()) {
      const Segment& unload = p.segments[2 * k + 1];
      CHECK(unload.kind == SegmentKind::unload_to_stress);
      CHECK(unload.target == 0.5e6);
    }
  }
  CHECK(p.segments.back().kind == SegmentKind::load_to_strain);

  // One multiple is a monotonic test.
  const Protocol one = Protocol::cyclic(eps_c, {3.0}, 0.5e6);
  CHECK(one.segments == Protocol::monotonic(3.0 * eps_c).segments);

  // Envelope strains must grow: a repeated or falling multiple is refused.
  CHECK_THROWS_WITH(Protocol::cyclic(eps_c, {1.0, 1.0}, 0.5e6), "segment 3", "must exceed");
  CHECK_THROWS_WITH(Protocol::cyclic(eps_c, {1.0, 0.5}, 0.5e6), "segment 3", "must exceed");
  CHECK_THROWS_WITH(Protocol::cyclic(eps_c, {}, 0.5e6), "multiples", "must not be empty");
  CHECK_THROWS_WITH(Protocol::cyclic(-eps_c, {1.0}, 0.5e6), "eps_c");
  CHECK_THROWS_WITH(Protocol::cyclic(eps_c, {1.0, 2.0}, -1.0), "segment 2", "unload_to_stress");
}

void text_round_trip() {
  Protocol p = Protocol::cyclic(0.0021987654321, {0.3, 0.9, 1.7, 2.9}, 123456.789);
  p.segments.insert(p.segments.begin() + 2, {SegmentKind::hold, 0.0125});
  const Protocol back = parse(p.to_text());
  CHECK(back.segments == p.segments);  // exact: 17 significant digits
}

void units_comments_line_endings() {
  const Protocol p = parse(
      "# a cyclic test\r\n"
      "\n"
      "load_to_strain 0.001   # first envelope\r\n"
      "  unload_to_stress 0.5 MPa\n"
      "hold 2.5 s\n"
      "hold 1.5s\n"
      "load_to_strain +2e-3\n"
      "unload_to_stress 250000 Pa\n"
      "unload_to_stress 0.75MPa\n"
      "\tload_to_strain\t0.004\n");
  const std::vector<Segment> expected{
      {SegmentKind::load_to_strain, 0.001}, {SegmentKind::unload_to_stress, 0.5e6},
      {SegmentKind::hold, 2.5},             {SegmentKind::hold, 1.5},
      {SegmentKind::load_to_strain, 2e-3},  {SegmentKind::unload_to_stress, 250000},
      {SegmentKind::unload_to_stress, 0.75e6}, {SegmentKind::load_to_strain, 0.004}};
  CHECK(p.segments.size() == expected.size());
  for (std::size_t k = 0; k < expected.size() && k < p.segments.size(); ++k) {
    CHECK(p.segments[k].kind == expected[k].kind);
    CHECK_REL(p.segments[k].target, expected[k].target, 1e-15);
  }
}

void monotonic() {
  const Protocol p = Protocol::monotonic(0.0066);
  CHECK(p.segments.size() == 1);
  CHECK(p.segments[0].kind == SegmentKind::load_to_strain);
  CHECK(p.segments[0].target == 0.0066);
  CHECK_THROWS_WITH(Protocol::monotonic(0.0), "monotonic protocol", "must exceed");
  CHECK_THROWS_WITH(Protocol::monotonic(0.6), "not a concrete test");
}

// Direct tension, tension-compression and repeated cycles (Karsan & Jirsa).
void tension_and_repeats() {
  const Protocol t = Protocol::direct_tension(1e-3);
  CHECK(t.segments.size() == 1 && t.segments[0].kind == SegmentKind::pull_to_strain);
  CHECK(t.segments[0].target == 1e-3);
  CHECK(t.pulls() && !Protocol::monotonic(1e-3).pulls());
  CHECK_THROWS_WITH(Protocol::direct_tension(0.0), "direct tension protocol segment 1 (pull_to_strain)",
                    "must be > 0");
  CHECK_THROWS_WITH(Protocol::direct_tension(-1e-3), "pull_to_strain", "written positive");
  CHECK_THROWS_WITH(Protocol::direct_tension(0.7), "pull_to_strain", "not a concrete test");

  const Protocol tc = Protocol::tension_compression(3e-4, 1.1e-3);
  CHECK(tc.segments == (std::vector<Segment>{{SegmentKind::pull_to_strain, 3e-4},
                                             {SegmentKind::load_to_strain, 1.1e-3}}));
  CHECK(tc.pulls());

  const double eps_c = 0.0022;
  const Protocol r = Protocol::repeated(eps_c, 0.8, 10, 0.5e6);
  CHECK(r.segments.size() == 21);
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    CHECK(r.segments[k].kind == (k % 2 == 0 ? SegmentKind::load_to_strain : SegmentKind::unload_to_stress));
    CHECK(r.segments[k].target == (k % 2 == 0 ? 0.8 * eps_c : 0.5e6));
  }
  CHECK(!r.pulls());
  CHECK_THROWS_WITH(Protocol::repeated(eps_c, 0.8, 0, 0.5e6), "repeated protocol cycles", "[1, 10000]");
  CHECK_THROWS_WITH(Protocol::repeated(eps_c, -0.8, 3, 0.5e6), "repeated protocol multiple");
  CHECK_THROWS_WITH(Protocol::repeated(eps_c, 0.8, 3, -1.0), "segment 2", "unload_to_stress");

  // The text form: equal load targets repeat a cycle; pulls take no unit
  // and a positive tensile strain; all read back exactly.
  const Protocol back = parse(r.to_text());
  CHECK(back.segments == r.segments);
  const Protocol mixed = parse(
      "pull_to_strain 2e-4   # crack the sample\n"
      "load_to_strain 0.001\n"
      "unload_to_stress 0.5 MPa\n"
      "load_to_strain 0.001  # the same strain again\n"
      "pull_to_strain +1e-4\n");
  CHECK(mixed.segments == (std::vector<Segment>{{SegmentKind::pull_to_strain, 2e-4},
                                                {SegmentKind::load_to_strain, 0.001},
                                                {SegmentKind::unload_to_stress, 0.5e6},
                                                {SegmentKind::load_to_strain, 0.001},
                                                {SegmentKind::pull_to_strain, 1e-4}}));
  CHECK(parse(mixed.to_text()).segments == mixed.segments);
  CHECK_THROWS_WITH(parse("pull_to_strain -2e-4\n"), "test:1: segment 1 (pull_to_strain) = -0.0002",
                    "must be > 0", "written positive");
  CHECK_THROWS_WITH(parse("load_to_strain 1e-3\npull_to_strain 0\n"), "test:2:", "(pull_to_strain) = 0",
                    "must be > 0");
  CHECK_THROWS_WITH(parse("pull_to_strain 0.6\n"), "test:1:", "above 0.5");
  CHECK_THROWS_WITH(parse("pull_to_strain 1e-4 MPa\n"), "test:1:", "unit 'MPa' not allowed for pull_to_strain");
  CHECK_THROWS_WITH(parse("pull_to_strain\n"), "test:1:", "expected a number after 'pull_to_strain'");
  CHECK_THROWS_WITH(parse("pull_to_strain 1e-4 s\n"), "test:1:", "unit 's' not allowed", "strain: none");
  CHECK_THROWS_WITH(parse("pull_to_strain 1e-4 5e-4\n"), "test:1:", "unit '5e-4' not allowed");
  CHECK_THROWS_WITH(parse("pull_to_stress 1e6\n"), "test:1:", "unknown segment 'pull_to_stress'",
                    "pull_to_strain <tensile strain>");
  // A repeat is an equal target, never a lower one; the first must exceed 0.
  CHECK_THROWS_WITH(parse("load_to_strain 0.002\nunload_to_stress 0\nload_to_strain 0.001\n"), "test:3:",
                    "must exceed the previous one (0.002) or equal it");
  CHECK_THROWS_WITH(parse("pull_to_strain 1e-4\nload_to_strain 0\n"), "test:2:",
                    "must exceed the previous one (0)");
  // An envelope test (cyclic) may not repeat.
  CHECK_THROWS_WITH(Protocol::cyclic(eps_c, {1.0, 1.0}, 0.5e6), "segment 3", "must exceed");
}

}  // namespace

int main() {
  cyclic_generator();
  text_round_trip();
  units_comments_line_endings();
  monotonic();
  tension_and_repeats();
  return check::report("test_protocol");
}
