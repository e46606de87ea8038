#pragma once
// The command line of the compression drivers (cyclic_compression,
// monotonic_compression): --config --out --threads --packing --preset
// paper --resume --help. Every malformed option is a bdem::Error naming
// the option and what was expected.
#include <bdem/concrete/run_config.hpp>
#include <bdem/core/error.hpp>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace bdem {

struct CompressionOptions {
  std::string config, out = "out", packing;
  int threads = 0;
  bool paper = false;
  std::string resume;  // --resume DIR: continue the run stopped in DIR
  bool out_given = false;
};

inline void compression_usage(const char* program, bool cyclic) {
  std::printf(
      "usage: %s [--config FILE.json] [--out DIR] [--threads N] [--packing FILE] [--preset paper]\n"
      "       %s --resume DIR [--threads N]\n"
      "  Runs a %s compression test of a concrete cylinder between rigid platens.\n"
      "  --config   parameter file (JSON); default: examples/configs/%s_default.json\n"
      "  --out      output folder (default: out); the run works in DIR/in_progress and\n"
      "             replaces the outputs in DIR only when it ends or is stopped\n"
      "  --threads  OpenMP threads (default: all)\n"
      "  --packing  packing file (overrides the parameter file's sample)\n"
      "  --preset paper  the full-size 100 x 200 mm sample, generated (overrides the parameter\n"
      "             file's sample; hours of run time)\n"
      "  --resume   continue the run stopped (Ctrl-C, kill, crash) in DIR from its last\n"
      "             checkpoint, with the configuration stored there\n",
      program, program, cyclic ? "cyclic" : "monotonic", cyclic ? "cyclic" : "monotonic");
}

// --help prints the usage and exits.
inline CompressionOptions parse_compression_options(int argc, char** argv, bool cyclic) {
  CompressionOptions o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw Error("option " + a + ": expected a value after it");
      return argv[++k];
    };
    if (a == "--config") o.config = value();
    else if (a == "--out") {
      o.out = value();
      o.out_given = true;
    } else if (a == "--packing") o.packing = value();
    else if (a == "--resume") o.resume = value();
    else if (a == "--threads") {
      const std::string v = value();
      const auto res = std::from_chars(v.data(), v.data() + v.size(), o.threads);
      if (res.ec != std::errc() || res.ptr != v.data() + v.size() || o.threads < 1)
        throw Error("option --threads = " + v + ": expected an integer >= 1");
    } else if (a == "--preset") {
      const std::string v = value();
      if (v != "paper") throw Error("option --preset = " + v + ": expected 'paper'");
      o.paper = true;
    } else if (a == "--help" || a == "-h") {
      compression_usage(argv[0], cyclic);
      std::exit(0);
    } else {
      throw Error("unknown option '" + a + "' (see --help)");
    }
  }
  if (!o.packing.empty() && o.paper)
    throw Error("options --packing " + o.packing + " and --preset paper: each chooses the sample; give one of them");
  if (!o.resume.empty()) {
    if (!o.config.empty() || !o.packing.empty() || o.paper)
      throw Error("option --resume " + o.resume +
                  ": continues with the configuration stored in the run folder; drop "
                  "--config, --packing and --preset");
    if (o.out_given && std::filesystem::path(o.out) != std::filesystem::path(o.resume))
      throw Error("option --resume " + o.resume + ": the outputs stay in that folder; drop --out " + o.out);
    o.out = o.resume;
  }
  return o;
}

// The command line's choice of sample over the parameter file's: --packing
// FILE reads FILE; --preset paper generates the paper sample, dropping the
// parameter file's packing file and cylinder override (the shipped
// parameter files name the default sample's file, which would otherwise
// be run instead).
inline void apply_sample_options(const CompressionOptions& o, CompressionRunConfig& c) {
  if (!o.packing.empty()) c.packing_file = o.packing;
  if (o.paper) {
    c.packing_file.clear();
    c.packing_preset = "paper";
    c.packing_diameter = c.packing_height = 0;
  }
}

}  // namespace bdem
