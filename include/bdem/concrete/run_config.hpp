#pragma once
// What a compression run of the concrete model needs (docs/RUNS.md): the
// sample (a packing file, or a preset generated from a seed), the model's
// parameters, the test settings, the outputs' schedule and the protocol.
// concrete/config_json.hpp reads it from a JSON parameter file and writes
// it back; this header has no JSON dependency.
#include <bdem/concrete.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/io/plain_spheres.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/protocol.hpp>
#include <bdem/run/run_folder.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace bdem {

struct CompressionRunConfig {
  std::string packing_file;            // empty: generate
  std::string packing_preset = "default";
  std::uint64_t packing_seed = 1;
  // A packing file without bdem's first line is read as a plain
  // x y z r [phase] list (io/plain_spheres.hpp: YADE's export/ymport
  // format) with these options (packing.scale, packing.aggregate_radius).
  PlainSpheresOptions<double> plain;
  double packing_diameter = 0, packing_height = 0;  // > 0: override the preset's cylinder
  ConcreteParameters model;
  // What the `run` keys set for the compression test (damping, strain
  // rate, time step, output interval); the drivers' strain rate default is
  // 0.1 /s.
  CompressionTestSettings run = [] {
    CompressionTestSettings t;
    t.strain_rate = 0.1;
    return t;
  }();
  bool vtk = true;
  // Checkpoints (docs/RELIABILITY.md): every this many steps (0: not by
  // steps) and every this many minutes of wall time (0: not by time); also
  // on SIGINT/SIGTERM and at a guard trip.
  long checkpoint_every = 0;
  double checkpoint_minutes = 10;
  // Guard: a particle that moves more than this fraction of its radius in
  // one step stops the run (0: off).
  double guard_max_move = 0.5;
  double eps_c = 0.0022;               // nominal strain at peak: protocol and VTK frames
  Protocol protocol;
  std::string config_text;             // the parameter file as read, for the summary
};

// The packing a run uses: read from a file, or generated from the preset.
inline Packing<double> load_packing(const CompressionRunConfig& cfg, bool verbose) {
  if (!cfg.packing_file.empty()) {
    const bool plain = !is_packing_text(cfg.packing_file);
    auto packing = plain ? read_plain_spheres<double>(cfg.packing_file, cfg.plain)
                         : read_packing_text<double>(cfg.packing_file);
    if (verbose)
      std::printf("packing: %s (%zu particles%s)\n", cfg.packing_file.c_str(), packing.size(),
                  plain ? ", a plain x y z r list" : "");
    return packing;
  }
  auto settings = cfg.packing_preset == "paper" ? paper_packing_settings<double>()
                                                : default_packing_settings<double>();
  settings.seed = cfg.packing_seed;
  if (cfg.packing_diameter > 0)
    settings.domain = DomainSpec<double>::cylinder(cfg.packing_diameter, cfg.packing_height);
  const auto t0 = std::chrono::steady_clock::now();
  auto packing = generate_packing(settings);
  if (verbose)
    std::printf("packing: generated the %s sample (seed %llu): %zu particles in %.1f s\n",
                cfg.packing_preset.c_str(), (unsigned long long)cfg.packing_seed, packing.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return packing;
}

// The run folder of a compression run (run/run_folder.hpp): the outputs a
// publish puts in DIR, and the restart files that stay in DIR/in_progress.
inline RunFolder compression_run_folder(const std::filesystem::path& out) {
  return RunFolder(out,
                   {"curve.csv", "cycles.csv", "crack_events.csv", "summary.json", "series.pvd", "protocol.txt",
                    "stress_strain.gp", "stress_strain.png", "vtk", "vtk.new", "vtk.old"},
                   {"run_config.json", "packing.txt", "checkpoint.bin", "checkpoint_at_failure.bin", "source.json"});
}

}  // namespace bdem
