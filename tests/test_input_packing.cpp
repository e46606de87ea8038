// Malformed packing text files (io/packing_text.hpp), one class per block:
// each is refused with a bdem::Error naming the source, the line and the
// expected form; the forms the reader accepts on purpose (Windows line
// endings, comments among the particles, overlapping spheres) are read.
// test_packing_text.cpp has the round trip and the first error classes.
#include "check.hpp"

#include <bdem/io/packing_text.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using Packing = bdem::Packing<double>;

const std::string header =
    "# bdem-packing-text 1\n"
    "# units: m\n"
    "# columns: x y z r phase\n"
    "# domain: cylinder diameter 0.04 height 0.08\n"
    "# phases: aggregate mortar\n"
    "# seed: 7\n";

// A valid file with the given particle lines (count filled in).
std::string file_with(const std::string& body, int count) {
  return header + "# particles: " + std::to_string(count) + "\n" + body;
}
const std::string two = "0 0 0.01 0.002 0\n0.004 0 0.01 0.001 1\n";

Packing read(const std::string& text, const std::string& name = "p.txt") {
  std::istringstream in(text);
  return bdem::read_packing_text<double>(in, name);
}

}  // namespace

int main() {
  CHECK(read(file_with(two, 2)).size() == 2);

  std::puts("missing file");
  CHECK_THROWS_WITH(bdem::read_packing_text<double>(std::string("no_such_dir/p.txt")),
                    "no_such_dir/p.txt", "cannot open for reading", "no such file");
  std::puts("a directory instead of a file");
  {
    std::filesystem::create_directories("test_input_packing.d");
    CHECK_THROWS_WITH(bdem::read_packing_text<double>(std::string("test_input_packing.d")),
                      "test_input_packing.d", "is a directory", "expected a packing text file");
    std::filesystem::remove_all("test_input_packing.d");
  }
  std::puts("empty file, and a header that stops before the particle count");
  {
    CHECK_THROWS_WITH(read(""), "p.txt", "empty", "expected a bdem packing text file");
    CHECK_THROWS_WITH(read(header), "p.txt:7:", "end of file before the '# particles: N' header line");
  }
  std::puts("no particles and a header field missing (found by fuzz_packing_text: was read, then not writable)");
  {
    std::string h = header;
    h.erase(h.find("# domain:"), h.find("# phases:") - h.find("# domain:"));
    CHECK_THROWS_WITH(read(h + "# particles: 0\n"), "p.txt:7:", "end of file before the '# domain: ...' header line");
    h = header;
    h.erase(h.find("# units:"), h.find("# columns:") - h.find("# units:"));
    CHECK_THROWS_WITH(read(h + "# particles: 0\n"), "p.txt:7:", "before the '# units: m' header line");
    CHECK(read(header + "# particles: 0\n").size() == 0);
  }
  std::puts("too few columns, too many (trailing garbage), comma separated");
  {
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002\n", 1)), "p.txt:8:",
                      "expected 5 columns 'x y z r phase', found 4");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 0 # first\n", 1)), "p.txt:8:",
                      "found 7", "'0 0 0.01 0.002 0 # first'");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 0x\n", 1)), "p.txt:8:", "column 5 (phase)",
                      "'0x'", "expected a phase index 0..1");
  }
  std::puts("non-numeric field; number with trailing letters; doubled sign");
  {
    CHECK_THROWS_WITH(read(file_with("0 zero 0.01 0.002 0\n", 1)), "p.txt:8:", "column 2 (y)",
                      "'zero'", "expected a finite number");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01m 0.002 0\n", 1)), "p.txt:8:", "column 3 (z)", "'0.01m'");
    CHECK_THROWS_WITH(read(file_with("+-1 0 0.01 0.002 0\n", 1)), "p.txt:8:", "column 1 (x)", "'+-1'");
  }
  std::puts("zero and negative radius");
  {
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0 0\n", 1)), "p.txt:8:", "column 4 (r) = '0'",
                      "expected a radius > 0");
    CHECK_THROWS_WITH(read(file_with(two + "0 0.01 0.01 -1e-3 1\n", 3)), "p.txt:10:",
                      "column 4 (r) = '-1e-3'", "> 0");
  }
  std::puts("NaN, infinity, overflow");
  {
    CHECK_THROWS_WITH(read(file_with("nan 0 0.01 0.002 0\n", 1)), "p.txt:8:", "column 1 (x) = 'nan'",
                      "expected a finite number");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 inf 0\n", 1)), "p.txt:8:", "column 4 (r) = 'inf'",
                      "finite");
    CHECK_THROWS_WITH(read(file_with("0 -infinity 0.01 0.002 0\n", 1)), "p.txt:8:", "column 2 (y)");
    CHECK_THROWS_WITH(read(file_with("0 0 1e400 0.002 0\n", 1)), "p.txt:8:", "column 3 (z) = '1e400'",
                      "expected a finite number");
    CHECK_THROWS_WITH(read(header + "# domain: cylinder diameter nan height 0.08\n"), "p.txt:7:",
                      "given twice");
    std::string bad_domain = header;
    bad_domain.replace(bad_domain.find("0.04"), 4, "inf");
    CHECK_THROWS_WITH(read(bad_domain + "# particles: 0\n"), "p.txt:4:",
                      "domain parameter 'diameter' = 'inf'", "expected a finite number");
  }
  std::puts("unknown phase: index outside the phase list, negative, not an index");
  {
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 2\n", 1)), "p.txt:8:", "column 5 (phase) = 2",
                      "expected a phase index 0..1", "lists 2");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 -1\n", 1)), "p.txt:8:", "'-1'", "phase index");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 1.0\n", 1)), "p.txt:8:", "'1.0'", "phase index");
  }
  std::puts("two particles with the same centre (overlap alone is allowed)");
  {
    CHECK_THROWS_WITH(read(file_with(two + "# a remark\n0 0 0.01 0.001 1\n", 3)), "p.txt:11:",
                      "particle 3 has the same centre as particle 1 (line 8)",
                      "expected distinct centres");
    CHECK_THROWS_WITH(read(file_with("0 0 0.01 0.002 0\n-0 0 0.01 0.002 0\n", 2)), "p.txt:9:",
                      "same centre");
    CHECK(read(file_with("0 0 0.01 0.002 0\n0.001 0 0.01 0.002 1\n", 2)).size() == 2);  // overlapping
  }
  std::puts("more particle lines than declared: refused at the first extra line");
  CHECK_THROWS_WITH(read(file_with(two + "0 0.01 0.01 0.001 1\n", 2)), "p.txt:10:",
                    "particle line 3 but '# particles: 2' on line 7", "expected 2 particle lines");
  std::puts("a huge declared count is refused by the count check, not by memory");
  CHECK_THROWS_WITH(read(file_with(two, 0).replace(header.size(), 14, "# particles: 18446744073709551615")),
                    "p.txt:7:", "particles '18446744073709551615'", "expected the particle count");
  CHECK_THROWS_WITH(read(file_with(two, 0).replace(header.size(), 14, "# particles: 4611686018427387903")),
                    "p.txt:7:", "'# particles: 4611686018427387903' but the file has 2 particle lines");
  std::puts("a header field given twice");
  {
    CHECK_THROWS_WITH(read(header + "# units: m\n"), "p.txt:7:", "'# units:' is given twice (first on line 2)");
    CHECK_THROWS_WITH(read(header + "# phases: steel\n"), "p.txt:7:", "'# phases:' is given twice");
    CHECK_THROWS_WITH(read(file_with("", 0) + "# particles: 0\n"), "p.txt:8:",
                      "'# particles:' is given twice");
  }
  std::puts("header: a format version that is not a small integer (was undefined behaviour)");
  {
    std::string v = file_with(two, 2);
    CHECK_THROWS_WITH(read(v.replace(20, 1, "1e300")), "p.txt:1:", "format version 1e300 is not supported");
    v = file_with(two, 2);
    CHECK_THROWS_WITH(read(v.replace(20, 1, "1.5")), "p.txt:1:", "format version '1.5' is not an integer");
  }
  std::puts("names the writer could not write back: '#' in a phase or setting name");
  {
    std::string h = header;
    h.replace(h.find("mortar"), 6, "mor#tar");
    CHECK_THROWS_WITH(read(h), "p.txt:5:", "phases: name 'mor#tar'", "without '#'");
    CHECK_THROWS_WITH(read(header + "# setting: a#b 1\n"), "p.txt:7:", "setting name 'a#b'");
    CHECK_THROWS_WITH(read(header + "# seed: 18446744073709551616\n"), "p.txt:7:", "given twice");
  }
  std::puts("Windows line endings are read; a stray carriage return, NUL or BOM is refused");
  {
    std::string crlf;
    for (char ch : file_with(two, 2)) {
      if (ch == '\n') crlf += '\r';
      crlf += ch;
    }
    CHECK(read(crlf) == read(file_with(two, 2)));
    CHECK_THROWS_WITH(read(file_with("0 0 0.01\r0.002 0\n", 1)), "p.txt:8:", "carriage return");
    CHECK_THROWS_WITH(read(file_with(std::string("0 0 0.01 0.002 0\0\n", 18), 1)), "p.txt:8:", "NUL byte");
    CHECK_THROWS_WITH(read("\xEF\xBB\xBF" + file_with(two, 2)), "p.txt:1:", "byte order mark");
    CHECK_THROWS_WITH(read(file_with(two, 2) + "\n"), "p.txt:10:", "blank line");
    // No newline after the last line: read.
    const std::string t = file_with(two, 2);
    CHECK(read(t.substr(0, t.size() - 1)).size() == 2);
  }
  std::puts("more phase names than a phase id holds");
  {
    std::string names;
    for (int k = 0; k < 65537; ++k) names += " p" + std::to_string(k);
    std::string h = header;
    h.replace(h.find("# phases: aggregate mortar"), 26, "# phases:" + names);
    CHECK_THROWS_WITH(read(h), "p.txt:5:", "65537 names", "at most 65536");
  }
  std::puts("the shipped default packing reads (distinct centres, all checks)");
  {
    const std::string path =
        (std::filesystem::path(__FILE__).parent_path() / ".." / "examples" / "data" / "default_packing.txt")
            .string();
    if (std::filesystem::exists(path)) {
      const auto p = bdem::read_packing_text<double>(path);
      CHECK(p.size() > 1000);
      std::printf("  %s: %zu particles\n", path.c_str(), p.size());
    }
  }
  return check::report("test_input_packing");
}
