#pragma once
// A 2-D toy world for the OMPL peer tests: a point robot on two prismatic joints (x, y) in the
// unit square, a wall at x in [0.45, 0.55] with a gap at y in [0.8, 0.9], and a checker with
// the shape and counters of agp::CollisionChecker that also detects concurrent use of one
// instance (it is meant to be not thread-safe, like the real one).
//
// The checker's edge test is exact (the segment clipped against the wall's slab), so every
// point of an edge it accepts is free at any resolution: the peers' logic is tested without the
// artefacts of sampled edges (a state between two samples may be in collision, which Thunder's
// roadmap then inherits). It still counts the configurations a sampled check at its
// resolution would have looked at, so the counters move like the real checker's.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agp/model/config_space.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp::test {

inline Model make_xy_model() {
  Model::Builder b("xy_point");
  const int root = b.add_root("base");
  Joint jx;
  jx.name = "x";
  jx.type = JointType::kPrismatic;
  jx.axis = Vec3::UnitX();
  jx.lower = 0.0;
  jx.upper = 1.0;
  const int lx = b.add_link("lx", root, jx);
  Joint jy = jx;
  jy.name = "y";
  jy.axis = Vec3::UnitY();
  b.add_link("ly", lx, jy);
  return std::move(b).finalize();
}

struct ToyCounters {
  std::uint64_t config_checks = 0;
  std::uint64_t motion_checks = 0;
  std::uint64_t motion_configs = 0;
};

// Violations of "one thread at a time per checker instance", over all instances.
inline std::atomic<int>& concurrent_use_violations() {
  static std::atomic<int> v{0};
  return v;
}

class ToyChecker {
 public:
  ToyChecker(const ConfigSpace& space, double resolution)
      : space_(&space), resolution_(resolution) {}
  ToyChecker(const ToyChecker& o)
      : space_(o.space_), resolution_(o.resolution_), counters_(o.counters_), closed_(o.closed_) {}

  static constexpr double kWallLow = 0.45, kWallHigh = 0.55, kGapLow = 0.8, kGapHigh = 0.9;

  static bool free(ConfigView q, bool closed = false) {
    const bool in_wall = q[0] >= kWallLow && q[0] <= kWallHigh;
    const bool in_gap = !closed && q[1] >= kGapLow && q[1] <= kGapHigh;
    return !in_wall || in_gap;
  }

  // Every point of the segment a-b free: the part of the segment inside the wall's slab
  // (x in [kWallLow, kWallHigh]) must stay within the gap; y is linear along it, so its extremes
  // are at the ends of that part.
  static bool segment_free(ConfigView a, ConfigView b, bool closed = false) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = b[0] - a[0];
    if (dx == 0.0) {
      if (a[0] < kWallLow || a[0] > kWallHigh) return true;
    } else {
      double ta = (kWallLow - a[0]) / dx, tb = (kWallHigh - a[0]) / dx;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return true;
    }
    if (closed) return false;
    const double y0 = a[1] + t0 * (b[1] - a[1]), y1 = a[1] + t1 * (b[1] - a[1]);
    return std::min(y0, y1) >= kGapLow && std::max(y0, y1) <= kGapHigh;
  }

  bool is_valid(ConfigView q) {
    Guard g(*this);
    ++counters_.config_checks;
    return state_free(q);
  }

  bool is_motion_valid(ConfigView a, ConfigView b) {
    Guard g(*this);
    ++counters_.motion_checks;
    const int n = std::max(1, static_cast<int>(std::ceil(space_->distance(a, b) / resolution_)));
    counters_.motion_configs += static_cast<std::uint64_t>(n - 1);
    return segment_free(a, b, closed_);
  }

  const ToyCounters& counters() const { return counters_; }
  double edge_resolution() const { return resolution_; }
  // Closes the gap: no path exists any more.
  void set_closed(bool closed) { closed_ = closed; }

 private:
  struct Guard {
    explicit Guard(ToyChecker& c) : c_(c) {
      if (c_.active_.fetch_add(1) != 0) concurrent_use_violations().fetch_add(1);
    }
    ~Guard() { c_.active_.fetch_sub(1); }
    ToyChecker& c_;
  };
  bool state_free(ConfigView q) const { return free(q, closed_); }

  const ConfigSpace* space_;
  double resolution_;
  ToyCounters counters_;
  bool closed_ = false;
  std::atomic<int> active_{0};
};

}  // namespace agp::test
