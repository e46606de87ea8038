// The leapfrog update alone (integrate/leapfrog.hpp), block by block as the
// engine's step calls it: ns per particle for a sweep of N particles, one
// thread, median of 31 repeats of 5 sweeps
// (docs/archive/PERFORMANCE-history-2026-12-22.md, 2.11).
// Usage: bench_integrator [N ...]   (default 10000 1000000)
#include <bdem/parallel/threads.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/integrate/leapfrog.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#ifndef BDEM_CXX_FLAGS
#define BDEM_CXX_FLAGS "unknown"
#endif

namespace {

void sweep(std::size_t n) {
  using namespace bdem;
  ParticleStore<double> p;
  for (std::size_t k = 0; k < n; ++k) p.add(Vec3<double>(double(k) * 1e-3, 0, 0), 1e-3, 2400, 0);
  for (std::size_t k = 0; k < n; ++k) {
    p.force[k] = Vec3<double>(1e-3 * double(k % 7), -2e-3, 3e-3);
    p.torque[k] = Vec3<double>(1e-6, 0, -1e-6);
  }
  const IntegratorSettings<double> set{0.3, Vec3<double>::Zero(), 0};
  std::vector<double> partial(4 * block_count(n));
  std::vector<double> ns;
  constexpr int sweeps = 5;
  for (int r = 0; r < 31; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < sweeps; ++s)
      for (std::size_t k = 0; k < block_count(n); ++k)
        Leapfrog<double>::advance_block(p, 1e-9, set, k * reduction_block,
                                        std::min(n, (k + 1) * reduction_block), &partial[4 * k]);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ns.push_back(1e9 * seconds / sweeps / double(n));
  }
  std::sort(ns.begin(), ns.end());
  std::printf("particles %zu ns_per_particle %.2f min %.2f\n", n, ns[ns.size() / 2], ns.front());
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("# bench_integrator: leapfrog with local damping, one thread, flags: %s\n", BDEM_CXX_FLAGS);
  std::vector<std::size_t> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::stoul(argv[k]));
  if (sizes.empty()) sizes = {10000, 1000000};
  for (std::size_t n : sizes) sweep(n);
  return 0;
}
