// Whole-step throughput of the engine on a bonded concrete cylinder: the
// default cyclic sample (generate_packing(default_packing_settings()),
// 40 x 80 mm, ~3.3k particles, ~14k bonds) or the same mix in a cylinder
// scaled by --scale (N grows as scale^3), between the rig's platens,
// loaded at the default strain rate, exactly as the cyclic example runs.
//
//   bench_step [--scale S] [--steps K] [--repeat R] [--warmup W] [--threads T[,T2...]]
//              [--shuffle] [--no-reorder] [--packing-cache DIR] [--seed N]
//              [--packing FILE] [--gamma G] [--scheme S] [--phases]
//              [--config FILE] [--crack-faces on|off] [--rate R] [--post-peak M]
//              [--force-breaks B[,B2...]]
//
// Each of the R repeats times K consecutive steps; the median repeat is
// reported (the machine is shared: medians, not means). Per-step cost is
// quoted per particle-step and per bond-step (bond updates). W untimed
// steps come first (default 300), a team with the automatic scheme
// steps on until its trial of both schemes has chosen one, and an owned
// team then steps Simulation::owned_rebalance_interval more, so that it has
// measured its threads once and moved its split.
//   --shuffle      randomly permute the particles before bonding (what a
//                  packing in no spatial order costs);
//   --no-reorder   do not call Simulation::reorder_particles() (engines
//                  that have it: space-filling-curve order at set-up);
//   --phases       time the phases of the step (wall time per phase and step
//                  after the warm-up; adds clock reads, so the step figures
//                  are not the headline ones);
//   --scheme S     force scheme: automatic (default), direct (one thread,
//                  scatter), gather (two-pass, any thread count) or owned.
//   --threads 1,2  one simulation of the sample per thread count, timed in
//                  alternating repeats (order reversed every round) within
//                  one process: on a machine whose speed drifts, both see
//                  the same conditions; the speed-up is the median of the
//                  per-round ratios.
// The packing is cached as text under --packing-cache (default: the
// working folder) so that every binary times the same sample; --packing
// reads one instead (examples/data/default_packing.txt is the default
// cyclic sample). Bonds by Eq. 1 with gamma = --gamma (default 0.5, as the
// default cyclic configuration).
//   --config FILE  the model of a compression parameter file (its laws,
//                  contacts, gamma and eps_c) instead of the built-in
//                  defaults, e.g. examples/configs/cyclic_default.json (the
//                  shipped model, whose broken bonds stay as crack faces);
//   --crack-faces on|off  override the bond laws' crack_faces (off: a
//                  broken bond's row is removed on the step it breaks);
//   --rate R       the rig's strain rate, 1/s (default 0.1; the shipped
//                  configuration loads at 4);
//   --post-peak M  first load the sample to M x eps_c (past the peak when
//                  M > 1: bonds break nearly every step), untimed, then
//                  warm up and time the steps from there; reports the
//                  bonds broken per timed step.
//   --force-breaks B  the cost of a step that breaks B bonds, at any size:
//                  after the warm-up, each repeat times, per case and per B,
//                  --steps pairs of two-step units, alternated (ABAB..., the
//                  first of a pair alternating too): one with no bond made
//                  to break, one whose first step breaks B bonds picked at
//                  random and primed (forced_breaks.hpp), untimed, to break
//                  there through the engine's own breakage path. The second
//                  step of a unit carries what a team defers to the next
//                  step (the rebuild of its incidence or routes after
//                  removed rows). Reported: a step without (half the median
//                  unit without), a step with B breaks (the median unit with,
//                  less a step without), their ratio, the median of the
//                  pairs' ratios (2 with / without - 1), the primed bonds
//                  that broke in the step they were primed for (else exit 3),
//                  and with --phases the phases of both kinds of unit and
//                  the median and mean breakage phase of a unit with. Both
//                  kinds step the same sample in turn: the crack faces and
//                  contacts the breaks leave weigh on both.
#include "bench_options.hpp"
#include "forced_breaks.hpp"

#include <bdem/concrete.hpp>
#include <bdem/concrete/config_json.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#ifndef BDEM_CXX_FLAGS
#define BDEM_CXX_FLAGS "unknown"
#endif

namespace {

struct Options {
  double scale = 1;
  long steps = 500, repeat = 5, warmup = 300;
  std::vector<int> threads{0};  // 0: OpenMP's default
  bool shuffle = false, reorder = true, phases = false;
  std::string scheme = "automatic";
  std::string packing;  // a packing file instead of a generated cylinder
  double gamma = 0.5;   // bonding range of Eq. 1 (examples/configs/cyclic_default.json)
  bool gamma_set = false;  // (with --config: its gamma unless --gamma is given)
  std::string config;      // a compression parameter file's model instead of the defaults
  int crack_faces = -1;    // -1: as the model says
  double rate = 0.1;       // the rig's strain rate [1/s]
  double post_peak = 0;    // > 0: load to this multiple of eps_c before the warm-up
  std::vector<std::size_t> force_breaks;  // --force-breaks: bonds made to break per forced step
  std::string cache = ".";
  std::uint64_t seed = 1;
  unsigned vector_width = 0;  // 0: the widest this machine runs
};

Options parse(int argc, char** argv) {
  Options o;
  bench::Options args(argc, argv,
                      "bench_step [--scale S] [--steps K] [--repeat R] [--warmup W] [--threads T[,T2...]] "
                      "[--shuffle] [--no-reorder] [--packing-cache DIR] [--seed N] [--packing FILE] "
                      "[--gamma G] [--scheme S] [--phases] [--vector-width W] [--config FILE] "
                      "[--crack-faces on|off] [--rate R] [--post-peak M] [--force-breaks B[,B2...]]");
  while (args.next()) {
    if (args.is("--scale")) o.scale = args.number();
    else if (args.is("--steps")) o.steps = args.integer();
    else if (args.is("--repeat")) o.repeat = args.integer();
    else if (args.is("--warmup")) o.warmup = args.integer();
    else if (args.is("--threads")) {
      o.threads.clear();
      for (double t : args.numbers()) {
        if (t < 1 || t != double(int(t))) args.fail("thread counts are whole numbers of at least 1");
        o.threads.push_back(int(t));
      }
    }
    else if (args.is("--shuffle")) o.shuffle = true;
    else if (args.is("--no-reorder")) o.reorder = false;
    else if (args.is("--phases")) o.phases = true;
    else if (args.is("--scheme")) o.scheme = args.text();
    else if (args.is("--packing")) o.packing = args.text();
    else if (args.is("--gamma")) {
      o.gamma = args.number();
      o.gamma_set = true;
    }
    else if (args.is("--config")) o.config = args.text();
    else if (args.is("--crack-faces")) {
      const std::string v = args.text();
      if (v != "on" && v != "off") args.fail("on or off");
      o.crack_faces = v == "on";
    }
    else if (args.is("--rate")) o.rate = args.number();
    else if (args.is("--post-peak")) o.post_peak = args.number();
    else if (args.is("--force-breaks")) {
      o.force_breaks.clear();
      for (double b : args.numbers()) {
        if (b < 1 || b != double(std::size_t(b))) args.fail("bond counts are whole numbers of at least 1");
        o.force_breaks.push_back(std::size_t(b));
      }
    }
    else if (args.is("--packing-cache")) o.cache = args.text();
    else if (args.is("--seed")) o.seed = std::uint64_t(args.integer());
    else if (args.is("--vector-width")) o.vector_width = unsigned(args.integer());
    else args.unknown();
  }
  if (!o.force_breaks.empty() && (o.steps < 1 || o.repeat < 1))
    throw bdem::Error("--force-breaks: --steps and --repeat must be at least 1");
  return o;
}

bdem::Packing<double> sample(const Options& o) {
  namespace fs = std::filesystem;
  if (!o.packing.empty()) return bdem::read_packing_text<double>(o.packing);
  char name[128];
  std::snprintf(name, sizeof name, "bench_step_packing_scale%.4g_seed%llu.txt", o.scale,
                (unsigned long long)o.seed);
  const fs::path file = fs::path(o.cache) / name;
  if (fs::exists(file)) return bdem::read_packing_text<double>(file.string());
  auto settings = bdem::default_packing_settings<double>();
  settings.seed = o.seed;
  settings.domain = bdem::DomainSpec<double>::cylinder(0.04 * o.scale, 0.08 * o.scale);
  const auto t0 = std::chrono::steady_clock::now();
  auto packing = bdem::generate_packing(settings);
  std::printf("# generated the packing (%zu particles) in %.1f s -> %s\n", packing.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              file.c_str());
  fs::create_directories(o.cache);
  bdem::write_packing_text(file.string(), packing);
  return packing;
}

// CPU time of the process (all threads): on a shared machine it does not
// count the time the process waited for a core.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Threads of OpenMP's team from now on (0: the default); the count in use.
int use_threads(int t) {
#ifdef _OPENMP
  static const int initial = omp_get_max_threads();
  omp_set_num_threads(t > 0 ? t : initial);
  return omp_get_max_threads();
#else
  (void)t;
  return 1;
#endif
}

// --force-breaks: the timed units of one bond count B in one case.
struct ForcedSeries {
  std::size_t count = 0;                 // B
  std::vector<double> without, with;     // seconds per two-step unit (the k-th of each: a pair)
  std::array<double, bdem::PhaseTimes::count> phases_without{}, phases_with{};  // (summed)
  std::vector<double> breakage_with;     // seconds of the breakage phase per unit with
  std::size_t primed = 0, broke = 0;     // bonds primed; of them, broken in the step primed for
  std::size_t min_broke = ~std::size_t(0), max_broke = 0;  // per forced step
  std::size_t other = 0;                 // other breaks in the timed units
};

// One simulation of the sample, loaded as the cyclic example is, and its timings.
struct Case {
  int threads = 1;
  std::unique_ptr<bdem::ConcreteSimulation> sim;
  std::unique_ptr<bdem::CompressionRig<bdem::ConcreteSimulation>> rig;
  bool reordered = false;
  double warm = 0;
  long warm_steps = 0;
  std::vector<double> per_step, cpu_per_step;
  double start_strain = 0;                              // (after --post-peak's loading)
  std::size_t timed_steps = 0, break_steps = 0, broke = 0;  // (bonds broken in the timed steps)
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  bdem::PhaseTimes after_warmup;  // (the phases of the timed and settling steps are the rest)
#endif
  std::vector<ForcedSeries> forced;  // (--force-breaks: one per B)
  std::unique_ptr<bench::ForcedBreaks<bdem::ConcreteSimulation>> picker;
};

// The model: the built-in defaults or --config's, with --gamma and --crack-faces.
bdem::ConcreteParameters model_of(const Options& o, double* eps_c = nullptr) {
  bdem::CompressionRunConfig cfg;
  if (!o.config.empty()) bdem::read_compression_config(o.config, cfg);
  if (eps_c) *eps_c = cfg.eps_c;
  bdem::ConcreteParameters model = cfg.model;
  if (o.config.empty() || o.gamma_set) model.bonding.gamma = o.gamma;
  if (o.crack_faces >= 0) model.mortar.crack_faces = model.itz.crack_faces = o.crack_faces == 1;
  return model;
}

Case make_case(const Options& o, const bdem::Packing<double>& packing, int threads) {
  // As the compression drivers (CompressionRunConfig): damping 0.3, safety 0.3, the
  // model's default laws with the bonding range of the default config.
  const bdem::ConcreteParameters model = model_of(o);
  bdem::SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  ss.time_step_safety = 0.3;
#if defined(BDEM_SIMULATION_HAS_REORDER)
  if (o.scheme == "direct") ss.force_scheme = bdem::ForceScheme::direct;
  else if (o.scheme == "gather") ss.force_scheme = bdem::ForceScheme::gather;
#if defined(BDEM_SIMULATION_HAS_VECTOR_WIDTH)
  else if (o.scheme == "owned") ss.force_scheme = bdem::ForceScheme::owned;
#endif
  else if (o.scheme != "automatic") throw bdem::Error("--scheme: automatic, direct, gather or owned");
#endif
#if defined(BDEM_SIMULATION_HAS_VECTOR_WIDTH)
  ss.vector_width = o.vector_width;
#endif
  Case c;
  c.threads = threads;
  c.sim = std::make_unique<bdem::ConcreteSimulation>(bdem::concrete_particles(packing, model),
                                                     bdem::make_concrete_table(model), ss);
  c.sim->create_bonds(model.bonding);
#if defined(BDEM_SIMULATION_HAS_REORDER)
  if (o.reorder) {
    c.sim->reorder_particles();
    c.reordered = true;
  }
#endif
  bdem::RigSettings<double> rs;
  rs.strain_rate = o.rate;
  const double d = packing.domain.get("diameter");
  rs.area = bdem::pi<double> * 0.25 * d * d;
  c.rig = std::make_unique<bdem::CompressionRig<bdem::ConcreteSimulation>>(
      *c.sim, bdem::Protocol::monotonic(3 * 0.0022), rs, model.platen);
  (void)c.sim->time_step();
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  if (o.phases) c.sim->enable_phase_timing();
#endif
  return c;
}

// Between the cases of a paired run: at least a quarter of a repeat, and
// for a one-thread case at least 20 ms, by when the previous case's idle
// OpenMP worker has stopped spinning (libgomp spins a few ms). Measured:
// timed right after a two-thread repeat, the default sample's one-thread
// step took 405 us instead of 370 us; after these steps, the same as in a
// one-thread-only run.
constexpr long settle_ms = 20;
void settle(Case& c, long steps) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  long done = 0;
  while (done < (steps + 3) / 4 ||
         (c.threads == 1 && clock::now() - t0 < std::chrono::milliseconds(settle_ms))) {
    c.sim->run(1);
    ++done;
  }
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void report(const Options& o, const bdem::Packing<double>& packing, Case& c) {
  auto& sim = *c.sim;
  const double median = median_of(c.per_step), cpu_median = median_of(c.cpu_per_step);
  const double min_cpu = *std::min_element(c.cpu_per_step.begin(), c.cpu_per_step.end());
  const double np = double(sim.particles().size()), nb = double(sim.bonds().size());
  std::printf("# bench_step: bonded concrete cylinder %.4g x %.4g m (%s), gamma %.3g, %s%s\n",
              packing.domain.get("diameter"), packing.domain.get("height"),
              o.packing.empty() ? ("generated, scale " + std::to_string(o.scale)).c_str() : o.packing.c_str(),
              o.gamma, o.shuffle ? "shuffled particle order, " : "",
              c.reordered ? "reordered at set-up" : "no reorder");
  std::printf("# particles %.0f, bonds %.0f, contact candidates %zu, contacts %zu, dt %.3g s, "
              "strain after the run %.3e, broken bonds %zu\n",
              np, nb, sim.contacts().size(), sim.active_contacts(), sim.time_step(), c.rig->strain(),
              sim.bonds().broken.size());
  unsigned lanes = 1;
  std::string scheme = o.scheme;
#if defined(BDEM_SIMULATION_HAS_VECTOR_WIDTH)
  lanes = sim.vector_width();
  if (o.scheme == "automatic" && c.threads > 1)
    scheme += sim.team_scheme_chosen() == bdem::ForceScheme::owned    ? " (chose owned)"
              : sim.team_scheme_chosen() == bdem::ForceScheme::gather ? " (chose gather)"
              : sim.team_scheme_chosen() == bdem::ForceScheme::direct ? " (chose one thread)"
                                                                      : " (trial running)";
#endif
  std::printf("# threads %d, scheme %s, bond kernel lanes %u, flags: %s, warm-up %ld steps in %.3g s\n",
              c.threads, scheme.c_str(), lanes, BDEM_CXX_FLAGS, c.warm_steps, c.warm);
  if (o.post_peak > 0)
    std::printf("# post-peak: timed from strain %.3e (%.3g eps_c), crack faces %s; bonds broken per "
                "timed step %.2f, steps with a break %.1f %%\n",
                c.start_strain, o.post_peak, model_of(o).mortar.crack_faces ? "on" : "off",
                double(c.broke) / double(c.timed_steps), 100.0 * double(c.break_steps) / double(c.timed_steps));
  std::printf("# repeats (us/step):");
  for (double v : c.per_step) std::printf(" %.1f", v * 1e6);
  std::printf("\n");
  std::printf("particles %.0f bonds %.0f threads %d us_per_step %.2f ns_per_particle_step %.2f "
              "ns_per_bond_step %.2f particle_steps_per_s %.4g bond_updates_per_s %.4g "
              "cpu_us_per_step %.2f min_cpu_us_per_step %.2f\n",
              np, nb, c.threads, median * 1e6, median * 1e9 / np, median * 1e9 / nb, np / median,
              nb / median, cpu_median * 1e6, min_cpu * 1e6);
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  // After the warm-up (its first steps build the neighbour lists).
  const auto& t = sim.phase_times();
  const auto& w = c.after_warmup;
  if (t.steps > w.steps) {
    const double steps = double(t.steps - w.steps);
    std::printf("# phases (us per step after the warm-up, %.0f steps):", steps);
    for (std::size_t k = 0; k < t.seconds.size(); ++k)
      std::printf(" %s %.1f", t.names[k], 1e6 * (t.seconds[k] - w.seconds[k]) / steps);
    std::printf("\n");
  }
#endif
}

// --force-breaks: one two-step unit of case c, with series f's B bonds
// primed (untimed) to break in its first step or none.
void forced_unit(Case& c, ForcedSeries& f, bool with) {
  auto& sim = *c.sim;
  std::vector<bdem::Index> ids;
  if (with) ids = c.picker->prime(sim, f.count, c.threads);
  const auto& B = bench::stored_bonds(sim);
  const std::size_t before = B.broken.size();
  const std::uint64_t step0 = sim.step_count();
  const bdem::PhaseTimes p0 = sim.phase_times();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(2);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bdem::PhaseTimes& p1 = sim.phase_times();
  auto& phases = with ? f.phases_with : f.phases_without;
  for (std::size_t k = 0; k < phases.size(); ++k) phases[k] += p1.seconds[k] - p0.seconds[k];
  if (with)
    f.breakage_with.push_back(p1.seconds[bdem::PhaseTimes::breakage] - p0.seconds[bdem::PhaseTimes::breakage]);
  (with ? f.with : f.without).push_back(seconds);
  const std::unordered_set<bdem::Index> primed(ids.begin(), ids.end());
  std::size_t broke = 0;
  for (std::size_t k = before; k < B.broken.size(); ++k)
    if (B.broken[k].step == step0 && primed.count(B.broken[k].id)) ++broke;
  f.other += B.broken.size() - before - broke;
  if (!with) return;
  f.primed += ids.size();
  f.broke += broke;
  f.min_broke = std::min(f.min_broke, broke);
  f.max_broke = std::max(f.max_broke, broke);
}

// --force-breaks: the timed units of every case (after the warm-up), then
// the report. Returns the exit status: 3 when a primed bond did not break
// in the step it was primed for.
int forced_run(const Options& o, std::vector<Case>& cases) {
  if (o.steps < 1 || o.repeat < 1) throw bdem::Error("--force-breaks: --steps and --repeat must be at least 1");
  for (Case& c : cases) {
    c.picker = std::make_unique<bench::ForcedBreaks<bdem::ConcreteSimulation>>(o.seed * 7919 + 17);
    for (std::size_t b : o.force_breaks) {
      c.forced.emplace_back();
      c.forced.back().count = b;
    }
  }
  for (long r = 0; r < o.repeat; ++r)
    for (std::size_t k = 0; k < cases.size(); ++k) {
      Case& c = cases[r % 2 ? cases.size() - 1 - k : k];
      use_threads(c.threads);
      if (cases.size() > 1) settle(c, 2 * o.steps);
      for (std::size_t q = 0; q < c.forced.size(); ++q) {
        ForcedSeries& f = c.forced[r % 2 ? c.forced.size() - 1 - q : q];
        for (long u = 0; u < o.steps; ++u) {
          const bool with_first = (u + r) % 2 == 1;
          forced_unit(c, f, with_first);
          forced_unit(c, f, !with_first);
        }
      }
    }
  int status = 0;
  const bool faces = model_of(o).mortar.crack_faces;
  for (Case& c : cases) {
    const auto& sim = *c.sim;
    const auto& B = sim.bonds();
    std::string scheme = o.scheme;
    if (o.scheme == "automatic" && c.threads > 1)
      scheme += sim.team_scheme_chosen() == bdem::ForceScheme::owned    ? " (chose owned)"
                : sim.team_scheme_chosen() == bdem::ForceScheme::gather ? " (chose gather)"
                                                                        : " (trial running)";
    std::printf("# forced breaks: threads %d, scheme %s, crack faces %s; after the run: particles %zu, "
                "bond rows %zu, broken bonds %zu (crack faces %zu), contacts %zu\n",
                c.threads, scheme.c_str(), faces ? "on" : "off", sim.particles().size(), B.size(),
                B.broken.size(), B.crack_faces(), sim.active_contacts());
    for (const ForcedSeries& f : c.forced) {
      const double a = median_of(f.without) / 2, w = median_of(f.with) - a;
      std::vector<double> ratio;
      for (std::size_t k = 0; k < f.with.size(); ++k) ratio.push_back(2 * f.with[k] / f.without[k] - 1);
      const double units = double(f.with.size());
      std::printf("# B %zu: %zu primed in %zu forced steps, broken in the step primed for: %zu of %zu "
                  "(per step min %zu, max %zu); other breaks in the timed units: %zu\n",
                  f.count, f.primed, f.with.size(), f.broke, f.primed, f.min_broke, f.max_broke, f.other);
      if (o.phases) {
        for (int with = 0; with < 2; ++with) {
          const auto& p = with ? f.phases_with : f.phases_without;
          std::printf("# B %zu: phases per two-step unit %s (us):", f.count, with ? "with" : "without");
          for (std::size_t k = 0; k < p.size(); ++k)
            std::printf(" %s %.1f", sim.phase_times().names[k], 1e6 * p[k] / units);
          std::printf("\n");
        }
      }
      std::printf("forced_breaks %zu particles %zu bonds %zu crack_faces %s threads %d "
                  "us_per_step_without %.2f us_per_step_with %.2f ratio %.4f median_pair_ratio %.4f "
                  "min_pair_ratio %.4f max_pair_ratio %.4f breakage_us_per_forced_step %.2f "
                  "mean_breakage_us_per_forced_step %.2f breakage_us_per_step_without %.2f pairs %zu\n",
                  f.count, sim.particles().size(), B.size(), faces ? "on" : "off", c.threads, a * 1e6,
                  w * 1e6, w / a, median_of(ratio), *std::min_element(ratio.begin(), ratio.end()),
                  *std::max_element(ratio.begin(), ratio.end()),
                  1e6 * median_of(f.breakage_with), 1e6 * f.phases_with[bdem::PhaseTimes::breakage] / units,
                  1e6 * f.phases_without[bdem::PhaseTimes::breakage] / (2 * units), f.with.size());
      if (f.broke != f.primed) status = 3;
    }
  }
  if (status) std::fprintf(stderr, "error: primed bonds that did not break in the step primed for\n");
  return status;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  bdem::Packing<double> packing = sample(o);
  if (o.shuffle) {
    std::vector<std::size_t> order(packing.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::mt19937_64 rng(12345);
    std::shuffle(order.begin(), order.end(), rng);
    auto copy = packing;
    for (std::size_t k = 0; k < order.size(); ++k) {
      packing.position[k] = copy.position[order[k]];
      packing.radius[k] = copy.radius[order[k]];
      packing.phase[k] = copy.phase[order[k]];
    }
  }
  std::vector<Case> cases;
  for (int t : o.threads) cases.push_back(make_case(o, packing, use_threads(t)));

  using clock = std::chrono::steady_clock;
  double eps_c = 0;
  (void)model_of(o, &eps_c);
  for (Case& c : cases) {
    use_threads(c.threads);
    if (o.post_peak > 0) {  // (untimed: the loading to the post-peak strain)
      const double target = o.post_peak * eps_c;
      c.sim->run_while([&] { return c.rig->strain() < target; });
      c.start_strain = c.rig->strain();
    }
    const auto t0 = clock::now();
    c.sim->run(std::uint64_t(o.warmup));
    c.warm_steps = o.warmup;
#if defined(BDEM_SIMULATION_HAS_VECTOR_WIDTH)
    // A team's automatic choice tries the gather, the owned team and one
    // thread over its first 144 steps (older engines: the two teams over
    // 96): the timed steps are those of the one it keeps. (Capped, in case
    // the sample is too small for a team and no trial runs.)
    for (int k = 0; k < 200 && c.threads > 1 && o.scheme == "automatic" &&
                    c.sim->team_scheme_chosen() == bdem::ForceScheme::automatic;
         ++k, ++c.warm_steps)
      c.sim->run(1);
#endif
#if defined(BDEM_SIMULATION_HAS_REBALANCE)
    // And an owned team has measured its threads once and moved its split
    // (docs/archive/PERFORMANCE-history-2026-12-22.md, 2.12): the split of
    // a long run, not the first.
    if (c.threads > 1 && (o.scheme == "owned" || c.sim->team_scheme_chosen() == bdem::ForceScheme::owned)) {
      c.sim->run(bdem::ConcreteSimulation::owned_rebalance_interval);
      c.warm_steps += bdem::ConcreteSimulation::owned_rebalance_interval;
    }
#endif
    c.warm = std::chrono::duration<double>(clock::now() - t0).count();
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
    c.after_warmup = c.sim->phase_times();
#endif
  }
  if (!o.force_breaks.empty()) return forced_run(o, cases);
  for (long r = 0; r < o.repeat; ++r)
    for (std::size_t k = 0; k < cases.size(); ++k) {
      Case& c = cases[r % 2 ? cases.size() - 1 - k : k];
      use_threads(c.threads);
      // (untimed steps first: the caches hold the other case's sample, and
      // the other case's idle team is still spinning: see PERFORMANCE.md)
      if (cases.size() > 1) settle(c, o.steps);
      const auto t0 = clock::now();
      const double c0 = cpu_seconds();
      // (the count of broken bonds: a read after each step, on the master thread)
      std::size_t before = bench::stored_bonds(*c.sim).broken.size(), done = 0;
      c.sim->run_while([&] {
        const std::size_t now = bench::stored_bonds(*c.sim).broken.size();
        c.break_steps += now != before;
        c.broke += now - before;
        before = now;
        return ++done < std::size_t(o.steps);
      });
      c.timed_steps += std::size_t(o.steps);
      c.per_step.push_back(std::chrono::duration<double>(clock::now() - t0).count() / double(o.steps));
      c.cpu_per_step.push_back((cpu_seconds() - c0) / double(o.steps));
    }
  for (Case& c : cases) report(o, packing, c);
  // Speed-ups against the first count, round by round.
  for (std::size_t k = 1; k < cases.size(); ++k) {
    std::vector<double> ratio;
    for (long r = 0; r < o.repeat; ++r)
      ratio.push_back(cases[0].per_step[std::size_t(r)] / cases[k].per_step[std::size_t(r)]);
    std::printf("speedup threads %d over %d median_of_round_ratios %.3f min_ratio %.3f "
                "max_ratio %.3f ratio_of_medians %.3f rounds %ld\n",
                cases[k].threads, cases[0].threads, median_of(ratio),
                *std::min_element(ratio.begin(), ratio.end()),
                *std::max_element(ratio.begin(), ratio.end()),
                median_of(cases[0].per_step) / median_of(cases[k].per_step), o.repeat);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
