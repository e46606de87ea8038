// bdem_cpm_compression: the bdem half of the YADE comparison (docs/PEERS.md).
// Reads a bdem packing file, bonds it with the CPM-equivalent law
// (laws/cpm_bond.hpp, YADE's parameter names) and compresses it under
// YADE's UniaxialStrainer boundary conditions (cpm_uniaxial.hpp); writes
// curve.csv and timing.csv in the format yade_cpm_compression.py writes.
//
//   bdem_cpm_compression --packing FILE --out DIR [--threads N] [--dt S]
//       [--strain-rate R] [--damping D] [--output-every N] [--max-steps N]
//       [--max-strain E] [--stop-ratio R] [--young E] [--poisson P]
//       [--sigmaT S] [--tanFrictionAngle T] [--epsCrackOnset E]
//       [--relDuctility R] [--density RHO] [--gamma G] [--reorder 0|1] [--note TEXT]
#include "cpm_uniaxial.hpp"

#include <bdem/io/csv.hpp>
#include <bdem/io/packing_text.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace {

namespace fs = std::filesystem;
using namespace bdem::peers;

struct Options {
  std::string packing, out = "out-bdem", note;
  int threads = 1;
  UniaxialSettings s;
};

void usage() {
  std::printf(
      "usage: bdem_cpm_compression --packing FILE --out DIR [options]\n"
      "  Monotonic uniaxial compression with the CPM-equivalent bond law under YADE's\n"
      "  UniaxialStrainer boundary conditions (docs/PEERS.md). Writes DIR/curve.csv and\n"
      "  DIR/timing.csv (the columns yade_cpm_compression.py writes).\n"
      "  --threads N          OpenMP threads (1)\n"
      "  --dt S               time step (default min(0.8 PWaveTimeStep, critical estimate))\n"
      "  --strain-rate R      compression positive [1/s] (0.5)\n"
      "  --damping D          local damping (0.4)\n"
      "  --output-every N     curve row interval [steps] (20)\n"
      "  --max-steps N        stop after N steps (0: none)\n"
      "  --max-strain E       stop at this strain (5e-3)\n"
      "  --stop-ratio R       stop past the peak once stress < R peak (0.5)\n"
      "  --young --poisson --sigmaT --tanFrictionAngle --epsCrackOnset --relDuctility\n"
      "                       CpmMat parameters (YADE uniax.py defaults)\n"
      "  --density RHO        (4800)   --gamma G   Eq. 1 range (0.5)\n"
      "  --reorder 0|1        sort the particles along a Hilbert curve first (0)\n"
      "  --note TEXT          a comment line for the outputs (e.g. the engine revision)\n");
}

double number(const std::string& option, const std::string& text) {
  double v;
  if (!bdem::parse_number(text, v)) throw bdem::Error("option " + option + " = '" + text + "': expected a number");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      usage();
      std::exit(0);
    }
    if (k + 1 >= argc) throw bdem::Error("option " + a + ": expected a value after it");
    const std::string v = argv[++k];
    auto& s = o.s;
    if (a == "--packing") o.packing = v;
    else if (a == "--out") o.out = v;
    else if (a == "--note") o.note = v;
    else if (a == "--threads") o.threads = int(number(a, v));
    else if (a == "--dt") s.dt = number(a, v);
    else if (a == "--strain-rate") s.strain_rate = number(a, v);
    else if (a == "--damping") s.damping = number(a, v);
    else if (a == "--output-every") s.output_every = std::uint64_t(number(a, v));
    else if (a == "--max-steps") s.max_steps = std::uint64_t(number(a, v));
    else if (a == "--max-strain") s.max_strain = number(a, v);
    else if (a == "--stop-ratio") s.stop_ratio = number(a, v);
    else if (a == "--young") s.bond.young = number(a, v);
    else if (a == "--poisson") s.bond.poisson = number(a, v);
    else if (a == "--sigmaT") s.bond.sigmaT = number(a, v);
    else if (a == "--tanFrictionAngle") s.bond.tanFrictionAngle = number(a, v);
    else if (a == "--epsCrackOnset") s.bond.epsCrackOnset = number(a, v);
    else if (a == "--relDuctility") s.bond.relDuctility = number(a, v);
    else if (a == "--density") s.density = number(a, v);
    else if (a == "--gamma") s.gamma = number(a, v);
    else if (a == "--reorder") s.reorder = number(a, v) != 0;
    else throw bdem::Error("unknown option '" + a + "' (see --help)");
  }
  if (o.packing.empty()) throw bdem::Error("option --packing: required");
  if (o.threads < 1) throw bdem::Error("option --threads: must be >= 1");
  return o;
}

std::string fmt(double v) { return bdem::format_number(v); }

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
#if defined(_OPENMP)
  omp_set_num_threads(o.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const auto& s = o.s;
  const auto packing = bdem::read_packing_text<double>(o.packing);
  auto r = make_uniaxial_run(packing, s);
  auto& sim = *r.sim;
  const auto& st = *r.strainer;
  std::printf("bdem: %zu particles, %zu bonds (gamma %g), ends %zu bottom + %zu top (reference #%u, #%u), "
              "L0 %.6g m, A %.6g m^2\n",
              sim.particles().size(), r.bonds0, s.gamma, st.bottom_count(), st.top_count(),
              unsigned(st.bottom_reference()), unsigned(st.top_reference()), st.length0(), r.area);
  std::printf("bdem: dt %.6g s (0.8 PWaveTimeStep %.6g, critical estimate %.6g), strain rate %g /s, "
              "damping %g, %d thread(s)\n",
              r.dt, 0.8 * r.dt_pwave, r.dt_critical, s.strain_rate, s.damping, threads);
  std::fflush(stdout);

  fs::create_directories(o.out);
  std::vector<std::string> comments{
      "code: bdem (benchmarks/peers/bdem_cpm_compression.cpp, laws/cpm_bond.hpp)",
      "packing: " + o.packing,
      "particles " + std::to_string(sim.particles().size()) + " bonds " + std::to_string(r.bonds0) +
          " ends " + std::to_string(st.bottom_count()) + " " + std::to_string(st.top_count()) +
          " L0 " + fmt(st.length0()) + " area " + fmt(r.area),
      "dt " + fmt(r.dt) + " strain_rate " + fmt(s.strain_rate) + " damping " + fmt(s.damping) +
          " threads " + std::to_string(threads) + (s.reorder ? " reorder hilbert" : ""),
      "CpmMat young " + fmt(s.bond.young) + " poisson " + fmt(s.bond.poisson) + " sigmaT " +
          fmt(s.bond.sigmaT) + " tanFrictionAngle " + fmt(s.bond.tanFrictionAngle) + " epsCrackOnset " +
          fmt(s.bond.epsCrackOnset) + " relDuctility " + fmt(s.bond.relDuctility) + " density " +
          fmt(s.density) + " gamma " + fmt(s.gamma),
      "compression positive; stress = (top - bottom axial end forces) / (2 area); wall_s: loading loop"};
  if (!o.note.empty()) comments.push_back("note: " + o.note);
  bdem::CsvWriter curve(fs::path(o.out) / "curve.csv", curve_columns(), {false, false, comments});
  auto on_row = [&](const PeerRow& row) {
    curve.row({bdem::CsvCell(row.step), bdem::CsvCell(row.time), bdem::CsvCell(row.strain),
               bdem::CsvCell(row.stress), bdem::CsvCell(row.stress_top), bdem::CsvCell(row.stress_bottom),
               bdem::CsvCell(row.bonds), bdem::CsvCell(row.damaged_bonds), bdem::CsvCell(row.contacts),
               bdem::CsvCell(row.wall)});
  };
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  sim.enable_phase_timing(true);
#endif
  const auto res = run_uniaxial(r, s, on_row);
  curve.close();
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  {
    const auto& pt = sim.phase_times();
    std::printf("bdem: phases (all steps):");
    for (std::size_t k = 0; k < pt.seconds.size(); ++k)
      std::printf(" %s %.1f %%", pt.names[k], 100 * pt.seconds[k] / pt.total());
    std::printf("; %llu neighbour rebuilds\n", (unsigned long long)pt.rebuilds);
  }
#endif

  // Timing: the loop after the first step; the elastic window: steps 200..1200.
  const double timed_steps = double(res.steps - 1);
  const double n = double(sim.particles().size());
  const double inter = res.interaction_steps / timed_steps;
  double w0 = -1, w1 = -1;
  std::uint64_t s0 = 0, s1 = 0;
  for (const auto& row : res.rows) {
    if (w0 < 0 && row.step >= 200) { w0 = row.wall; s0 = row.step; }
    if (w1 < 0 && row.step >= 1200) { w1 = row.wall; s1 = row.step; }
  }
  const double window_ns = (w1 > 0 && s1 > s0) ? 1e9 * (w1 - w0) / (double(s1 - s0) * inter) : 0.0;
  {
    bdem::CsvWriter t(fs::path(o.out) / "timing.csv",
                      {"threads", "particles", "interactions", "steps", "wall_s", "ns_per_step",
                       "ns_per_particle_step", "ns_per_interaction_step", "window_first",
                       "window_last", "window_wall_s", "window_ns_per_interaction_step", "cpu_s"},
                      {false, false, comments});
    t.row({bdem::CsvCell(threads), bdem::CsvCell(n), bdem::CsvCell(inter), bdem::CsvCell(timed_steps),
           bdem::CsvCell(res.wall), bdem::CsvCell(1e9 * res.wall / timed_steps),
           bdem::CsvCell(1e9 * res.wall / (timed_steps * n)),
           bdem::CsvCell(1e9 * res.wall / res.interaction_steps), bdem::CsvCell(s0), bdem::CsvCell(s1),
           bdem::CsvCell(w1 > 0 ? w1 - w0 : 0.0), bdem::CsvCell(window_ns), bdem::CsvCell(res.cpu)});
    t.close();
  }
  const auto c = summarise(res.rows);
  std::printf("bdem: %llu steps in %.3f s (cpu %.3f s): %.4g ns/step, %.4g ns/particle-step, %.4g ns/interaction-step "
              "(window %llu-%llu: %.4g ns/interaction-step)\n",
              (unsigned long long)res.steps, res.wall, res.cpu, 1e9 * res.wall / timed_steps,
              1e9 * res.wall / (timed_steps * n), 1e9 * res.wall / res.interaction_steps,
              (unsigned long long)s0, (unsigned long long)s1, window_ns);
  std::printf("bdem: modulus %.5g GPa (%zu points), peak %.5g MPa at strain %.5g%s; damaged bonds %llu of %zu\n",
              c.modulus / 1e9, c.modulus_points, c.peak / 1e6, c.strain_at_peak,
              res.stopped_after_peak ? "" : " (stopped before the post-peak drop)",
              (unsigned long long)damaged_bonds(sim), sim.bonds().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bdem_cpm_compression: error: %s\n", e.what());
    return 1;
  }
}
