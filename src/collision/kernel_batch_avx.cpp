// The eight-lane kernel compiled for AVX (one 256-bit vector per F8) under a target pragma, for
// CPUs that have it; the rest of the library stays portable (kernel_batch.hpp). Everything the
// pragma region defines lives in the inline namespace `avx`, and every header with code of its
// own is included before the pragma, so no function shared with other translation units is
// compiled for AVX.

#include "kernel_batch.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX__)

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "kernel_data.hpp"

#define AGP_SIMD_NS avx
#define AGP_SIMD_AVX 1
#pragma GCC push_options
#pragma GCC target("avx")
#include "kernel_batch_impl.hpp"
#pragma GCC pop_options

namespace agp::collision_detail {

const BatchKernel* avx_batch_kernel() {
  static const BatchKernel k{"avx", avx::kLanes, avx::make_scratch8, avx::check8, avx::kinematics8};
  static const bool ok = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx") != 0;
  }();
  return ok ? &k : nullptr;
}

}  // namespace agp::collision_detail

#else

namespace agp::collision_detail {
const BatchKernel* avx_batch_kernel() {
  return nullptr;
}
}  // namespace agp::collision_detail

#endif
