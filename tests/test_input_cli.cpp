// Command lines of the compression drivers (concrete/options.hpp):
// malformed ones, one class per block, each refused with a bdem::Error
// naming the option and what was expected; and the sample a command line
// chooses over the shipped parameter file's (compression_run_config in
// concrete/config_json.hpp): --preset paper generates the paper sample
// and --packing F reads F, though the shipped file names the default
// sample's file (which --preset paper used to run instead, silently). Needs nlohmann_json (the
// driver reads JSON); without it: skipped (exit 77).
#if __has_include(<nlohmann/json.hpp>)
#include "check.hpp"

#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/options.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

bdem::CompressionOptions parse(std::vector<std::string> args) {
  args.insert(args.begin(), "cyclic_compression");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return bdem::parse_compression_options(int(args.size()), argv.data(), true);
}

}  // namespace

int main() {
  std::puts("a valid command line");
  {
    const auto o = parse({"--config", "c.json", "--out", "o", "--threads", "2", "--packing", "p.txt"});
    CHECK(o.config == "c.json" && o.out == "o" && o.threads == 2 && o.packing == "p.txt" && !o.paper);
    const auto q = parse({"--config", "c.json", "--preset", "paper"});
    CHECK(q.config == "c.json" && q.packing.empty() && q.paper);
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
  std::puts("--preset other than paper; --preset paper with --packing");
  CHECK_THROWS_WITH(parse({"--preset", "huge"}), "option --preset = huge", "expected 'paper'");
  CHECK_THROWS_WITH(parse({"--packing", "p.txt", "--preset", "paper"}), "--packing p.txt", "--preset paper",
                    "give one of them");

  std::puts("the sample chosen on the command line wins over the shipped parameter file's");
  {
    const auto configs = std::filesystem::path(__FILE__).parent_path() / ".." / "examples" / "configs";
    for (const char* name : {"cyclic_default.json", "monotonic_default.json"}) {
      const std::string shipped = (configs / name).string();
      std::printf("  %s\n", shipped.c_str());
      const bool cyclic = name[0] == 'c';
      // The shipped file alone: its own sample file, the default sample.
      const auto plain =
          bdem::compression_run_config(parse({"--config", shipped}), cyclic, "", nullptr, false);
      CHECK(plain.packing_file.ends_with("default_packing.txt"));
      // --preset paper: generated from the paper preset, no file.
      std::string used;
      const auto paper = bdem::compression_run_config(parse({"--config", shipped, "--preset", "paper"}),
                                                      cyclic, "", &used, false);
      CHECK(paper.packing_file.empty());
      CHECK(paper.packing_preset == "paper");
      CHECK(paper.packing_diameter == 0 && paper.packing_height == 0);
      CHECK(used == shipped);
      // The rest of the parameter file still applies.
      CHECK(paper.model.mortar.sigma_t == plain.model.mortar.sigma_t);
      CHECK(paper.run.strain_rate == plain.run.strain_rate);
      // --packing F: F.
      const auto file = bdem::compression_run_config(parse({"--config", shipped, "--packing", "mine.txt"}),
                                                     cyclic, "", nullptr, false);
      CHECK(file.packing_file == "mine.txt");
    }
  }
  std::puts("the sample line and summary entry name the source, the count and the size");
  {
    bdem::Packing<double> p;
    p.domain = bdem::DomainSpec<double>::cylinder(0.1, 0.2);
    p.phase_names = {"aggregate", "mortar"};
    p.position.assign(3, bdem::Vec3<double>::Zero());
    p.radius.assign(3, 1e-3);
    p.phase = {0, 1, 1};
    bdem::CompressionRunConfig c;
    c.packing_preset = "paper";
    const auto j = bdem::sample_json(c, p);
    CHECK(j.at("source") == "preset" && j.at("preset") == "paper" && j.at("seed") == 1);
    CHECK(j.at("particles") == 3 && j.at("particles_aggregate") == 1 && j.at("particles_mortar") == 2);
    CHECK(j.at("domain").at("kind") == "cylinder" && j.at("domain").at("diameter") == 0.1);
    const std::string line = bdem::sample_line(j);
    std::printf("  %s\n", line.c_str());
    CHECK(line == "preset paper (generated, seed 1), 3 particles, cylinder diameter 100 mm height 200 mm");
    c.packing_file = "s.txt";
    CHECK(bdem::sample_line(bdem::sample_json(c, p)).starts_with("file s.txt, 3 particles"));
  }
  return check::report("test_input_cli");
}
#else
#include <cstdio>
int main() {
  std::puts("test_input_cli: nlohmann_json not found, skipped");
  return 77;
}
#endif
