#pragma once
// Team steps in a row in one OpenMP region (Simulation::run_while):
// between two steps the team waits on a barrier while the master thread
// ends the step, decides and starts the next one. That saves the region's
// fork and join, which cost more than the two waits (docs/PERFORMANCE.md,
// section 2.16).
#include <bdem/core/error.hpp>
#include <bdem/parallel/threads.hpp>

#include <cstddef>
#include <exception>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bdem {

// Runs a region of `threads`: master() on thread 0 (it ends the step
// before, if any, and starts the next; false: leave the region), then
// step(t) on every thread, until master() says no more. An exception of
// master() ends the region and is rethrown after it.
template <class Master, class Step>
void team_region(int threads, SpinBarrier& barrier, Master&& master, Step&& step) {
#ifdef _OPENMP
  bool go = false;
  std::exception_ptr error;
#pragma omp parallel num_threads(threads)
  {
    const std::size_t t = std::size_t(omp_get_thread_num());
    // (a smaller team than asked would never pass the barrier: leave)
    const bool whole = omp_get_num_threads() == threads;
    if (!whole && t == 0)
      error = std::make_exception_ptr(Error(detail::concat(
          "the OpenMP runtime gave ", omp_get_num_threads(), " threads for a team of ", threads,
          "; set OMP_DYNAMIC=false or lower OMP_NUM_THREADS")));
    while (whole) {
      if (t == 0) {
        go = false;
        if (!error) {
          try {
            go = master();
          } catch (...) {
            error = std::current_exception();
          }
        }
      }
      // (the master's writes above are seen by all after the wait)
      barrier.wait(unsigned(threads));
      if (!go) break;
      step(t);
      barrier.wait(unsigned(threads));
    }
  }
  if (error) std::rethrow_exception(error);
#else
  (void)threads, (void)barrier, (void)master, (void)step;
#endif
}

}  // namespace bdem
