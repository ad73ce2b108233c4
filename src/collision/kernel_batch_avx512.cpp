// The sixteen-lane kernel compiled for AVX-512F (one 512-bit vector per F8) under a target pragma,
// for CPUs that have it; the rest of the library stays portable (kernel_batch.hpp). Everything the
// pragma region defines lives in the inline namespace `avx512`, and every header with code of its
// own is included before the pragma, so no function shared with other translation units is
// compiled for AVX-512.

#include "kernel_batch.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX512F__)

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "kernel_data.hpp"

#define AGP_SIMD_NS avx512
#define AGP_SIMD_AVX512 1
#pragma GCC push_options
#pragma GCC target("avx512f")
// avx512f brings FMA with it: keep the same IEEE operations as the other builds (no contraction).
#pragma GCC optimize("fp-contract=off")
#include "kernel_batch_impl.hpp"
#pragma GCC pop_options

namespace agp::collision_detail {

const BatchKernel* avx512_batch_kernel() {
  static const BatchKernel k{"avx512", avx512::kLanes, avx512::make_scratch8, avx512::check8,
                             avx512::kinematics8};
  static const bool ok = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") != 0;
  }();
  return ok ? &k : nullptr;
}

}  // namespace agp::collision_detail

#else

namespace agp::collision_detail {
const BatchKernel* avx512_batch_kernel() {
  return nullptr;
}
}  // namespace agp::collision_detail

#endif
