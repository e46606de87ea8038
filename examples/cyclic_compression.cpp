// Cyclic compression of a concrete cylinder (the main job): loaded to
// increasing envelope strains, unloaded to sigma_min, reloaded, well past
// the peak (MODEL.md 4). See --help and examples/configs/. With
// BDEM_MONOTONIC defined it is monotonic_compression (the calibration test,
// MODEL.md 6): examples/monotonic_compression.cpp.
//
// How to run a test with the library, in six steps: the parameters, the
// sample, the run folder, the run, the analysis, the publish. The run
// layer (include/bdem/run/, docs/RUNS.md) does what every long run needs:
// checkpoints, Ctrl-C, --resume DIR after a stop or a kill with identical
// outputs, the progress line, the VTK frames, and a publish that leaves
// DIR with the old outputs or the new ones, never a mix.
#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/options.hpp>
#include <bdem/concrete/run_config.hpp>
#include <bdem/concrete/sample_counts.hpp>
#include <bdem/concrete/summary_json.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/run/compression_run.hpp>
#include <bdem/run/driver.hpp>
#include <bdem/run/plot.hpp>
#include <bdem/run/run_folder.hpp>
#include <bdem/run/stop.hpp>
#include <bdem/run/summary.hpp>

#include <chrono>
#include <cstdio>
#include <string>

namespace {

// The protocol without a parameter file, the shipped file, the names.
#if defined(BDEM_MONOTONIC)
const bool cyclic = false;
#define BDEM_DRIVER_KIND "monotonic"
#define BDEM_DRIVER_TITLE "Monotonic"
#else
const bool cyclic = true;
#define BDEM_DRIVER_KIND "cyclic"
#define BDEM_DRIVER_TITLE "Cyclic"
#endif

int run(int argc, char** argv) {
  const auto start = std::chrono::steady_clock::now();

  // 1. The parameters: the command line, then the parameter file (--config,
  //    else the shipped one; a resumed run: the one stored in its folder).
  const bdem::CompressionOptions opt = bdem::parse_compression_options(argc, argv, cyclic);
  const bool resuming = !opt.resume.empty();
  const bdem::RunFolder folder = bdem::compression_run_folder(opt.out);
  folder.open();  // completes a publish a kill stopped; refuses a folder that is not a run's
  bdem::CompressionOptions read = opt;
  if (resuming) read.config = folder.stored("run_config.json").string();
  const bdem::config::Json source = resuming ? bdem::stored_compression_source(folder) : bdem::config::Json();
#if defined(BDEM_EXAMPLES_CONFIG_DIR)
  const std::string shipped = BDEM_EXAMPLES_CONFIG_DIR "/" BDEM_DRIVER_KIND "_default.json";
#else
  const std::string shipped;
#endif
  std::string config_file;
  const bdem::CompressionRunConfig cfg = bdem::compression_run_config(read, cyclic, shipped, &config_file);
  const int threads = bdem::use_threads(opt.threads);

  // 2. The sample: read or generate the packing, bond it (Eq. 1) and put
  //    it between the platens (every input is checked before DIR is touched).
  const auto packing = bdem::load_packing(cfg, true);
  bdem::config::Json sample = bdem::sample_json(cfg, packing);
  if (resuming && source.contains("sample")) sample = source.at("sample");  // the run's own
  std::printf("sample source: %s\n", bdem::sample_line(sample).c_str());
  auto test = bdem::make_concrete_test(packing, cfg.model, cfg.protocol, cfg.run);

  // 3. The run: a fresh one stores its inputs in DIR/in_progress; a
  //    resumed one loads its last checkpoint there.
  const std::string stored = bdem::stored_config_json(cfg).dump(2) + "\n";
  const bdem::CompressionRunSettings settings{.output_every = cfg.run.output_every,
                                              .vtk = cfg.vtk,
                                              .eps_c = cfg.eps_c,
                                              .guard_max_move = cfg.guard_max_move,
                                              .checkpoint_every = std::uint64_t(cfg.checkpoint_every),
                                              .checkpoint_minutes = cfg.checkpoint_minutes};
  bdem::CompressionRun run(test, folder, settings, stored, start);
  const bool restored = resuming && run.restore(folder.work() / "run_config.json");
  const double dt = test.sim->time_step();
  const auto counts = bdem::count_concrete_sample(*test.sim, cfg.model.caps);
  bdem::print_concrete_sample(counts, run.state().bonds0, restored, test.rig->height0(), test.rig->area0(),
                              cfg.model.caps);
  std::printf("run: dt %.3g s (safety %.2g, mass scaling %.3g), strain rate %.3g /s (reversal ramp %.3g), "
              "damping %.2g, %d thread(s), %zu protocol segments\n",
              dt, cfg.run.time_step_safety, cfg.run.mass_scaling, cfg.run.strain_rate, cfg.run.reversal_strain,
              cfg.run.damping, threads, cfg.protocol.segments.size());
  std::fflush(stdout);
  if (!resuming) {
    folder.start_fresh();
    bdem::store_compression_inputs(folder, cfg, packing, config_file, sample, stored);
  }

  // 4. Run the protocol: curve.csv, crack_events.csv and the VTK frames
  //    grow in DIR/in_progress; Ctrl-C (or SIGTERM) stops between two steps.
  bdem::stop_on_signals();
  const bool stopped = run.run(bdem::stop_requested);

  // 5. Analyse the curve: cycles.csv, summary.json, the plot.
  const auto result = bdem::analyse_compression_run(run.rows(), cfg.protocol, test.rig->height0(), cfg.eps_c);
  bdem::write_cycles_csv(folder.work() / "cycles.csv", result.cycles);
  const bdem::CompressionRunFacts facts{.program = BDEM_DRIVER_KIND "_compression",
                                        .stopped = stopped,
                                        .resumed = resuming,
                                        .threads = threads,
                                        .wall_seconds = run.wall_seconds(),
                                        .dt = dt,
                                        .bonds0 = run.state().bonds0,
                                        .bonds_broken = test.sim->bonds().broken.size(),
                                        .steps = test.sim->step_count()};
  const auto summary = bdem::compression_summary_json(facts, cfg, test, counts, result,
                                                      bdem::stored_compression_source(folder), sample);
  bdem::write_file_atomically(folder.work() / "summary.json", summary.dump(2) + "\n");
  bdem::write_stress_strain_plot(folder.work(), BDEM_DRIVER_TITLE, BDEM_DRIVER_KIND);

  // 6. Publish: DIR's outputs are replaced at once (a stopped run keeps
  //    its work folder there, for --resume DIR).
  folder.publish(stopped);
  bdem::print_run_end(result, stopped, test.sim->step_count(), test.sim->particles().size(), facts.wall_seconds,
                      folder.out(), argv[0]);
  return stopped ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bdem::run_guarded([&] { return run(argc, argv); });
}
