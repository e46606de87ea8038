// Neighbour-search build time versus N on a concrete-like packing:
// CellGridSearch (hierarchical grid), CgalKdTreeSearch (CGAL kd-tree) and
// BruteForceSearch (to N = 1e4). items_per_second counts particles.
//
// Packing (not timed): a cube of side L; aggregates r in [5, 10] mm placed
// by random sequential addition (largest first, at least 0.75 mm apart) up
// to 30 % of the volume; mortar r in [0.5, 1] mm on a simple cubic lattice
// of spacing 1.5 mm (the mean mortar diameter), jittered by +-0.15 mm, at the
// sites that do not overlap an aggregate. Size ratio 10, solid fraction
// ~0.65, reported per run. Particle order is shuffled (a generator's order
// carries no spatial locality) unless the name says "sorted" (lattice order).
//
// Searches: bonding (Eq. 1, scale 1 + gamma = 1.1, margin 0) for every
// backend; contact candidates (scale 1, Verlet skin 0.1 mm) for the grid.
//
// --packing FILE (repeatable) adds a packing file written by make_packing,
// in its own (Morton) order, searched by the grid and the CGAL kd-tree:
// eq1/ (the bonding candidates of Eq. 1, scale 1 + gamma with --gamma G,
// default 0.5 as the shipped configs) and relax/ (the packing generator's
// relaxation lists at full size: scale 1.02, margin the smallest radius).
//   bench_neighbour_search [--packing FILE]... [--gamma G] [benchmark flags]
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/search/brute_force.hpp>
#include <bdem/search/cell_grid.hpp>
#ifdef BDEM_HAS_CGAL
#include <bdem/search/cgal_kd_tree.hpp>
#endif
#include <benchmark/benchmark.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#ifndef BDEM_CXX_FLAGS
#define BDEM_CXX_FLAGS "unknown"
#endif

namespace {

using bdem::Vec3;

struct Packing {
  std::vector<Vec3<double>> x;
  std::vector<double> r;
  double solid_fraction = 0;
  std::size_t aggregates = 0;
};

Packing make_packing(double side, std::uint64_t seed) {
  constexpr double mm = 1e-3, pi = 3.141592653589793;
  const double a = 1.5 * mm, jitter = 0.15 * mm, gap = 0.75 * mm, phi_aggregate = 0.30;
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing p;

  // Aggregates: random sequential addition, largest first.
  std::vector<double> radii;
  double volume = 0;
  while (true) {
    const double r = (5 + 5 * u(gen)) * mm;
    const double v = 4.0 / 3.0 * pi * r * r * r;
    if (volume + v > phi_aggregate * side * side * side) break;
    radii.push_back(r);
    volume += v;
  }
  std::sort(radii.rbegin(), radii.rend());
  std::vector<Vec3<double>> centres;
  std::vector<double> placed;
  for (double r : radii) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Vec3<double> c = side * Vec3<double>(u(gen), u(gen), u(gen));
      bool clear = true;
      for (std::size_t k = 0; k < centres.size() && clear; ++k)
        clear = (c - centres[k]).norm() >= r + placed[k] + gap;
      if (clear) {
        centres.push_back(c);
        placed.push_back(r);
        break;
      }
    }
  }
  // Mortar: jittered lattice; a site is dropped if its sphere overlaps an
  // aggregate (marked aggregate by aggregate over its bounding box).
  const auto m = std::max<std::size_t>(1, std::size_t(side / a));
  std::vector<Vec3<double>> site(m * m * m);
  std::vector<double> site_r(m * m * m);
  std::vector<char> keep(m * m * m, 1);
  for (std::size_t k = 0; k < m; ++k)
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t s = i + m * (j + m * k);
        site[s] = a * Vec3<double>(double(i), double(j), double(k)) +
                  jitter * Vec3<double>(2 * u(gen) - 1, 2 * u(gen) - 1, 2 * u(gen) - 1);
        site_r[s] = (0.5 + 0.5 * u(gen)) * mm;
      }
  for (std::size_t g = 0; g < centres.size(); ++g) {
    const double reach = placed[g] + 1.0 * mm + jitter;
    std::array<std::size_t, 3> lo, hi;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::size_t(std::max(0.0, std::floor((centres[g][d] - reach) / a)));
      hi[d] = std::min(m - 1, std::size_t(std::max(0.0, std::ceil((centres[g][d] + reach) / a))));
    }
    for (std::size_t k = lo[2]; k <= hi[2]; ++k)
      for (std::size_t j = lo[1]; j <= hi[1]; ++j)
        for (std::size_t i = lo[0]; i <= hi[0]; ++i) {
          const std::size_t s = i + m * (j + m * k);
          if ((site[s] - centres[g]).norm() < placed[g] + site_r[s]) keep[s] = 0;
        }
  }
  for (std::size_t g = 0; g < centres.size(); ++g) {
    p.x.push_back(centres[g]);
    p.r.push_back(placed[g]);
  }
  p.aggregates = centres.size();
  for (std::size_t s = 0; s < site.size(); ++s)
    if (keep[s]) {
      p.x.push_back(site[s]);
      p.r.push_back(site_r[s]);
    }
  double solid = 0;
  for (double r : p.r) solid += 4.0 / 3.0 * pi * r * r * r;
  p.solid_fraction = solid / (side * side * side);
  return p;
}

// About n_target particles: the side is rescaled until the count is within 3 %.
Packing make_packing(std::size_t n_target, bool shuffled) {
  double side = 1.5e-3 * std::cbrt(double(n_target) / 0.65);
  Packing p = make_packing(side, 12345 + n_target);
  for (int round = 0; round < 4 && std::abs(double(p.x.size()) / double(n_target) - 1) > 0.03;
       ++round) {
    side *= std::cbrt(double(n_target) / double(p.x.size()));
    p = make_packing(side, 12345 + n_target);
  }
  std::mt19937_64 gen(999 + n_target);
  if (shuffled) {
    std::vector<std::size_t> order(p.x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), gen);
    Packing q = p;
    for (std::size_t i = 0; i < order.size(); ++i) {
      q.x[i] = p.x[order[i]];
      q.r[i] = p.r[order[i]];
    }
    p = std::move(q);
  }
  return p;
}

const Packing& packing(std::size_t n, bool shuffled) {
  static std::map<std::pair<std::size_t, bool>, Packing> cache;
  auto it = cache.find({n, shuffled});
  if (it == cache.end()) it = cache.emplace(std::pair{n, shuffled}, make_packing(n, shuffled)).first;
  return it->second;
}

template <class Search>
void run_on(benchmark::State& state, const Packing& p, double scale, double margin) {
  Search search;
  bdem::PairList pairs;
  const std::span<const Vec3<double>> x(p.x);
  const std::span<const double> r(p.r);
  search.find_pairs(x, r, scale, margin, pairs);  // warm buffers, as in Verlet rebuilds
  for (auto _ : state) {
    search.find_pairs(x, r, scale, margin, pairs);
    benchmark::DoNotOptimize(pairs.neighbours.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.x.size()));
  state.counters["particles"] = double(p.x.size());
  state.counters["aggregates"] = double(p.aggregates);
  state.counters["pairs_per_particle"] = double(pairs.size()) / double(p.x.size());
  state.counters["solid_fraction"] = p.solid_fraction;
}

template <class Search>
void run(benchmark::State& state, bool shuffled, double scale, double margin) {
  run_on<Search>(state, packing(std::size_t(state.range(0)), shuffled), scale, margin);
}

Packing read_file(const std::string& path) {
  const auto f = bdem::read_packing_text<double>(path);
  Packing p;
  p.x.assign(f.position.begin(), f.position.end());
  p.r.assign(f.radius.begin(), f.radius.end());
  double solid = 0;
  for (double r : p.r) solid += 4.0 / 3.0 * 3.141592653589793 * r * r * r;
  p.solid_fraction = solid / bdem::make_domain(f.domain)->volume();
  for (auto ph : f.phase) p.aggregates += f.phase_names[ph] == "aggregate";
  return p;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  // Our own options first; the rest goes to Google Benchmark.
  std::vector<std::string> files;
  double gamma = 0.5;
  {
    int kept = 1;
    for (int a = 1; a < argc; ++a) {
      if (std::strcmp(argv[a], "--packing") == 0 && a + 1 < argc) {
        files.push_back(argv[++a]);
      } else if (std::strcmp(argv[a], "--gamma") == 0 && a + 1 < argc) {
        gamma = std::stod(argv[++a]);
      } else {
        argv[kept++] = argv[a];
      }
    }
    argc = kept;
  }
  static std::deque<Packing> from_files;  // stable addresses for the lambdas
  for (const auto& f : files) {
    const Packing& p = from_files.emplace_back(read_file(f));
    const std::string name = f.substr(f.find_last_of('/') + 1) + "/" + std::to_string(p.x.size());
    const double rmin = *std::min_element(p.r.begin(), p.r.end());
    std::printf("packing %s: %zu particles (%zu aggregates), solid fraction %.4f\n", f.c_str(),
                p.x.size(), p.aggregates, p.solid_fraction);
    benchmark::RegisterBenchmark(("eq1/CellGridSearch/" + name).c_str(), [&p, gamma](benchmark::State& s) {
      run_on<bdem::CellGridSearch<double>>(s, p, 1 + gamma, 0.0);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
#ifdef BDEM_HAS_CGAL
    benchmark::RegisterBenchmark(("eq1/CgalKdTreeSearch/" + name).c_str(), [&p, gamma](benchmark::State& s) {
      run_on<bdem::CgalKdTreeSearch<double>>(s, p, 1 + gamma, 0.0);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
#endif
    benchmark::RegisterBenchmark(("relax/CellGridSearch/" + name).c_str(), [&p, rmin](benchmark::State& s) {
      run_on<bdem::CellGridSearch<double>>(s, p, 1.02, rmin);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
#ifdef BDEM_HAS_CGAL
    benchmark::RegisterBenchmark(("relax/CgalKdTreeSearch/" + name).c_str(), [&p, rmin](benchmark::State& s) {
      run_on<bdem::CgalKdTreeSearch<double>>(s, p, 1.02, rmin);
    })->Unit(benchmark::kMillisecond)->UseRealTime();
#endif
  }
  const double bond_scale = 1.1, skin = 0.1e-3;
  const std::vector<std::int64_t> sizes{1000, 10000, 100000, 1000000};
  for (auto n : sizes) {
    benchmark::RegisterBenchmark("bonding/CellGridSearch", [=](benchmark::State& s) {
      run<bdem::CellGridSearch<double>>(s, true, bond_scale, 0.0);
    })->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
#ifdef BDEM_HAS_CGAL
  for (auto n : sizes) {
    benchmark::RegisterBenchmark("bonding/CgalKdTreeSearch", [=](benchmark::State& s) {
      run<bdem::CgalKdTreeSearch<double>>(s, true, bond_scale, 0.0);
    })->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
#endif
  for (auto n : {std::int64_t(1000), std::int64_t(10000)}) {
    benchmark::RegisterBenchmark("bonding/BruteForceSearch", [=](benchmark::State& s) {
      run<bdem::BruteForceSearch<double>>(s, true, bond_scale, 0.0);
    })->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  for (auto n : sizes) {
    benchmark::RegisterBenchmark("contact/CellGridSearch", [=](benchmark::State& s) {
      run<bdem::CellGridSearch<double>>(s, true, 1.0, skin);
    })->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  for (auto n : sizes) {
    benchmark::RegisterBenchmark("contact_sorted/CellGridSearch", [=](benchmark::State& s) {
      run<bdem::CellGridSearch<double>>(s, false, 1.0, skin);
    })->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
  }

  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  benchmark::AddCustomContext("cpu_model", cpu_model());
  benchmark::AddCustomContext("omp_threads", std::to_string(threads));
  benchmark::AddCustomContext("cxx_flags", BDEM_CXX_FLAGS);
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("packing",
                              "aggregates r 5-10 mm (RSA, 30 % vol) + mortar r 0.5-1 mm on a "
                              "jittered 1.5 mm lattice, shuffled order unless 'sorted'");
  benchmark::AddCustomContext("eq1_gamma", std::to_string(gamma));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
