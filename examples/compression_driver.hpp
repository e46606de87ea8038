#pragma once
// The shared body of the compression drivers (monotonic_compression,
// cyclic_compression): read a JSON parameter file, build or read the
// packing, bond it, run the rig through the protocol with a progress line,
// and write the outputs (curve.csv, cycles.csv, crack_events.csv,
// summary.json, VTK frames with a .pvd series, stress_strain.png).
// Reliability (docs/RELIABILITY.md): the run works in DIR/in_progress
// (stored parameter file, packing and protocol, checkpoints, the growing
// outputs) and copies its outputs into DIR when it ends or is stopped, so
// a failing run leaves the previous outputs in DIR as they were;
// --resume DIR continues a stopped or killed run from its last checkpoint
// with byte-identical outputs; numerical guards stop a blow-up.
#include <bdem/concrete/config_json.hpp>
#include <bdem/concrete/options.hpp>
#include <bdem/concrete/run_config.hpp>

#include <bdem/calibrate/targets.hpp>
#include <bdem/concrete.hpp>
#include <bdem/io/checkpoint.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/io/vtk.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/crack_history.hpp>
#include <bdem/rig/cycles.hpp>
#include <bdem/rig/curve.hpp>
#include <bdem/rig/tension.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <iostream>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace driver {

namespace fs = std::filesystem;
using bdem::CyclicDamageBond;
using BondParams = CyclicDamageBond<double>::Params;

using Json = bdem::config::Json;
using bdem::config::read_json;
using RunConfig = bdem::CompressionRunConfig;
using Options = bdem::CompressionOptions;
inline Options parse_options(int argc, char** argv, bool cyclic) {
  return bdem::parse_compression_options(argc, argv, cyclic);
}
inline RunConfig run_config(const Options& o, bool cyclic, std::string* config_used = nullptr,
                            bool verbose = true) {
#if defined(BDEM_EXAMPLES_CONFIG_DIR)
  const std::string shipped = std::string(BDEM_EXAMPLES_CONFIG_DIR) +
                              (cyclic ? "/cyclic_default.json" : "/monotonic_default.json");
#else
  const std::string shipped;
#endif
  return bdem::compression_run_config(o, cyclic, shipped, config_used, verbose);
}
inline void read_config(const std::string& path, RunConfig& c) { bdem::read_compression_config(path, c); }
inline Json config_json(const RunConfig& c, bool cyclic, const std::vector<double>& multiples, double sigma_min,
                        double final_strain) {
  return bdem::compression_config_json(c, cyclic, multiples, sigma_min, final_strain);
}
using bdem::load_packing;
using bdem::sample_json;
using bdem::sample_line;
using bdem::stored_config_json;
inline bdem::ConcreteCompressionTest make_test(const RunConfig& cfg, const bdem::Packing<double>& packing,
                                               const bdem::ConcreteParameters& model) {
  return bdem::make_concrete_test(packing, model, cfg.protocol, cfg.run);
}

inline std::atomic<bool> stop_requested{false};
extern "C" inline void on_signal(int) { stop_requested = true; }

// Fraction of the protocol done, for the ETA: segments count equally,
// each by its own progress.
inline double protocol_progress(const bdem::Protocol& p, std::size_t segment, double strain,
                                double stress, double segment_start_strain,
                                double segment_start_stress) {
  if (segment >= p.segments.size()) return 1.0;
  const auto& s = p.segments[segment];
  double f = 0;
  if (s.kind == bdem::SegmentKind::load_to_strain)
    f = (strain - segment_start_strain) / std::max(1e-30, s.target - segment_start_strain);
  else if (s.kind == bdem::SegmentKind::unload_to_stress)
    f = (segment_start_stress - stress) / std::max(1e-30, segment_start_stress - s.target);
  else if (s.kind == bdem::SegmentKind::pull_to_strain)
    f = (segment_start_strain - strain) / std::max(1e-30, s.target + segment_start_strain);
  return (double(segment) + std::clamp(f, 0.0, 1.0)) / double(p.segments.size());
}

inline void write_gnuplot(const fs::path& out, bool cyclic) {
  const fs::path script = out / "stress_strain.gp";
  std::ofstream g(script);
  g << "# Draws stress_strain.png from curve.csv (gnuplot " << (cyclic ? "cyclic" : "monotonic")
    << " test; compression positive)\n"
       "set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,12'\n"
       "set output 'stress_strain.png'\n"
       "set datafile separator ','\n"
       "set key autotitle columnhead top right\n"
       "set xlabel 'axial strain [10^{-3}]'\nset ylabel 'axial stress [MPa]'\n"
       "set grid\n"
       "set title '" << (cyclic ? "Cyclic" : "Monotonic") << " compression (bdem)'\n"
       "plot 'curve.csv' using ($5*1e3):($6/1e6) with lines lw 2 lc rgb '#1f4e9c' title 'axial', \\\n"
       "     'curve.csv' using (-$7*1e3):($6/1e6) with lines lw 1 lc rgb '#c0504d' title 'lateral (expansion, negative)'\n";
  g.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    const std::string cmd = "cd '" + out.string() + "' && gnuplot stress_strain.gp";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "warning: gnuplot failed on %s\n", script.c_str());
  } else {
    std::fprintf(stderr, "note: gnuplot not found; run 'gnuplot stress_strain.gp' in %s\n", out.c_str());
  }
}

// run_protocol with a progress line (ETA) every 2 s and Ctrl-C handling
// (calibrate; the compression drivers run their own checkpointed loop).
inline std::vector<bdem::CurveRow> run_with_progress(bdem::ConcreteCompressionTest& t, const RunConfig& cfg,
                                                     const std::function<void(const bdem::CurveRow&)>& on_record,
                                                     const std::function<void()>& on_step) {
  auto& sim = *t.sim;
  auto& rig = *t.rig;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  double seg_strain = 0, seg_stress = 0, last_qs = 0;
  std::size_t seg = 0;
  auto record = [&](const bdem::CurveRow& row) {
    last_qs = row.quasi_static;
    if (on_record) on_record(row);
  };
  auto step = [&] {
    if (rig.segment_changed()) {
      seg = rig.segment();
      seg_strain = rig.strain();
      seg_stress = rig.stress();
    }
    if (on_step) on_step();
    if ((sim.step_count() & 255) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print < std::chrono::seconds(2)) return;
    last_print = now;
    const double f = protocol_progress(rig.protocol(), seg, rig.strain(), rig.stress(), seg_strain, seg_stress);
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double eta = f > 1e-6 ? elapsed * (1 - f) / f : 0;
    std::printf("\rstep %llu  segment %zu/%zu  strain %.3e  stress %6.2f MPa  broken %zu  "
                "KE/E %.1e  %4.1f %%  ETA %.0f s   ",
                (unsigned long long)sim.step_count(), seg + 1, rig.protocol().segments.size(),
                rig.strain(), rig.stress() / 1e6, sim.bonds().broken.size(), last_qs, 100 * f, eta);
    std::fflush(stdout);
  };
  auto rows = bdem::run_protocol(t, cfg.run.output_every, record, step, &stop_requested);
  std::printf("\n");
  return rows;
}

// The folder a run works in (DIR/in_progress): everything is written there
// and copied into DIR when the run ends or is stopped, so a run that fails
// (a guard trip, a crash, kill -9) leaves the outputs of the previous run
// in DIR as they were.
inline fs::path work_folder(const fs::path& out) { return out / "in_progress"; }

// Copies `from` to `to` atomically (temporary + rename); VTK frames, never
// rewritten in place, are hard-linked instead when the file system allows.
inline void publish_file(const fs::path& from, const fs::path& to, bool link) {
  const fs::path tmp = to.string() + ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);
  if (!link || (fs::create_hard_link(from, tmp, ec), ec)) {
    ec.clear();
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) throw bdem::Error(from.string() + ": cannot copy to " + tmp.string() + ": " + ec.message());
  }
  fs::rename(tmp, to, ec);
  if (ec) throw bdem::Error(tmp.string() + ": cannot rename to " + to.string() + ": " + ec.message());
}

// The outputs of the work folder replace those of DIR (the restart files
// stay in the work folder only).
inline void publish(const fs::path& work, const fs::path& out) {
  static const std::vector<std::string> restart_files{"run_config.json", "packing.txt", "checkpoint.bin",
                                                      "checkpoint_at_failure.bin", "source.json"};
  for (const auto& e : fs::directory_iterator(work)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.ends_with(".tmp") ||
        std::find(restart_files.begin(), restart_files.end(), name) != restart_files.end())
      continue;
    publish_file(e.path(), out / name, false);
  }
  // The frames: a new folder, swapped in for the old one.
  const fs::path fresh = out / "vtk.new", old = out / "vtk.old";
  std::error_code ec;
  fs::remove_all(fresh, ec);
  fs::remove_all(old, ec);
  fs::create_directories(fresh);
  if (fs::exists(work / "vtk"))
    for (const auto& e : fs::directory_iterator(work / "vtk"))
      if (e.is_regular_file() && !e.path().filename().string().ends_with(".tmp"))
        publish_file(e.path(), fresh / e.path().filename(), true);
  if (fs::exists(out / "vtk")) fs::rename(out / "vtk", old);
  fs::rename(fresh, out / "vtk");
  fs::remove_all(old, ec);
}

// What the driver itself keeps between steps, in the checkpoint after the
// Simulation and the rig.
struct DriverState {
  std::string config;  // the stored parameter file's text (must match at resume)
  bdem::ProtocolRun run;
  bdem::CrackHistory cracks;
  std::uint64_t events_written = 0, frame = 0, next_frame = 0, bonds0 = 0;
  double envelope = 0, wall_seconds = 0;
  std::vector<double> frame_times;
  std::vector<std::string> frame_files;
  std::vector<bdem::Index> initial_counts;
  std::uint64_t curve_bytes = 0, events_bytes = 0;  // output file lengths at the checkpoint

  template <class Archive>
  void checkpoint(Archive& a) {
    a.section("driver");
    a.expect(config, "stored parameter file");
    a(run);
    a(cracks);
    a(events_written); a(frame); a(next_frame); a(bonds0); a(envelope); a(wall_seconds);
    a(frame_times); a(frame_files); a(initial_counts); a(curve_bytes); a(events_bytes);
  }
};

inline int run(int argc, char** argv, bool cyclic) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Options opt = parse_options(argc, argv, cyclic);
  const bool resuming = !opt.resume.empty();
  const fs::path out = opt.out, work = work_folder(out);
  Options fresh = opt;
  if (resuming) {
    // The stored parameter file; its sample is the stored packing.txt.
    fresh.config = (work / "run_config.json").string();
    if (!fs::exists(fresh.config))
      throw bdem::Error(opt.resume + ": no run to resume (no " + fresh.config +
                        "; a run that ended normally leaves none)");
    if (!fs::exists(work / "source.json"))
      throw bdem::Error((work / "source.json").string() + ": missing (not a folder of this driver?)");
  }
  std::string config;
  RunConfig cfg = run_config(fresh, cyclic, &config);
#if defined(_OPENMP)
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif

  // Every input is read and checked before the output folder is touched.
  const auto packing = load_packing(cfg, true);
  Json sample = sample_json(cfg, packing);
  if (resuming) {  // the sample the run started with (packing.txt is its copy)
    const Json source = read_json((work / "source.json").string());
    if (source.contains("sample")) sample = source.at("sample");
  }
  std::printf("sample source: %s\n", sample_line(sample).c_str());
  auto test = make_test(cfg, packing, cfg.model);
  auto& sim = *test.sim;
  auto& rig = *test.rig;
  const std::string stored_config = stored_config_json(cfg).dump(2) + "\n";
  DriverState d;
  d.config = resuming ? std::string() : stored_config;
  const fs::path checkpoint_file = work / "checkpoint.bin";
  bool restored = false;
  if (resuming) {
    // The stored file as read back must be what this run stores again.
    std::ifstream in(config, std::ios::binary);
    d.config.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (d.config != stored_config)
      throw bdem::Error(config + ": was edited since the run started; --resume needs it as written");
    if (fs::exists(checkpoint_file)) {
      auto reader = bdem::CheckpointReader::open(checkpoint_file);
      sim.checkpoint(reader);
      rig.checkpoint(reader);
      reader(d);
      reader.finish();
      restored = true;
      for (const auto& [name, bytes] : {std::pair{"curve.csv", d.curve_bytes}, std::pair{"crack_events.csv", d.events_bytes}}) {
        std::error_code ec;
        const auto have = fs::file_size(work / name, ec);
        if (ec || have < bytes)
          throw bdem::Error(bdem::detail::concat((work / name).string(), ": ", ec ? 0 : have,
                                                 " bytes, the checkpoint needs its first ", bytes,
                                                 " (not the outputs of this checkpoint)"));
      }
      std::printf("resumed: %s at step %llu (t = %.6g s, segment %zu, %zu curve rows)\n",
                  checkpoint_file.c_str(), (unsigned long long)sim.step_count(), sim.time(),
                  rig.segment() + 1, d.run.rows.size());
    } else {
      std::printf("resume: no checkpoint in %s yet, starting the stored run over\n", work.c_str());
    }
  }
  if (!restored) {
    d.bonds0 = test.bonds0;
    d.initial_counts = bdem::bond_counts(sim.particles().size(), sim.bonds());
  }
  const double dt = sim.time_step();
  std::vector<std::size_t> per_phase(sim.table().phase_count(), 0);
  for (auto ph : sim.particles().phase) ++per_phase[ph];
  const auto names = bdem::pair_names(sim.table());
  std::vector<std::size_t> bonds_per_pair(sim.table().pair_count(), 0);
  for (auto k : sim.bonds().pair) ++bonds_per_pair[k];
  const std::size_t itz = bonds_per_pair[sim.table().pair(0, 1)], mm = bonds_per_pair[sim.table().pair(1, 1)];
  const std::size_t caps = cfg.model.caps.enabled() ? per_phase[bdem::concrete_cap_phase] : 0;
  std::size_t cap_bonds = 0;
  if (cfg.model.caps.enabled())
    for (bdem::PhaseId ph = 0; ph <= bdem::concrete_cap_phase; ++ph)
      cap_bonds += bonds_per_pair[sim.table().pair(ph, bdem::concrete_cap_phase)];
  std::printf("sample: %zu aggregate + %zu mortar particles, %zu bonds (%zu ITZ, %zu MM%s), "
              "H0 %.4g m, A0 %.4g m^2\n",
              per_phase[0], per_phase[1] + caps, std::size_t(d.bonds0), itz, mm, restored ? " intact now" : "",
              rig.height0(), rig.area0());
  if (cfg.model.caps.enabled())
    std::printf("end caps: %zu mortar particles within %.3g m of the end faces, %zu cap bonds%s "
                "(strengths x %.3g)\n",
                caps, cfg.model.caps.depth, cap_bonds, restored ? " intact now" : "",
                cfg.model.caps.strength_factor);
  std::printf("run: dt %.3g s (safety %.2g, mass scaling %.3g), strain rate %.3g /s (reversal ramp %.3g), damping %.2g, "
              "%d thread(s), %zu protocol segments\n",
              dt, cfg.run.time_step_safety, cfg.run.mass_scaling, cfg.run.strain_rate, cfg.run.reversal_strain, cfg.run.damping, threads,
              cfg.protocol.segments.size());
  std::fflush(stdout);

  // The work folder: a fresh run replaces a stale one; a resumed run cuts
  // its outputs back to the checkpoint.
  if (!resuming) {
    std::error_code ec;
    fs::remove_all(work, ec);
    fs::create_directories(work / "vtk");
    if (!cfg.packing_file.empty())
      fs::copy_file(cfg.packing_file, work / "packing.txt", fs::copy_options::overwrite_existing);
    else
      bdem::write_packing_text((work / "packing.txt").string(), packing);
    bdem::write_file_atomically(work / "protocol.txt", cfg.protocol.to_text());
    bdem::write_file_atomically(work / "run_config.json", stored_config);
    // Where the run came from, for the summary (also of a resumed run).
    const Json source{{"config_file", config.empty() ? std::string("built-in defaults") : config},
                      {"config", config.empty() ? Json("built-in defaults") : Json::parse(cfg.config_text)},
                      {"packing", cfg.packing_file.empty() ? "generated:" + cfg.packing_preset : cfg.packing_file},
                      {"sample", sample}};
    bdem::write_file_atomically(work / "source.json", source.dump(2) + "\n");
  } else {
    fs::create_directories(work / "vtk");
    if (restored) {
      fs::resize_file(work / "curve.csv", d.curve_bytes);
      fs::resize_file(work / "crack_events.csv", d.events_bytes);
    }
    // Frames written after the checkpoint are written again.
    for (const auto& e : fs::directory_iterator(work / "vtk")) {
      const std::string name = e.path().filename().string();
      char* end = nullptr;
      const unsigned long long k = std::strtoull(name.c_str(), &end, 10);
      if (end != name.c_str() && *end == '_' && (!restored || k >= d.frame)) fs::remove(e.path());
    }
  }

  // Outputs.
  bdem::CsvOptions append;
  append.append = restored;
  bdem::CsvWriter curve(work / "curve.csv", bdem::curve_columns(names), append);
  bdem::CsvWriter events(work / "crack_events.csv",
                         {"bond", "i", "j", "phase_pair", "from", "to", "step", "cycle", "strain", "nx", "ny", "nz"},
                         append);
  if (!restored) {
    std::string legend = "phase_pair:";
    for (std::size_t k = 0; k < names.size(); ++k) legend += " " + std::to_string(k) + " " + names[k];
    legend += "; states: 0 intact, 1 open, 2 closed, 3 reopened, 4 broken";
    events.comment(legend);
  }
  bdem::PvdSeries series(work / "series.pvd");
  for (std::size_t k = 0; k < d.frame_files.size(); ++k) series.add(d.frame_times[k], d.frame_files[k]);
  auto write_frame = [&](const std::string& label) {
    if (!cfg.vtk) return;
    const std::string stem = "vtk/" + std::to_string(d.frame++) + "_" + label;
    const auto damage = bdem::particle_damage(sim.bonds(), std::span<const bdem::Index>(d.initial_counts));
    const auto states = d.cracks.states_of(sim.bonds());
    bdem::write_particles_vtu(work / (stem + "_particles.vtu"), sim.particles(), std::span<const double>(damage));
    bdem::write_bonds_vtu(work / (stem + "_bonds.vtu"), sim.particles(), sim.bonds(),
                          std::span<const std::uint8_t>(states), std::span<const std::string>(names));
    bdem::write_broken_bonds_vtu(work / (stem + "_broken.vtu"), sim.bonds().broken,
                                 std::span<const std::string>(names));
    bdem::write_contacts_vtu(work / (stem + "_contacts.vtu"), sim.particles(), sim.contacts());
    series.add(sim.time(), stem + "_particles.vtu");
    d.frame_times.push_back(sim.time());
    d.frame_files.push_back(stem + "_particles.vtu");
  };
  auto on_record = [&](const bdem::CurveRow& row) {
    curve.row(std::span<const double>(bdem::curve_values(row)));
    d.cracks.update(sim.bonds(), sim.step_count(), rig.cycle(), rig.strain(), &sim.particles().position);
    for (; d.events_written < d.cracks.events().size(); ++d.events_written) {
      const auto& e = d.cracks.events()[d.events_written];
      events.row({bdem::CsvCell(std::uint64_t(e.bond)), bdem::CsvCell(std::uint64_t(e.i)),
                  bdem::CsvCell(std::uint64_t(e.j)), bdem::CsvCell(std::uint64_t(e.pair)),
                  bdem::CsvCell(std::uint64_t(e.from)), bdem::CsvCell(std::uint64_t(e.to)),
                  bdem::CsvCell(std::uint64_t(e.step)), bdem::CsvCell(std::uint64_t(e.cycle)),
                  bdem::CsvCell(e.strain), bdem::CsvCell(e.normal[0]), bdem::CsvCell(e.normal[1]),
                  bdem::CsvCell(e.normal[2])});
    }
  };
  const double wall_before = d.wall_seconds;
  auto wall_now = [&] {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  // The whole state, between two steps, to `file` (atomically).
  auto save = [&](const fs::path& file) {
    curve.flush();
    events.flush();
    d.curve_bytes = fs::file_size(work / "curve.csv");
    d.events_bytes = fs::file_size(work / "crack_events.csv");
    d.wall_seconds = wall_now();
    bdem::CheckpointWriter w;
    sim.checkpoint(w);
    rig.checkpoint(w);
    w(d);
    bdem::write_checkpoint_file(file, w);
  };
  // VTK frames on the envelope at these multiples of the nominal eps_c.
  const std::vector<double> frame_strains{0.5, 1.0, 1.5, 2.0, 3.0};
  const std::uint64_t output_every = cfg.run.output_every;
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto last_print = last_checkpoint;
  double seg_strain = rig.strain(), seg_stress = rig.stress();
  std::size_t seg = rig.segment();
  auto on_step = [&] {
    sim.check_numerics(cfg.guard_max_move, sim.step_count() % output_every == 0);
    const double strain = rig.strain();
    d.envelope = std::max(d.envelope, strain);
    if (d.next_frame < frame_strains.size() && strain >= frame_strains[d.next_frame] * cfg.eps_c &&
        strain >= d.envelope) {
      char label[32];
      std::snprintf(label, sizeof label, "eps%.1f", frame_strains[d.next_frame]);
      write_frame(label);
      series.write();
      ++d.next_frame;
    }
    if (rig.segment_changed()) {
      seg = rig.segment();
      seg_strain = rig.strain();
      seg_stress = rig.stress();
    }
    const auto now = std::chrono::steady_clock::now();
    if ((cfg.checkpoint_every > 0 && sim.step_count() % std::uint64_t(cfg.checkpoint_every) == 0) ||
        (cfg.checkpoint_minutes > 0 && (sim.step_count() & 63) == 0 &&
         now - last_checkpoint >= std::chrono::duration<double>(60 * cfg.checkpoint_minutes))) {
      save(checkpoint_file);
      last_checkpoint = std::chrono::steady_clock::now();
    }
    if ((sim.step_count() & 255) != 0 || now - last_print < std::chrono::seconds(2)) return true;
    last_print = now;
    const double f = protocol_progress(rig.protocol(), seg, rig.strain(), rig.stress(), seg_strain, seg_stress);
    const double elapsed = std::chrono::duration<double>(now - wall_start).count();
    const double eta = f > 1e-6 ? elapsed * (1 - f) / f : 0;
    const double qs = d.run.rows.empty() ? 0 : d.run.rows.back().quasi_static;
    std::printf("\rstep %llu  segment %zu/%zu  strain %.3e  stress %6.2f MPa  broken %zu  "
                "KE/E %.1e  %4.1f %%  ETA %.0f s   ",
                (unsigned long long)sim.step_count(), seg + 1, rig.protocol().segments.size(),
                rig.strain(), rig.stress() / 1e6, sim.bonds().broken.size(), qs, 100 * f, eta);
    std::fflush(stdout);
    return true;
  };

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!restored) {
    write_frame("initial");
    series.write();
  }
  try {
    bdem::protocol_start(test, d.run, on_record);
    bdem::protocol_steps(test, d.run, output_every, on_record, on_step, &stop_requested);
  } catch (const bdem::Error& e) {
    // A guard trip (or a failed write): the state as it is, for a look in
    // ParaView and in the checkpoint; DIR's outputs stay those of before.
    std::printf("\n");
    std::string saved;
    try {
      save(work / "checkpoint_at_failure.bin");
      saved = " State at the failure: " + (work / "checkpoint_at_failure.bin").string();
    } catch (const bdem::Error&) {}
    try {
      write_frame("failure");
      series.write();
      saved += ", VTK frame " + d.frame_files.back();
    } catch (const bdem::Error&) {}
    throw bdem::Error(std::string(e.what()) + "." + saved + " (last checkpoint: " +
                      checkpoint_file.string() + "; the outputs in " + out.string() +
                      " are those of the previous run)");
  }
  std::printf("\n");
  const bool interrupted = !rig.finished();
  if (interrupted) save(checkpoint_file);  // before the last row: the resumed run continues from here
  bdem::protocol_record(test, d.run, on_record);
  const auto& rows = d.run.rows;
  write_frame(interrupted ? "interrupted" : "final");
  series.write();
  curve.close();
  events.close();

  const auto cycles = bdem::analyse_cycles(rows);
  {
    bdem::CsvWriter cw(work / "cycles.csv.part", bdem::cycle_columns());
    for (const auto& c : cycles) cw.row(std::span<const double>(bdem::cycle_values(c)));
    cw.close();
    fs::rename(work / "cycles.csv.part", work / "cycles.csv");
  }
  const auto props = bdem::monotonic_response(rows);
  double worst_balance = 0, worst_qs = 0;
  for (const auto& r : rows) {
    if (r.external_work > 0.05 * rows.back().external_work)
      worst_balance = std::max(worst_balance, std::abs(r.balance_error) / r.external_work);
    if (r.strain > 0.2 * cfg.eps_c) worst_qs = std::max(worst_qs, r.quasi_static);
  }
  const double wall = wall_now();
  {
    Json s;
    s["program"] = cyclic ? "cyclic_compression" : "monotonic_compression";
    s["interrupted"] = interrupted;
    s["particles"] = sim.particles().size();
    s["aggregate_particles"] = per_phase[0];
    s["mortar_particles"] = per_phase[1] + caps;
    s["cap_particles"] = caps;
    s["caps_depth"] = cfg.model.caps.depth;
    s["caps_strength_factor"] = cfg.model.caps.strength_factor;
    s["bonds"] = d.bonds0;
    s["bonds_ITZ"] = itz;
    s["bonds_MM"] = mm;
    s["bonds_cap"] = cap_bonds;
    s["bonds_broken"] = sim.bonds().broken.size();
    s["steps"] = sim.step_count();
    s["dt"] = dt;
    s["mass_scaling"] = cfg.run.mass_scaling;
    s["strain_rate"] = cfg.run.strain_rate;
    s["time_step_target"] = cfg.run.time_step_target;
    s["adaptive_time_step"] = cfg.run.adaptive_time_step;
    s["added_mass_fraction"] = sim.added_mass_fraction();
    s["reversal_strain"] = cfg.run.reversal_strain;
    s["damping"] = cfg.run.damping;
    s["threads"] = threads;
    s["wall_time_s"] = wall;
    s["resumed"] = resuming;
    s["height"] = rig.height0();
    s["area"] = rig.area0();
    s["E"] = props.E;
    s["nu"] = props.nu;
    s["f_c"] = props.f_c;
    s["eps_c"] = props.eps_c;
    s["stress_at_1.5_eps_c"] = props.stress_1_5;
    s["stress_at_2_eps_c"] = props.stress_2;
    s["cycles"] = cycles.size();
    s["energy_balance_error_max"] = worst_balance;
    s["quasi_static_indicator_max"] = worst_qs;
    if (cfg.protocol.pulls()) {  // direct tension (rig/tension.hpp: what is computed)
      const auto t = bdem::tension_response(rows, cfg.protocol, rig.height0());
      s["tension"] = Json{{"f_t", t.f_t}, {"eps_t_peak", t.eps_t_peak}, {"E_t", t.E_t}, {"G_F", t.G_F},
                          {"G_F_post_peak", t.G_F_post_peak}, {"eps_t_end", t.eps_t_end},
                          {"cutoff", t.cutoff}, {"softened", t.softened},
                          {"glued_particles", rig.bottom_glue().size() + rig.top_glue().size()}};
      std::printf("tension: f_t %.3f MPa at eps_t %.3e, E_t %.2f GPa, G_F %.4g N/m (post-peak %.4g)%s\n",
                  t.f_t / 1e6, t.eps_t_peak, t.E_t / 1e9, t.G_F, t.G_F_post_peak,
                  t.softened ? "" : " (the stress did not fall below 1 % of f_t: a lower bound)");
    }
    const Json source = read_json((work / "source.json").string());
    s["packing"] = source.at("packing");
    s["sample"] = source.contains("sample") ? source.at("sample") : sample;
    s["config_file"] = source.at("config_file");
    s["config"] = source.at("config");
    bdem::write_file_atomically(work / "summary.json", s.dump(2) + "\n");
  }
  write_gnuplot(work, cyclic);
  publish(work, out);
  if (!interrupted) fs::remove_all(work);
  std::printf("%s: %llu steps in %.1f s (%.3g particle-steps/s); E %.2f GPa, nu %.3f, f_c %.2f MPa, "
              "eps_c %.3e; %zu cycles; energy balance error <= %.2g %%; outputs in %s\n",
              interrupted ? "interrupted" : "done", (unsigned long long)sim.step_count(), wall,
              double(sim.step_count()) * double(sim.particles().size()) / wall, props.E / 1e9,
              props.nu, props.f_c / 1e6, props.eps_c, cycles.size(), 100 * worst_balance, out.c_str());
  if (interrupted)
    std::printf("continue with: %s --resume %s\n", argv[0], out.c_str());
  return interrupted ? 130 : 0;
}

inline int main_guarded(int argc, char** argv, bool cyclic) {
  try {
    return run(argc, argv, cyclic);
  } catch (const bdem::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // file system errors, out of memory
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace driver
