// The block scan of BlockNearest (agp/planning/nearest_neighbors.hpp): the weighted squared
// distances of the real coordinates of eight nodes per block, in the layout VAMP uses for its
// sphere sets (one coordinate of eight nodes contiguous). One body, compiled three times: for
// the SSE2 baseline, and under target attributes for AVX and AVX-512F, chosen once at run time.
// Every build performs the same IEEE double operations in the same order as
// JointMetric::distance_squared, d = q - x, s = s + (w * d) * d, without contraction into FMA
// (-ffp-contract=off on this file, CMakeLists.txt), so the distances, hence the nearest node,
// the tree and the path, are bit-identical to the scalar scan on any x86-64 CPU.

#include <cstring>

#include "agp/core/error.hpp"
#include "agp/planning/nearest_neighbors.hpp"

namespace agp::nearest_detail {
namespace {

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

using ScanFn = void (*)(const double*, std::size_t, std::size_t, const double*, const double*,
                        double*);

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

void block_distances(ScanIsa isa, const double* blocks, std::size_t num_blocks,
                     std::size_t num_real, const double* q, const double* w, double* out) {
  AGP_DEMAND(scan_isa_available(isa),
             "nearest scan: this CPU has no " << (isa == ScanIsa::kAvx512 ? "AVX-512F" : "AVX"));
  scan_for(isa)(blocks, num_blocks, num_real, q, w, out);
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
