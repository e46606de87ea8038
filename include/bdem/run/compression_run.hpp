#pragma once
// A compression test run through its protocol with everything a long run
// needs (docs/RUNS.md): the outputs written as it goes in the run's work
// folder (curve.csv, crack_events.csv, VTK frames with series.pvd),
// checkpoints on a schedule, a stop between two steps on request, the
// numerical guard, the progress line, and --resume: a continued run writes
// the same outputs, byte for byte, as one never stopped
// (docs/RELIABILITY.md).
//
//   bdem::CompressionRun run(test, folder, settings, stored_config);
//   if (resuming) run.restore(folder.work() / "run_config.json");
//   const bool stopped = run.run(bdem::stop_requested);
//   // run.rows(): the curve; then cycles.csv, summary.json, folder.publish(stopped)
#include <bdem/core/error.hpp>
#include <bdem/io/checkpoint.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/io/vtk.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/crack_history.hpp>
#include <bdem/rig/curve.hpp>
#include <bdem/run/checkpoint_schedule.hpp>
#include <bdem/run/progress.hpp>
#include <bdem/run/run_folder.hpp>
#include <bdem/run/vtk_schedule.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace bdem {

struct CompressionRunSettings {
  std::uint64_t output_every = 100;  // steps between curve rows
  bool vtk = true;                   // VTK frames (EnvelopeFrameSchedule)
  double eps_c = 0.0022;             // the frames' strains are multiples of it
  double guard_max_move = 0.5;       // Simulation::check_numerics (0: off)
  std::uint64_t checkpoint_every = 0;  // CheckpointSchedule
  double checkpoint_minutes = 10;
};

// What a run keeps between steps besides the Simulation and the rig; in
// the checkpoint after them.
struct CompressionRunState {
  std::string config;  // the stored parameter file's text (must match at resume)
  ProtocolRun run;
  CrackHistory cracks;
  std::uint64_t events_written = 0, bonds0 = 0;
  VtkFrameList frames;
  EnvelopeFrameSchedule schedule;
  double wall_seconds = 0;                          // before the last start
  std::vector<Index> initial_counts;                // bonds per particle at the start
  std::uint64_t curve_bytes = 0, events_bytes = 0;  // output file lengths at the checkpoint

  template <class Archive>
  void checkpoint(Archive& a) {
    a.section("driver");
    a.expect(config, "stored parameter file");
    a(run);
    a(cracks);
    a(events_written); a(frames.count); a(schedule.next); a(bonds0); a(schedule.envelope); a(wall_seconds);
    a(frames.times); a(frames.files); a(initial_counts); a(curve_bytes); a(events_bytes);
  }
};

class CompressionRun {
public:
  using Clock = std::chrono::steady_clock;

  // `stored_config`: the text of the parameter file the run stores (a
  // checkpoint only loads into the run that stored it); `start`: where the
  // wall time and the ETA count from.
  CompressionRun(ConcreteCompressionTest& test, const RunFolder& folder, const CompressionRunSettings& settings,
                 std::string stored_config, Clock::time_point start = Clock::now())
      : test_(test), folder_(folder), settings_(settings), start_(start),
        names_(pair_names(test.sim->table())) {
    d_.config = std::move(stored_config);
    d_.schedule.eps_c = settings.eps_c;
    d_.bonds0 = test.bonds0;
    d_.initial_counts = bond_counts(test.sim->particles().size(), test.sim->bonds());
  }

  // --resume: `stored_config_file` must still hold the stored text; loads
  // the work folder's checkpoint into the test and this run, when there is
  // one (else the stored run starts over). Returns whether it loaded one.
  bool restore(const std::filesystem::path& stored_config_file) {
    namespace fs = std::filesystem;
    std::ifstream in(stored_config_file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text != d_.config)
      throw Error(stored_config_file.string() + ": was edited since the run started; --resume needs it as written");
    const fs::path checkpoint = folder_.checkpoint_file();
    if (!fs::exists(checkpoint)) {
      std::printf("resume: no checkpoint in %s yet, starting the stored run over\n", folder_.work().c_str());
      return false;
    }
    auto reader = CheckpointReader::open(checkpoint);
    test_.sim->checkpoint(reader);
    test_.rig->checkpoint(reader);
    reader(d_);
    reader.finish();
    restored_ = true;
    for (const auto& [name, bytes] : {std::pair{"curve.csv", d_.curve_bytes}, std::pair{"crack_events.csv", d_.events_bytes}}) {
      std::error_code ec;
      const auto have = fs::file_size(folder_.work() / name, ec);
      if (ec || have < bytes)
        throw Error(detail::concat((folder_.work() / name).string(), ": ", ec ? 0 : have,
                                   " bytes, the checkpoint needs its first ", bytes,
                                   " (not the outputs of this checkpoint)"));
    }
    std::printf("resumed: %s at step %llu (t = %.6g s, segment %zu, %zu curve rows)\n", checkpoint.c_str(),
                (unsigned long long)test_.sim->step_count(), test_.sim->time(), test_.rig->segment() + 1,
                d_.run.rows.size());
    return true;
  }

  bool restored() const { return restored_; }
  const CompressionRunState& state() const { return d_; }
  const std::vector<CurveRow>& rows() const { return d_.run.rows; }
  // Wall time of the run, with that of its stopped parts.
  double wall_seconds() const { return wall_before_ + std::chrono::duration<double>(Clock::now() - start_).count(); }

  // Runs the protocol to its end, or until `stop` (then writes a
  // checkpoint): returns whether it was stopped. A guard trip or a failed
  // write throws bdem::Error after saving the state at the failure.
  bool run(const std::atomic<bool>& stop) {
    namespace fs = std::filesystem;
    auto& sim = *test_.sim;
    auto& rig = *test_.rig;
    const fs::path& work = folder_.work();
    wall_before_ = d_.wall_seconds;
    // A resumed run cuts its outputs back to the checkpoint.
    if (restored_) {
      fs::resize_file(work / "curve.csv", d_.curve_bytes);
      fs::resize_file(work / "crack_events.csv", d_.events_bytes);
    }
    folder_.remove_frames(restored_ ? d_.frames.count : 0);

    CsvOptions append;
    append.append = restored_;
    CsvWriter curve(work / "curve.csv", curve_columns(names_), append);
    CsvWriter events(work / "crack_events.csv",
                     {"bond", "i", "j", "phase_pair", "from", "to", "step", "cycle", "strain", "nx", "ny", "nz"},
                     append);
    if (!restored_) {
      std::string legend = "phase_pair:";
      for (std::size_t k = 0; k < names_.size(); ++k) legend += " " + std::to_string(k) + " " + names_[k];
      legend += "; states: 0 intact, 1 open, 2 closed, 3 reopened, 4 broken";
      events.comment(legend);
    }
    PvdSeries series = d_.frames.series(work / "series.pvd");
    auto frame = [&](const std::string& label) {
      if (settings_.vtk)
        write_bonded_frame(work, sim, d_.cracks, std::span<const Index>(d_.initial_counts),
                           std::span<const std::string>(names_), label, d_.frames, series);
      series.write();
    };
    auto on_record = [&](const CurveRow& row) {
      curve.row(std::span<const double>(curve_values(row)));
      d_.cracks.update(sim.bonds(), sim.step_count(), rig.cycle(), rig.strain(), &sim.particles().position);
      for (; d_.events_written < d_.cracks.events().size(); ++d_.events_written) {
        const auto& e = d_.cracks.events()[d_.events_written];
        events.row({CsvCell(std::uint64_t(e.bond)), CsvCell(std::uint64_t(e.i)), CsvCell(std::uint64_t(e.j)),
                    CsvCell(std::uint64_t(e.pair)), CsvCell(std::uint64_t(e.from)), CsvCell(std::uint64_t(e.to)),
                    CsvCell(std::uint64_t(e.step)), CsvCell(std::uint64_t(e.cycle)), CsvCell(e.strain),
                    CsvCell(e.normal[0]), CsvCell(e.normal[1]), CsvCell(e.normal[2])});
      }
    };
    // The whole state, between two steps, to `file` (atomically).
    auto save = [&](const fs::path& file) {
      curve.flush();
      events.flush();
      d_.curve_bytes = fs::file_size(work / "curve.csv");
      d_.events_bytes = fs::file_size(work / "crack_events.csv");
      d_.wall_seconds = wall_seconds();
      CheckpointWriter w;
      sim.checkpoint(w);
      rig.checkpoint(w);
      w(d_);
      write_checkpoint_file(file, w);
    };
    CheckpointSchedule checkpoints(settings_.checkpoint_every, settings_.checkpoint_minutes);
    ProgressLine progress(rig, start_);
    auto on_step = [&] {
      sim.check_numerics(settings_.guard_max_move, sim.step_count() % settings_.output_every == 0);
      if (const std::string label = d_.schedule.due(rig.strain()); !label.empty()) {
        frame(label);
        d_.schedule.advance();
      }
      if (checkpoints.due(sim.step_count())) {
        save(folder_.checkpoint_file());
        checkpoints.written();
      }
      progress.step(sim, rig, d_.run.rows.empty() ? 0 : d_.run.rows.back().quasi_static);
      return true;
    };

    if (!restored_) frame("initial");
    try {
      protocol_start(test_, d_.run, on_record);
      protocol_steps(test_, d_.run, settings_.output_every, on_record, on_step, &stop);
    } catch (const Error& e) {
      // The state as it is, for a look in ParaView and in the checkpoint;
      // the outputs in the run folder stay those of before.
      ProgressLine::finish();
      std::string saved;
      try {
        save(work / "checkpoint_at_failure.bin");
        saved = " State at the failure: " + (work / "checkpoint_at_failure.bin").string();
      } catch (const Error&) {}
      try {
        frame("failure");
        if (settings_.vtk) saved += ", VTK frame " + d_.frames.files.back();
      } catch (const Error&) {}
      throw Error(std::string(e.what()) + "." + saved + " (last checkpoint: " + folder_.checkpoint_file().string() +
                  "; the outputs in " + folder_.out().string() + " are those of the previous run)");
    }
    ProgressLine::finish();
    const bool stopped = !rig.finished();
    if (stopped) save(folder_.checkpoint_file());  // before the last row: the resumed run continues from here
    protocol_record(test_, d_.run, on_record);
    frame(stopped ? "interrupted" : "final");
    curve.close();
    events.close();
    return stopped;
  }

private:
  ConcreteCompressionTest& test_;
  const RunFolder& folder_;
  CompressionRunSettings settings_;
  Clock::time_point start_;
  std::vector<std::string> names_;
  CompressionRunState d_;
  bool restored_ = false;
  double wall_before_ = 0;
};

}  // namespace bdem
