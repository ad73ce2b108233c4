#pragma once
// A small SIMD layer for the collision kernels (private to src/collision).
//
// F8 holds kLanes floats, one configuration per lane (VAMP's layout: several configurations of an
// edge go through forward kinematics and collision checking together). It is written on GCC/Clang
// vector extensions over the widest native float vector the build targets: one 512-bit vector
// (16 lanes) with AVX-512F (kernel_batch_avx512.cpp), one 256-bit vector with AVX (the `native`
// preset, -march=native, or kernel_batch_avx.cpp), two 128-bit vectors otherwise (SSE2 is the
// x86-64 baseline, the portable default), plain 4-float generic vectors elsewhere; 8 lanes but
// with AVX-512. Wider generic vectors are not used on narrower targets because GCC 12 lowers
// their comparisons element by element, with branches.
//
// The same kernels are instantiated with V = float (one configuration, the scalar reference
// path) and V = F8; every operation below has a scalar overload with identical arithmetic so the
// two instantiations compute the same numbers.
//
// Nothing here depends on -ffast-math: rounding tricks (round_nearest) need IEEE semantics.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Vector arguments wider than the baseline ABI trigger -Wpsabi notes; every function here is
// inline and internal, so the ABI never crosses a translation unit.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

// The instruction set of the lane code. A translation unit may compile it for another one
// (kernel_batch_avx.cpp: AVX under `#pragma GCC target`, chosen at run time) by defining
// AGP_SIMD_NS and AGP_SIMD_AVX first; the inline namespace keeps the two builds' symbols apart.
#if !defined(AGP_SIMD_NS)
#if defined(__AVX512F__)
#define AGP_SIMD_NS avx512
#define AGP_SIMD_AVX512 1
#elif defined(__AVX__)
#define AGP_SIMD_NS avx
#define AGP_SIMD_AVX 1
#else
#define AGP_SIMD_NS base
#endif
#endif

namespace agp::collision_detail {
inline namespace AGP_SIMD_NS {

#if defined(AGP_SIMD_AVX512)
constexpr int kLanes = 16;  // one 512-bit vector
#else
constexpr int kLanes = 8;
#endif

// Plain vector types, not __m128/__m256: those carry may_alias, which would make every vector
// store a possible write to any float and force the compiler to reload the kernel's tables.
// They convert implicitly to the intrinsics' types.
#if defined(AGP_SIMD_AVX512)
using NativeF = float __attribute__((vector_size(64)));
using NativeI = std::int32_t __attribute__((vector_size(64)));
constexpr int kParts = 1;
#elif defined(AGP_SIMD_AVX)
using NativeF = float __attribute__((vector_size(32)));
using NativeI = std::int32_t __attribute__((vector_size(32)));
constexpr int kParts = 1;
#elif defined(__SSE2__)
using NativeF = float __attribute__((vector_size(16)));
using NativeI = std::int32_t __attribute__((vector_size(16)));
constexpr int kParts = 2;
#else
using NativeF = float __attribute__((vector_size(16)));
using NativeI = std::int32_t __attribute__((vector_size(16)));
constexpr int kParts = 2;
#endif
constexpr int kPartLanes = kLanes / kParts;

struct M8 {
  NativeI p[kParts];
};

struct alignas(kLanes * 4 / kParts) F8 {
  NativeF p[kParts];
};

// ------------------------------------------------------------------ construction, load, store
inline F8 broadcast8(float x) {
  F8 r;
  // GCC 12 lowers the element loop below into one insert per lane (AVX: vinsertps; AVX-512: a
  // masked broadcast each) instead of a broadcast.
#if defined(AGP_SIMD_AVX512)
  r.p[0] = _mm512_set1_ps(x);
#elif defined(AGP_SIMD_AVX)
  r.p[0] = _mm256_set1_ps(x);
#elif defined(__SSE2__)
  for (int i = 0; i < kParts; ++i) r.p[i] = _mm_set1_ps(x);
#else
  for (int i = 0; i < kParts; ++i) {
    NativeF v;
    for (int l = 0; l < kPartLanes; ++l) v[l] = x;
    r.p[i] = v;
  }
#endif
  return r;
}

inline F8 load8(const float* x) {
  F8 r;
  std::memcpy(&r, x, sizeof(F8));
  return r;
}

inline void store8(float* x, const F8& v) {
  std::memcpy(x, &v, sizeof(F8));
}

inline float lane(const F8& v, int l) {
  float x[kLanes];
  store8(x, v);
  return x[l];
}

// ------------------------------------------------------------------ arithmetic
#define AGP_F8_BINOP(op)                                        \
  inline F8 operator op(const F8& a, const F8& b) {             \
    F8 r;                                                       \
    for (int i = 0; i < kParts; ++i) r.p[i] = a.p[i] op b.p[i]; \
    return r;                                                   \
  }                                                             \
  inline F8 operator op(const F8& a, float b) {                 \
    return a op broadcast8(b);                                  \
  }                                                             \
  inline F8 operator op(float a, const F8& b) {                 \
    return broadcast8(a) op b;                                  \
  }
AGP_F8_BINOP(+)
AGP_F8_BINOP(-)
AGP_F8_BINOP(*)
AGP_F8_BINOP(/)
#undef AGP_F8_BINOP

inline F8 operator-(const F8& a) {
  F8 r;
  for (int i = 0; i < kParts; ++i) r.p[i] = -a.p[i];
  return r;
}
inline F8& operator+=(F8& a, const F8& b) {
  return a = a + b;
}
inline F8& operator-=(F8& a, const F8& b) {
  return a = a - b;
}
inline F8& operator*=(F8& a, const F8& b) {
  return a = a * b;
}

// ------------------------------------------------------------------ comparisons and masks
#define AGP_F8_CMP(op)                                          \
  inline M8 operator op(const F8& a, const F8& b) {             \
    M8 r;                                                       \
    for (int i = 0; i < kParts; ++i) r.p[i] = a.p[i] op b.p[i]; \
    return r;                                                   \
  }                                                             \
  inline M8 operator op(const F8& a, float b) {                 \
    return a op broadcast8(b);                                  \
  }
AGP_F8_CMP(<)
AGP_F8_CMP(<=)
AGP_F8_CMP(>)
AGP_F8_CMP(>=)
AGP_F8_CMP(==)
#undef AGP_F8_CMP

inline M8 operator|(const M8& a, const M8& b) {
  M8 r;
  for (int i = 0; i < kParts; ++i) r.p[i] = a.p[i] | b.p[i];
  return r;
}
inline M8 operator&(const M8& a, const M8& b) {
  M8 r;
  for (int i = 0; i < kParts; ++i) r.p[i] = a.p[i] & b.p[i];
  return r;
}
inline M8 operator~(const M8& a) {
  M8 r;
  for (int i = 0; i < kParts; ++i) r.p[i] = ~a.p[i];
  return r;
}
inline M8& operator|=(M8& a, const M8& b) {
  return a = a | b;
}

inline M8 mask_none8() {
  M8 r;
  for (int i = 0; i < kParts; ++i) r.p[i] = NativeI{} & 0;
  return r;
}

// Mask with the first n lanes set.
inline M8 mask_first8(int n) {
  std::int32_t bits[kLanes];
  for (int l = 0; l < kLanes; ++l) bits[l] = l < n ? -1 : 0;
  M8 r;
  std::memcpy(&r, bits, sizeof(M8));
  return r;
}

// One bit per lane, lane 0 in bit 0.
inline unsigned bits(const M8& m) {
#if defined(AGP_SIMD_AVX512)
  return static_cast<unsigned>(
      _mm512_cmplt_epi32_mask(std::bit_cast<__m512i>(m.p[0]), _mm512_setzero_si512()));
#elif defined(AGP_SIMD_AVX)
  return static_cast<unsigned>(_mm256_movemask_ps(std::bit_cast<__m256>(m.p[0])));
#elif defined(__SSE2__)
  return static_cast<unsigned>(_mm_movemask_ps(std::bit_cast<__m128>(m.p[0]))) |
         (static_cast<unsigned>(_mm_movemask_ps(std::bit_cast<__m128>(m.p[1]))) << 4);
#else
  std::int32_t b[kLanes];
  std::memcpy(b, &m, sizeof(M8));
  unsigned r = 0;
  for (int l = 0; l < kLanes; ++l) r |= (b[l] != 0 ? 1u : 0u) << l;
  return r;
#endif
}

inline bool any(const M8& m) {
  return bits(m) != 0;
}

inline F8 select(const M8& m, const F8& a, const F8& b) {
  F8 r;
  for (int i = 0; i < kParts; ++i) {
    const NativeI ai = std::bit_cast<NativeI>(a.p[i]);
    const NativeI bi = std::bit_cast<NativeI>(b.p[i]);
    r.p[i] = std::bit_cast<NativeF>((m.p[i] & ai) | (~m.p[i] & bi));
  }
  return r;
}

// ------------------------------------------------------------------ min, max, abs, sqrt
#if defined(AGP_SIMD_AVX512)
// The masked forms with every lane selected: GCC 12's unmasked _mm512_min_ps and friends pass
// _mm512_undefined_ps() and trip -Wmaybe-uninitialized.
constexpr __mmask16 kAll16 = 0xffff;
#endif
// vmin(a, b) = a < b ? a : b and vmax(a, b) = a > b ? a : b, exactly as minps/maxps compute them
// (and as the scalar overloads below do), so NaN handling agrees between the two paths.
inline F8 vmin(const F8& a, const F8& b) {
  F8 r;
#if defined(AGP_SIMD_AVX512)
  r.p[0] = _mm512_mask_min_ps(a.p[0], kAll16, a.p[0], b.p[0]);
#elif defined(AGP_SIMD_AVX)
  r.p[0] = _mm256_min_ps(a.p[0], b.p[0]);
#elif defined(__SSE2__)
  for (int i = 0; i < kParts; ++i) r.p[i] = _mm_min_ps(a.p[i], b.p[i]);
#else
  r = select(a < b, a, b);
#endif
  return r;
}
inline F8 vmax(const F8& a, const F8& b) {
  F8 r;
#if defined(AGP_SIMD_AVX512)
  r.p[0] = _mm512_mask_max_ps(a.p[0], kAll16, a.p[0], b.p[0]);
#elif defined(AGP_SIMD_AVX)
  r.p[0] = _mm256_max_ps(a.p[0], b.p[0]);
#elif defined(__SSE2__)
  for (int i = 0; i < kParts; ++i) r.p[i] = _mm_max_ps(a.p[i], b.p[i]);
#else
  r = select(a > b, a, b);
#endif
  return r;
}
inline F8 vmin(const F8& a, float b) {
  return vmin(a, broadcast8(b));
}
inline F8 vmax(const F8& a, float b) {
  return vmax(a, broadcast8(b));
}

inline F8 vabs(const F8& a) {
  F8 r;
  for (int i = 0; i < kParts; ++i) {
    const NativeI ai = std::bit_cast<NativeI>(a.p[i]);
    r.p[i] = std::bit_cast<NativeF>(ai & 0x7fffffff);
  }
  return r;
}

inline F8 vsqrt(const F8& a) {
  F8 r;
#if defined(AGP_SIMD_AVX512)
  r.p[0] = _mm512_mask_sqrt_ps(a.p[0], kAll16, a.p[0]);
#elif defined(AGP_SIMD_AVX)
  r.p[0] = _mm256_sqrt_ps(a.p[0]);
#elif defined(__SSE2__)
  for (int i = 0; i < kParts; ++i) r.p[i] = _mm_sqrt_ps(a.p[i]);
#else
  for (int i = 0; i < kParts; ++i)
    for (int l = 0; l < kPartLanes; ++l) r.p[i][l] = std::sqrt(a.p[i][l]);
#endif
  return r;
}

// ------------------------------------------------------------------ scalar counterparts
// minss/maxss: the same semantics as the vector forms, and no branch.
#if defined(__SSE2__)
inline float vmin(float a, float b) {
  return _mm_cvtss_f32(_mm_min_ss(_mm_set_ss(a), _mm_set_ss(b)));
}
inline float vmax(float a, float b) {
  return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(a), _mm_set_ss(b)));
}
#else
inline float vmin(float a, float b) {
  return a < b ? a : b;
}
inline float vmax(float a, float b) {
  return a > b ? a : b;
}
#endif
inline float vabs(float a) {
  return std::fabs(a);
}
inline float vsqrt(float a) {
  return std::sqrt(a);
}
inline float select(bool m, float a, float b) {
  return m ? a : b;
}
inline bool any(bool m) {
  return m;
}

// ------------------------------------------------------------------ traits for the kernels
template <class V>
struct Lanes;

template <>
struct Lanes<float> {
  using Mask = bool;
  static constexpr int kCount = 1;
  static float splat(float x) { return x; }
  static bool none_mask() { return false; }
  static bool first(int n) { return n > 0; }
  static unsigned to_bits(bool m) { return m ? 1u : 0u; }
};

template <>
struct Lanes<F8> {
  using Mask = M8;
  static constexpr int kCount = kLanes;
  static F8 splat(float x) { return broadcast8(x); }
  static M8 none_mask() { return mask_none8(); }
  static M8 first(int n) { return mask_first8(n); }
  static unsigned to_bits(const M8& m) { return bits(m); }
};

inline bool mask_and(bool a, bool b) {
  return a && b;
}
inline bool mask_or(bool a, bool b) {
  return a || b;
}
inline bool mask_andnot(bool a, bool b) {
  return a && !b;
}  // a & ~b
inline M8 mask_and(const M8& a, const M8& b) {
  return a & b;
}
inline M8 mask_or(const M8& a, const M8& b) {
  return a | b;
}
inline M8 mask_andnot(const M8& a, const M8& b) {
  return a & ~b;
}

// ------------------------------------------------------------------ rounding and sincos
// Round to nearest (ties to even) for |x| < 2^22 by the 1.5 * 2^23 trick; the volatile-free
// form is safe because we never compile with -ffast-math (which would fold it away).
template <class V>
inline V round_nearest(const V& x) {
  constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23
  return (x + kMagic) - kMagic;
}

// sin and cos of x (radians, |x| < 4096) in single precision, with the same operations on a
// float and on F8. Cody-Waite reduction by pi/2 into [-pi/4, pi/4] with a three-part pi/2
// (P1, P2 carry 8 and 12 significant bits so k * P1 and k * P2 are exact), then the classic
// single-precision minimax polynomials (Cephes coefficients). Absolute error below 2e-7 (tested
// against std::sin/std::cos).
template <class V>
inline void sincos(const V& x, V& s, V& c) {
  using L = Lanes<V>;
  constexpr float kTwoOverPi = 0.636619772367581343f;
  constexpr float kP1 = 1.5703125f;
  constexpr float kP2 = 4.838705062866211e-4f;
  constexpr float kP3 = -4.371138828673793e-08f;
  const V k = round_nearest(x * kTwoOverPi);
  const V r = ((x - k * kP1) - k * kP2) - k * kP3;
  const V z = r * r;
  const V sr = r + r * z *
                       (L::splat(-1.6666654611e-1f) +
                        z * (L::splat(8.3321608736e-3f) + z * L::splat(-1.9515295891e-4f)));
  const V cr = L::splat(1.0f) - z * 0.5f +
               z * z *
                   (L::splat(4.166664568298827e-2f) +
                    z * (L::splat(-1.388731625493765e-3f) + z * L::splat(2.443315711809948e-5f)));
  // Quadrant j = k mod 4 in {0, 1, 2, 3}, computed in float: floor(k / 4) = round(k / 4 - 3/8)
  // since k / 4 has fractional part 0, 1/4, 1/2 or 3/4.
  const V j = k - round_nearest(k * 0.25f - 0.375f) * 4.0f;
  const auto swap = mask_or(j == L::splat(1.0f), j == L::splat(3.0f));
  const auto neg_s = j >= L::splat(2.0f);
  const auto neg_c = mask_or(j == L::splat(1.0f), j == L::splat(2.0f));
  const V s0 = select(swap, cr, sr);
  const V c0 = select(swap, sr, cr);
  s = select(neg_s, -s0, s0);
  c = select(neg_c, -c0, c0);
}

}  // namespace AGP_SIMD_NS
}  // namespace agp::collision_detail
