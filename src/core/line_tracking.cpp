#include "agp/core/line_tracking.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace {

// Principal axis of a symmetric positive semi-definite 3x3 scatter matrix, or UnitX when the
// matrix is (numerically) zero, i.e. the points coincide.
Vec3 principal_axis(const Mat3& scatter) {
  const double scale = scatter.trace();
  if (!(scale > 0.0) || !std::isfinite(scale)) return Vec3::UnitX();
  // The iterative solver (not computeDirect) stays accurate when the two smaller eigenvalues are
  // close, which is the normal case for points spread along one axis (the others are noise).
  Eigen::SelfAdjointEigenSolver<Mat3> solver(scatter / scale);
  // Eigenvalues come in increasing order: the last column is the principal axis.
  Vec3 d = solver.eigenvectors().col(2);
  const double norm = d.norm();
  return norm > 0.0 ? Vec3(d / norm) : Vec3::UnitX();
}

}  // namespace

double Line3::distance(const Vec3& p) const {
  const Vec3 v = p - point;
  return (v - v.dot(direction) * direction).norm();
}

void LineFit::clear() {
  sum_.setZero();
  moment_.setZero();
  count_ = 0;
}

void LineFit::add(const Vec3& p) {
  sum_ += p;
  moment_.noalias() += p * p.transpose();
  ++count_;
}

void LineFit::remove(const Vec3& p) {
  AGP_DEBUG_ASSERT(count_ > 0, "LineFit::remove on an empty fit");
  sum_ -= p;
  moment_.noalias() -= p * p.transpose();
  --count_;
  if (count_ == 0) clear();  // no round-off left behind
}

Mat3 LineFit::scatter() const {
  if (through_origin_ || count_ == 0) return moment_;
  return moment_ - sum_ * sum_.transpose() / static_cast<double>(count_);
}

Line3 LineFit::line() const {
  Line3 line;
  if (count_ == 0) return line;
  line.point = through_origin_ ? Vec3::Zero() : Vec3(sum_ / static_cast<double>(count_));
  line.direction = principal_axis(scatter());
  return line;
}

Line3 LineFit::track(Vec3& direction) const {
  Line3 line;
  if (count_ == 0) return line;
  line.point = through_origin_ ? Vec3::Zero() : Vec3(sum_ / static_cast<double>(count_));
  const Mat3 s = scatter();
  for (int i = 0; i < 2; ++i) {
    Vec3 v = s * direction;
    double n = v.norm();
    if (!(n > 1e-300) || !std::isfinite(n)) {
      // No estimate yet, or one orthogonal to every point: restart from the largest column.
      int c = 0;
      s.diagonal().maxCoeff(&c);
      v = s.col(c);
      n = v.norm();
      if (!(n > 0.0) || !std::isfinite(n)) {
        direction = Vec3::UnitX();
        break;
      }
    }
    direction = v / n;
  }
  line.direction = direction;
  return line;
}

double LineFit::spread(const Vec3& direction) const {
  if (count_ == 0) return 0.0;
  return direction.dot(scatter() * direction) / static_cast<double>(count_);
}

Line3 fit_line(std::span<const Vec3> points) {
  LineFit fit(false);
  for (const Vec3& p : points) fit.add(p);
  Line3 line = fit.line();
  // Orient along the order of the points so that the result does not depend on the solver's sign.
  if (!points.empty() && line.direction.dot(points.back() - points.front()) < 0.0) {
    line.direction = -line.direction;
  }
  return line;
}

Line3 fit_line_through_origin(std::span<const Vec3> points) {
  LineFit fit(true);
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) {
    fit.add(p);
    sum += p;
  }
  Line3 line = fit.line();
  if (line.direction.dot(sum) < 0.0) line.direction = -line.direction;
  return line;
}

void LineTrackingSettings::validate() const {
  AGP_DEMAND(std::isfinite(threshold) && threshold > 0.0,
             "line tracking: threshold must be positive and finite, got " << threshold);
  // Fewer than three points always fit a line, so a smaller window could never break.
  AGP_DEMAND(max_window >= 3, "line tracking: max_window must be at least 3, got " << max_window);
}

std::vector<std::size_t> line_tracking(std::span<const Vec3> points,
                                       const LineTrackingSettings& settings) {
  settings.validate();
  std::vector<std::size_t> breakpoints;
  const std::size_t n = points.size();
  const std::size_t window_cap = static_cast<std::size_t>(settings.max_window);
  // Points that always satisfy the line condition: two for a free line, one through the origin.
  const std::size_t seed_size = settings.through_origin ? 1 : 2;
  LineFit fit(settings.through_origin);
  std::size_t first = 0;  // first point of the window
  for (std::size_t i = 0; i < n; ++i) {
    fit.add(points[i]);
    if (i + 1 - first > window_cap) fit.remove(points[first++]);
    if (i + 1 - first <= seed_size) continue;
    const Line3 line = fit.line();
    bool holds = true;
    for (std::size_t j = first; j <= i; ++j) {
      if (!(line.distance(points[j]) <= settings.threshold)) {  // NaN breaks too
        holds = false;
        break;
      }
    }
    if (holds) continue;
    // Thesis 2.3.2: the newly included point is the breakpoint and the window restarts there.
    if (i + 1 < n) breakpoints.push_back(i);
    fit.clear();
    fit.add(points[i]);
    first = i;
  }
  return breakpoints;
}

}  // namespace agp
