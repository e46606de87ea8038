#pragma once
// The shared body of the compression drivers (monotonic_compression,
// cyclic_compression): read a JSON parameter file, build or read the
// packing, bond it, run the rig through the protocol with a progress line,
// and write the outputs (curve.csv, cycles.csv, crack_events.csv,
// summary.json, VTK frames with a .pvd series, stress_strain.png).
#include "json_config.hpp"

#include <bdem/concrete.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/io/vtk.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>
#include <bdem/rig/crack_history.hpp>
#include <bdem/rig/cycles.hpp>
#include <bdem/rig/curve.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

struct Options {
  std::string config, out = "out", packing;
  int threads = 0;
  bool paper = false;
};

inline void usage(const char* program, bool cyclic) {
  std::printf(
      "usage: %s [--config FILE.json] [--out DIR] [--threads N] [--packing FILE] [--preset paper]\n"
      "  Runs a %s compression test of a concrete cylinder between rigid platens.\n"
      "  --config   parameter file (JSON); see examples/configs/ (default: built-in values)\n"
      "  --out      output folder (default: out)\n"
      "  --threads  OpenMP threads (default: all)\n"
      "  --packing  packing file (overrides the parameter file)\n"
      "  --preset paper  the full-size 100 x 200 mm sample (hours of run time)\n",
      program, cyclic ? "cyclic" : "monotonic");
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

// E and nu by least squares over the first loading between 10 % and 40 %
// of the peak stress; f_c and eps_c at the peak of the envelope.
struct MonotonicProperties {
  double E = NAN, nu = NAN, f_c = NAN, eps_c = NAN;
};
inline MonotonicProperties monotonic_properties(const std::vector<bdem::CurveRow>& rows) {
  MonotonicProperties m;
  double peak = -1;
  for (const auto& r : rows)
    if (r.stress > peak) {
      peak = r.stress;
      m.f_c = r.stress;
      m.eps_c = r.strain;
    }
  double sx = 0, sy = 0, sxx = 0, sxy = 0, sl = 0, sxl = 0;
  int n = 0;
  for (const auto& r : rows) {
    if (r.segment != 0) break;
    if (r.stress < 0.1 * peak || r.stress > 0.4 * peak) continue;
    sx += r.strain; sy += r.stress; sxx += r.strain * r.strain; sxy += r.strain * r.stress;
    sl += r.lateral_strain; sxl += r.strain * r.lateral_strain;
    ++n;
  }
  if (n >= 3) {
    const double d = n * sxx - sx * sx;
    m.E = (n * sxy - sx * sy) / d;
    m.nu = (n * sxl - sx * sl) / d;
  }
  return m;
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

inline int run(int argc, char** argv, bool cyclic) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Options opt = parse_options(argc, argv, cyclic);
  RunConfig cfg;
  // Built-in defaults: the reference concrete (MODEL.md 7).
  cfg.protocol = cyclic ? bdem::Protocol::cyclic(cfg.eps_c, {0.5, 1.0, 1.5, 2.0, 2.5, 3.0}, 0.5e6)
                        : bdem::Protocol::monotonic(3.0 * cfg.eps_c);
  if (!opt.config.empty()) read_config(opt.config, cfg);
  if (!opt.packing.empty()) cfg.packing_file = opt.packing;
  if (opt.paper) cfg.packing_preset = "paper";
#if defined(_OPENMP)
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const fs::path out = opt.out;
  fs::create_directories(out);

  // Sample.
  bdem::Packing<double> packing;
  if (!cfg.packing_file.empty()) {
    packing = bdem::read_packing_text<double>(cfg.packing_file);
    std::printf("packing: %s (%zu particles)\n", cfg.packing_file.c_str(), packing.size());
  } else {
    auto settings = cfg.packing_preset == "paper" ? bdem::paper_packing_settings<double>()
                                                  : bdem::default_packing_settings<double>();
    settings.seed = cfg.packing_seed;
    const auto t0 = std::chrono::steady_clock::now();
    packing = bdem::generate_packing(settings);
    std::printf("packing: generated the %s sample (seed %llu): %zu particles in %.1f s\n",
                cfg.packing_preset.c_str(), (unsigned long long)cfg.packing_seed, packing.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  bdem::SimulationSettings<double> ss;
  ss.local_damping = cfg.damping;
  ss.mass_scaling = cfg.mass_scaling;
  ss.time_step_safety = cfg.time_step_safety;
  bdem::ConcreteSimulation sim(bdem::concrete_particles(packing, cfg.model),
                               bdem::make_concrete_table(cfg.model), ss);
  const std::size_t bonds0 = sim.create_bonds(cfg.model.bonding);
  bdem::RigSettings<double> rs;
  rs.strain_rate = cfg.strain_rate;
  if (packing.domain.kind == "cylinder") {
    const double d = packing.domain.get("diameter");
    rs.area = bdem::pi<double> * 0.25 * d * d;
  }
  bdem::CompressionRig<bdem::ConcreteSimulation> rig(sim, cfg.protocol, rs, cfg.model.platen);
  const double dt = sim.time_step();
  std::size_t per_phase[2] = {0, 0};
  for (auto ph : sim.particles().phase) ++per_phase[ph];
  const auto names = bdem::pair_names(sim.table());
  std::size_t bonds_per_pair[3] = {0, 0, 0};
  for (auto k : sim.bonds().pair) ++bonds_per_pair[k];
  std::printf("sample: %zu aggregate + %zu mortar particles, %zu bonds (%zu ITZ, %zu MM), "
              "H0 %.4g m, A0 %.4g m^2\n",
              per_phase[0], per_phase[1], bonds0, bonds_per_pair[sim.table().pair(0, 1)],
              bonds_per_pair[sim.table().pair(1, 1)], rig.height0(), rig.area0());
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
  bdem::BrokenBondCounter counter(sim.table().pair_count());
  bdem::CrackHistory cracks;
  std::vector<bdem::CurveRow> rows;
  bdem::PvdSeries series(out / "series.pvd");
  const auto initial_counts = bdem::bond_counts(sim.particles().size(), sim.bonds());
  fs::create_directories(out / "vtk");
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
    std::printf("\nframe %s at strain %.4g\n", stem.c_str(), rig.strain());
  };
  std::size_t events_written = 0;
  auto record = [&] {
    rows.push_back(bdem::sample_curve(sim, rig, counter));
    curve.row(std::span<const double>(bdem::curve_values(rows.back())));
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

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  record();
  write_frame("initial");
  // VTK frames on the envelope at these multiples of the nominal eps_c.
  std::vector<double> frame_strains{0.5, 1.0, 1.5, 2.0, 3.0};
  std::size_t next_frame = 0;
  double envelope = 0, seg_strain = 0, seg_stress = 0;
  std::size_t seg = 0;
  auto last_print = std::chrono::steady_clock::now();
  while (!rig.finished() && !stop_requested) {
    sim.step();
    if (rig.segment_changed()) {
      seg = rig.segment();
      seg_strain = rig.strain();
      seg_stress = rig.stress();
    }
    if (sim.step_count() % std::uint64_t(cfg.output_every) == 0 || rig.segment_changed()) record();
    const double strain = rig.strain();
    envelope = std::max(envelope, strain);
    if (next_frame < frame_strains.size() && strain >= frame_strains[next_frame] * cfg.eps_c &&
        strain >= envelope) {
      char label[32];
      std::snprintf(label, sizeof label, "eps%.1f", frame_strains[next_frame]);
      write_frame(label);
      ++next_frame;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print > std::chrono::seconds(2)) {
      last_print = now;
      const double f = protocol_progress(rig.protocol(), seg, strain, rig.stress(), seg_strain, seg_stress);
      const double elapsed = std::chrono::duration<double>(now - wall_start).count();
      const double eta = f > 1e-6 ? elapsed * (1 - f) / f : 0;
      std::printf("\rstep %llu  segment %zu/%zu  strain %.3e  stress %6.2f MPa  broken %zu  "
                  "KE/E %.1e  %4.1f %%  ETA %.0f s   ",
                  (unsigned long long)sim.step_count(), seg + 1, rig.protocol().segments.size(),
                  strain, rig.stress() / 1e6, sim.bonds().broken.size(), rows.back().quasi_static,
                  100 * f, eta);
      std::fflush(stdout);
    }
  }
  const bool interrupted = !rig.finished();
  record();
  write_frame(interrupted ? "interrupted" : "final");
  series.write();
  curve.close();
  events.close();

  const auto cycles = bdem::analyse_cycles(rows);
  {
    bdem::CsvWriter cw(out / "cycles.csv", bdem::cycle_columns());
    for (const auto& c : cycles) cw.row(std::span<const double>(bdem::cycle_values(c)));
  }
  const auto props = monotonic_properties(rows);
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
    s["bonds"] = bonds0;
    s["bonds_ITZ"] = bonds_per_pair[sim.table().pair(0, 1)];
    s["bonds_MM"] = bonds_per_pair[sim.table().pair(1, 1)];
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
    s["cycles"] = cycles.size();
    s["energy_balance_error_max"] = worst_balance;
    s["quasi_static_indicator_max"] = worst_qs;
    s["packing"] = cfg.packing_file.empty() ? "generated:" + cfg.packing_preset : cfg.packing_file;
    s["config"] = opt.config.empty() ? Json("built-in defaults") : Json::parse(cfg.config_text);
    std::ofstream(out / "summary.json") << s.dump(2) << '\n';
  }
  write_gnuplot(out, cyclic);
  std::printf("\n%s: %llu steps in %.1f s (%.3g particle-steps/s); E %.2f GPa, nu %.3f, f_c %.2f MPa, "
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
