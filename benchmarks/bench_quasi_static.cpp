// Fewer steps, honestly: what mass scaling and the adaptive time step do
// to the monotonic compression curve of the default sample
// (docs/PERFORMANCE.md, "Fewer steps").
//
//   bench_quasi_static [--rate R] [--strain E] [--packing-cache DIR] [--packing FILE]
//                      [--configs LIST] [--curves FILE]
//
// Each configuration runs the same packing through the same rig (platens,
// strain rate R /s, to strain E) and records the stress on a fixed strain
// grid; the first configuration is the reference. LIST is comma-separated:
//   uniform:F   SimulationSettings::mass_scaling = F (dt grows as sqrt F)
//   target:F    time_step_target = F x the unscaled step (per-particle scaling)
//   adaptive    adaptive_time_step (unscaled masses)
// Printed per configuration: steps, wall and CPU time, dt, added mass,
// E (secant 10-40 % of the peak), f_c, eps_c, the largest kinetic/elastic
// energy ratio past 0.2 eps_c, and the largest stress deviation from the
// reference curve over the grid, relative to its f_c.
#include "bench_options.hpp"

#include <bdem/concrete.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Config {
  std::string name;
  double uniform = 1, target = 0;
  bool adaptive = false;
};

struct Result {
  std::uint64_t steps = 0;
  double wall = 0, cpu = 0, dt_first = 0, dt_min = 1e300, dt_max = 0, added = 0;
  double E = NAN, f_c = 0, eps_c = 0, worst_qs = 0;
  std::uint64_t estimates = 0;
  std::vector<double> stress;  // on the grid
};

}  // namespace

int main(int argc, char** argv) try {
  double rate = 1.0, final_strain = 4e-3;
  std::string cache = ".", list = "uniform:1,uniform:4,uniform:16,target:2,target:4,adaptive", curves;
  std::string packing_file;  // instead of the default sample (its cache)
  bench::Options args(argc, argv,
                      "bench_quasi_static [--rate R] [--strain E] [--packing-cache DIR] [--packing FILE] "
                      "[--configs uniform:F,target:F,adaptive,...] [--curves FILE]");
  while (args.next()) {
    if (args.is("--rate")) rate = args.number();
    else if (args.is("--strain")) final_strain = args.number();
    else if (args.is("--packing-cache")) cache = args.text();
    else if (args.is("--packing")) packing_file = args.text();
    else if (args.is("--configs")) list = args.text();
    else if (args.is("--curves")) curves = args.text();
    else args.unknown();
  }
  std::vector<Config> configs;
  {
    std::stringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
      Config c;
      c.name = item;
      if (item.rfind("uniform:", 0) == 0) c.uniform = std::stod(item.substr(8));
      else if (item.rfind("target:", 0) == 0) c.target = std::stod(item.substr(7));
      else if (item == "adaptive") c.adaptive = true;
      else throw bdem::Error("--configs entry '" + item + "': uniform:F, target:F or adaptive");
      configs.push_back(c);
    }
  }
  namespace fs = std::filesystem;
  const fs::path file = fs::path(cache) / "bench_step_packing_scale1_seed1.txt";
  bdem::Packing<double> packing;
  if (!packing_file.empty()) {
    packing = bdem::read_packing_text<double>(packing_file);
  } else if (fs::exists(file)) {
    packing = bdem::read_packing_text<double>(file.string());
  } else {
    packing = bdem::generate_packing(bdem::default_packing_settings<double>());
    fs::create_directories(cache);
    bdem::write_packing_text(file.string(), packing);
  }
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const bdem::ConcreteParameters model;
  const std::size_t grid = 200;
  double dt0 = 0;
  std::vector<Result> results;
  for (const auto& c : configs) {
    bdem::SimulationSettings<double> ss;
    ss.local_damping = 0.3;
    ss.time_step_safety = 0.3;
    ss.mass_scaling = c.uniform;
    ss.adaptive_time_step = c.adaptive;
    if (c.target > 0) {
      if (dt0 == 0) throw bdem::Error("target:F needs an unscaled configuration first");
      ss.time_step_target = c.target * dt0;
    }
    using Sim = bdem::ConcreteSimulation;
    Sim sim(bdem::concrete_particles(packing, model), bdem::make_concrete_table(model), ss);
    sim.create_bonds(model.bonding);
    bdem::RigSettings<double> rs;
    rs.strain_rate = rate;
    const double d = packing.domain.get("diameter");
    rs.area = bdem::pi<double> * 0.25 * d * d;
    bdem::CompressionRig<Sim> rig(sim, bdem::Protocol::monotonic(final_strain), rs, model.platen);
    Result r;
    r.dt_first = sim.time_step();
    if (c.uniform == 1 && c.target == 0 && !c.adaptive && dt0 == 0) dt0 = r.dt_first;
    r.added = c.target > 0 ? sim.added_mass_fraction() : c.uniform - 1;
    r.stress.assign(grid + 1, NAN);
    std::size_t next = 0;
    double last_strain = 0, last_stress = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    std::vector<std::pair<double, double>> samples;  // (strain, stress) every 100 steps
    std::vector<double> qs;
    while (!rig.finished()) {
      sim.step();
      const double dt = sim.time_step();
      r.dt_min = std::min(r.dt_min, dt);
      r.dt_max = std::max(r.dt_max, dt);
      const double strain = rig.strain(), stress = rig.stress();
      while (next <= grid && strain >= final_strain * double(next) / double(grid)) {
        const double at = final_strain * double(next) / double(grid);
        const double t = strain > last_strain ? (at - last_strain) / (strain - last_strain) : 1.0;
        r.stress[next++] = last_stress + t * (stress - last_stress);
      }
      last_strain = strain;
      last_stress = stress;
      if (sim.step_count() % 100 == 0) {
        const auto& e = sim.energy();
        const double elastic = e.bond_stored + e.contact_stored + e.boundary_stored;
        samples.push_back({strain, stress});
        qs.push_back(elastic > 0 ? e.kinetic / elastic : 0.0);
      }
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.cpu = cpu_seconds() - c0;
    r.steps = sim.step_count();
    r.estimates = sim.time_step_estimates();
    for (const auto& [e, s] : samples)
      if (s > r.f_c) {
        r.f_c = s;
        r.eps_c = e;
      }
    for (std::size_t k = 0; k < samples.size(); ++k)
      if (samples[k].first > 0.2 * r.eps_c) r.worst_qs = std::max(r.worst_qs, qs[k]);
    // Secant modulus between 10 % and 40 % of the peak, before it.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (const auto& [e, s] : samples) {
      if (e > r.eps_c) break;
      if (s < 0.1 * r.f_c || s > 0.4 * r.f_c) continue;
      sx += e; sy += s; sxx += e * e; sxy += e * s;
      ++n;
    }
    if (n >= 3) r.E = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    results.push_back(r);
    std::printf("%-12s steps %9llu  wall %7.1f s  cpu %7.1f s  dt %.3g s (min %.3g, max %.3g, %llu estimates)  "
                "added mass %.3g  E %.4g GPa  f_c %.4g MPa  eps_c %.4g  max KE/E %.3g\n",
                c.name.c_str(), (unsigned long long)r.steps, r.wall, r.cpu, r.dt_first, r.dt_min,
                r.dt_max, (unsigned long long)r.estimates, r.added, r.E / 1e9, r.f_c / 1e6, r.eps_c,
                r.worst_qs);
    std::fflush(stdout);
  }
  std::printf("# sample %zu particles, strain rate %.3g /s to strain %.3g, damping 0.3, safety 0.3, "
              "%d thread(s), flags %s\n",
              packing.size(), rate, final_strain, threads, BDEM_CXX_FLAGS);
  const Result& ref = results.front();
  std::printf("# relative to %s: steps, curve deviation max |s - s_ref| / f_c_ref over the strain grid "
              "(and up to the peak), f_c and E changes\n",
              configs.front().name.c_str());
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    double worst = 0, worst_pre = 0;
    for (std::size_t g = 0; g <= grid; ++g) {
      if (std::isnan(r.stress[g]) || std::isnan(ref.stress[g])) continue;
      const double dev = std::abs(r.stress[g] - ref.stress[g]) / ref.f_c;
      worst = std::max(worst, dev);
      if (final_strain * double(g) / double(grid) <= ref.eps_c) worst_pre = std::max(worst_pre, dev);
    }
    std::printf("%-12s steps x%.3f  deviation %.3g (pre-peak %.3g)  f_c %+.3g %%  E %+.3g %%\n",
                configs[k].name.c_str(), double(r.steps) / double(ref.steps), worst, worst_pre,
                100 * (r.f_c / ref.f_c - 1), 100 * (r.E / ref.E - 1));
  }
  if (!curves.empty()) {
    std::ofstream out(curves);
    out << "strain";
    for (const auto& c : configs) out << "," << c.name;
    out << "\n";
    for (std::size_t g = 0; g <= grid; ++g) {
      out << final_strain * double(g) / double(grid);
      for (const auto& r : results) out << "," << r.stress[g];
      out << "\n";
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
