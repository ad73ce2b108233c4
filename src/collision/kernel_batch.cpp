// The baseline eight-lane kernel and the choice of kernel (kernel_batch.hpp).

#include <cstdlib>
#include <cstring>

#include "kernel_batch_impl.hpp"

namespace agp::collision_detail {

const BatchKernel& baseline_batch_kernel() {
  static const BatchKernel k {
#if defined(AGP_SIMD_AVX512)
    "avx512 (compiled in)",
#elif defined(AGP_SIMD_AVX)
    "avx (compiled in)",
#elif defined(__SSE2__)
    "sse2",
#else
    "generic",
#endif
        kLanes, make_scratch8, check8, kinematics8
  };
  return k;
}

const BatchKernel& batch_kernel() {
  static const BatchKernel& k = [&]() -> const BatchKernel& {
    const char* force = std::getenv("AGP_COLLISION_SIMD");
    if (force != nullptr && std::strcmp(force, "base") == 0) return baseline_batch_kernel();
    const bool avx_only = force != nullptr && std::strcmp(force, "avx") == 0;
    if (const BatchKernel* avx512 = avx512_batch_kernel(); avx512 != nullptr && !avx_only)
      return *avx512;
    if (const BatchKernel* avx = avx_batch_kernel()) return *avx;
    return baseline_batch_kernel();
  }();
  return k;
}

}  // namespace agp::collision_detail
