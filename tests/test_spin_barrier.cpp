// SpinBarrier (parallel/threads.hpp), the team step's waits: no thread leaves
// a wait before every thread has arrived, and each sees what the others
// wrote before it; with more threads than cores too (the short spin, then
// yields). SpinFlag, the owned pass's halo wait: a reader that waits for
// a stamp sees what the setter wrote before setting it. Plain
// std::threads: neither needs anything of OpenMP.
#include "check.hpp"

#include <bdem/parallel/threads.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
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

// One writer fills a row of plain ints with the round and sets the flag to
// it; one reader waits for that stamp and reads the row. Returns the
// entries read stale. (A second flag sends the reader's "done" back, so
// the writer never overwrites a row still being read.)
int stale_flag_reads(int rounds) {
  bdem::SpinFlag ready, done;
  std::vector<int> row(256, -1);
  std::atomic<int> stale{0};
  std::thread writer([&] {
    for (int r = 1; r <= rounds; ++r) {
      if (r > 1) done.wait_for(std::uint64_t(r - 1), 2);
      for (int& x : row) x = r;
      ready.set(std::uint64_t(r));
    }
  });
  std::thread reader([&] {
    for (int r = 1; r <= rounds; ++r) {
      ready.wait_for(std::uint64_t(r), 2);
      for (int x : row)
        if (x != r) stale.fetch_add(1, std::memory_order_relaxed);
      done.set(std::uint64_t(r));
    }
  });
  writer.join();
  reader.join();
  return stale.load();
}

}  // namespace

int main() {
  const int flag_stale = stale_flag_reads(3000);
  std::printf("flag: %d stale reads\n", flag_stale);
  CHECK(flag_stale == 0);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned threads : {2u, 3u, cores + 2}) {
    const int stale = stale_reads(threads, threads > cores ? 300 : 3000);
    std::printf("%u threads (%u cores): %d stale reads\n", threads, cores, stale);
    CHECK(stale == 0);
  }
  return check::report("test_spin_barrier");
}
