// A Segmenter that has seen a clip allocates nothing when it segments a clip of that size again
// (flat arrays, preallocated workspace: no heap allocation per frame). Counted by replacing the
// global operator new for this test executable.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "agp/core/random.hpp"
#include "agp/mocap/segmentation.hpp"
#include "agp/mocap/synthetic.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// These are the replacements of the global operators, so free() does match their allocations;
// GCC 12 under -fsanitize=address cannot see that and warns (-Wmismatched-new-delete).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): left to the runtime
// they would allocate with its operator new and be freed here with free().
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace agp {
namespace {

TEST(SegmenterAllocation, NoneOnceWarm) {
  Rng rng(8);
  SyntheticMotion m(120.0);
  m.hold(0.5).translate(Vec3(0.3, 0, 0), 1.0).hold(0.3).rotate(Vec3(0, 0, 1), 1.5, 1.0);
  m.hold(0.3)
      .wander(2.0, 0.25, 1.0, rng)
      .hold(0.3)
      .turn(Vec3(0.7, 0.1, 1.0), Vec3::UnitZ(), 1.5, 1.5);
  m.hold(0.5);
  const Clip a = m.observed(TrackerNoise{}, rng);
  const Clip b = m.observed(TrackerNoise{}, rng);  // same length, other noise
  Segmenter segmenter{MocapParams{}};
  const long cold_before = g_allocations.load();
  const std::size_t warm = segmenter.run(a).segments.size();
  EXPECT_GT(g_allocations.load() - cold_before, 0);  // the counter counts
  segmenter.run(b);
  const long before = g_allocations.load();
  const Segmentation& s = segmenter.run(a);
  const long during = g_allocations.load() - before;
  EXPECT_EQ(s.segments.size(), warm);
  EXPECT_EQ(during, 0);
}

}  // namespace
}  // namespace agp
