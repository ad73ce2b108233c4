#include "agp/planning/tree.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "agp/planning/path.hpp"

namespace agp {
namespace {

TEST(Tree, StoresConfigurationsFlatWithIndexParents) {
  Tree t;
  const std::vector<double> root{0.0, 1.0}, a{2.0, 3.0}, b{4.0, 5.0};
  t.reset(root, 4);
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(t.parent(0), kNoParent);
  const NodeIndex ia = t.add(a, 0);
  const NodeIndex ib = t.add(b, ia);
  EXPECT_EQ(ia, 1u);
  EXPECT_EQ(ib, 2u);
  EXPECT_EQ(t.parent(ib), ia);
  EXPECT_EQ(t.config(ib)[0], 4.0);
  EXPECT_EQ(t.config(ib)[1], 5.0);
  EXPECT_EQ(t.configs()[2 * 2 + 1], 5.0);  // contiguous rows
  EXPECT_EQ(t.depth(ib), 3u);
  // Growth past the reservation keeps the contents.
  for (int i = 0; i < 1000; ++i) t.add(a, ib);
  EXPECT_EQ(t.config(1)[0], 2.0);
  EXPECT_EQ(t.size(), 1003u);
}

TEST(Tree, PruneRemovesTheSubtreeOnly) {
  Tree t;
  const std::vector<double> q{0.0};
  t.reset(q);
  // 0 -> 1 -> 2 -> 4, 0 -> 3, 1 -> 5, 3 -> 6
  t.add(q, 0);  // 1
  t.add(q, 1);  // 2
  t.add(q, 0);  // 3
  t.add(q, 2);  // 4
  t.add(q, 1);  // 5
  t.add(q, 3);  // 6
  t.prune(1);
  const std::vector<bool> alive{true, false, false, true, false, false, true};
  for (NodeIndex i = 0; i < t.size(); ++i) EXPECT_EQ(t.alive(i), alive[i]) << "node " << i;
  EXPECT_EQ(t.num_alive(), 3u);
  t.prune(1);  // idempotent
  EXPECT_EQ(t.num_alive(), 3u);
  // reset revives everything.
  t.reset(q);
  EXPECT_EQ(t.num_alive(), 1u);
  EXPECT_TRUE(t.alive(0));
}

TEST(Path, FlatWaypointsReverseAndCompare) {
  Path p(2);
  for (int i = 0; i < 5; ++i) {
    const std::vector<double> q{static_cast<double>(i), -static_cast<double>(i)};
    p.push_back(q);
  }
  ASSERT_EQ(p.size(), 5u);
  Path r = p;
  r.reverse_from(1);
  EXPECT_EQ(r[0][0], 0.0);
  EXPECT_EQ(r[1][0], 4.0);
  EXPECT_EQ(r[4][0], 1.0);
  EXPECT_EQ(r[4][1], -1.0);
  EXPECT_FALSE(r == p);
  r.reverse_from(1);
  EXPECT_TRUE(r == p);
}

}  // namespace
}  // namespace agp
