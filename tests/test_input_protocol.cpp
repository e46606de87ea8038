// Malformed protocol files (bdem::Protocol::parse / read), one class per
// block: each is refused with a bdem::Error naming the file, the line and
// the expected form. What the format accepts on purpose (comments, blank
// lines, Windows line endings, units written apart or glued on) is read.
#include "check.hpp"

#include <bdem/rig/protocol.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

bdem::Protocol parse(const std::string& text, const std::string& name = "cyc.txt") {
  std::istringstream in(text);
  return bdem::Protocol::parse(in, name);
}

}  // namespace

int main() {
  using bdem::SegmentKind;
  std::puts("a valid protocol: comments, blank lines, units, CRLF");
  {
    const auto p = parse("# increasing amplitude\n\nload_to_strain 0.001\r\n"
                         "unload_to_stress 0.5 MPa   # to half a MPa\n"
                         "hold 2 s\nload_to_strain 2e-3\nunload_to_stress 1e5Pa\n"
                         "load_to_strain +0.003\n");
    CHECK(p.segments.size() == 6);
    CHECK(p.segments[1].kind == SegmentKind::unload_to_stress && p.segments[1].target == 0.5e6);
    CHECK(p.segments[2].kind == SegmentKind::hold && p.segments[2].target == 2);
    CHECK(p.segments[4].target == 1e5);
    CHECK(p.segments[5].target == 0.003);
    CHECK(parse(p.to_text()).segments == p.segments);  // the text form reads back exactly
  }
  std::puts("missing file, directory");
  {
    CHECK_THROWS_WITH(bdem::Protocol::read("no_such_dir/cyc.txt"), "protocol file no_such_dir/cyc.txt",
                      "cannot be opened");
    std::filesystem::create_directories("test_input_protocol.d");
    CHECK_THROWS_WITH(bdem::Protocol::read("test_input_protocol.d"), "test_input_protocol.d",
                      "is a directory");
    std::filesystem::remove_all("test_input_protocol.d");
  }
  std::puts("empty protocol: empty file, only comments");
  {
    CHECK_THROWS_WITH(parse(""), "cyc.txt: no segments (empty file)",
                      "expected '<segment> <value> [unit]'");
    CHECK_THROWS_WITH(parse("# nothing\n\n   \n"), "cyc.txt: no segments (only comments)",
                      "load_to_strain <strain>");
  }
  std::puts("unknown segment kind");
  CHECK_THROWS_WITH(parse("load_to_strain 0.001\nreload 0.002\n"), "cyc.txt:2:",
                    "unknown segment 'reload'", "unload_to_stress <stress> [Pa|MPa] or hold <seconds>");
  std::puts("missing value");
  CHECK_THROWS_WITH(parse("load_to_strain 0.001\nhold\n"), "cyc.txt:2:", "expected a number after 'hold'");
  std::puts("non-numeric value");
  CHECK_THROWS_WITH(parse("load_to_strain x0.001\n"), "cyc.txt:1:", "'x0.001' after 'load_to_strain'",
                    "is not a number");
  std::puts("NaN and infinite values");
  {
    CHECK_THROWS_WITH(parse("load_to_strain nan\n"), "cyc.txt:1:", "value 'nan'", "expected a finite number");
    CHECK_THROWS_WITH(parse("load_to_strain 0.001\nhold inf\n"), "cyc.txt:2:", "value 'inf'", "finite");
    CHECK_THROWS_WITH(parse("load_to_strain 1e999\n"), "cyc.txt:1:", "'1e999'", "not a number");
  }
  std::puts("non-monotone load strains: named by line");
  CHECK_THROWS_WITH(parse("load_to_strain 0.002\nunload_to_stress 0\n# next\nload_to_strain 0.001\n"),
                    "cyc.txt:4: segment 3 (load_to_strain) = 0.001",
                    "must exceed the previous one (0.002)");
  std::puts("negative and zero strain targets; a strain no concrete test reaches");
  {
    CHECK_THROWS_WITH(parse("load_to_strain -0.001\n"), "cyc.txt:1: segment 1 (load_to_strain) = -0.001",
                      "must exceed the previous one (0)");
    CHECK_THROWS_WITH(parse("load_to_strain 0\n"), "cyc.txt:1:", "= 0", "must exceed");
    CHECK_THROWS_WITH(parse("load_to_strain 0.75\n"), "cyc.txt:1:", "= 0.75", "above 0.5");
  }
  std::puts("negative unload stress, zero or negative hold");
  {
    CHECK_THROWS_WITH(parse("load_to_strain 0.001\nunload_to_stress -1 MPa\n"),
                      "cyc.txt:2: segment 2 (unload_to_stress) = -1000000", ">= 0");
    CHECK_THROWS_WITH(parse("load_to_strain 0.001\nhold 0\n"), "cyc.txt:2: segment 2 (hold) = 0", "> 0");
    CHECK_THROWS_WITH(parse("hold -3 s\n"), "cyc.txt:1:", "(hold) = -3", "> 0");
  }
  std::puts("unit not allowed for the segment");
  {
    CHECK_THROWS_WITH(parse("load_to_strain 0.001 MPa\n"), "cyc.txt:1:",
                      "unit 'MPa' not allowed for load_to_strain", "strain: none");
    CHECK_THROWS_WITH(parse("load_to_strain 0.001\nunload_to_stress 0.5 kPa\n"), "cyc.txt:2:",
                      "unit 'kPa'", "stress: Pa or MPa");
    CHECK_THROWS_WITH(parse("load_to_strain 0.001%\n"), "cyc.txt:1:", "unit '%'");
  }
  std::puts("trailing garbage after the value and unit");
  CHECK_THROWS_WITH(parse("load_to_strain 0.001\nunload_to_stress 0.5 MPa now\n"), "cyc.txt:2:",
                    "unexpected 'now' after the value", "expected '<segment> <value> [unit]'");
  std::puts("NUL byte in a line");
  CHECK_THROWS_WITH(parse(std::string("load_to_strain 0.001\0\n", 22)), "cyc.txt:1:", "NUL byte");
  std::puts("control characters are not echoed raw");
  CHECK_THROWS_WITH(parse("load\x1b[2J 1\n"), "cyc.txt:1:", "unknown segment 'load?[2J'");
  std::puts("a protocol file read from disk");
  {
    const std::string path = "test_input_protocol.txt";
    std::ofstream(path) << "load_to_strain 0.001\nunload_to_stress 0.5 MPa\nload_to_strain 0.0005\n";
    CHECK_THROWS_WITH(bdem::Protocol::read(path), "test_input_protocol.txt:3:", "segment 3", "0.0005");
    std::remove(path.c_str());
  }
  return check::report("test_input_protocol");
}
