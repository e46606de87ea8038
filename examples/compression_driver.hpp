#pragma once
// The shared body of the compression drivers (monotonic_compression,
// cyclic_compression): read a JSON parameter file, build or read the
// packing, bond it, run the rig through the protocol with a progress line,
// and write the outputs (curve.csv, cycles.csv, crack_events.csv,
// summary.json, VTK frames with a .pvd series, stress_strain.png).
#include "json_config.hpp"

#include <bdem/calibrate/targets.hpp>
#include <bdem/concrete.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/io/vtk.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/crack_history.hpp>
#include <bdem/rig/cycles.hpp>
#include <bdem/rig/curve.hpp>

#include <atomic>
#include <chrono>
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

inline std::atomic<bool> stop_requested{false};
extern "C" inline void on_signal(int) { stop_requested = true; }

struct RunConfig {
  std::string packing_file;            // empty: generate
  std::string packing_preset = "default";
  std::uint64_t packing_seed = 1;
  double packing_diameter = 0, packing_height = 0;  // > 0: override the preset's cylinder
  bdem::ConcreteParameters model;
  double damping = 0.3, mass_scaling = 1, strain_rate = 0.1, time_step_safety = 0.3;
  long output_every = 100;
  bool vtk = true;
  double eps_c = 0.0022;               // nominal strain at peak: protocol and VTK frames
  bdem::Protocol protocol;
  std::string config_text;             // the parameter file as read, for the summary
};

inline BondParams read_bond(ConfigSection s, BondParams p) {
  p.E_b = s.number("E_b", p.E_b);
  p.alpha = s.number("alpha", p.alpha);
  p.sigma_t = s.number("sigma_t", p.sigma_t);
  p.tension_softening = s.number("tension_softening", p.tension_softening);
  p.sigma_c = s.number("sigma_c", p.sigma_c);
  p.compression_softening = s.number("compression_softening", p.compression_softening);
  p.rho_c = s.number("rho_c", p.rho_c);
  p.cohesion = s.number("cohesion", p.cohesion);
  p.mu_b = s.number("mu_b", p.mu_b);
  p.shear_softening = s.number("shear_softening", p.shear_softening);
  p.mu_r = s.number("mu_r", p.mu_r);
  p.w_c = s.number("w_c", p.w_c);
  p.beta_p = s.number("beta_p", p.beta_p);
  p.break_tolerance = s.number("break_tolerance", p.break_tolerance);
  const std::string shape = s.text("softening", bdem::to_string(p.softening));
  if (shape == "linear") p.softening = bdem::SofteningShape::linear;
  else if (shape == "exponential") p.softening = bdem::SofteningShape::exponential;
  else s.fail("softening", "\"linear\" or \"exponential\"");
  return p;
}

inline bdem::LinearContact<double>::Params read_contact(ConfigSection s,
                                                         bdem::LinearContact<double>::Params p) {
  p.young = s.number("young", p.young);
  p.stiffness_ratio = s.number("stiffness_ratio", p.stiffness_ratio);
  p.friction = s.number("friction", p.friction);
  return p;
}

// Reads `path` over the defaults in `c`; relative file names in it are
// relative to the file's folder.
inline void read_config(const std::string& path, RunConfig& c) {
  const Json json = read_json(path);
  c.config_text = json.dump(2);
  const fs::path base = fs::path(path).parent_path();
  ConfigSection root(json, path, "");
  {
    auto s = root.section("packing");
    c.packing_file = s.text("file", c.packing_file);
    if (!c.packing_file.empty() && fs::path(c.packing_file).is_relative())
      c.packing_file = (base / c.packing_file).string();
    c.packing_preset = s.text("preset", c.packing_preset);
    if (c.packing_preset != "default" && c.packing_preset != "paper")
      s.fail("preset", "\"default\" or \"paper\"");
    c.packing_seed = std::uint64_t(s.integer("seed", long(c.packing_seed)));
    c.packing_diameter = s.number("diameter", c.packing_diameter);
    c.packing_height = s.number("height", c.packing_height);
    if ((c.packing_diameter > 0) != (c.packing_height > 0))
      s.fail("diameter", "both diameter and height (> 0) to override the preset's cylinder");
  }
  {
    auto s = root.section("model");
    c.model.mortar = read_bond(s.section("mortar"), c.model.mortar);
    c.model.itz = read_bond(s.section("itz"), c.model.itz);
    c.model.contact = read_contact(s.section("contact"), c.model.contact);
    c.model.platen = read_contact(s.section("platen"), c.model.platen);
    c.model.bonding.gamma = s.number("gamma", c.model.bonding.gamma);
    c.model.bonding.lambda_b = s.number("lambda_b", c.model.bonding.lambda_b);
    c.model.aggregate_density = s.number("aggregate_density", c.model.aggregate_density);
    c.model.mortar_density = s.number("mortar_density", c.model.mortar_density);
  }
  {
    auto s = root.section("run");
    c.damping = s.number("damping", c.damping);
    c.mass_scaling = s.number("mass_scaling", c.mass_scaling);
    c.strain_rate = s.number("strain_rate", c.strain_rate);
    c.time_step_safety = s.number("time_step_safety", c.time_step_safety);
    c.output_every = s.integer("output_every", c.output_every);
    if (c.output_every < 1) s.fail("output_every", "an integer >= 1");
    c.vtk = s.boolean("vtk", c.vtk);
  }
  {
    auto s = root.section("protocol");
    const std::string type = s.text("type", c.protocol.segments.size() > 1 ? "cyclic" : "monotonic");
    c.eps_c = s.number("eps_c", c.eps_c);
    if (type == "file") {
      std::string file = s.text("file", "");
      if (file.empty()) s.fail("file", "the protocol file name");
      if (fs::path(file).is_relative()) file = (base / file).string();
      c.protocol = bdem::Protocol::read(file);
    } else if (type == "cyclic") {
      const auto multiples = s.numbers("multiples", {0.5, 1.0, 1.5, 2.0, 2.5, 3.0});
      c.protocol = bdem::Protocol::cyclic(c.eps_c, multiples, s.number("sigma_min", 0.5e6));
    } else if (type == "monotonic") {
      c.protocol = bdem::Protocol::monotonic(s.number("final_strain", 3.0 * c.eps_c));
    } else {
      s.fail("type", "\"cyclic\", \"monotonic\" or \"file\"");
    }
  }
  c.model.validate();
}

inline Json bond_json(const BondParams& p) {
  return Json{{"E_b", p.E_b}, {"alpha", p.alpha}, {"sigma_t", p.sigma_t},
              {"tension_softening", p.tension_softening}, {"sigma_c", p.sigma_c},
              {"compression_softening", p.compression_softening}, {"rho_c", p.rho_c},
              {"cohesion", p.cohesion}, {"mu_b", p.mu_b}, {"shear_softening", p.shear_softening},
              {"mu_r", p.mu_r}, {"w_c", p.w_c}, {"beta_p", p.beta_p},
              {"softening", bdem::to_string(p.softening)}, {"break_tolerance", p.break_tolerance}};
}
inline Json contact_json(const bdem::LinearContact<double>::Params& p) {
  return Json{{"young", p.young}, {"stiffness_ratio", p.stiffness_ratio}, {"friction", p.friction}};
}

// A parameter file that read_config reads back to `c` (protocol: cyclic
// with the given multiples, or monotonic to final_strain).
inline Json config_json(const RunConfig& c, bool cyclic, const std::vector<double>& multiples,
                        double sigma_min, double final_strain) {
  Json j;
  j["packing"] = Json{{"preset", c.packing_preset}, {"seed", c.packing_seed}};
  if (!c.packing_file.empty()) j["packing"]["file"] = c.packing_file;
  if (c.packing_diameter > 0) {
    j["packing"]["diameter"] = c.packing_diameter;
    j["packing"]["height"] = c.packing_height;
  }
  j["model"] = Json{{"mortar", bond_json(c.model.mortar)}, {"itz", bond_json(c.model.itz)},
                    {"contact", contact_json(c.model.contact)}, {"platen", contact_json(c.model.platen)},
                    {"gamma", c.model.bonding.gamma}, {"lambda_b", c.model.bonding.lambda_b},
                    {"aggregate_density", c.model.aggregate_density},
                    {"mortar_density", c.model.mortar_density}};
  j["run"] = Json{{"damping", c.damping}, {"mass_scaling", c.mass_scaling},
                  {"strain_rate", c.strain_rate}, {"time_step_safety", c.time_step_safety},
                  {"output_every", c.output_every}, {"vtk", c.vtk}};
  if (cyclic)
    j["protocol"] = Json{{"type", "cyclic"}, {"eps_c", c.eps_c}, {"multiples", multiples}, {"sigma_min", sigma_min}};
  else
    j["protocol"] = Json{{"type", "monotonic"}, {"eps_c", c.eps_c}, {"final_strain", final_strain}};
  return j;
}

struct Options {
  std::string config, out = "out", packing;
  int threads = 0;
  bool paper = false;
};

inline void usage(const char* program, bool cyclic) {
  std::printf(
      "usage: %s [--config FILE.json] [--out DIR] [--threads N] [--packing FILE] [--preset paper]\n"
      "  Runs a %s compression test of a concrete cylinder between rigid platens.\n"
      "  --config   parameter file (JSON); default: examples/configs/%s_default.json\n"
      "  --out      output folder (default: out)\n"
      "  --threads  OpenMP threads (default: all)\n"
      "  --packing  packing file (overrides the parameter file)\n"
      "  --preset paper  the full-size 100 x 200 mm sample (hours of run time)\n",
      program, cyclic ? "cyclic" : "monotonic", cyclic ? "cyclic" : "monotonic");
}

inline Options parse_options(int argc, char** argv, bool cyclic) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw bdem::Error("option " + a + ": expected a value after it");
      return argv[++k];
    };
    if (a == "--config") o.config = value();
    else if (a == "--out") o.out = value();
    else if (a == "--packing") o.packing = value();
    else if (a == "--threads") {
      const std::string v = value();
      try { o.threads = std::stoi(v); } catch (...) { o.threads = -1; }
      if (o.threads < 1) throw bdem::Error("option --threads = " + v + ": expected an integer >= 1");
    } else if (a == "--preset") {
      const std::string v = value();
      if (v != "paper") throw bdem::Error("option --preset = " + v + ": expected 'paper'");
      o.paper = true;
    } else if (a == "--help" || a == "-h") {
      usage(argv[0], cyclic);
      std::exit(0);
    } else {
      throw bdem::Error("unknown option '" + a + "' (see --help)");
    }
  }
  return o;
}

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

// The packing a run uses: read from a file, or generated from the preset.
inline bdem::Packing<double> load_packing(const RunConfig& cfg, bool verbose) {
  if (!cfg.packing_file.empty()) {
    auto packing = bdem::read_packing_text<double>(cfg.packing_file);
    if (verbose) std::printf("packing: %s (%zu particles)\n", cfg.packing_file.c_str(), packing.size());
    return packing;
  }
  auto settings = cfg.packing_preset == "paper" ? bdem::paper_packing_settings<double>()
                                                : bdem::default_packing_settings<double>();
  settings.seed = cfg.packing_seed;
  if (cfg.packing_diameter > 0)
    settings.domain = bdem::DomainSpec<double>::cylinder(cfg.packing_diameter, cfg.packing_height);
  const auto t0 = std::chrono::steady_clock::now();
  auto packing = bdem::generate_packing(settings);
  if (verbose)
    std::printf("packing: generated the %s sample (seed %llu): %zu particles in %.1f s\n",
                cfg.packing_preset.c_str(), (unsigned long long)cfg.packing_seed, packing.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return packing;
}

inline bdem::CompressionTestSettings test_settings(const RunConfig& c) {
  bdem::CompressionTestSettings t;
  t.damping = c.damping;
  t.mass_scaling = c.mass_scaling;
  t.strain_rate = c.strain_rate;
  t.time_step_safety = c.time_step_safety;
  t.output_every = std::uint64_t(c.output_every);
  return t;
}

inline bdem::ConcreteCompressionTest make_test(const RunConfig& cfg, const bdem::Packing<double>& packing,
                                               const bdem::ConcreteParameters& model) {
  return bdem::make_concrete_test(packing, model, cfg.protocol, test_settings(cfg));
}

// run_protocol with a progress line (ETA) every 2 s and Ctrl-C handling.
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
  auto rows = bdem::run_protocol(t, std::uint64_t(cfg.output_every), record, step, &stop_requested);
  std::printf("\n");
  return rows;
}

inline int run(int argc, char** argv, bool cyclic) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Options opt = parse_options(argc, argv, cyclic);
  RunConfig cfg;
  // Built-in defaults: the reference concrete (MODEL.md 7).
  cfg.protocol = cyclic ? bdem::Protocol::cyclic(cfg.eps_c, {0.5, 1.0, 1.5, 2.0, 2.5, 3.0}, 0.5e6)
                        : bdem::Protocol::monotonic(3.0 * cfg.eps_c);
  std::string config = opt.config;
#if defined(BDEM_EXAMPLES_CONFIG_DIR)
  // The shipped, calibrated parameter file is the default.
  if (config.empty()) {
    const std::string shipped = std::string(BDEM_EXAMPLES_CONFIG_DIR) +
                                (cyclic ? "/cyclic_default.json" : "/monotonic_default.json");
    if (fs::exists(shipped)) config = shipped;
  }
#endif
  if (!config.empty()) {
    read_config(config, cfg);
    std::printf("parameters: %s\n", config.c_str());
  }
  if (!opt.packing.empty()) cfg.packing_file = opt.packing;
  if (opt.paper) cfg.packing_preset = "paper";
#if defined(_OPENMP)
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const fs::path out = opt.out;
  fs::create_directories(out / "vtk");

  const auto packing = load_packing(cfg, true);
  auto test = make_test(cfg, packing, cfg.model);
  auto& sim = *test.sim;
  auto& rig = *test.rig;
  const double dt = sim.time_step();
  std::size_t per_phase[2] = {0, 0};
  for (auto ph : sim.particles().phase) ++per_phase[ph];
  const auto names = bdem::pair_names(sim.table());
  std::vector<std::size_t> bonds_per_pair(sim.table().pair_count(), 0);
  for (auto k : sim.bonds().pair) ++bonds_per_pair[k];
  const std::size_t itz = bonds_per_pair[sim.table().pair(0, 1)], mm = bonds_per_pair[sim.table().pair(1, 1)];
  std::printf("sample: %zu aggregate + %zu mortar particles, %zu bonds (%zu ITZ, %zu MM), "
              "H0 %.4g m, A0 %.4g m^2\n",
              per_phase[0], per_phase[1], test.bonds0, itz, mm, rig.height0(), rig.area0());
  std::printf("run: dt %.3g s (safety %.2g, mass scaling %.3g), strain rate %.3g /s, damping %.2g, "
              "%d thread(s), %zu protocol segments\n",
              dt, cfg.time_step_safety, cfg.mass_scaling, cfg.strain_rate, cfg.damping, threads,
              cfg.protocol.segments.size());
  std::fflush(stdout);

  // Outputs.
  bdem::CsvWriter curve(out / "curve.csv", bdem::curve_columns(names));
  bdem::CsvWriter events(out / "crack_events.csv",
                         {"bond", "i", "j", "phase_pair", "from", "to", "step", "cycle", "strain"});
  {
    std::string legend = "phase_pair:";
    for (std::size_t k = 0; k < names.size(); ++k) legend += " " + std::to_string(k) + " " + names[k];
    legend += "; states: 0 intact, 1 open, 2 closed, 3 reopened, 4 broken";
    events.comment(legend);
  }
  { std::ofstream(out / "protocol.txt") << cfg.protocol.to_text(); }
  bdem::CrackHistory cracks;
  bdem::PvdSeries series(out / "series.pvd");
  const auto initial_counts = bdem::bond_counts(sim.particles().size(), sim.bonds());
  int frame = 0;
  auto write_frame = [&](const std::string& label) {
    if (!cfg.vtk) return;
    const std::string stem = "vtk/" + std::to_string(frame++) + "_" + label;
    const auto damage = bdem::particle_damage(sim.bonds(), std::span<const bdem::Index>(initial_counts));
    const auto states = cracks.states_of(sim.bonds());
    bdem::write_particles_vtu(out / (stem + "_particles.vtu"), sim.particles(), std::span<const double>(damage));
    bdem::write_bonds_vtu(out / (stem + "_bonds.vtu"), sim.particles(), sim.bonds(),
                          std::span<const std::uint8_t>(states), std::span<const std::string>(names));
    bdem::write_broken_bonds_vtu(out / (stem + "_broken.vtu"), sim.bonds().broken,
                                 std::span<const std::string>(names));
    bdem::write_contacts_vtu(out / (stem + "_contacts.vtu"), sim.particles(), sim.contacts());
    series.add(sim.time(), stem + "_particles.vtu");
  };
  std::size_t events_written = 0;
  auto on_record = [&](const bdem::CurveRow& row) {
    curve.row(std::span<const double>(bdem::curve_values(row)));
    cracks.update(sim.bonds(), sim.step_count(), rig.cycle(), rig.strain());
    for (; events_written < cracks.events().size(); ++events_written) {
      const auto& e = cracks.events()[events_written];
      events.row({bdem::CsvCell(std::uint64_t(e.bond)), bdem::CsvCell(std::uint64_t(e.i)),
                  bdem::CsvCell(std::uint64_t(e.j)), bdem::CsvCell(std::uint64_t(e.pair)),
                  bdem::CsvCell(std::uint64_t(e.from)), bdem::CsvCell(std::uint64_t(e.to)),
                  bdem::CsvCell(std::uint64_t(e.step)), bdem::CsvCell(std::uint64_t(e.cycle)),
                  bdem::CsvCell(e.strain)});
    }
  };
  // VTK frames on the envelope at these multiples of the nominal eps_c.
  const std::vector<double> frame_strains{0.5, 1.0, 1.5, 2.0, 3.0};
  std::size_t next_frame = 0;
  double envelope = 0;
  auto on_step = [&] {
    const double strain = rig.strain();
    envelope = std::max(envelope, strain);
    if (next_frame < frame_strains.size() && strain >= frame_strains[next_frame] * cfg.eps_c &&
        strain >= envelope) {
      char label[32];
      std::snprintf(label, sizeof label, "eps%.1f", frame_strains[next_frame]);
      write_frame(label);
      ++next_frame;
    }
  };

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  write_frame("initial");
  const auto rows = run_with_progress(test, cfg, on_record, on_step);
  const bool interrupted = !rig.finished();
  write_frame(interrupted ? "interrupted" : "final");
  series.write();
  curve.close();
  events.close();

  const auto cycles = bdem::analyse_cycles(rows);
  {
    bdem::CsvWriter cw(out / "cycles.csv", bdem::cycle_columns());
    for (const auto& c : cycles) cw.row(std::span<const double>(bdem::cycle_values(c)));
  }
  const auto props = bdem::monotonic_response(rows);
  double worst_balance = 0, worst_qs = 0;
  for (const auto& r : rows) {
    if (r.external_work > 0.05 * rows.back().external_work)
      worst_balance = std::max(worst_balance, std::abs(r.balance_error) / r.external_work);
    if (r.strain > 0.2 * cfg.eps_c) worst_qs = std::max(worst_qs, r.quasi_static);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  {
    Json s;
    s["program"] = cyclic ? "cyclic_compression" : "monotonic_compression";
    s["interrupted"] = interrupted;
    s["particles"] = sim.particles().size();
    s["aggregate_particles"] = per_phase[0];
    s["mortar_particles"] = per_phase[1];
    s["bonds"] = test.bonds0;
    s["bonds_ITZ"] = itz;
    s["bonds_MM"] = mm;
    s["bonds_broken"] = sim.bonds().broken.size();
    s["steps"] = sim.step_count();
    s["dt"] = dt;
    s["mass_scaling"] = cfg.mass_scaling;
    s["strain_rate"] = cfg.strain_rate;
    s["damping"] = cfg.damping;
    s["threads"] = threads;
    s["wall_time_s"] = wall;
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
    s["packing"] = cfg.packing_file.empty() ? "generated:" + cfg.packing_preset : cfg.packing_file;
    s["config_file"] = config.empty() ? std::string("built-in defaults") : config;
    s["config"] = config.empty() ? Json("built-in defaults") : Json::parse(cfg.config_text);
    std::ofstream(out / "summary.json") << s.dump(2) << '\n';
  }
  write_gnuplot(out, cyclic);
  std::printf("%s: %llu steps in %.1f s (%.3g particle-steps/s); E %.2f GPa, nu %.3f, f_c %.2f MPa, "
              "eps_c %.3e; %zu cycles; energy balance error <= %.2g %%; outputs in %s\n",
              interrupted ? "interrupted" : "done", (unsigned long long)sim.step_count(), wall,
              double(sim.step_count()) * double(sim.particles().size()) / wall, props.E / 1e9,
              props.nu, props.f_c / 1e6, props.eps_c, cycles.size(), 100 * worst_balance, out.c_str());
  return interrupted ? 130 : 0;
}

inline int main_guarded(int argc, char** argv, bool cyclic) {
  try {
    return run(argc, argv, cyclic);
  } catch (const bdem::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace driver
