// The private SIMD layer: single-precision sincos against std::sin/std::cos, and every F8
// operation lane by lane against its scalar counterpart (the kernels rely on the two giving
// the same numbers).

#include <gtest/gtest.h>

#include <cmath>

#include "../../src/collision/simd.hpp"
#include "agp/core/random.hpp"

namespace agp::collision_detail {
namespace {

TEST(Simd, SincosAccuracy) {
  double worst = 0.0;
  for (int i = 0; i <= 400000; ++i) {
    const float x = static_cast<float>(-20.0 + 40.0 * i / 400000.0);
    float s = 0, c = 0;
    sincos(x, s, c);
    worst = std::max({worst, std::abs(static_cast<double>(s) - std::sin(static_cast<double>(x))),
                      std::abs(static_cast<double>(c) - std::cos(static_cast<double>(x)))});
  }
  std::printf("  sincos worst absolute error on [-20, 20]: %.3g\n", worst);
  EXPECT_LT(worst, 2e-7);
}

TEST(Simd, LanesMatchScalar) {
  Rng rng(11);
  for (int rep = 0; rep < 2000; ++rep) {
    float a[kLanes], b[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      a[l] = static_cast<float>(rng.uniform(-10, 10));
      b[l] = static_cast<float>(rng.uniform(-10, 10));
    }
    if (rep % 7 == 0) b[3] = a[3];  // ties
    const F8 va = load8(a), vb = load8(b);
    F8 s, c;
    sincos(va, s, c);
    const F8 sum = va + vb, prod = va * vb, quot = va / vb, mn = vmin(va, vb), mx = vmax(va, vb);
    const F8 ab = vabs(va), sq = vsqrt(vabs(va));
    const unsigned lt = bits(va < vb), le = bits(va <= vb);
    const F8 sel = select(va < vb, va, vb);
    for (int l = 0; l < kLanes; ++l) {
      float ss, cc;
      sincos(a[l], ss, cc);
      ASSERT_EQ(lane(s, l), ss);
      ASSERT_EQ(lane(c, l), cc);
      ASSERT_EQ(lane(sum, l), a[l] + b[l]);
      ASSERT_EQ(lane(prod, l), a[l] * b[l]);
      ASSERT_EQ(lane(quot, l), a[l] / b[l]);
      ASSERT_EQ(lane(mn, l), vmin(a[l], b[l]));
      ASSERT_EQ(lane(mx, l), vmax(a[l], b[l]));
      ASSERT_EQ(lane(ab, l), vabs(a[l]));
      ASSERT_EQ(lane(sq, l), vsqrt(vabs(a[l])));
      ASSERT_EQ(((lt >> l) & 1u) != 0, a[l] < b[l]);
      ASSERT_EQ(((le >> l) & 1u) != 0, a[l] <= b[l]);
      ASSERT_EQ(lane(sel, l), a[l] < b[l] ? a[l] : b[l]);
    }
  }
}

TEST(Simd, Masks) {
  EXPECT_EQ(bits(mask_first8(0)), 0u);
  EXPECT_EQ(bits(mask_first8(3)), 0x7u);
  EXPECT_EQ(bits(mask_first8(8)), 0xffu);
  EXPECT_FALSE(any(mask_none8()));
  EXPECT_EQ(bits(mask_first8(5) & ~mask_first8(2)), 0x1cu);
}

}  // namespace
}  // namespace agp::collision_detail
