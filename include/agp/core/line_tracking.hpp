#pragma once
// LineTracking (Nguyen et al. 2005, as modified by Siagian; thesis 2.3.2), the one line-fitting
// implementation shared by attractor extraction (wrist paths, chapter 2) and constraint
// detection (rotation axes and translation vectors, chapter 3.3.2).
//
// A window starts with two points and takes the next point while the line fitted to the window
// still satisfies the line condition (every window point within `threshold` of the fitted line);
// when it fails, the newly added point is a breakpoint and the window restarts there. The window
// holds at most `max_window` points (the thesis limits it to ten), sliding forward past that.
//
// For a clean corner at point c the line condition first breaks when point c+1 joins the window,
// so the reported breakpoint is c+1 (the thesis's literal rule); with a small turning angle or a
// loose threshold it comes later, when the deviation from the first line exceeds the threshold.

#include <cstddef>
#include <span>
#include <vector>

#include "agp/core/types.hpp"

namespace agp {

struct Line3 {
  Vec3 point = Vec3::Zero();             // a point on the line (the centroid of the fitted points)
  Vec3 direction = Vec3::UnitX();        // unit direction
  double distance(const Vec3& p) const;  // perpendicular distance of p to the line
};

// Total-least-squares line through the points (principal axis of their scatter). The direction
// points from the first point towards the last one; coincident points (or fewer than two) give
// direction UnitX through their centroid; an empty span gives the default Line3.
Line3 fit_line(std::span<const Vec3> points);

// Total-least-squares line constrained to pass through the origin (point = 0): the principal
// axis of the second moment sum p p^T. This is the model of chapter 3.3.2's patterned motions:
// translation vectors t_k of travel along one line, and rotation axes d_k of rotation about one
// axis, are all parallel to a fixed direction, i.e. lie on a line through the origin, whatever
// the speed. The direction points along the sum of the points.
Line3 fit_line_through_origin(std::span<const Vec3> points);

// Incremental total-least-squares line fit: the running moments of the points (sum, second
// moment), so that points can join and leave a window in O(1). fit_line, fit_line_through_origin
// and line_tracking use it, and so does the streaming patterned-motion detection of chapter 3.3.2
// (agp/mocap/segmentation.hpp): one line fit for both chapters.
class LineFit {
 public:
  explicit LineFit(bool through_origin = false) : through_origin_(through_origin) {}

  void clear();
  void add(const Vec3& p);
  void remove(const Vec3& p);  // p must have been added
  std::size_t count() const { return count_; }
  bool through_origin() const { return through_origin_; }

  // The fitted line (eigen-decomposition of the scatter). Direction UnitX when the points
  // coincide or there are none.
  Line3 line() const;

  // A cheap running estimate for streams: `direction` is refined by two power-iteration steps on
  // the scatter from its previous value (which changes little per point) and returned with the
  // current centroid (or the origin). Pass a zero vector to start from the largest column.
  Line3 track(Vec3& direction) const;

  // Second moment of the points along `direction` about the line's point, per point: for points
  // spread evenly along a segment of length l it is l^2 / 12.
  double spread(const Vec3& direction) const;

 private:
  Mat3 scatter() const;  // about the centroid, or about the origin when through_origin_
  bool through_origin_;
  Vec3 sum_ = Vec3::Zero();
  Mat3 moment_ = Mat3::Zero();  // sum of p p^T
  std::size_t count_ = 0;
};

struct LineTrackingSettings {
  double threshold = 0.01;  // line condition: largest point-to-line distance (units of the data)
  int max_window = 10;      // thesis 2.3.2: "we limit the length of the window by ten"
  // Fit lines through the origin (fit_line_through_origin) instead of free lines. A window then
  // starts with one point, since a single point already fixes a line through the origin.
  bool through_origin = false;
  void validate() const;
};

// Indices (ascending, strictly inside (0, n-1)) of the points where the line condition broke.
std::vector<std::size_t> line_tracking(std::span<const Vec3> points,
                                       const LineTrackingSettings& settings);

}  // namespace agp
