// Packing time versus particle count (MODEL.md 5): the default mix
// (aggregates 5-10 mm on the Fuller curve at volume fraction 0.375, mortar
// radii 0.8-1.6 mm, solid fraction 0.62) in cylinders of height 2 x
// diameter sized for 1e3 ... 1e6 particles, and the paper's 100 mm x 200 mm
// cylinder at the default (paper) mortar size, 0.6-1.2 mm radius.
// Prints time, relaxation iterations, neighbour-list builds, time / N and
// time / (N log N), and the growth exponent between sizes (1: linear).
//
//   bench_packing [--max N] [--sizes N1,N2,...] [--no-paper] [--threads T]
#include "bench_options.hpp"

#include <bdem/packing/generator.hpp>
#include <bdem/packing/statistics.hpp>

#include <chrono>
#include <sys/resource.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#ifndef BDEM_CXX_FLAGS
#define BDEM_CXX_FLAGS "(unknown)"
#endif

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

double cpu_seconds() {  // user + system time of all threads so far
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Row {
  std::size_t n = 0;
  double seconds = 0, cpu = 0, solid = 0, grading = 0;
  std::size_t iterations = 0, builds = 0;
};

Row run(const bdem::PackingSettings<double>& s) {
  bdem::PackingReport<double> rep;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  const auto p = bdem::generate_packing(s, &rep);
  Row r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu = cpu_seconds() - c0;
  r.n = p.size();
  r.iterations = rep.iterations;
  r.builds = rep.list_builds;
  const auto st = bdem::packing_statistics(p, &s.grading);
  r.solid = st.solid_fraction;
  r.grading = st.max_grading_error;
  return r;
}

void print(const Row& r, const Row* previous) {
  const double nlogn = double(r.n) * std::log(double(r.n));
  std::printf("%9zu %9.2f %9.2f %7zu %6zu %10.3f %12.4f %7.4f %6.2f", r.n, r.seconds, r.cpu,
              r.iterations, r.builds, 1e6 * r.cpu / double(r.n), 1e6 * r.cpu / nlogn, r.solid,
              100 * r.grading);
  if (previous)
    std::printf("   %5.2f", std::log(r.cpu / previous->cpu) /
                                std::log(double(r.n) / double(previous->n)));
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) try {
  std::vector<double> sizes = {1e3, 1e4, 1e5, 1e6};
  bool paper = true;
  bench::Options args(argc, argv, "bench_packing [--max N] [--sizes N1,N2,...] [--no-paper] [--threads T]");
  while (args.next()) {
    if (args.is("--max")) {
      const double m = args.number();
      sizes.clear();
      for (double n = 1e3; n <= m * 1.0001; n *= 10) sizes.push_back(n);
    } else if (args.is("--sizes")) {
      sizes = args.numbers();
    } else if (args.is("--no-paper")) {
      paper = false;
    } else if (args.is("--threads")) {
      [[maybe_unused]] const long t = args.integer();
#if defined(_OPENMP)
      if (t < 1) args.fail("expected at least 1");
      omp_set_num_threads(int(t));
#endif
    } else {
      args.unknown();
    }
  }
  int threads = 1;
#if defined(_OPENMP)
  threads = omp_get_max_threads();
#endif
  std::printf("bench_packing: CPU %s, %d thread(s), flags %s\n", cpu_model().c_str(), threads,
              BDEM_CXX_FLAGS);

  // Particles per m^3 of the default mix, from the default sample.
  const auto base = bdem::default_packing_settings<double>();
  const Row ref = run(base);
  const double density = double(ref.n) / bdem::make_domain(base.domain)->volume();
  std::printf("default sample (40 x 80 mm): %zu particles, %.3f s wall, %.3f s CPU, %zu "
              "iterations\n\n",
              ref.n, ref.seconds, ref.cpu, ref.iterations);

  std::printf("default mix in cylinders H = 2 D:\n");
  std::printf("(wall and CPU seconds; per-particle costs and the slope d ln(CPU) / d ln N use CPU "
              "time, which a busy machine disturbs less)\n");
  std::printf("%9s %9s %9s %7s %6s %10s %12s %7s %6s   %5s\n", "N", "wall s", "CPU s", "iters",
              "builds", "us/N", "us/(N ln N)", "solid", "grad%", "slope");
  Row previous;
  bool have_previous = false;
  std::vector<Row> rows;
  for (double target : sizes) {
    auto s = base;
    const double volume = target / density;
    const double d = std::cbrt(2 * volume / bdem::pi<double>);
    s.domain = bdem::DomainSpec<double>::cylinder(d, 2 * d);
    const Row r = run(s);
    print(r, have_previous ? &previous : nullptr);
    rows.push_back(r);
    previous = r;
    have_previous = true;
  }
  if (rows.size() >= 2) {
    // Least-squares slope of log t against log N.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& r : rows) {
      const double x = std::log(double(r.n)), y = std::log(r.cpu);
      sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    const double m = double(rows.size());
    std::printf("fitted growth: CPU time ~ N^%.3f over N = %zu ... %zu\n",
                (m * sxy - sx * sy) / (m * sxx - sx * sx), rows.front().n, rows.back().n);
  }
  if (paper) {
    const auto s = bdem::paper_packing_settings<double>();
    const Row r = run(s);
    std::printf("\npaper sample (100 x 200 mm cylinder, aggregates 4.75-10 mm, mortar radius "
                "0.6-1.2 mm): %zu particles, %.2f s wall, %.2f s CPU, %zu iterations, %zu builds, "
                "solid fraction %.4f, worst sieve error %.2f points\n",
                r.n, r.seconds, r.cpu, r.iterations, r.builds, r.solid, 100 * r.grading);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_packing: %s\n", e.what());
  return 1;
}
