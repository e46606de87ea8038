// SpinBarrier (core/parallel.hpp), the team step's waits: no thread leaves
// a wait before every thread has arrived, and each sees what the others
// wrote before it; with more threads than cores too (the short spin, then
// yields). Plain std::threads: the barrier needs nothing of OpenMP.
#include "check.hpp"

#include <bdem/core/parallel.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

namespace {

// `threads` threads, `rounds` rounds: each writes its slot (a plain int),
// waits, reads every slot, waits again. Returns the slots read stale.
int stale_reads(unsigned threads, int rounds) {
  bdem::SpinBarrier barrier;
  std::vector<int> slot(threads, -1);
  std::atomic<int> stale{0};
  std::vector<std::thread> team;
  for (unsigned t = 0; t < threads; ++t)
    team.emplace_back([&, t] {
      std::mt19937 rng(t + 1);
      volatile double sink = 0;
      for (int r = 0; r < rounds; ++r) {
        for (unsigned k = rng() % 2000; k > 0; --k) sink = sink + 1.0;  // (arrive at different times)
        slot[t] = r;
        barrier.wait(threads);
        for (unsigned u = 0; u < threads; ++u)
          if (slot[u] != r) stale.fetch_add(1, std::memory_order_relaxed);
        barrier.wait(threads);
      }
    });
  for (auto& th : team) th.join();
  return stale.load();
}

}  // namespace

int main() {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned threads : {2u, 3u, cores + 2}) {
    const int stale = stale_reads(threads, threads > cores ? 300 : 3000);
    std::printf("%u threads (%u cores): %d stale reads\n", threads, cores, stale);
    CHECK(stale == 0);
  }
  return check::report("test_spin_barrier");
}
