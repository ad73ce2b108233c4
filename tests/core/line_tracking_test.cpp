// LineTracking (thesis 2.3.2): corners of synthetic polylines, with and without noise; the
// line fit against an independent SVD computation.

#include "agp/core/line_tracking.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"

namespace agp {
namespace {

// Points every `step` along the polyline through `vertices`; `corners` receives the indices of
// the inner vertices in the returned sequence.
std::vector<Vec3> sample_polyline(const std::vector<Vec3>& vertices, double step,
                                  std::vector<std::size_t>* corners) {
  std::vector<Vec3> points{vertices.front()};
  for (std::size_t s = 0; s + 1 < vertices.size(); ++s) {
    const Vec3 a = vertices[s];
    const Vec3 b = vertices[s + 1];
    const int steps = static_cast<int>(std::lround((b - a).norm() / step));
    for (int j = 1; j <= steps; ++j)
      points.push_back(a + (b - a) * (j / static_cast<double>(steps)));
    if (s + 2 < vertices.size()) corners->push_back(points.size() - 1);
  }
  return points;
}

void add_noise(std::vector<Vec3>& points, double sigma, Rng& rng) {
  for (Vec3& p : points) p += Vec3(rng.normal(), rng.normal(), rng.normal()) * sigma;
}

TEST(FitLine, MatchesSvdOfCentredPoints) {
  Rng rng(7);
  const Vec3 p0(1.0, -2.0, 0.5);
  const Vec3 dir = Vec3(0.3, 0.9, -0.2).normalized();
  std::vector<Vec3> points;
  for (int i = 0; i < 50; ++i) {
    points.push_back(p0 + dir * (0.1 * i) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.01);
  }
  const Line3 line = fit_line(points);
  // Oracle: first right singular vector of the centred data matrix.
  Eigen::MatrixXd a(points.size(), 3);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) = (points[i] - centroid).transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinV);
  const Vec3 v = svd.matrixV().col(0);
  EXPECT_NEAR(std::abs(v.dot(line.direction)), 1.0, 1e-12);
  EXPECT_LT((line.point - centroid).norm(), 1e-12);
  EXPECT_NEAR(line.direction.norm(), 1.0, 1e-12);
  EXPECT_GT(line.direction.dot(dir), 0.999);  // oriented from first to last point
  for (const Vec3& p : points) EXPECT_LT(line.distance(p), 0.05);
}

TEST(FitLine, DistanceIsPerpendicular) {
  Line3 line;
  line.point = Vec3(1, 1, 1);
  line.direction = Vec3::UnitZ();
  EXPECT_DOUBLE_EQ(line.distance(Vec3(4, 5, -10)), 5.0);
  EXPECT_DOUBLE_EQ(line.distance(Vec3(1, 1, 42)), 0.0);
}

TEST(FitLine, DegenerateInputs) {
  EXPECT_EQ(fit_line({}).direction, Vec3::UnitX());
  const std::vector<Vec3> same(4, Vec3(2, 3, 4));
  const Line3 line = fit_line(same);
  EXPECT_EQ(line.direction, Vec3::UnitX());
  EXPECT_LT((line.point - Vec3(2, 3, 4)).norm(), 1e-15);
}

TEST(FitLineThroughOrigin, RecoversDirectionWhateverTheMagnitudes) {
  Rng rng(3);
  const Vec3 dir = Vec3(-1.0, 2.0, 0.5).normalized();
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i) {
    // Varying speed, including reversals: all still on one line through the origin.
    points.push_back(dir * std::sin(0.3 * i) * 2.0 +
                     Vec3(rng.normal(), rng.normal(), rng.normal()) * 1e-3);
  }
  const Line3 line = fit_line_through_origin(points);
  EXPECT_EQ(line.point, Vec3::Zero());
  EXPECT_NEAR(std::abs(line.direction.dot(dir)), 1.0, 1e-5);
  // A free fit of points that are collinear but off the origin is not a line through the origin.
  std::vector<Vec3> offset;
  for (int i = 0; i < 10; ++i) offset.push_back(Vec3(1.0, 0.0, 0.0) + Vec3::UnitY() * i);
  const Line3 free_line = fit_line(offset);
  const Line3 origin_line = fit_line_through_origin(offset);
  double free_worst = 0.0, origin_worst = 0.0;
  for (const Vec3& p : offset) {
    free_worst = std::max(free_worst, free_line.distance(p));
    origin_worst = std::max(origin_worst, origin_line.distance(p));
  }
  EXPECT_LT(free_worst, 1e-12);
  EXPECT_GT(origin_worst, 0.3);
}

TEST(LineTracking, StraightLineHasNoBreakpoint) {
  std::vector<std::size_t> corners;
  const auto points = sample_polyline({Vec3(0, 0, 0), Vec3(10, 5, -3)}, 0.1, &corners);
  EXPECT_TRUE(line_tracking(points, {}).empty());
}

TEST(LineTracking, TooFewPoints) {
  EXPECT_TRUE(line_tracking({}, {}).empty());
  const std::vector<Vec3> two{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_TRUE(line_tracking(two, {}).empty());
}

TEST(LineTracking, NoiselessCornersAreFoundOnePointLate) {
  std::vector<std::size_t> corners;
  const auto points = sample_polyline(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0.2, 1.6, 0.4)}, 0.05,
      &corners);
  ASSERT_EQ(corners.size(), 3u);
  const auto breaks = line_tracking(points, {});
  // The line condition breaks when the first point past the corner joins the window.
  ASSERT_EQ(breaks.size(), corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) EXPECT_EQ(breaks[i], corners[i] + 1);
}

TEST(LineTracking, NoisyCornersWithinTwoPoints) {
  Rng rng(11);
  // 60-degree turns of 1 m legs sampled every 2 cm, noise 2 mm per axis, threshold 1 cm.
  std::vector<Vec3> vertices{Vec3(0, 0, 0)};
  double heading = 0.0;
  for (int s = 0; s < 6; ++s) {
    vertices.push_back(vertices.back() + Vec3(std::cos(heading), std::sin(heading), 0.1 * s));
    heading += (s % 2 == 0 ? 1.0 : -1.0) * M_PI / 3.0;
  }
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::size_t> corners;
    auto points = sample_polyline(vertices, 0.02, &corners);
    add_noise(points, 0.002, rng);
    const auto breaks = line_tracking(points, {0.01, 10});
    ASSERT_EQ(breaks.size(), corners.size()) << "trial " << trial;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      EXPECT_GE(breaks[i], corners[i]) << "trial " << trial;
      EXPECT_LE(breaks[i], corners[i] + 2) << "trial " << trial;
    }
  }
}

TEST(LineTracking, WindowLengthBoundsTheFit) {
  // A gentle arc: any ten consecutive points are within the threshold of a line, the whole arc
  // is not. The ten-point window therefore never breaks, a long window does.
  std::vector<Vec3> arc;
  for (int i = 0; i < 200; ++i) {
    const double a = 0.005 * i;
    arc.push_back(Vec3(std::cos(a), std::sin(a), 0.0) * 10.0);
  }
  EXPECT_TRUE(line_tracking(arc, {0.01, 10}).empty());
  EXPECT_FALSE(line_tracking(arc, {0.01, 200}).empty());
}

TEST(LineTracking, ThroughOriginBreaksWhereTheDirectionChanges) {
  Rng rng(5);
  std::vector<Vec3> vectors;
  // Translation vectors of travel along x with varying speed, then along a tilted direction.
  for (int i = 0; i < 30; ++i) vectors.push_back(Vec3::UnitX() * (1.0 + 0.5 * std::sin(0.4 * i)));
  const Vec3 tilted = Vec3(1.0, 1.0, 0.0).normalized();
  for (int i = 0; i < 30; ++i) vectors.push_back(tilted * (1.0 + 0.5 * std::cos(0.4 * i)));
  for (Vec3& v : vectors) v += Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.01;
  LineTrackingSettings settings{0.1, 10, true};
  const auto breaks = line_tracking(vectors, settings);
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_EQ(breaks[0], 30u);
  // A free line fits varying-speed vectors along x just as well, but it also accepts vectors
  // that are collinear without being parallel, which through-origin fitting rejects.
  std::vector<Vec3> skew;
  for (int i = 0; i < 20; ++i) skew.push_back(Vec3(1.0, 0.2 * i, 0.0));
  EXPECT_TRUE(line_tracking(skew, {0.1, 10, false}).empty());
  EXPECT_FALSE(line_tracking(skew, {0.1, 10, true}).empty());
}

TEST(LineTracking, BadSettingsAndNonFiniteInput) {
  const std::vector<Vec3> points(5, Vec3::Zero());
  EXPECT_THROW(line_tracking(points, {0.0, 10}), Error);
  EXPECT_THROW(line_tracking(points, {-1.0, 10}), Error);
  EXPECT_THROW(line_tracking(points, {std::numeric_limits<double>::quiet_NaN(), 10}), Error);
  EXPECT_THROW(line_tracking(points, {0.1, 2}), Error);
  // NaN points break the line condition; the call still terminates.
  std::vector<Vec3> bad;
  for (int i = 0; i < 10; ++i) bad.push_back(Vec3(i, 0, 0));
  bad[5] = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  const auto breaks = line_tracking(bad, {});
  EXPECT_FALSE(breaks.empty());
  for (std::size_t b : breaks) EXPECT_LT(b, bad.size() - 1);
}

}  // namespace
}  // namespace agp
