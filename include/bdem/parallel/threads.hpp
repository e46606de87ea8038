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
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>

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

// Threads a loop over `n` items should use when `available` threads are
// at hand: fewer when n is too small to share.
inline int team_size_of(int available, std::size_t n, std::size_t min_items_per_thread) {
  if (available <= 1) return 1;
  const std::size_t useful = n / (min_items_per_thread > 0 ? min_items_per_thread : 1);
  return useful >= std::size_t(available) ? available : (useful >= 2 ? int(useful) : 1);
}

// Threads a loop over `n` items should use (1 outside OpenMP, inside an
// enclosing parallel region, or when n is too small to share).
inline int team_size(std::size_t n, std::size_t min_items_per_thread) {
#ifdef _OPENMP
  if (omp_in_parallel()) return 1;
  return team_size_of(omp_get_max_threads(), n, min_items_per_thread);
#else
  (void)n;
  (void)min_items_per_thread;
  return 1;
#endif
}

namespace detail {
inline unsigned available_cores() {
#ifdef _OPENMP
  static const unsigned cores = unsigned(omp_get_num_procs());
#else
  static const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
#endif
  return cores;
}
}  // namespace detail

// Waits, in a team of `threads`, until ready() holds: spins a while (a few
// pauses only when the team has more threads than the process has cores:
// the thread it waits for may need its core), then yields.
template <class Ready>
void spin_until(unsigned threads, Ready&& ready) {
  const unsigned spin_limit = threads <= detail::available_cores() ? 4096u : 16u;
  for (unsigned spins = 0; !ready(); ++spins) {
    if (spins < spin_limit) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}

// A barrier for the threads of one parallel region. GOMP's barrier makes
// a futex wake system call in the last thread to arrive, every time, two
// or three times in each team step (timings: docs/PERFORMANCE.md, section
// 2.15). A waiting thread spins, then yields
// (spin_until). Everything a thread wrote before wait() is visible to
// every thread after.
class SpinBarrier {
public:
  // (a copy is a fresh barrier: its state means something inside a region only)
  SpinBarrier() = default;
  SpinBarrier(const SpinBarrier&) {}
  SpinBarrier& operator=(const SpinBarrier&) { return *this; }

  void wait(unsigned threads) {
    const unsigned generation = generation_.load(std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      return;
    }
    spin_until(threads, [&] { return generation_.load(std::memory_order_acquire) != generation; });
  }

private:
  alignas(64) std::atomic<unsigned> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
};

// A stamp one thread of a team sets and others wait for (each on a cache
// line of its own): what the setter wrote before set() is visible to a
// thread once its wait_for() returns.
class SpinFlag {
public:
  SpinFlag() = default;
  SpinFlag(const SpinFlag&) {}
  SpinFlag& operator=(const SpinFlag&) { return *this; }
  void set(std::uint64_t stamp) { stamp_.store(stamp, std::memory_order_release); }
  void wait_for(std::uint64_t stamp, unsigned threads) const {
    spin_until(threads, [&] { return stamp_.load(std::memory_order_acquire) == stamp; });
  }

private:
  alignas(64) std::atomic<std::uint64_t> stamp_{0};
};

// Holds the calling thread's OpenMP team size at one while it lives
// (team_size() then gives 1), and restores the size it found: a step the
// automatic force scheme runs on one thread starts no team in its
// integration or boundaries either, so that no thread of it waits for
// another.
class OneThreadScope {
public:
  OneThreadScope() {
#ifdef _OPENMP
    threads_ = omp_get_max_threads();
    omp_set_num_threads(1);
#endif
  }
  ~OneThreadScope() {
#ifdef _OPENMP
    omp_set_num_threads(threads_);
#endif
  }
  OneThreadScope(const OneThreadScope&) = delete;
  OneThreadScope& operator=(const OneThreadScope&) = delete;

private:
  [[maybe_unused]] int threads_ = 1;
};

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
