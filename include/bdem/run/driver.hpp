#pragma once
// What every driver's main needs around a run (docs/RUNS.md): the thread
// count, and errors turned into a message and an exit status.
#include <bdem/core/error.hpp>

#include <cstdio>
#include <exception>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace bdem {

// Uses `requested` OpenMP threads (0: OpenMP's default: all) and returns
// how many; 1 without OpenMP. The engine's results do not depend on it.
inline int use_threads(int requested) {
#if defined(_OPENMP)
  if (requested > 0) omp_set_num_threads(requested);
  return omp_get_max_threads();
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
