#pragma once
// A small world for the planner tests, independent of the robot model: a box configuration
// space [lower, upper]^n with the Euclidean metric and axis-aligned box obstacles in it, and a
// checker that samples edges at a fixed resolution and counts its work like
// agp::CollisionChecker.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/planning/nearest_neighbors.hpp"
#include "agp/planning/path.hpp"

namespace agp::test {

class BoxSpace {
 public:
  BoxSpace(int nq, double lower, double upper)
      : lower_(static_cast<std::size_t>(nq), lower), upper_(static_cast<std::size_t>(nq), upper) {}

  int nq() const { return static_cast<int>(lower_.size()); }
  double distance(ConfigView a, ConfigView b) const {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  }
  void interpolate(ConfigView a, ConfigView b, double t, ConfigSpan out) const {
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
  }
  void sample_uniform(Rng& rng, ConfigSpan out) const {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = rng.uniform(lower_[i], upper_[i]);
  }
  void sample_gaussian(Rng& rng, ConfigView center, double sigma, ConfigSpan out) const {
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = std::clamp(rng.normal(center[i], sigma), lower_[i], upper_[i]);
  }
  bool within_limits(ConfigView q) const {
    for (std::size_t i = 0; i < q.size(); ++i)
      if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return false;
    return true;
  }
  bool is_finite(ConfigView q) const {
    return std::all_of(q.begin(), q.end(), [](double x) { return std::isfinite(x); });
  }
  JointMetric nearest_metric() const {
    return JointMetric(std::vector<double>(lower_.size(), 1.0));
  }

 private:
  std::vector<double> lower_, upper_;
};

struct Box {
  std::vector<double> lo, hi;  // per coordinate; coordinates beyond lo.size() are unbounded
  bool contains(ConfigView q) const {
    for (std::size_t i = 0; i < lo.size(); ++i)
      if (q[i] < lo[i] || q[i] > hi[i]) return false;
    return true;
  }
};

struct ToyCounters {
  std::uint64_t config_checks = 0;
  std::uint64_t motion_checks = 0;
  std::uint64_t motion_configs = 0;
};

class BoxChecker {
 public:
  BoxChecker(int nq, std::vector<Box> boxes, double resolution)
      : nq_(static_cast<std::size_t>(nq)),
        boxes_(std::move(boxes)),
        resolution_(resolution),
        q_(nq_) {}

  bool is_valid(ConfigView q) {
    ++counters_.config_checks;
    return free(q);
  }
  // States strictly inside the edge at spacing <= resolution (endpoints are known valid), in
  // coarse-to-fine (bisection) order as a real edge checker does: state k = odd * 2^j is
  // checked in the pass of stride 2^j, largest strides first.
  bool is_motion_valid(ConfigView a, ConfigView b) {
    ++counters_.motion_checks;
    double d = 0.0;
    for (std::size_t i = 0; i < nq_; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    const auto n = static_cast<std::size_t>(std::ceil(std::sqrt(d) / resolution_));
    std::size_t stride = 1;
    while (stride < n) stride *= 2;
    for (; stride >= 1; stride /= 2) {
      for (std::size_t k = stride; k < n; k += 2 * stride) {
        const double t = static_cast<double>(k) / static_cast<double>(n);
        for (std::size_t i = 0; i < nq_; ++i) q_[i] = a[i] + t * (b[i] - a[i]);
        ++counters_.motion_configs;
        if (!free(ConfigView(q_))) return false;
      }
    }
    return true;
  }
  double edge_resolution() const { return resolution_; }
  const ToyCounters& counters() const { return counters_; }
  void set_resolution(double r) { resolution_ = r; }

 private:
  bool free(ConfigView q) const {
    for (const Box& b : boxes_)
      if (b.contains(q)) return false;
    return true;
  }
  std::size_t nq_;
  std::vector<Box> boxes_;
  double resolution_;
  std::vector<double> q_;
  ToyCounters counters_;
};

// BoxChecker that says how it segments an edge (as agp::CollisionChecker::motion_segments does)
// and records every configuration is_valid checks, for tests of what a fine re-validation asks.
class SegmentingBoxChecker : public BoxChecker {
 public:
  using BoxChecker::BoxChecker;
  int motion_segments(ConfigView a, ConfigView b) const {
    double d = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    return std::max(1, static_cast<int>(std::ceil(std::sqrt(d) / edge_resolution())));
  }
  bool is_valid(ConfigView q) {
    checked.emplace_back(q.begin(), q.end());
    return BoxChecker::is_valid(q);
  }
  std::vector<std::vector<double>> checked;
};

// A wall across coordinate 0 at [x0, x1] with a square gap of half-width `gap` around 0.5 in
// coordinates 1 .. gap_dims (the narrow passage of thesis figure 2.3(b), in n dimensions).
inline std::vector<Box> wall_with_gap(int nq, double x0, double x1, double gap, int gap_dims = 1) {
  std::vector<Box> boxes;
  // The wall minus the gap, as 2 boxes per gap coordinate (below and above the gap); earlier
  // coordinates are restricted to the gap so the boxes do not need to overlap.
  for (int d = 1; d <= gap_dims && d < nq; ++d) {
    for (int side = 0; side < 2; ++side) {
      Box b;
      b.lo.assign(static_cast<std::size_t>(d + 1), 0.0);
      b.hi.assign(static_cast<std::size_t>(d + 1), 0.0);
      b.lo[0] = x0;
      b.hi[0] = x1;
      for (int e = 1; e < d; ++e) {
        b.lo[static_cast<std::size_t>(e)] = 0.5 - gap;
        b.hi[static_cast<std::size_t>(e)] = 0.5 + gap;
      }
      const double inf = std::numeric_limits<double>::infinity();
      b.lo[static_cast<std::size_t>(d)] = side == 0 ? -inf : 0.5 + gap;
      b.hi[static_cast<std::size_t>(d)] = side == 0 ? 0.5 - gap : inf;
      boxes.push_back(b);
    }
  }
  return boxes;
}

// Exact test (slab method): does the segment a-b meet the box shrunk by `erosion` on every
// side? A path checked state by state at spacing s never meets the boxes shrunk by s/2: a
// point that deep lies on a chord of length >= s inside the box, which holds a checked state.
inline bool segment_hits_box(ConfigView a, ConfigView b, const Box& box, double erosion) {
  double t0 = 0.0, t1 = 1.0;
  for (std::size_t i = 0; i < box.lo.size(); ++i) {
    const double lo = box.lo[i] + erosion, hi = box.hi[i] - erosion;
    if (lo > hi) return false;
    const double d = b[i] - a[i];
    if (d == 0.0) {
      if (a[i] < lo || a[i] > hi) return false;
      continue;
    }
    double ta = (lo - a[i]) / d, tb = (hi - a[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

inline bool path_hits_boxes(const Path& path, const std::vector<Box>& boxes, double erosion) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    for (const Box& b : boxes)
      if (segment_hits_box(path[i], path[i + 1], b, erosion)) return true;
  return false;
}

// The unit square crossed by three walls 0.025 thick (half a 0.05 edge resolution, so that a
// coarse edge check can step over them) with a fourth above the gap between the first two:
// start (0.1, 0.1) and goal (0.9, 0.1) are joined only by a path that winds over the walls.
inline std::vector<Box> thin_walls_2d() {
  std::vector<Box> walls;
  for (double x : {0.3, 0.5, 0.7}) walls.push_back(Box{{x, 0.0}, {x + 0.025, 0.8}});
  walls.push_back(Box{{0.4, 0.9}, {0.425, 1.0}});
  return walls;
}

inline std::vector<double> config(int nq, double first, double rest) {
  std::vector<double> q;
  q.reserve(static_cast<std::size_t>(nq));
  q.push_back(first);
  for (int i = 1; i < nq; ++i) q.push_back(rest);
  return q;
}

}  // namespace agp::test
