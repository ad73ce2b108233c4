// The block scan of BlockNearest (agp/planning/nearest_neighbors.hpp): the weighted squared
// distances of the real coordinates of eight nodes per block, in the layout VAMP uses for its
// sphere sets (one coordinate of eight nodes contiguous). One body, compiled three times: for
// the SSE2 baseline, and under target attributes for AVX and AVX-512F, chosen once at run time.
// Every build performs the same IEEE double operations in the same order as
// JointMetric::distance_squared, d = q - x, s = s + (w * d) * d, without contraction into FMA
// (-ffp-contract=off on this file, CMakeLists.txt), so the distances, hence the nearest node,
// the tree and the path, are bit-identical to the scalar scan on any x86-64 CPU.
//
// block_nearest fuses the selection into the scan (AVX-512F and AVX intrinsics; the SSE2
// baseline scans a block and selects from it), and block_nearest_filtered puts a
// single-precision filter with a proven rounding bound in front of it, recomputing the exact
// double distance of the nodes that pass: the same answer, bit for bit, as the scan.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "agp/core/error.hpp"
#include "agp/planning/nearest_neighbors.hpp"

namespace agp::nearest_detail {
namespace {

// Nodes scanned exactly before the filter starts (a multiple of kFilterLanes).
constexpr std::size_t kFilterHead = 128;
static_assert(kFilterHead % kFilterLanes == 0);

struct FilterParams {
  double delta_sqrt_w = 0.0;  // bound of the coordinate differences' rounding, times sqrt(W)
  double relative = 1.0;      // 1 + the relative rounding of the float products and sums
};

using V8 = double __attribute__((vector_size(8 * sizeof(double))));
static_assert(sizeof(V8) == kBlockLanes * sizeof(double));

[[gnu::always_inline]] inline void scan(const double* blocks, std::size_t num_blocks,
                                        std::size_t num_real, const double* q, const double* w,
                                        double* out) {
  for (std::size_t b = 0; b < num_blocks; ++b) {
    const double* x = blocks + b * num_real * kBlockLanes;
    V8 s = {};
    for (std::size_t k = 0; k < num_real; ++k) {
      V8 xk;
      std::memcpy(&xk, x + k * kBlockLanes, sizeof(V8));
      const V8 d = q[k] - xk;
      s += w[k] * d * d;
    }
    std::memcpy(out + b * kBlockLanes, &s, sizeof(V8));
  }
}

void scan_base(const double* blocks, std::size_t num_blocks, std::size_t num_real, const double* q,
               const double* w, double* out) {
  scan(blocks, num_blocks, num_real, q, w, out);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define AGP_NEAREST_SCAN_X86 1
__attribute__((target("avx"))) void scan_avx(const double* blocks, std::size_t num_blocks,
                                             std::size_t num_real, const double* q, const double* w,
                                             double* out) {
  scan(blocks, num_blocks, num_real, q, w, out);
}
__attribute__((target("avx512f"))) void scan_avx512(const double* blocks, std::size_t num_blocks,
                                                    std::size_t num_real, const double* q,
                                                    const double* w, double* out) {
  scan(blocks, num_blocks, num_real, q, w, out);
}
#endif

// Nodes `first` to n - 1 one by one, with the scan's operations in its order, into the running
// best (strictly smaller only: they come after every node before them).
[[gnu::always_inline]] inline void tail(const double* blocks, std::size_t first, std::size_t n,
                                        std::size_t num_real, const double* q, const double* w,
                                        std::size_t& best, double& best_d) {
  for (std::size_t i = first; i < n; ++i) {
    const double* x = blocks + (i / kBlockLanes) * num_real * kBlockLanes;
    const std::size_t lane = i % kBlockLanes;
    double s = 0.0;
    for (std::size_t k = 0; k < num_real; ++k) {
      const double d = q[k] - x[k * kBlockLanes + lane];
      s += w[k] * d * d;
    }
    if (s < best_d) {
      best_d = s;
      best = i;
    }
  }
}

std::size_t nearest_base(const double* blocks, std::size_t n, std::size_t num_real, const double* q,
                         const double* w, double* best_distance) {
  std::size_t best = n;
  double best_d = *best_distance;
  double d[kBlockLanes];
  const std::size_t full = n / kBlockLanes;
  for (std::size_t b = 0; b < full; ++b) {
    scan(blocks + b * num_real * kBlockLanes, 1, num_real, q, w, d);
    for (std::size_t l = 0; l < kBlockLanes; ++l) {
      if (d[l] < best_d) {
        best_d = d[l];
        best = b * kBlockLanes + l;
      }
    }
  }
  tail(blocks, full * kBlockLanes, n, num_real, q, w, best, best_d);
  *best_distance = best_d;
  return best;
}

#ifdef AGP_NEAREST_SCAN_X86
// Running minimum per lane and the block where it was found, updated on strictly smaller
// distances only (so each lane keeps its earliest block on ties); then the lanes are reduced to
// the smallest distance and, among equal ones, the lowest node index: the scalar scan's answer.
void reduce_lanes(const double* m, const double* blk, std::size_t& best, double& best_d) {
  for (std::size_t l = 0; l < kBlockLanes; ++l) {
    if (!(blk[l] >= 0.0)) continue;  // lane never updated
    const std::size_t i = static_cast<std::size_t>(blk[l]) * kBlockLanes + l;
    if (m[l] < best_d || (m[l] == best_d && i < best)) {
      best_d = m[l];
      best = i;
    }
  }
}

__attribute__((target("avx512f"))) std::size_t nearest_avx512(const double* blocks, std::size_t n,
                                                              std::size_t num_real, const double* q,
                                                              const double* w,
                                                              double* best_distance) {
  const std::size_t full = n / kBlockLanes;
  __m512d m = _mm512_set1_pd(*best_distance);
  __m512d blk = _mm512_set1_pd(-1.0);  // block index of each lane's minimum (exact as double)
  for (std::size_t b = 0; b < full; ++b) {
    const double* x = blocks + b * num_real * kBlockLanes;
    __m512d s = _mm512_setzero_pd();
    for (std::size_t k = 0; k < num_real; ++k) {
      const __m512d d = _mm512_sub_pd(_mm512_set1_pd(q[k]), _mm512_loadu_pd(x + k * kBlockLanes));
      s = _mm512_add_pd(s, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(w[k]), d), d));
    }
    const __mmask8 lt = _mm512_cmp_pd_mask(s, m, _CMP_LT_OQ);
    m = _mm512_mask_blend_pd(lt, m, s);
    blk = _mm512_mask_blend_pd(lt, blk, _mm512_set1_pd(static_cast<double>(b)));
  }
  alignas(64) double mv[kBlockLanes], bv[kBlockLanes];
  _mm512_store_pd(mv, m);
  _mm512_store_pd(bv, blk);
  std::size_t best = n;
  double best_d = *best_distance;
  reduce_lanes(mv, bv, best, best_d);
  tail(blocks, full * kBlockLanes, n, num_real, q, w, best, best_d);
  *best_distance = best_d;
  return best;
}

__attribute__((target("avx"))) std::size_t nearest_avx(const double* blocks, std::size_t n,
                                                       std::size_t num_real, const double* q,
                                                       const double* w, double* best_distance) {
  const std::size_t full = n / kBlockLanes;
  __m256d m0 = _mm256_set1_pd(*best_distance), m1 = m0;
  __m256d b0 = _mm256_set1_pd(-1.0), b1 = b0;
  for (std::size_t b = 0; b < full; ++b) {
    const double* x = blocks + b * num_real * kBlockLanes;
    __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd();
    for (std::size_t k = 0; k < num_real; ++k) {
      const __m256d qk = _mm256_set1_pd(q[k]), wk = _mm256_set1_pd(w[k]);
      const __m256d d0 = _mm256_sub_pd(qk, _mm256_loadu_pd(x + k * kBlockLanes));
      const __m256d d1 = _mm256_sub_pd(qk, _mm256_loadu_pd(x + k * kBlockLanes + 4));
      s0 = _mm256_add_pd(s0, _mm256_mul_pd(_mm256_mul_pd(wk, d0), d0));
      s1 = _mm256_add_pd(s1, _mm256_mul_pd(_mm256_mul_pd(wk, d1), d1));
    }
    const __m256d bb = _mm256_set1_pd(static_cast<double>(b));
    const __m256d lt0 = _mm256_cmp_pd(s0, m0, _CMP_LT_OQ);
    const __m256d lt1 = _mm256_cmp_pd(s1, m1, _CMP_LT_OQ);
    m0 = _mm256_blendv_pd(m0, s0, lt0);
    m1 = _mm256_blendv_pd(m1, s1, lt1);
    b0 = _mm256_blendv_pd(b0, bb, lt0);
    b1 = _mm256_blendv_pd(b1, bb, lt1);
  }
  alignas(32) double mv[kBlockLanes], bv[kBlockLanes];
  _mm256_store_pd(mv, m0);
  _mm256_store_pd(mv + 4, m1);
  _mm256_store_pd(bv, b0);
  _mm256_store_pd(bv + 4, b1);
  std::size_t best = n;
  double best_d = *best_distance;
  reduce_lanes(mv, bv, best, best_d);
  tail(blocks, full * kBlockLanes, n, num_real, q, w, best, best_d);
  *best_distance = best_d;
  return best;
}
#endif

// The single-precision filter of block_nearest_filtered (see the header): the bound on a node's
// float distance that any node nearer than `best_d` stays under, rounded up to a float.
float filter_bound(double best_d, const FilterParams& f) {
  if (!(best_d < std::numeric_limits<double>::infinity()))
    return std::numeric_limits<float>::infinity();
  const double r = std::sqrt(best_d) + f.delta_sqrt_w;
  const double t = f.relative * r * r;
  float tf = static_cast<float>(t);
  if (static_cast<double>(tf) < t) tf = std::nextafter(tf, std::numeric_limits<float>::infinity());
  return tf;
}

// The exact distances (the double mirror, as the scan computes them) of the nodes of a float
// block that passed the filter (bit l: node base + l), in index order, into the best; true when
// the best improved, so that the bound must be tightened.
[[gnu::always_inline]] inline bool recheck(unsigned pass, std::size_t base, const double* blocks,
                                           std::size_t num_real, const double* q, const double* w,
                                           std::size_t& best, double& best_d) {
  const double before = best_d;
  for (; pass != 0; pass &= pass - 1) {
    const std::size_t i = base + static_cast<std::size_t>(__builtin_ctz(pass));
    tail(blocks, i, i + 1, num_real, q, w, best, best_d);
  }
  return best_d < before;
}

#ifdef AGP_NEAREST_SCAN_X86
// From node `first` (a multiple of kFilterLanes) on, into the running best (`best`, best_d).
__attribute__((target("avx512f"))) void filtered_avx512(const float* fblocks, const double* blocks,
                                                        std::size_t first, std::size_t n,
                                                        std::size_t num_real, const double* q,
                                                        const double* w, const float* qf,
                                                        const float* wf, const FilterParams& f,
                                                        std::size_t& best, double& best_d) {
  const std::size_t full = n / kFilterLanes;
  __m512 bound = _mm512_set1_ps(filter_bound(best_d, f));
  for (std::size_t b = first / kFilterLanes; b < full; ++b) {
    const float* x = fblocks + b * num_real * kFilterLanes;
    __m512 s = _mm512_setzero_ps();
    for (std::size_t k = 0; k < num_real; ++k) {
      const __m512 d = _mm512_sub_ps(_mm512_set1_ps(qf[k]), _mm512_loadu_ps(x + k * kFilterLanes));
      s = _mm512_add_ps(s, _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(wf[k]), d), d));
    }
    unsigned pass = _mm512_cmp_ps_mask(s, bound, _CMP_LE_OQ);
    if (pass != 0 && recheck(pass, b * kFilterLanes, blocks, num_real, q, w, best, best_d))
      bound = _mm512_set1_ps(filter_bound(best_d, f));
  }
  tail(blocks, std::max(first, full * kFilterLanes), n, num_real, q, w, best, best_d);
}

__attribute__((target("avx"))) void filtered_avx(const float* fblocks, const double* blocks,
                                                 std::size_t first, std::size_t n,
                                                 std::size_t num_real, const double* q,
                                                 const double* w, const float* qf, const float* wf,
                                                 const FilterParams& f, std::size_t& best,
                                                 double& best_d) {
  const std::size_t full = n / kFilterLanes;
  __m256 bound = _mm256_set1_ps(filter_bound(best_d, f));
  for (std::size_t b = first / kFilterLanes; b < full; ++b) {
    const float* x = fblocks + b * num_real * kFilterLanes;
    __m256 s0 = _mm256_setzero_ps(), s1 = _mm256_setzero_ps();
    for (std::size_t k = 0; k < num_real; ++k) {
      const __m256 qk = _mm256_set1_ps(qf[k]), wk = _mm256_set1_ps(wf[k]);
      const __m256 d0 = _mm256_sub_ps(qk, _mm256_loadu_ps(x + k * kFilterLanes));
      const __m256 d1 = _mm256_sub_ps(qk, _mm256_loadu_ps(x + k * kFilterLanes + 8));
      s0 = _mm256_add_ps(s0, _mm256_mul_ps(_mm256_mul_ps(wk, d0), d0));
      s1 = _mm256_add_ps(s1, _mm256_mul_ps(_mm256_mul_ps(wk, d1), d1));
    }
    unsigned pass =
        static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(s0, bound, _CMP_LE_OQ))) |
        (static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(s1, bound, _CMP_LE_OQ))) << 8);
    if (pass != 0 && recheck(pass, b * kFilterLanes, blocks, num_real, q, w, best, best_d))
      bound = _mm256_set1_ps(filter_bound(best_d, f));
  }
  tail(blocks, std::max(first, full * kFilterLanes), n, num_real, q, w, best, best_d);
}
#endif

using ScanFn = void (*)(const double*, std::size_t, std::size_t, const double*, const double*,
                        double*);
using NearestFn = std::size_t (*)(const double*, std::size_t, std::size_t, const double*,
                                  const double*, double*);

NearestFn nearest_for(ScanIsa isa) {
  switch (isa) {
#ifdef AGP_NEAREST_SCAN_X86
    case ScanIsa::kAvx512:
      return nearest_avx512;
    case ScanIsa::kAvx:
      return nearest_avx;
#endif
    default:
      return nearest_base;
  }
}

ScanFn scan_for(ScanIsa isa) {
  switch (isa) {
#ifdef AGP_NEAREST_SCAN_X86
    case ScanIsa::kAvx512:
      return scan_avx512;
    case ScanIsa::kAvx:
      return scan_avx;
#endif
    default:
      return scan_base;
  }
}

}  // namespace

ScanIsa best_scan_isa() {
  static const ScanIsa isa = [] {
#ifdef AGP_NEAREST_SCAN_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return ScanIsa::kAvx512;
    if (__builtin_cpu_supports("avx")) return ScanIsa::kAvx;
#endif
    return ScanIsa::kBase;
  }();
  return isa;
}

bool scan_isa_available(ScanIsa isa) {
  return static_cast<int>(isa) <= static_cast<int>(best_scan_isa());  // kBase is 0
}

void block_distances(const double* blocks, std::size_t num_blocks, std::size_t num_real,
                     const double* q, const double* w, double* out) {
  static const ScanFn fn = scan_for(best_scan_isa());
  fn(blocks, num_blocks, num_real, q, w, out);
}

namespace {

// The entry points that take an instruction set (the tests') refuse one the CPU lacks.
void demand_isa(ScanIsa isa) {
  AGP_DEMAND(scan_isa_available(isa),
             "nearest scan: this CPU has no " << (isa == ScanIsa::kAvx512 ? "AVX-512F" : "AVX"));
}

}  // namespace

void block_distances(ScanIsa isa, const double* blocks, std::size_t num_blocks,
                     std::size_t num_real, const double* q, const double* w, double* out) {
  demand_isa(isa);
  scan_for(isa)(blocks, num_blocks, num_real, q, w, out);
}

std::size_t block_nearest(const double* blocks, std::size_t n, std::size_t num_real,
                          const double* q, const double* w, double* best_distance) {
  static const NearestFn fn = nearest_for(best_scan_isa());
  return fn(blocks, n, num_real, q, w, best_distance);
}

std::size_t block_nearest(ScanIsa isa, const double* blocks, std::size_t n, std::size_t num_real,
                          const double* q, const double* w, double* best_distance) {
  demand_isa(isa);
  return nearest_for(isa)(blocks, n, num_real, q, w, best_distance);
}

namespace {

std::size_t filtered(ScanIsa isa, const float* fblocks, const double* blocks, std::size_t n,
                     std::size_t num_real, const double* q, const double* w, double max_abs,
                     double weight_sum, double* best_distance) {
  constexpr double kU = 0x1p-24;  // unit roundoff of float
  float qf[kFilterMaxReal], wf[kFilterMaxReal];
  bool bounded = max_abs < 1e30 && weight_sum < 1e30;  // false for NaN too
  double m = max_abs;
  for (std::size_t k = 0; k < num_real && bounded; ++k) {
    bounded = std::abs(q[k]) < 1e30;
    m = std::max(m, std::abs(q[k]));
  }
  // No filter for what it cannot bound: the exact fused scan answers (same answer).
  if (isa == ScanIsa::kBase || num_real > kFilterMaxReal || !bounded)
    return nearest_for(isa)(blocks, n, num_real, q, w, best_distance);
  for (std::size_t k = 0; k < num_real; ++k) {
    qf[k] = static_cast<float>(q[k]);
    wf[k] = static_cast<float>(w[k]);
  }
  // Rounding the coordinates (u |x| each) and their difference (u |q_f - x_f|) moves a
  // coordinate difference by at most delta = 4 u M (1 + u) (taken as 5 u M); by Minkowski the
  // weighted sum of the float differences squared is at most (sqrt(exact) + delta sqrt(W))^2,
  // and the float products and sums add a relative (num_real + 4) u (taken as + 6 u).
  FilterParams f;
  f.delta_sqrt_w = 5.0 * kU * m * std::sqrt(weight_sum);
  f.relative = 1.0 + (static_cast<double>(num_real) + 6.0) * kU;
#ifdef AGP_NEAREST_SCAN_X86
  // The first nodes exactly (the fused double scan): the filter then starts from a bound close
  // to the answer, so that few nodes pass it and need their exact distance.
  const std::size_t head = std::min(n, kFilterHead);
  std::size_t best = nearest_for(isa)(blocks, head, num_real, q, w, best_distance);
  if (best == head) best = n;
  double best_d = *best_distance;
  if (head < n) {
    if (isa == ScanIsa::kAvx512)
      filtered_avx512(fblocks, blocks, head, n, num_real, q, w, qf, wf, f, best, best_d);
    else
      filtered_avx(fblocks, blocks, head, n, num_real, q, w, qf, wf, f, best, best_d);
  }
  *best_distance = best_d;
  return best;
#else
  return nearest_for(isa)(blocks, n, num_real, q, w, best_distance);
#endif
}

}  // namespace

std::size_t block_nearest_filtered(ScanIsa isa, const float* fblocks, const double* blocks,
                                   std::size_t n, std::size_t num_real, const double* q,
                                   const double* w, double max_abs, double weight_sum,
                                   double* best_distance) {
  demand_isa(isa);
  return filtered(isa, fblocks, blocks, n, num_real, q, w, max_abs, weight_sum, best_distance);
}

std::size_t block_nearest_filtered(const float* fblocks, const double* blocks, std::size_t n,
                                   std::size_t num_real, const double* q, const double* w,
                                   double max_abs, double weight_sum, double* best_distance) {
  static const ScanIsa isa = best_scan_isa();
  return filtered(isa, fblocks, blocks, n, num_real, q, w, max_abs, weight_sum, best_distance);
}

const char* scan_isa_name(ScanIsa isa) {
  switch (isa) {
    case ScanIsa::kAvx512:
      return "avx512";
    case ScanIsa::kAvx:
      return "avx";
    case ScanIsa::kBase:
      break;
  }
  return "base";
}

}  // namespace agp::nearest_detail
