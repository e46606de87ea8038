#pragma once
// Thread helpers of the engine's loops (DESIGN.md, Data: results that do
// not depend on the thread count).
//
// Sums over bonds, contacts or particles are taken over fixed blocks of
// `reduction_block` items, one partial sum per block, and the partials are
// added in block order: the same additions in the same order for any number
// of threads, so energies are bit-identical for 1, 2 or 16 threads. Forces
// are never reduced across threads (see simulation.hpp: each particle
// gathers its own contributions in a fixed order).
//
// A loop runs on a team only when it is worth it: below `min_items` items
// per extra thread the parallel region costs more than it saves (GOMP's
// fork/join and barrier costs are microseconds, far more when the cores are
// shared and a team member is descheduled). A one-thread run (OMP_NUM_THREADS=1
// or --threads 1) never enters the OpenMP runtime in the hot loops.
#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace bdem {

// 256: small enough that a sample of a few thousand particles splits into
// near-equal halves (a block is the unit of the static schedule).
inline constexpr std::size_t reduction_block = 256;

inline std::size_t block_count(std::size_t n, std::size_t block = reduction_block) {
  return (n + block - 1) / block;
}

// Threads a loop over `n` items should use (1 outside OpenMP, inside an
// enclosing parallel region, or when n is too small to share).
inline int team_size(std::size_t n, std::size_t min_items_per_thread) {
#ifdef _OPENMP
  if (omp_in_parallel()) return 1;
  const int t = omp_get_max_threads();
  if (t <= 1) return 1;
  const std::size_t useful = n / (min_items_per_thread > 0 ? min_items_per_thread : 1);
  return useful >= std::size_t(t) ? t : (useful >= 2 ? int(useful) : 1);
#else
  (void)n;
  (void)min_items_per_thread;
  return 1;
#endif
}

// Calls f(block_index, begin, end) for every block of [0, n), on `threads`
// threads (static schedule: thread k gets the k-th contiguous share of the
// blocks, so a thread's items are contiguous in memory).
template <class F>
inline void for_blocks(std::size_t n, int threads, F&& f, std::size_t block = reduction_block) {
  const std::size_t blocks = block_count(n, block);
  if (threads <= 1) {
    for (std::size_t k = 0; k < blocks; ++k) f(k, k * block, k + 1 == blocks ? n : (k + 1) * block);
    return;
  }
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(blocks); ++k) {
    const std::size_t kk = std::size_t(k);
    f(kk, kk * block, kk + 1 == blocks ? n : (kk + 1) * block);
  }
}

}  // namespace bdem
