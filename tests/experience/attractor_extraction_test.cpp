// Attractor extraction (thesis 2.3.2): LineTracking over the wrist path gives the corners, the
// validation step inserts mid-path attractors where a straight segment between attractors
// collides. Toy worlds: the "robot" is a point whose configuration is its wrist position, so
// the wrist path is the path itself and collision is analytic.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/experience/attractor_extraction.hpp"

namespace agp {
namespace {

// A point robot in R^3 among spheres; edges checked analytically (closest point of the segment
// to each centre), an oracle independent of any sampling resolution.
struct SphereWorld {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::size_t motion_calls = 0;

  static Vec3 point(ConfigView q) { return Vec3(q[0], q[1], q[2]); }
  bool is_valid(ConfigView q) const {
    for (std::size_t i = 0; i < centres.size(); ++i)
      if ((point(q) - centres[i]).norm() <= radii[i]) return false;
    return true;
  }
  bool is_motion_valid(ConfigView a, ConfigView b) {
    ++motion_calls;
    const Vec3 pa = point(a), pb = point(b), ab = pb - pa;
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((centres[i] - pa).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((pa + t * ab - centres[i]).norm() <= radii[i]) return false;
    }
    return true;
  }
};

// The same world checked by dense sampling: a second computation of segment validity.
bool segment_free_sampled(const SphereWorld& w, const Vec3& a, const Vec3& b) {
  const int n = 2000;
  for (int k = 0; k <= n; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
    const double q[3] = {p.x(), p.y(), p.z()};
    if (!w.is_valid(ConfigView(q, 3))) return false;
  }
  return true;
}

Path path_of(const std::vector<Vec3>& points) {
  Path p(3);
  for (const Vec3& x : points) p.push_back(ConfigView(x.data(), 3));
  return p;
}

std::vector<Vec3> polyline(const std::vector<Vec3>& vertices, int points_per_segment) {
  std::vector<Vec3> out;
  for (std::size_t s = 0; s + 1 < vertices.size(); ++s)
    for (int k = 0; k < points_per_segment; ++k)
      out.push_back(vertices[s] + (vertices[s + 1] - vertices[s]) *
                                      (static_cast<double>(k) / points_per_segment));
  out.push_back(vertices.back());
  return out;
}

TEST(AttractorExtraction, FindsTheCornersOfAPolylinePath) {
  // A zig-zag in 3D, 12 points a segment: corners at waypoints 12, 24, 36.
  const std::vector<Vec3> v = {
      {0, 0, 0}, {0.6, 0, 0}, {0.6, 0.5, 0.1}, {0.1, 0.5, 0.5}, {0.1, 0, 0.9}};
  const std::vector<Vec3> pts = polyline(v, 12);
  const Path path = path_of(pts);
  SphereWorld free_world;
  const AttractorExtraction a = extract_attractors(path, pts, free_world, {});
  ASSERT_EQ(a.indices.size(), 3u);
  EXPECT_EQ(a.line_tracking_attractors, 3);
  EXPECT_EQ(a.validation_insertions, 0);  // free world: every segment valid
  for (std::size_t c = 0; c < 3; ++c) {
    const std::size_t corner = 12 * (c + 1);
    // LineTracking flags the first point that breaks the line: the corner or just after it.
    EXPECT_GE(a.indices[c], corner) << c;
    EXPECT_LE(a.indices[c], corner + 2) << c;
  }
  // The attractor configurations are the waypoints at those indices.
  const std::vector<double> q = a.configurations(path);
  ASSERT_EQ(q.size(), 9u);
  for (std::size_t c = 0; c < 3; ++c)
    for (int j = 0; j < 3; ++j)
      EXPECT_EQ(q[c * 3 + static_cast<std::size_t>(j)], pts[a.indices[c]][j]);
  // Validation checks the chain c_1, a_1..a_3, c_n: four segments.
  EXPECT_EQ(a.segment_checks, 4u);
  EXPECT_EQ(free_world.motion_calls, 4u);
}

TEST(AttractorExtraction, StraightPathHasNoAttractorsUnlessEndpointsAreAsked) {
  const std::vector<Vec3> pts = polyline({{0, 0, 0}, {1, 1, 0}}, 30);
  const Path path = path_of(pts);
  SphereWorld w;
  EXPECT_TRUE(extract_attractors(path, pts, w, {}).indices.empty());
  AttractorExtractionSettings s;
  s.include_endpoints = true;
  const AttractorExtraction a = extract_attractors(path, pts, w, s);
  ASSERT_EQ(a.indices.size(), 2u);
  EXPECT_EQ(a.indices.front(), 0u);
  EXPECT_EQ(a.indices.back(), pts.size() - 1);
}

TEST(AttractorExtraction, ValidationInsertsMiddlePointsByPathIndex) {
  // Segments are valid when they span at most 4 waypoints: from the chain [0, 16] bisection by
  // index must give exactly 0, 4, 8, 12, 16 (midpoints of 0-16, 0-8, 8-16, ...).
  std::vector<std::size_t> chain = {0, 16};
  int refused = 0;
  std::size_t checks = 0;
  const int n = insert_validation_attractors(
      chain, [](std::size_t i, std::size_t j) { return j - i <= 4; }, &refused, &checks);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(chain, (std::vector<std::size_t>{0, 4, 8, 12, 16}));
  EXPECT_EQ(refused, 0);
  // Odd spans: the middle is i + (j - i) / 2.
  chain = {3, 10};
  insert_validation_attractors(
      chain, [](std::size_t i, std::size_t j) { return j - i <= 2; }, &refused, &checks);
  // [3, 10] -> 6; [3, 6] -> 4; [6, 10] -> 8.
  EXPECT_EQ(chain, (std::vector<std::size_t>{3, 4, 6, 8, 10}));
}

TEST(AttractorExtraction, ValidationMakesEverySegmentAroundAnObstacleCollisionFree) {
  // The path goes half way round a sphere of radius 1 on a circle of radius 1.2 (a smooth arc:
  // a large line threshold finds no corner), so the straight chord from start to goal crosses
  // the obstacle and the validation step must add attractors on the arc.
  SphereWorld w;
  w.centres = {Vec3::Zero()};
  w.radii = {1.0};
  std::vector<Vec3> pts;
  const int n = 61;
  for (int k = 0; k < n; ++k) {
    const double t = -std::numbers::pi / 2 + std::numbers::pi * k / (n - 1);
    pts.emplace_back(1.2 * std::cos(t), 1.2 * std::sin(t), 0.0);
  }
  const Path path = path_of(pts);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    ASSERT_TRUE(w.is_motion_valid(path[i], path[i + 1]));

  AttractorExtractionSettings s;
  s.line_tracking.threshold = 0.5;  // no LineTracking corner on this arc
  const AttractorExtraction a = extract_attractors(path, pts, w, s);
  EXPECT_EQ(a.line_tracking_attractors, 0);
  EXPECT_GT(a.validation_insertions, 0);
  EXPECT_EQ(a.indices.size(), static_cast<std::size_t>(a.validation_insertions));
  EXPECT_EQ(a.invalid_path_edges, 0);
  // Every segment of the chain c_1, a_1..a_k, c_n is free, by a second computation; and the
  // insertion stopped at the coarsest such chain: an arc of 180 degrees needs chords of at most
  // 2 acos(1/1.2) = 67 degrees, i.e. at least 3 segments (2 attractors); bisection gives 4.
  std::vector<std::size_t> chain = {0};
  chain.insert(chain.end(), a.indices.begin(), a.indices.end());
  chain.push_back(pts.size() - 1);
  EXPECT_TRUE(std::is_sorted(chain.begin(), chain.end()));
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    EXPECT_TRUE(segment_free_sampled(w, pts[chain[i]], pts[chain[i + 1]])) << i;
  EXPECT_EQ(a.indices, (std::vector<std::size_t>{15, 30, 45}));

  // Without the obstacle the same path needs no insertion.
  SphereWorld empty;
  EXPECT_EQ(extract_attractors(path, pts, empty, s).validation_insertions, 0);
  // With validation off, the colliding chord is kept.
  s.validate_segments = false;
  EXPECT_TRUE(extract_attractors(path, pts, w, s).indices.empty());
}

TEST(AttractorExtraction, InsertsWhereTheChordToACornerCutsAnObstacle) {
  // An L-shaped path; LineTracking finds its corner (waypoint 20, flagged at 20..22). An
  // obstacle sits just inside the corner, clear of the path itself (0.09 from the first leg,
  // radius 0.075), but the chord from c_1 to the corner attractor, slightly above the first leg
  // once the attractor is past the corner, clips it: validation must insert waypoints of the
  // first leg until the chord is clear.
  const std::vector<Vec3> pts = polyline({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 20);
  const Path path = path_of(pts);
  SphereWorld w;
  w.centres = {Vec3(0.8, 0.09, 0)};
  w.radii = {0.075};
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
    ASSERT_TRUE(w.is_motion_valid(path[i], path[i + 1]));
  const AttractorExtraction a = extract_attractors(path, pts, w, {});
  ASSERT_EQ(a.line_tracking_attractors, 1);
  ASSERT_GT(a.indices.back(), 20u) << "the corner is flagged past waypoint 20";
  EXPECT_GE(a.validation_insertions, 1);
  EXPECT_EQ(a.indices.size(), 1u + static_cast<std::size_t>(a.validation_insertions));
  // The inserted attractors lie on the first leg, before the corner.
  for (std::size_t i = 0; i + 1 < a.indices.size(); ++i) EXPECT_LT(a.indices[i], 20u);
  std::vector<std::size_t> chain = {0};
  chain.insert(chain.end(), a.indices.begin(), a.indices.end());
  chain.push_back(pts.size() - 1);
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    EXPECT_TRUE(segment_free_sampled(w, pts[chain[i]], pts[chain[i + 1]])) << i;
  // Without validation the chord c_1 -> corner collides (the sampled oracle says so too).
  EXPECT_FALSE(segment_free_sampled(w, pts[0], pts[a.indices.back()]));
}

TEST(AttractorExtraction, RefusedPathEdgesStopTheBisection) {
  // A checker that refuses every segment: bisection ends at adjacent waypoints, every interior
  // waypoint becomes an attractor and each path edge is reported refused.
  struct Refuse {
    bool is_valid(ConfigView) const { return true; }
    bool is_motion_valid(ConfigView, ConfigView) const { return false; }
  } refuse;
  const std::vector<Vec3> pts = polyline({{0, 0, 0}, {1, 0, 0}}, 9);
  const Path path = path_of(pts);
  const AttractorExtraction a = extract_attractors(path, pts, refuse, {});
  EXPECT_EQ(a.indices.size(), pts.size() - 2);
  EXPECT_EQ(a.invalid_path_edges, static_cast<int>(pts.size()) - 1);
}

TEST(AttractorExtraction, BadInputIsRefused) {
  const std::vector<Vec3> pts = polyline({{0, 0, 0}, {1, 0, 0}}, 5);
  const Path path = path_of(pts);
  SphereWorld w;
  const std::vector<Vec3> short_wrist(pts.begin(), pts.end() - 1);
  EXPECT_THROW(extract_attractors(path, short_wrist, w, {}), Error);
  AttractorExtractionSettings s;
  s.line_tracking.max_window = 11;  // the thesis limits the window to ten
  EXPECT_THROW(extract_attractors(path, pts, w, s), Error);
  s.line_tracking.max_window = 10;
  s.line_tracking.threshold = -1.0;
  EXPECT_THROW(extract_attractors(path, pts, w, s), Error);
  std::vector<Vec3> nan_wrist = pts;
  nan_wrist[2].x() = std::nan("");
  EXPECT_THROW(extract_attractors(path, nan_wrist, w, {}), Error);
  // Degenerate paths: nothing to extract.
  const Path one = path_of({Vec3::Zero()});
  const std::vector<Vec3> one_wrist = {Vec3::Zero()};
  EXPECT_TRUE(extract_attractors(one, one_wrist, w, {}).indices.empty());
  EXPECT_TRUE(extract_attractors(Path(3), std::span<const Vec3>(), w, {}).indices.empty());
}

}  // namespace
}  // namespace agp
