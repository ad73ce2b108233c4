#pragma once
// LineTracking (Nguyen et al. 2005, as modified by Siagian; thesis 2.3.2), the one line-fitting
// implementation shared by attractor extraction (wrist paths, chapter 2) and constraint
// detection (rotation axes and translation vectors, chapter 3.3.2).
//
// A window starts with two points and takes the next point while the line fitted to the window
// still satisfies the line condition (every window point within `threshold` of the fitted line);
// when it fails, the newly added point is a breakpoint and the window restarts there. The window
// holds at most `max_window` points (the thesis limits it to ten), sliding forward past that.

#include <cstddef>
#include <span>
#include <vector>

#include "agp/core/types.hpp"

namespace agp {

struct Line3 {
  Vec3 point = Vec3::Zero();          // a point on the line (the centroid of the fitted points)
  Vec3 direction = Vec3::UnitX();     // unit direction
  double distance(const Vec3& p) const;  // perpendicular distance of p to the line
};

// Total-least-squares line through the points (principal axis of their scatter).
Line3 fit_line(std::span<const Vec3> points);

struct LineTrackingSettings {
  double threshold = 0.01;  // line condition: largest point-to-line distance (units of the data)
  int max_window = 10;      // thesis 2.3.2: "we limit the length of the window by ten"
  void validate() const;
};

// Indices (ascending, strictly inside (0, n-1)) of the points where the line condition broke.
std::vector<std::size_t> line_tracking(std::span<const Vec3> points,
                                       const LineTrackingSettings& settings);

}  // namespace agp
