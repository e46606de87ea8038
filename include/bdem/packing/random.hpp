#pragma once
// A small, fully specified random number generator for packing (MODEL.md 5:
// "reproducible from a seed"). The standard library's distributions are
// implementation-defined, so a packing drawn with them could differ between
// standard libraries; this one (xoshiro256**, seeded by splitmix64, uniform
// doubles from the top 53 bits) gives the same numbers everywhere.
#include <cstdint>

namespace bdem {

class PackingRandom {
public:
  explicit PackingRandom(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& word : s_) word = splitmix64(z);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  // Uniform in [a, b).
  template <class S>
  S uniform(S a, S b) {
    return a + (b - a) * S(uniform());
  }

  // An independent stream for a sub-task (e.g. placement after drawing).
  PackingRandom split(std::uint64_t stream) {
    std::uint64_t z = next() ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    return PackingRandom(splitmix64(z));
  }

private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& z) {
    std::uint64_t r = (z += 0x9E3779B97F4A7C15ull);
    r = (r ^ (r >> 30)) * 0xBF58476D1CE4E5B9ull;
    r = (r ^ (r >> 27)) * 0x94D049BB133111EBull;
    return r ^ (r >> 31);
  }
  std::uint64_t s_[4];
};

}  // namespace bdem
