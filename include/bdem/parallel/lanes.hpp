#pragma once
// Lanes<W>: W doubles in one x86 vector register (2: SSE2, 4: AVX,
// 8: AVX-512F), with the few operations the pair kernels need. Every
// operation is the IEEE operation of the scalar code, lane by lane, so a
// kernel written once on Lanes<W> gives bit-identical results at every
// width (and to the scalar code it mirrors).
//
// The binary stays portable: the 4- and 8-lane operations carry a target
// attribute, and a kernel instantiated on them must be called from a
// function with the same target (BDEM_LANES_KERNEL), which inlines them
// (flatten). vector_width_supported() says at run time what the CPU and OS
// offer. Those kernels are compiled with fp-contract=off: AVX-512F has
// fused multiply-adds, and GCC would otherwise contract a * b + c into one
// rounding where the scalar code has two.
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#if defined(__x86_64__) && defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define BDEM_HAS_LANES 1
// The 4- and 8-lane kernels rely on GCC inlining the generic templates into
// their target functions before it checks the vector ABI; clang checks
// first and refuses, so clang builds get the 2-lane kernels only.
#if !defined(__clang__)
#define BDEM_HAS_WIDE_LANES 1
#endif
#endif

namespace bdem {

#if defined(BDEM_HAS_LANES)

#if defined(__clang__)
#define BDEM_LANES_KERNEL(isa) [[gnu::target(isa), gnu::flatten]]
#else
#define BDEM_LANES_KERNEL(isa) [[gnu::target(isa), gnu::flatten, gnu::optimize("fp-contract=off")]]
#endif

template <int W>
struct Lanes;

template <>
struct Lanes<2> {
  static constexpr int width = 2;
  using Mask = __m128d;
  __m128d v;
  // Lane l holds f(l).
  template <class F>
  static Lanes make(F f) {
    return {_mm_set_pd(f(1), f(0))};
  }
  static Lanes broadcast(double a) { return {_mm_set1_pd(a)}; }
  static Lanes load(const double* p) { return {_mm_loadu_pd(p)}; }
  // Components k = 0, 1, 2 of W consecutive 3-vectors at p (x0 y0 z0 x1 ...).
  static void load3(const double* p, Lanes (&c)[3]) {
    for (int k = 0; k < 3; ++k) c[k] = make([&](int l) { return p[3 * l + k]; });
  }
  void store(double* p) const { _mm_storeu_pd(p, v); }
  friend Lanes operator+(Lanes a, Lanes b) { return {_mm_add_pd(a.v, b.v)}; }
  friend Lanes operator-(Lanes a, Lanes b) { return {_mm_sub_pd(a.v, b.v)}; }
  friend Lanes operator*(Lanes a, Lanes b) { return {_mm_mul_pd(a.v, b.v)}; }
  friend Lanes operator/(Lanes a, Lanes b) { return {_mm_div_pd(a.v, b.v)}; }
  friend Lanes sqrt(Lanes a) { return {_mm_sqrt_pd(a.v)}; }
  friend Mask positive(Lanes a) { return _mm_cmpgt_pd(a.v, _mm_setzero_pd()); }
  friend Mask less_equal(Lanes a, Lanes b) { return _mm_cmple_pd(a.v, b.v); }
  friend Mask less(Lanes a, Lanes b) { return _mm_cmplt_pd(a.v, b.v); }
  static int bits(Mask m) { return _mm_movemask_pd(m); }
  // Indices into a table of at most 8 entries (Slots), and the lanes
  // table[slot l].
  struct Slots {
    int k[2];
  };
  template <class F>
  static Slots slots(F f) {
    return {{int(f(0)), int(f(1))}};
  }
  // The slots of W consecutive 16-bit indices.
  static Slots slots_of(const std::uint16_t* p) {
    return slots([&](int l) { return p[l]; });
  }
  static Lanes lookup(const double* table, const Slots& s) {
    return make([&](int l) { return table[s.k[l]]; });
  }
  friend Lanes abs(Lanes a) { return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)}; }
  // |magnitude| with the sign of s (magnitude >= 0), bit for bit.
  friend Lanes with_sign_of(Lanes magnitude, Lanes s) {
    return {_mm_or_pd(magnitude.v, _mm_and_pd(_mm_set1_pd(-0.0), s.v))};
  }
  // mask ? a : b, lane by lane, bit for bit.
  friend Lanes select(Mask m, Lanes a, Lanes b) {
    return {_mm_or_pd(_mm_and_pd(m, a.v), _mm_andnot_pd(m, b.v))};
  }
};

#if defined(BDEM_HAS_WIDE_LANES)
#define BDEM_AVX [[gnu::target("avx")]]
template <>
struct Lanes<4> {
  static constexpr int width = 4;
  using Mask = __m256d;
  __m256d v;
  template <class F>
  BDEM_AVX static Lanes make(F f) {
    return {_mm256_set_pd(f(3), f(2), f(1), f(0))};
  }
  BDEM_AVX static Lanes broadcast(double a) { return {_mm256_set1_pd(a)}; }
  BDEM_AVX static Lanes load(const double* p) { return {_mm256_loadu_pd(p)}; }
  BDEM_AVX static void load3(const double* p, Lanes (&c)[3]) {
    for (int k = 0; k < 3; ++k) c[k] = make([&](int l) { return p[3 * l + k]; });
  }
  BDEM_AVX void store(double* p) const { _mm256_storeu_pd(p, v); }
  BDEM_AVX friend Lanes operator+(Lanes a, Lanes b) { return {_mm256_add_pd(a.v, b.v)}; }
  BDEM_AVX friend Lanes operator-(Lanes a, Lanes b) { return {_mm256_sub_pd(a.v, b.v)}; }
  BDEM_AVX friend Lanes operator*(Lanes a, Lanes b) { return {_mm256_mul_pd(a.v, b.v)}; }
  BDEM_AVX friend Lanes operator/(Lanes a, Lanes b) { return {_mm256_div_pd(a.v, b.v)}; }
  BDEM_AVX friend Lanes sqrt(Lanes a) { return {_mm256_sqrt_pd(a.v)}; }
  BDEM_AVX friend Mask positive(Lanes a) {
    return _mm256_cmp_pd(a.v, _mm256_setzero_pd(), _CMP_GT_OQ);
  }
  BDEM_AVX friend Lanes select(Mask m, Lanes a, Lanes b) { return {_mm256_blendv_pd(b.v, a.v, m)}; }
  BDEM_AVX friend Mask less_equal(Lanes a, Lanes b) { return _mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ); }
  BDEM_AVX friend Mask less(Lanes a, Lanes b) { return _mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ); }
  BDEM_AVX static int bits(Mask m) { return _mm256_movemask_pd(m); }
  struct Slots {
    int k[4];
  };
  template <class F>
  BDEM_AVX static Slots slots(F f) {
    return {{int(f(0)), int(f(1)), int(f(2)), int(f(3))}};
  }
  BDEM_AVX static Slots slots_of(const std::uint16_t* p) {
    return slots([&](int l) { return p[l]; });
  }
  BDEM_AVX static Lanes lookup(const double* table, const Slots& s) {
    return make([&](int l) { return table[s.k[l]]; });
  }
  BDEM_AVX friend Lanes abs(Lanes a) { return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)}; }
  BDEM_AVX friend Lanes with_sign_of(Lanes magnitude, Lanes s) {
    return {_mm256_or_pd(magnitude.v, _mm256_and_pd(_mm256_set1_pd(-0.0), s.v))};
  }
};
#undef BDEM_AVX

#define BDEM_AVX512 [[gnu::target("avx512f")]]
template <>
struct Lanes<8> {
  static constexpr int width = 8;
  using Mask = __mmask8;
  __m512d v;
  template <class F>
  BDEM_AVX512 static Lanes make(F f) {
    return {_mm512_set_pd(f(7), f(6), f(5), f(4), f(3), f(2), f(1), f(0))};
  }
  BDEM_AVX512 static Lanes broadcast(double a) { return {_mm512_set1_pd(a)}; }
  BDEM_AVX512 static Lanes load(const double* p) { return {_mm512_loadu_pd(p)}; }
  // Three loads and two two-source permutes per component, instead of 8
  // scalar loads and 7 inserts.
  BDEM_AVX512 static void load3(const double* p, Lanes (&c)[3]) {
    const __m512d r0 = _mm512_loadu_pd(p), r1 = _mm512_loadu_pd(p + 8),
                  r2 = _mm512_loadu_pd(p + 16);
    for (int k = 0; k < 3; ++k) {
      // Component k of vector l sits at 3 l + k of the 24: from r0 / r1
      // first (indices 0 .. 15), then the rest from r2 (8 + position).
      alignas(64) std::int64_t first[8], second[8];
      for (int l = 0; l < 8; ++l) {
        const int at = 3 * l + k;
        first[l] = at < 16 ? at : 0;
        second[l] = at < 16 ? l : 8 + (at - 16);
      }
      const __m512d t = _mm512_permutex2var_pd(r0, _mm512_load_si512(first), r1);
      c[k].v = _mm512_permutex2var_pd(t, _mm512_load_si512(second), r2);
    }
  }
  BDEM_AVX512 void store(double* p) const { _mm512_storeu_pd(p, v); }
  BDEM_AVX512 friend Lanes operator+(Lanes a, Lanes b) { return {_mm512_add_pd(a.v, b.v)}; }
  BDEM_AVX512 friend Lanes operator-(Lanes a, Lanes b) { return {_mm512_sub_pd(a.v, b.v)}; }
  BDEM_AVX512 friend Lanes operator*(Lanes a, Lanes b) { return {_mm512_mul_pd(a.v, b.v)}; }
  BDEM_AVX512 friend Lanes operator/(Lanes a, Lanes b) { return {_mm512_div_pd(a.v, b.v)}; }
  // (the masked form: GCC 12's _mm512_sqrt_pd trips -Wuninitialized)
  BDEM_AVX512 friend Lanes sqrt(Lanes a) { return {_mm512_maskz_sqrt_pd(__mmask8(0xff), a.v)}; }
  BDEM_AVX512 friend Mask positive(Lanes a) {
    return _mm512_cmp_pd_mask(a.v, _mm512_setzero_pd(), _CMP_GT_OQ);
  }
  BDEM_AVX512 friend Lanes select(Mask m, Lanes a, Lanes b) {
    return {_mm512_mask_blend_pd(m, b.v, a.v)};
  }
  BDEM_AVX512 friend Mask less_equal(Lanes a, Lanes b) {
    return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ);
  }
  BDEM_AVX512 friend Mask less(Lanes a, Lanes b) {
    return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ);
  }
  BDEM_AVX512 static int bits(Mask m) { return int(m); }
  // (the indices in a register, built from registers: stored as scalars and
  // loaded as a vector they would stall store forwarding; one permute from
  // the table's register, whose 8 entries must be readable; the masked
  // form, as for sqrt)
  struct Slots {
    __m512i v;
  };
  template <class F>
  BDEM_AVX512 static Slots slots(F f) {
    return {_mm512_set_epi64(f(7), f(6), f(5), f(4), f(3), f(2), f(1), f(0))};
  }
  BDEM_AVX512 static Slots slots_of(const std::uint16_t* p) {
    return {_mm512_maskz_cvtepu16_epi64(__mmask8(0xff),
                                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))};
  }
  BDEM_AVX512 static Lanes lookup(const double* table, const Slots& s) {
    return {_mm512_maskz_permutexvar_pd(__mmask8(0xff), s.v, _mm512_loadu_pd(table))};
  }
  // (AVX-512F has no vandpd on zmm: the sign bit through the integer view)
  BDEM_AVX512 friend Lanes abs(Lanes a) {
    return {_mm512_castsi512_pd(_mm512_and_epi64(_mm512_castpd_si512(a.v),
                                                 _mm512_set1_epi64(0x7fffffffffffffff)))};
  }
  BDEM_AVX512 friend Lanes with_sign_of(Lanes magnitude, Lanes s) {
    const __m512i sign = _mm512_and_epi64(_mm512_castpd_si512(s.v),
                                          _mm512_set1_epi64(std::int64_t(0x8000000000000000ull)));
    return {_mm512_castsi512_pd(_mm512_or_epi64(_mm512_castpd_si512(magnitude.v), sign))};
  }
};
#undef BDEM_AVX512
#endif  // BDEM_HAS_WIDE_LANES

// Whether this CPU (and OS) and build run W-lane kernels: 1 (scalar) and 2
// always.
inline bool vector_width_supported(unsigned width) {
  switch (width) {
    case 1:
    case 2: return true;
#if defined(BDEM_HAS_WIDE_LANES)
    case 4: return __builtin_cpu_supports("avx");
    case 8: return __builtin_cpu_supports("avx512f");
#endif
    default: return false;
  }
}

#else

inline bool vector_width_supported(unsigned width) { return width == 1; }

#endif

// The widest width this machine runs (8, 4, 2 or 1).
inline unsigned widest_vector_width() {
  for (unsigned w : {8u, 4u, 2u})
    if (vector_width_supported(w)) return w;
  return 1;
}

}  // namespace bdem
