// Whole-step throughput of the engine on a bonded concrete cylinder: the
// default cyclic sample (generate_packing(default_packing_settings()),
// 40 x 80 mm, ~3.3k particles, ~14k bonds) or the same mix in a cylinder
// scaled by --scale (N grows as scale^3), between the rig's platens,
// loaded at the default strain rate, exactly as the cyclic example runs.
//
//   bench_step [--scale S] [--steps K] [--repeat R] [--warmup W] [--threads T]
//              [--shuffle] [--no-reorder] [--packing-cache DIR] [--seed N]
//              [--packing FILE] [--gamma G] [--scheme S] [--phases]
//
// Each of the R repeats times K consecutive steps; the median repeat is
// reported (the machine is shared: medians, not means). Per-step cost is
// quoted per particle-step and per bond-step (bond updates).
//   --shuffle      randomly permute the particles before bonding (what a
//                  packing in no spatial order costs);
//   --no-reorder   do not call Simulation::reorder_particles() (engines
//                  that have it: space-filling-curve order at set-up);
//   --phases       time the phases of the step (wall time per phase; adds
//                  clock reads, so the step figures are not the headline ones);
//   --scheme S     force scheme: automatic (default), direct (one thread,
//                  scatter) or gather (two-pass, any thread count).
// The packing is cached as text under --packing-cache (default: the
// working folder) so that every binary times the same sample; --packing
// reads one instead (examples/data/default_packing.txt is the default
// cyclic sample). Bonds by Eq. 1 with gamma = --gamma (default 0.5, as the
// default cyclic configuration).
#include <bdem/concrete.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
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
  int threads = 0;
  bool shuffle = false, reorder = true, phases = false;
  std::string scheme = "automatic";
  std::string packing;  // a packing file instead of a generated cylinder
  double gamma = 0.5;   // bonding range of Eq. 1 (examples/configs/cyclic_default.json)
  std::string cache = ".";
  std::uint64_t seed = 1;
  unsigned vector_width = 0;  // 0: the widest this machine runs
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw bdem::Error("option " + a + ": expected a value");
      return argv[++k];
    };
    if (a == "--scale") o.scale = std::stod(value());
    else if (a == "--steps") o.steps = std::stol(value());
    else if (a == "--repeat") o.repeat = std::stol(value());
    else if (a == "--warmup") o.warmup = std::stol(value());
    else if (a == "--threads") o.threads = std::stoi(value());
    else if (a == "--shuffle") o.shuffle = true;
    else if (a == "--no-reorder") o.reorder = false;
    else if (a == "--phases") o.phases = true;
    else if (a == "--scheme") o.scheme = value();
    else if (a == "--packing") o.packing = value();
    else if (a == "--gamma") o.gamma = std::stod(value());
    else if (a == "--packing-cache") o.cache = value();
    else if (a == "--seed") o.seed = std::stoull(value());
    else if (a == "--vector-width") o.vector_width = unsigned(std::stoul(value()));
    else throw bdem::Error("unknown option '" + a + "'");
  }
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

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
#ifdef _OPENMP
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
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

  // As examples/compression_driver.hpp: damping 0.3, safety 0.3, the
  // model's default laws with the bonding range of the default config.
  bdem::ConcreteParameters model;
  model.bonding.gamma = o.gamma;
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
  bdem::ConcreteSimulation sim(bdem::concrete_particles(packing, model),
                               bdem::make_concrete_table(model), ss);
  sim.create_bonds(model.bonding);
  bool reordered = false;
#if defined(BDEM_SIMULATION_HAS_REORDER)
  if (o.reorder) {
    sim.reorder_particles();
    reordered = true;
  }
#endif
  bdem::RigSettings<double> rs;
  rs.strain_rate = 0.1;
  const double d = packing.domain.get("diameter");
  rs.area = bdem::pi<double> * 0.25 * d * d;
  bdem::CompressionRig<bdem::ConcreteSimulation> rig(sim, bdem::Protocol::monotonic(3 * 0.0022),
                                                     rs, model.platen);
  const double dt = sim.time_step();
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  if (o.phases) sim.enable_phase_timing();
#endif

  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  sim.run(std::uint64_t(o.warmup));
  const double warm = std::chrono::duration<double>(clock::now() - t0).count();
  std::vector<double> per_step, cpu_per_step;
  for (long r = 0; r < o.repeat; ++r) {
    t0 = clock::now();
    const double c0 = cpu_seconds();
    sim.run(std::uint64_t(o.steps));
    per_step.push_back(std::chrono::duration<double>(clock::now() - t0).count() / double(o.steps));
    cpu_per_step.push_back((cpu_seconds() - c0) / double(o.steps));
  }
  std::vector<double> sorted = per_step;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::sort(cpu_per_step.begin(), cpu_per_step.end());
  const double cpu_median = cpu_per_step[cpu_per_step.size() / 2];
  const double np = double(sim.particles().size()), nb = double(sim.bonds().size());

  std::printf("# bench_step: bonded concrete cylinder %.4g x %.4g m (%s), gamma %.3g, %s%s\n",
              d, packing.domain.get("height"),
              o.packing.empty() ? ("generated, scale " + std::to_string(o.scale)).c_str() : o.packing.c_str(),
              o.gamma, o.shuffle ? "shuffled particle order, " : "",
              reordered ? "reordered at set-up" : "no reorder");
  std::printf("# particles %.0f, bonds %.0f, contact candidates %zu, contacts %zu, dt %.3g s, "
              "strain after the run %.3e, broken bonds %zu\n",
              np, nb, sim.contacts().size(), sim.active_contacts(), dt, rig.strain(),
              sim.bonds().broken.size());
  unsigned lanes = 1;
  std::string scheme = o.scheme;
#if defined(BDEM_SIMULATION_HAS_VECTOR_WIDTH)
  lanes = sim.vector_width();
  if (o.scheme == "automatic" && threads > 1)
    scheme += sim.team_scheme_chosen() == bdem::ForceScheme::owned    ? " (chose owned)"
              : sim.team_scheme_chosen() == bdem::ForceScheme::gather ? " (chose gather)"
                                                                      : " (trial running)";
#endif
  std::printf("# threads %d, scheme %s, bond kernel lanes %u, flags: %s, warm-up %ld steps in %.3g s\n",
              threads, scheme.c_str(), lanes, BDEM_CXX_FLAGS, o.warmup, warm);
  std::printf("# repeats (us/step):");
  for (double v : per_step) std::printf(" %.1f", v * 1e6);
  std::printf("\n");
  std::printf("particles %.0f bonds %.0f threads %d us_per_step %.2f ns_per_particle_step %.2f "
              "ns_per_bond_step %.2f particle_steps_per_s %.4g bond_updates_per_s %.4g "
              "cpu_us_per_step %.2f min_cpu_us_per_step %.2f\n",
              np, nb, threads, median * 1e6, median * 1e9 / np, median * 1e9 / nb, np / median,
              nb / median, cpu_median * 1e6, cpu_per_step.front() * 1e6);
#if defined(BDEM_SIMULATION_HAS_PHASE_TIMES)
  const auto& t = sim.phase_times();
  const double total = t.total();
  if (total > 0) {
    std::printf("# phases (share of the timed steps incl. warm-up):");
    for (std::size_t k = 0; k < t.seconds.size(); ++k)
      std::printf(" %s %.1f%%", t.names[k], 100 * t.seconds[k] / total);
    std::printf("\n");
  }
#endif
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
