// The two scans of TaskIndex::search (task_database.hpp, task_index_detail): the leaf scan (the
// float configuration bound of up to kMaxLeafChunk tasks of a leaf block, and which of them
// pass) and the node scan (the float bounds of the kNodeLanes children of a wide node). One
// body each (task_leaf_scan_impl.hpp), compiled twice: for the x86-64 baseline (SSE2) and in a
// GCC target region for AVX2 and F16C (a region rather than a target attribute, so that the
// body can use intrinsics: a lane mask is one compare and one movemask), chosen once at run
// time. Leaf blocks and node boxes are IEEE binary16 (TaskIndex::rebuild, collapse), read as
// floats by F16C in the AVX2 build and in software at the baseline (exact: the same floats).
// -ffp-contract=off on this file (CMakeLists.txt) keeps both builds to the same IEEE operations in
// the same order (vectors run over tasks or lanes, never over coordinates), so they return the same
// tasks with the same bounds; -fno-math-errno lets the square roots (of sums of squares, never
// negative) vectorise.
//
// The leaf scan tests 8 tasks at a time in float against a threshold with margins
// (reject_above) and computes the exact double bound of the old formula only for the few that
// pass it: the same tasks with the same bounds as the double test of every task, for a tenth
// of the double arithmetic. The tasks that pass are then bounded with their own obstacles (the
// leaf's copy of them per frame, 8 tasks at a time): first in float, the configuration and
// obstacle bounds summed and compared with a second threshold with margins
// (reject_total_above), then, for the few that pass that, in double as the search's bound
// needs. It spares most tasks of a moving-obstacle workload the exact obstacle term, and most
// of the tasks of a wide threshold (where nearly every task passes its configuration test) the
// double arithmetic.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "agp/core/error.hpp"
#include "agp/experience/task_database.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AGP_LEAF_SCAN_X86 1
#endif

namespace agp::task_index_detail {
namespace {

// binary16 to float, exact (every half is a float): subnormals scaled by 2^-24, the rest
// rebiased (exponent 15 -> 127); infinities and NaNs kept.
[[gnu::always_inline]] inline float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const std::uint32_t e = (h >> 10) & 0x1fu, m = h & 0x3ffu;
  if (e == 0) {
    const float v = static_cast<float>(m) * 0x1p-24f;
    return sign != 0 ? -v : v;
  }
  if (e == 31) return std::bit_cast<float>(sign | 0x7f800000u | (m << 13));
  return std::bit_cast<float>(sign | ((e + 112u) << 23) | (m << 13));
}

namespace base {
#include "task_leaf_scan_impl.hpp"
}  // namespace base

#ifdef AGP_LEAF_SCAN_X86
#pragma GCC push_options
#pragma GCC target("avx2,f16c")
#define AGP_LEAF_SCAN_AVX2 1
namespace avx2 {
#include "task_leaf_scan_impl.hpp"
}  // namespace avx2
#undef AGP_LEAF_SCAN_AVX2
#pragma GCC pop_options
#endif

}  // namespace

LeafScanIsa best_leaf_scan_isa() {
  static const LeafScanIsa isa = [] {
#ifdef AGP_LEAF_SCAN_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("f16c")) return LeafScanIsa::kAvx2;
#endif
    return LeafScanIsa::kBase;
  }();
  return isa;
}

bool leaf_scan_isa_available(LeafScanIsa isa) {
  return static_cast<int>(isa) <= static_cast<int>(best_leaf_scan_isa());  // kBase is 0
}

std::uint16_t to_half(float x) {
  const std::uint32_t f = std::bit_cast<std::uint32_t>(x);
  const auto sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
  const std::uint32_t a = f & 0x7fffffffu;
  if (a > 0x7f800000u) return static_cast<std::uint16_t>(sign | 0x7e00u);   // NaN
  if (a >= 0x477ff000u) return static_cast<std::uint16_t>(sign | 0x7c00u);  // rounds past 65504
  if (a < 0x38800000u) {
    // Below 2^-14: a subnormal half, a multiple of 2^-24 (the product is exact, the rounding
    // to an integer is to nearest, ties to even; 2^-14 itself may come out, as 0x400).
    const float scaled = std::bit_cast<float>(a) * 0x1p24f;
    return static_cast<std::uint16_t>(sign | static_cast<std::uint32_t>(std::nearbyint(scaled)));
  }
  // Normal: rebias the exponent (127 -> 15) and round the 13 dropped bits to nearest, ties to
  // even (a carry into the exponent is the correct result).
  const std::uint32_t odd = (a >> 13) & 1u;
  return static_cast<std::uint16_t>(sign | ((a - (112u << 23) + 0xfffu + odd) >> 13));
}

float from_half(std::uint16_t h) {
  return half_to_float(h);
}

// The neighbours of a finite half, or of an infinity towards the finite ones (the bit
// patterns are ordered by magnitude within each sign).
std::uint16_t to_half_down(float x) {
  const std::uint16_t h = to_half(x);
  if (!(half_to_float(h) > x)) return h;
  if (h == 0x0000u || h == 0x8000u) return 0x8001u;  // below zero: the smallest negative
  return static_cast<std::uint16_t>((h & 0x8000u) != 0 ? h + 1 : h - 1);
}
std::uint16_t to_half_up(float x) {
  const std::uint16_t h = to_half(x);
  if (!(half_to_float(h) < x)) return h;
  if (h == 0x0000u || h == 0x8000u) return 0x0001u;
  return static_cast<std::uint16_t>((h & 0x8000u) != 0 ? h - 1 : h + 1);
}

std::size_t leaf_candidates(LeafScanIsa isa, const LeafQuery& q, const std::uint16_t* block,
                            const LeafObstacles* obstacles, std::size_t stride, std::size_t len,
                            std::uint32_t* index, double* bound) {
  AGP_DEBUG_ASSERT(len <= kMaxLeafChunk, "leaf chunk of " << len << " tasks");
#ifdef AGP_LEAF_SCAN_X86
  if (isa == LeafScanIsa::kAvx2)
    return avx2::candidates_entry(q, block, obstacles, stride, len, index, bound);
#endif
  (void)isa;
  return base::candidates_entry(q, block, obstacles, stride, len, index, bound);
}

void node_config_roots(LeafScanIsa isa, const NodeQuery& q, const std::uint16_t* fields,
                       float* root) {
#ifdef AGP_LEAF_SCAN_X86
  if (isa == LeafScanIsa::kAvx2) return avx2::config_roots_entry(q, fields, root);
#endif
  (void)isa;
  base::config_roots_entry(q, fields, root);
}

void node_obstacle_roots(LeafScanIsa isa, const NodeQuery& q, const std::uint16_t* fields,
                         float (*obstacle_root)[kNodeLanes]) {
#ifdef AGP_LEAF_SCAN_X86
  if (isa == LeafScanIsa::kAvx2) return avx2::obstacle_roots_entry(q, fields, obstacle_root);
#endif
  (void)isa;
  base::obstacle_roots_entry(q, fields, obstacle_root);
}

const char* leaf_scan_isa_name(LeafScanIsa isa) {
  return isa == LeafScanIsa::kAvx2 ? "avx2" : "base";
}

}  // namespace agp::task_index_detail
