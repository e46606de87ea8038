// CSV output (io/csv.hpp): a written table reads back to the same numbers
// (10 significant digits, integers exact), append mode continues a file
// and refuses a different header or a cut-off row, and the reader's errors
// name file, line and column.
#include "check.hpp"

#include <bdem/io/csv.hpp>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using namespace bdem;
namespace fs = std::filesystem;

static fs::path dir() {
  static const fs::path d = [] {
    fs::path p = fs::current_path() / "test_csv_files";
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

static std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// CHECK_THROWS_WITH takes parts of one type; these C strings stay alive
// to the end of the test (a temporary std::string would not).
static const char* kept(std::string s) {
  static std::deque<std::string> keep;  // stable addresses
  keep.push_back(std::move(s));
  return keep.back().c_str();
}

static void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

static void round_trip() {
  const fs::path p = dir() / "curve.csv";
  const std::uint64_t big_step = (std::uint64_t(1) << 53) - 1;
  {
    CsvWriter w(p, {"step", "strain", "stress_MPa", "broken"},
                {.append = false, .flush_each_row = true, .comments = {"mass_scaling = 1", "seed 7"}});
    w.row({std::uint64_t(0), 0.0, 0.0, 0});
    w.row({std::uint64_t(1000), 1.2345678901234e-4, -3.25e6, std::int64_t(-5)});
    w.row({big_step, 0.1f, 1e300, 17u});
    const std::vector<double> v{4, 5.5, 6, 7};
    w.row(std::span<const double>(v));
    CHECK(w.rows_written() == 4);
    w.close();
  }
  const std::string text = slurp(p);
  std::printf("curve.csv:\n%s", text.c_str());
  CHECK(check::contains(text, "# mass_scaling = 1\n# seed 7\nstep,strain,stress_MPa,broken\n"));
  CHECK(check::contains(text, "1000,0.00012345678"));  // %.10g: 10 digits, no more
  CHECK(!check::contains(text, "0.000123456789012"));

  const CsvTable t = read_csv(p);
  CHECK(t.rows() == 4);
  CHECK(t.columns().size() == 4);
  CHECK(t.comments().size() == 2 && t.comments()[0] == "mass_scaling = 1");
  CHECK(t.has("strain") && !t.has("Strain"));
  CHECK(t.column("step")[1] == 1000);
  CHECK(t.column("step")[2] == double(big_step));  // integers are exact
  CHECK_REL(t.column("strain")[1], 1.2345678901234e-4, 5e-10);
  CHECK(t.column("stress_MPa")[1] == -3.25e6);
  CHECK(t.column("stress_MPa")[2] == 1e300);
  CHECK(t.column("broken")[1] == -5);
  CHECK_REL(t.column("strain")[2], double(0.1f), 5e-10);
  CHECK(t.column("strain")[3] == 5.5);
}

static void append_mode() {
  const fs::path p = dir() / "cycles.csv";
  {
    CsvWriter w(p, {"cycle", "eps_un"}, {.comments = {"first run"}});
    w.row({1, 0.001});
    w.row({2, 0.002});
  }
  {
    // A restart continues the table: no second header, no second comment.
    CsvWriter w(p, {"cycle", "eps_un"}, {.append = true, .comments = {"first run"}});
    w.comment("restart at cycle 3");
    w.row({3, 0.003});
  }
  const std::string text = slurp(p);
  std::printf("cycles.csv:\n%s", text.c_str());
  CHECK(text == "# first run\ncycle,eps_un\n1,0.001\n2,0.002\n# restart at cycle 3\n3,0.003\n");
  const CsvTable t = read_csv(p);
  CHECK(t.rows() == 3);
  CHECK(t.column("cycle")[2] == 3);
  CHECK(t.comments().size() == 2);

  // Append to a missing file starts it (with the header).
  const fs::path fresh = dir() / "fresh.csv";
  { CsvWriter(fresh, {"a"}, {.append = true}).row({1.5}); }
  CHECK(slurp(fresh) == "a\n1.5\n");

  // Without append, the file is started again.
  { CsvWriter(p, {"cycle", "eps_un"}).row({9, 0.5}); }
  CHECK(slurp(p) == "cycle,eps_un\n9,0.5\n");

  // A different header is refused, and the file is left alone.
  CHECK_THROWS_WITH(CsvWriter(p, {"cycle", "eps_p"}, {.append = true}), kept(p.string()),
                    "cycle,eps_un", "cycle,eps_p");
  CHECK(slurp(p) == "cycle,eps_un\n9,0.5\n");
  // A row cut off by a crash is not continued.
  write_text(p, "cycle,eps_un\n9,0.5\n10,0.");
  CHECK_THROWS_WITH(CsvWriter(p, {"cycle", "eps_un"}, {.append = true}), kept(p.string()), "incomplete");
}

static void writer_errors() {
  const fs::path p = dir() / "bad.csv";
  CHECK_THROWS_WITH(CsvWriter(p, {}), kept(p.string()), "column count");
  CHECK_THROWS_WITH(CsvWriter(p, {"a", "b,c"}), kept(p.string()), "column 2", "b,c");
  CHECK_THROWS_WITH(CsvWriter(p, {"a", "a"}), kept(p.string()), "twice");
  CsvWriter w(p, {"a", "b"});
  CHECK_THROWS_WITH(w.row({1.0}), kept(p.string()), "row 1", "column count 2");
  const fs::path missing_dir = dir() / "no_such_dir" / "x.csv";
  CHECK_THROWS_WITH(CsvWriter(missing_dir, {"a"}), kept(missing_dir.string()), "cannot open");
}

static void reader_errors() {
  const fs::path p = dir() / "input.csv";
  write_text(p, "# comment\nstep,strain,stress\n1,0.5,2\n\n2,abc,3\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string() + ":5"), "column 2", "'strain'", "'abc'", "not a number");

  write_text(p, "step,strain\r\n1,0.5\r\n2,1e-3\r\n");  // CRLF from a spreadsheet
  const CsvTable t = read_csv(p);
  CHECK(t.rows() == 2);
  CHECK(t.column("strain")[1] == 1e-3);
  CHECK_THROWS_WITH(t.column("stress"), kept(p.string()), "no column 'stress'", "step,strain");

  write_text(p, "a,b\n1,2\n3\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string() + ":3"), "1 values", "2 columns");
  write_text(p, "a,b\n1,\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string() + ":2"), "column 2 'b'", "not a number");
  write_text(p, "a,b\n1,2.5x\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string() + ":2"), "'2.5x'");
  write_text(p, "a,,c\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string() + ":1"), "column 2", "no name");
  write_text(p, "# only a comment\n");
  CHECK_THROWS_WITH(read_csv(p), kept(p.string()), "no header row");
  const fs::path missing = dir() / "missing.csv";
  CHECK_THROWS_WITH(read_csv(missing), kept(missing.string()), "cannot open");

  // What other tools write: leading '+', spaces, nan, subnormals.
  write_text(p, "a, b ,c,d\n+1, 2 ,nan,4.9e-324\n");
  const CsvTable u = read_csv(p);
  CHECK(u.column("a")[0] == 1 && u.column("b")[0] == 2);
  CHECK(std::isnan(u.column("c")[0]));
  CHECK(u.column("d")[0] == std::numeric_limits<double>::denorm_min());
}

int main() {
  round_trip();
  append_mode();
  writer_errors();
  reader_errors();
  return check::report("test_csv");
}
