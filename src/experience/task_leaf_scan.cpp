// The leaf scan of TaskIndex::search (task_database.hpp, task_index_detail): the float
// configuration bound of up to kMaxLeafChunk tasks of a leaf block, and which of them pass. One
// body, compiled twice: for the x86-64 baseline (SSE2) and under a target attribute for AVX2,
// chosen once at run time. -ffp-contract=off on this file (CMakeLists.txt) keeps both builds to
// the same IEEE operations in the same order (the loops vectorise over tasks, never over
// coordinates), so they return the same tasks with the same bounds; -fno-math-errno lets the
// square roots (of sums of squares, never negative) vectorise.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "agp/core/error.hpp"
#include "agp/experience/task_database.hpp"

namespace agp::task_index_detail {
namespace {

[[gnu::always_inline]] inline std::size_t candidates(const LeafQuery& q, const float* block,
                                                     std::size_t stride, std::size_t len,
                                                     std::uint32_t* index, double* bound) {
  float gap2[2][kMaxLeafChunk], pos[kMaxLeafChunk], neg[kMaxLeafChunk];
  double b[kMaxLeafChunk];
  for (std::size_t half = 0; half < 2; ++half) {
    float* a = gap2[half];
    for (std::size_t t = 0; t < len; ++t) a[t] = 0.0f;
    const std::size_t k0 = half * q.m;
    for (std::size_t k = k0; k < k0 + q.plain; ++k) {
      const float* p = block + k * stride;
      const float z = q.z[k];
      for (std::size_t t = 0; t < len; ++t) {
        const float d = z - p[t];
        a[t] += d * d;
      }
    }
    for (std::size_t ball = 0; ball < q.balls; ++ball) {
      for (std::size_t t = 0; t < len; ++t) pos[t] = neg[t] = 0.0f;
      const std::size_t kb = k0 + q.plain + 4 * ball;
      for (std::size_t k = kb; k < kb + 4; ++k) {
        const float* p = block + k * stride;
        const float z = q.z[k];
        for (std::size_t t = 0; t < len; ++t) {
          const float d = z - p[t], e = z + p[t];
          pos[t] += d * d;
          neg[t] += e * e;
        }
      }
      for (std::size_t t = 0; t < len; ++t) a[t] += neg[t] < pos[t] ? neg[t] : pos[t];
    }
  }
  for (std::size_t t = 0; t < len; ++t)
    b[t] =
        q.h1 *
        ((std::sqrt(static_cast<double>(gap2[0][t])) + std::sqrt(static_cast<double>(gap2[1][t]))) *
             q.one_minus_rslack -
         q.two_slack);
  std::size_t count = 0;
  for (std::size_t t = 0; t < len; ++t) {
    if ((b[t] + q.obstacle_bound) * (1.0 - kBoundRelativeSlack) > q.limit) continue;
    index[count] = static_cast<std::uint32_t>(t);
    bound[count] = b[t];
    ++count;
  }
  return count;
}

std::size_t candidates_base(const LeafQuery& q, const float* block, std::size_t stride,
                            std::size_t len, std::uint32_t* index, double* bound) {
  return candidates(q, block, stride, len, index, bound);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define AGP_LEAF_SCAN_X86 1
__attribute__((target("avx2"))) std::size_t candidates_avx2(const LeafQuery& q, const float* block,
                                                            std::size_t stride, std::size_t len,
                                                            std::uint32_t* index, double* bound) {
  return candidates(q, block, stride, len, index, bound);
}
#endif

}  // namespace

LeafScanIsa best_leaf_scan_isa() {
  static const LeafScanIsa isa = [] {
#ifdef AGP_LEAF_SCAN_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2")) return LeafScanIsa::kAvx2;
#endif
    return LeafScanIsa::kBase;
  }();
  return isa;
}

bool leaf_scan_isa_available(LeafScanIsa isa) {
  return static_cast<int>(isa) <= static_cast<int>(best_leaf_scan_isa());  // kBase is 0
}

std::size_t leaf_candidates(LeafScanIsa isa, const LeafQuery& q, const float* block,
                            std::size_t stride, std::size_t len, std::uint32_t* index,
                            double* bound) {
  AGP_DEBUG_ASSERT(len <= kMaxLeafChunk, "leaf chunk of " << len << " tasks");
#ifdef AGP_LEAF_SCAN_X86
  if (isa == LeafScanIsa::kAvx2) return candidates_avx2(q, block, stride, len, index, bound);
#endif
  (void)isa;
  return candidates_base(q, block, stride, len, index, bound);
}

const char* leaf_scan_isa_name(LeafScanIsa isa) {
  return isa == LeafScanIsa::kAvx2 ? "avx2" : "base";
}

}  // namespace agp::task_index_detail
