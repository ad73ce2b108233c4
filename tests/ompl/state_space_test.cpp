// The OMPL state space made from a group's coordinates: layout, exact round trip of
// configurations (ball joints included) and the metric / interpolation against independent
// computations with Eigen.

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "ompl/agp_ompl/state_space.hpp"

namespace agp {
namespace {

namespace ob = ompl::base;
using Coordinate = ConfigSpace::Coordinate;

Coordinate real_joint(int offset, double lower, double upper, double weight = 1.0) {
  Coordinate c{};
  c.type = JointType::kRevolute;
  c.offset = offset;
  c.lower = lower;
  c.upper = upper;
  c.weight = weight;
  return c;
}

Coordinate ball_joint(int offset, double weight = 1.0) {
  Coordinate c{};
  c.type = JointType::kBall;
  c.offset = offset;
  c.lower = 0.0;
  c.upper = 0.0;
  c.weight = weight;
  return c;
}

// A humanoid-arm-like layout: ball shoulder, revolute elbow, two revolute, ball wrist.
std::vector<Coordinate> mixed_coordinates() {
  return {ball_joint(0, 1.5), real_joint(4, -2.0, 0.5, 0.7), real_joint(5, -1.0, 1.0),
          real_joint(6, -0.3, 2.5, 2.0), ball_joint(7, 0.5)};
}
constexpr int kMixedNq = 11;

void random_config(const std::vector<Coordinate>& coords, Rng& rng, std::vector<double>& q) {
  for (const auto& c : coords) {
    const auto o = static_cast<std::size_t>(c.offset);
    if (c.type == JointType::kBall) {
      Eigen::Vector4d v(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      v.normalize();
      for (int i = 0; i < 4; ++i) q[o + static_cast<std::size_t>(i)] = v[i];
    } else {
      q[o] = rng.uniform(c.lower, c.upper);
    }
  }
}

Quat quat_at(const std::vector<double>& q, int offset) {
  const auto o = static_cast<std::size_t>(offset);
  return Quat(q[o], q[o + 1], q[o + 2], q[o + 3]);
}

// Independent metric: Eigen's angularDistance for balls (atan2-based), plain weighted squares.
double reference_distance(const std::vector<Coordinate>& coords, const std::vector<double>& a,
                          const std::vector<double>& b) {
  double sum = 0.0;
  for (const auto& c : coords) {
    if (c.type == JointType::kBall) {
      const double angle = quat_at(a, c.offset).angularDistance(quat_at(b, c.offset));
      sum += c.weight * angle * angle;
    } else {
      const double d =
          a[static_cast<std::size_t>(c.offset)] - b[static_cast<std::size_t>(c.offset)];
      sum += c.weight * d * d;
    }
  }
  return std::sqrt(sum);
}

TEST(OmplStateSpace, RealOnlyGroupIsOneRealVectorSpaceWithTheLimitsAsBounds) {
  const std::vector<Coordinate> coords = {real_joint(0, -2.9, 2.9), real_joint(1, -1.7, 1.7),
                                          real_joint(2, -3.0, 0.1)};
  const OmplStateMap map(coords, 3);
  EXPECT_FALSE(map.has_ball_joints());
  const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(map.space().get());
  ASSERT_NE(rv, nullptr);
  EXPECT_EQ(rv->getDimension(), 3u);
  const auto& bounds = rv->getBounds();
  for (std::size_t i = 0; i < coords.size(); ++i) {
    EXPECT_EQ(bounds.low[i], coords[i].lower);
    EXPECT_EQ(bounds.high[i], coords[i].upper);
  }
}

TEST(OmplStateSpace, BallJointsMakeACompoundInConfigurationOrder) {
  const OmplStateMap map(mixed_coordinates(), kMixedNq);
  EXPECT_TRUE(map.has_ball_joints());
  const auto* compound = map.space()->as<ob::CompoundStateSpace>();
  ASSERT_EQ(compound->getSubspaceCount(), 3u);
  EXPECT_NE(dynamic_cast<const ob::SO3StateSpace*>(compound->getSubspace(0).get()), nullptr);
  const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(compound->getSubspace(1).get());
  ASSERT_NE(rv, nullptr);
  EXPECT_EQ(rv->getDimension(), 3u);
  EXPECT_EQ(rv->getBounds().low[0], -2.0);
  EXPECT_EQ(rv->getBounds().high[2], 2.5);
  EXPECT_NE(dynamic_cast<const ob::SO3StateSpace*>(compound->getSubspace(2).get()), nullptr);
  ASSERT_EQ(map.blocks().size(), 3u);
  EXPECT_EQ(map.blocks()[1].offset, 4);
  EXPECT_EQ(map.blocks()[1].size, 3);
}

TEST(OmplStateSpace, RoundTripIsExactIncludingBallJoints) {
  const auto coords = mixed_coordinates();
  const OmplStateMap map(coords, kMixedNq);
  Rng rng(11);
  std::vector<double> q(kMixedNq), back(kMixedNq);
  ob::ScopedState<> s(map.space());
  for (int trial = 0; trial < 1000; ++trial) {
    random_config(coords, rng, q);
    map.to_ompl(q, s.get());
    map.from_ompl(s.get(), back);
    for (int i = 0; i < kMixedNq; ++i)
      ASSERT_EQ(back[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(i)]);
  }
  // And the fields land where OMPL expects them (SO3 is x, y, z, w; ours w, x, y, z).
  random_config(coords, rng, q);
  map.to_ompl(q, s.get());
  const auto* c = s->as<ob::CompoundState>();
  const auto* r = c->components[2]->as<ob::SO3StateSpace::StateType>();
  EXPECT_EQ(r->w, q[7]);
  EXPECT_EQ(r->x, q[8]);
  EXPECT_EQ(r->y, q[9]);
  EXPECT_EQ(r->z, q[10]);
  EXPECT_EQ(c->components[1]->as<ob::RealVectorStateSpace::StateType>()->values[1], q[5]);
}

TEST(OmplStateSpace, DistanceIsConfigSpaceMetricNotOmplsCompoundSum) {
  const auto coords = mixed_coordinates();
  const OmplStateMap map(coords, kMixedNq);
  Rng rng(12);
  std::vector<double> a(kMixedNq), b(kMixedNq);
  ob::ScopedState<> sa(map.space()), sb(map.space());
  for (int trial = 0; trial < 500; ++trial) {
    random_config(coords, rng, a);
    random_config(coords, rng, b);
    map.to_ompl(a, sa.get());
    map.to_ompl(b, sb.get());
    ASSERT_NEAR(map.space()->distance(sa.get(), sb.get()), reference_distance(coords, a, b), 1e-9);
  }
  // Extent: sqrt(sum w * extent^2) with pi for a ball joint.
  const double expected =
      std::sqrt(1.5 * std::numbers::pi * std::numbers::pi + 0.7 * 2.5 * 2.5 + 1.0 * 2.0 * 2.0 +
                2.0 * 2.8 * 2.8 + 0.5 * std::numbers::pi * std::numbers::pi);
  EXPECT_NEAR(map.space()->getMaximumExtent(), expected, 1e-12);
}

TEST(OmplStateSpace, WeightedRealDistance) {
  const std::vector<Coordinate> coords = {real_joint(0, -1, 1, 4.0), real_joint(1, -1, 1, 0.25)};
  const OmplStateMap map(coords, 2);
  ob::ScopedState<> sa(map.space()), sb(map.space());
  const std::vector<double> a = {0.0, 0.0}, b = {0.5, -1.0};
  map.to_ompl(a, sa.get());
  map.to_ompl(b, sb.get());
  EXPECT_NEAR(map.space()->distance(sa.get(), sb.get()), std::sqrt(4.0 * 0.25 + 0.25 * 1.0), 1e-15);
}

TEST(OmplStateSpace, InterpolationIsLerpAndShortestSlerp) {
  const auto coords = mixed_coordinates();
  const OmplStateMap map(coords, kMixedNq);
  Rng rng(13);
  std::vector<double> a(kMixedNq), b(kMixedNq), m(kMixedNq);
  ob::ScopedState<> sa(map.space()), sb(map.space()), sm(map.space());
  for (int trial = 0; trial < 200; ++trial) {
    random_config(coords, rng, a);
    random_config(coords, rng, b);
    const double t = rng.uniform01();
    map.to_ompl(a, sa.get());
    map.to_ompl(b, sb.get());
    map.space()->interpolate(sa.get(), sb.get(), t, sm.get());
    map.from_ompl(sm.get(), m);
    for (const auto& c : coords) {
      if (c.type == JointType::kBall) {
        const Quat expected = quat_at(a, c.offset).slerp(t, quat_at(b, c.offset));
        // Same rotation (q and -q are one rotation).
        ASSERT_NEAR(quat_at(m, c.offset).angularDistance(expected), 0.0, 1e-7);
      } else {
        const auto o = static_cast<std::size_t>(c.offset);
        ASSERT_NEAR(m[o], a[o] + t * (b[o] - a[o]), 1e-12);
      }
    }
    // Along the geodesic: d(a, m) = t d(a, b).
    ASSERT_NEAR(map.space()->distance(sa.get(), sm.get()),
                t * map.space()->distance(sa.get(), sb.get()), 1e-6);
  }
}

TEST(OmplStateSpace, ValidSegmentCountUsesOurMetric) {
  const auto coords = mixed_coordinates();
  const OmplStateMap map(coords, kMixedNq);
  const double resolution = 0.05;
  map.space()->setLongestValidSegmentFraction(resolution / map.space()->getMaximumExtent());
  map.space()->setup();
  EXPECT_NEAR(map.space()->getLongestValidSegmentLength(), resolution, 1e-12);
  Rng rng(14);
  std::vector<double> a(kMixedNq), b(kMixedNq);
  ob::ScopedState<> sa(map.space()), sb(map.space());
  for (int trial = 0; trial < 100; ++trial) {
    random_config(coords, rng, a);
    random_config(coords, rng, b);
    map.to_ompl(a, sa.get());
    map.to_ompl(b, sb.get());
    const double d = map.space()->distance(sa.get(), sb.get());
    const unsigned int n = map.space()->validSegmentCount(sa.get(), sb.get());
    ASSERT_EQ(n, static_cast<unsigned int>(std::ceil(d / resolution))) << d;
  }
}

TEST(OmplStateSpace, RejectsInfiniteLimitsAndGaps) {
  std::vector<Coordinate> coords = {real_joint(0, -1, 1)};
  coords[0].lower = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(OmplStateMap(coords, 1), Error);
  coords[0].lower = 1.0;  // empty range
  EXPECT_THROW(OmplStateMap(coords, 1), Error);
  EXPECT_THROW(OmplStateMap({real_joint(0, -1, 1), real_joint(2, -1, 1)}, 3), Error);
  EXPECT_THROW(OmplStateMap({real_joint(0, -1, 1)}, 2), Error);
}

// Continuous joints are angles on the circle in ConfigSpace; OMPL's SO2 has the same metric.
TEST(OmplStateSpace, ContinuousJointIsACircle) {
  std::vector<Coordinate> coords = {real_joint(0, -1, 1), real_joint(1, 0, 0, 2.0)};
  coords[1].type = JointType::kContinuous;
  coords[1].lower = -std::numeric_limits<double>::infinity();
  coords[1].upper = std::numeric_limits<double>::infinity();
  const OmplStateMap map(coords, 2);
  EXPECT_TRUE(map.is_compound());
  EXPECT_FALSE(map.has_ball_joints());
  ob::ScopedState<> sa(map.space()), sb(map.space());
  const std::vector<double> a = {0.0, 3.0}, b = {0.5, -3.0};
  map.to_ompl(a, sa.get());
  map.to_ompl(b, sb.get());
  const double wrapped = 2.0 * std::numbers::pi - 6.0;  // the short way round
  EXPECT_NEAR(map.space()->distance(sa.get(), sb.get()), std::sqrt(0.25 + 2.0 * wrapped * wrapped),
              1e-12);
  // Angles in [-pi, pi) round-trip exactly; others come back as the same angle.
  std::vector<double> back(2);
  map.from_ompl(sa.get(), back);
  EXPECT_EQ(back[1], 3.0);
  const std::vector<double> c = {0.0, 3.0 + 2.0 * std::numbers::pi};
  map.to_ompl(c, sa.get());
  map.from_ompl(sa.get(), back);
  EXPECT_NEAR(back[1], 3.0, 1e-12);
}

}  // namespace
}  // namespace agp
