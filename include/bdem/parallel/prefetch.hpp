#pragma once
// Software prefetch of the rows a loop will reach a little later.
//
// Why: the bond pass streams a dozen columns at once (particle indices,
// geometry, shear displacement, law state, outputs). Once they no longer fit
// the last-level cache the hardware prefetcher does not run far enough
// ahead on so many streams, and the kernel waits for memory between its
// arithmetic (docs/PERFORMANCE.md, section 2.9). A hint for each cache line
// of the rows a few batches ahead lets the loads overlap the arithmetic. A
// prefetch never faults and changes no result.
#include <bit>
#include <cstddef>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace bdem {

inline constexpr std::size_t cache_line = 64;

// Hints the cache lines of p[0 .. Count) into the cache (a line the range
// only ends in may be left to the next range's hint); ForWrite asks for
// the lines in a writable state (PREFETCHW where the target has it), so
// that the stores that follow need no second trip to memory. Count is a
// constant: the hints unroll into a few instructions.
template <std::size_t Count, bool ForWrite = false, class T>
inline void prefetch_rows([[maybe_unused]] const T* p) {
#if defined(__GNUC__)
  const char* const begin = reinterpret_cast<const char*>(p);
  for (std::size_t o = 0; o < Count * sizeof(T); o += cache_line)
    __builtin_prefetch(begin + o, ForWrite ? 1 : 0, 3);
#endif
}

// Hints the one or two cache lines that the row *p spans: a row of a
// column read at random, e.g. a particle by index (a 24-byte row spans two
// lines one time in four; what the second hint gains is measured in
// docs/PERFORMANCE.md, section 2.11).
template <bool ForWrite = false, class T>
inline void prefetch_row([[maybe_unused]] const T* p) {
  static_assert(sizeof(T) <= cache_line);
#if defined(__GNUC__)
  const char* const begin = reinterpret_cast<const char*>(p);
  __builtin_prefetch(begin, ForWrite ? 1 : 0, 3);
  __builtin_prefetch(begin + sizeof(T) - 1, ForWrite ? 1 : 0, 3);  // (the same line, mostly)
#endif
}

// Writes a row of doubles to memory past the cache (non-temporal stores):
// for rows that another core holds and reads next, which an ordinary store
// would first fetch back from it. stream_fence() after the last one, before
// the other core is told to read (the stores are weakly ordered).
template <class Row>
inline void stream_row(Row& to, const Row& from) {
#if defined(__x86_64__)
  if constexpr (std::is_same_v<std::remove_cvref_t<decltype(from[0])>, double>) {
    auto* const d = reinterpret_cast<long long*>(to.data());
    for (int k = 0; k < int(from.size()); ++k) _mm_stream_si64(d + k, std::bit_cast<long long>(from[k]));
    return;
  }
#endif
  to = from;
}
inline void stream_fence() {
#if defined(__x86_64__)
  _mm_sfence();
#endif
}

}  // namespace bdem
