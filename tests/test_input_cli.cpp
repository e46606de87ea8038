// Malformed command lines of the compression drivers (parse_options in
// examples/compression_driver.hpp), one class per block: each is refused
// with a bdem::Error naming the option and what was expected. Needs
// nlohmann_json (the driver reads JSON); without it: skipped (exit 77).
#if __has_include(<nlohmann/json.hpp>)
#include "check.hpp"

#include "../examples/compression_driver.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace {

driver::Options parse(std::vector<std::string> args) {
  args.insert(args.begin(), "cyclic_compression");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return driver::parse_options(int(args.size()), argv.data(), true);
}

}  // namespace

int main() {
  std::puts("a valid command line");
  {
    const auto o = parse({"--config", "c.json", "--out", "o", "--threads", "2", "--packing", "p.txt",
                          "--preset", "paper"});
    CHECK(o.config == "c.json" && o.out == "o" && o.threads == 2 && o.packing == "p.txt" && o.paper);
  }
  std::puts("unknown option, and a stray argument");
  {
    CHECK_THROWS_WITH(parse({"--confg", "c.json"}), "unknown option '--confg'", "see --help");
    CHECK_THROWS_WITH(parse({"c.json"}), "unknown option 'c.json'");
  }
  std::puts("missing value after an option");
  {
    CHECK_THROWS_WITH(parse({"--out", "o", "--config"}), "option --config", "expected a value after it");
    CHECK_THROWS_WITH(parse({"--threads"}), "option --threads", "expected a value");
  }
  std::puts("non-numeric, zero, negative and out-of-range --threads");
  {
    CHECK_THROWS_WITH(parse({"--threads", "two"}), "option --threads = two", "expected an integer >= 1");
    CHECK_THROWS_WITH(parse({"--threads", "0"}), "--threads = 0", ">= 1");
    CHECK_THROWS_WITH(parse({"--threads", "-4"}), "--threads = -4", ">= 1");
    CHECK_THROWS_WITH(parse({"--threads", "99999999999"}), "--threads = 99999999999", "integer");
  }
  std::puts("--preset other than paper");
  CHECK_THROWS_WITH(parse({"--preset", "huge"}), "option --preset = huge", "expected 'paper'");
  return check::report("test_input_cli");
}
#else
#include <cstdio>
int main() {
  std::puts("test_input_cli: nlohmann_json not found, skipped");
  return 77;
}
#endif
