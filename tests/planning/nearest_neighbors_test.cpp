#include "agp/planning/nearest_neighbors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agp/core/random.hpp"
#include "planning/toy_world.hpp"

namespace agp {
namespace {

// Brute force through space.distance(), the reference.
template <class S>
Neighbor reference_nearest(const S& space, const Tree& tree, ConfigView q) {
  Neighbor best;
  for (NodeIndex i = 0; i < tree.size(); ++i) {
    if (!tree.alive(i)) continue;
    const double d = space.distance(q, tree.config(i));
    if (d * d < best.distance_squared) best = {i, d * d};
  }
  return best;
}

void random_tree(const test::BoxSpace& space, int n, Rng& rng, Tree& tree) {
  std::vector<double> q(static_cast<std::size_t>(space.nq()));
  space.sample_uniform(rng, q);
  tree.reset(q);
  for (int i = 1; i < n; ++i) {
    space.sample_uniform(rng, q);
    tree.add(q, static_cast<NodeIndex>(rng.uniform_index(tree.size())));
  }
}

TEST(NearestNeighbors, LinearAndKdTreeAgreeWithBruteForce) {
  for (int nq : {2, 7}) {
    const test::BoxSpace space(nq, -3.0, 3.0);
    Rng rng(42 + static_cast<std::uint64_t>(nq));
    for (int n : {1, 10, 100, 2000}) {
      Tree tree;
      random_tree(space, n, rng, tree);
      LinearNearest<JointMetric> linear(space.nearest_metric());
      KdTreeNearest<JointMetric> kd(space.nearest_metric());
      LinearNearest<SpaceMetric<test::BoxSpace>> generic{SpaceMetric<test::BoxSpace>(space)};
      for (NodeIndex i = 0; i < tree.size(); ++i) kd.insert(tree, i);
      std::vector<double> q(static_cast<std::size_t>(nq));
      for (int k = 0; k < 200; ++k) {
        space.sample_uniform(rng, q);
        const Neighbor ref = reference_nearest(space, tree, q);
        const Neighbor a = linear.nearest(tree, q);
        const Neighbor b = kd.nearest(tree, q);
        const Neighbor c = generic.nearest(tree, q);
        ASSERT_EQ(a.index, ref.index) << "nq " << nq << " n " << n;
        ASSERT_EQ(b.index, ref.index) << "nq " << nq << " n " << n;
        ASSERT_EQ(c.index, ref.index);
        EXPECT_NEAR(a.distance_squared, ref.distance_squared, 1e-12);
      }
    }
  }
}

TEST(NearestNeighbors, SkipDeadNodes) {
  const test::BoxSpace space(3, 0.0, 1.0);
  Rng rng(7);
  Tree tree;
  random_tree(space, 500, rng, tree);
  for (NodeIndex i = 1; i < tree.size(); i += 7) tree.prune(i);
  ASSERT_LT(tree.num_alive(), tree.size());
  LinearNearest<JointMetric> linear(space.nearest_metric());
  KdTreeNearest<JointMetric> kd(space.nearest_metric());
  for (NodeIndex i = 0; i < tree.size(); ++i) kd.insert(tree, i);
  std::vector<double> q(3);
  for (int k = 0; k < 300; ++k) {
    space.sample_uniform(rng, q);
    const Neighbor ref = reference_nearest(space, tree, q);
    ASSERT_TRUE(tree.alive(ref.index));
    EXPECT_EQ(linear.nearest(tree, q).index, ref.index);
    EXPECT_EQ(kd.nearest(tree, q).index, ref.index);
  }
}

TEST(NearestNeighbors, JointMetricWithBallJoints) {
  // Layout: real, ball (4), real; weights 2, 3, 0.5.
  const JointMetric m({2.0, 0.0, 0.0, 0.0, 0.0, 0.5}, {{1, 3.0}});
  Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    std::vector<double> a(6), b(6);
    for (auto* q : {&a, &b}) {
      (*q)[0] = rng.uniform(-1, 1);
      (*q)[5] = rng.uniform(-1, 1);
      Vec4 quat(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      quat.normalize();
      for (int i = 0; i < 4; ++i) (*q)[static_cast<std::size_t>(1 + i)] = quat[i];
    }
    if (k % 2 == 0) {  // the antipodal quaternion is the same rotation
      for (int i = 1; i < 5; ++i) b[static_cast<std::size_t>(i)] = -a[static_cast<std::size_t>(i)];
    }
    double dot = 0.0;
    for (int i = 1; i < 5; ++i)
      dot += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(dot)));
    const double expected = 2.0 * (a[0] - b[0]) * (a[0] - b[0]) + 3.0 * angle * angle +
                            0.5 * (a[5] - b[5]) * (a[5] - b[5]);
    EXPECT_NEAR(m.distance_squared(a.data(), b.data(), 1e300), expected, 1e-12);
    // Early exit returns something above the bound, never below the truth's side of it.
    const double bound = expected * 0.5;
    EXPECT_GT(m.distance_squared(a.data(), b.data(), bound), bound);
  }
}

}  // namespace
}  // namespace agp
