#pragma once
// What every driver's main needs around a run (docs/RUNS.md): the thread
// count, and errors turned into a message and an exit status.
#include <bdem/core/error.hpp>

#include <cstdio>
#include <exception>
#include <thread>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace bdem {

// The machine's load average over the last minute (Linux; < 0: unknown).
inline double load_average() {
  double load = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1;
    std::fclose(f);
  }
  return load;
}

// A team of threads meets several times a step; when other processes keep
// the cores busy, each meeting waits for a thread the system has taken
// off its core, and the team runs many times slower than one thread
// (docs/PERFORMANCE.md, "Threads on a busy machine"). The automatic force
// scheme then falls back to one thread for its steps (SchemeTrial), after
// a trial that runs the team too, and again at every retrial; a forced
// scheme and the neighbour search do not. Says so before a run.
inline void warn_if_cores_busy(int threads) {
  const unsigned cores = std::thread::hardware_concurrency();
  const double load = load_average();
  if (threads > 1 && cores > 0 && load >= 0 && load + threads > cores + 0.5)
    std::fprintf(stderr,
                 "warning: %d threads on %u cores with a load average of %.1f: a team will wait for "
                 "preempted threads (the automatic force scheme falls back to one thread when that is "
                 "faster; --threads 1 skips its trial)\n",
                 threads, cores, load);
}

// Uses `requested` OpenMP threads (0: OpenMP's default: all) and returns
// how many; 1 without OpenMP. The engine's results do not depend on it.
// Warns when the cores are busy with other work (warn_if_cores_busy).
inline int use_threads(int requested) {
#if defined(_OPENMP)
  if (requested > 0) omp_set_num_threads(requested);
  const int threads = omp_get_max_threads();
  warn_if_cores_busy(threads);
  return threads;
#else
  (void)requested;
  return 1;
#endif
}

// Runs `body` (returning the exit status); an error (bdem::Error: bad
// input, a guard trip; or a file system error, out of memory) is printed
// as "error: ..." and exits with status 2.
template <class Body>
int run_guarded(Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}

}  // namespace bdem
