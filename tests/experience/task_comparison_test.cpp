// Task comparison (thesis 2.3.3): figure 2.2 rebuilt, asymmetry, the range of the local frames,
// the missing-obstacle cost and the similarity threshold.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/experience/task_comparison.hpp"

namespace agp {
namespace {

// Euclidean joint space of any dimension (a ConfigSpace of real joints with unit weights).
struct EuclideanSpace {
  int n = 2;
  int nq() const { return n; }
  double distance(ConfigView a, ConfigView b) const {
    double s = 0.0;
    for (int i = 0; i < n; ++i)
      s += (a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]) *
           (a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]);
    return std::sqrt(s);
  }
};

Obstacle sphere(const std::string& name, const Vec3& p, double r) {
  Obstacle o;
  o.name = name;
  o.geometry.type = GeometryType::kSphere;
  o.geometry.radius = r;
  o.geometry.X_LG = Iso3::Identity();
  o.geometry.X_LG.translation() = p;
  return o;
}

Iso3 at(const Vec3& p) {
  Iso3 X = Iso3::Identity();
  X.translation() = p;
  return X;
}

VecX vec2(double a, double b) {
  VecX v(2);
  v << a, b;
  return v;
}

// One task of figure 2.2: configurations, hand positions at init and goal, obstacles A and B.
struct Figure22Task {
  VecX c_init, c_goal;
  Vec3 hand_init, hand_goal;
  Vec3 a, b;
};

TaskRecord record_of(const Figure22Task& t, const ObstacleFrameSettings& frames, std::int64_t id) {
  Environment env;
  env.obstacles = {sphere("A", t.a, 0.05), sphere("B", t.b, 0.05)};
  TaskRecord r;
  r.id = id;
  r.c_init = t.c_init;
  r.c_goal = t.c_goal;
  r.obstacles = relevant_obstacles(env, at(t.hand_init), at(t.hand_goal), frames);
  return r;
}

// Figure 2.2: tasks 1 and 2 solved before, a query. Obstacle B is far from the hand in every
// task (out of range) and moves a lot; obstacle A is in range of the initial configuration.
// Task 1's initial and goal configurations are closer to the query's, but A sits where the
// query has it only in task 2 (v2 close to v3): the query must choose task 2.
struct Figure22 : ::testing::Test {
  ObstacleFrameSettings frames;  // defaults: tool position, 0.5 m
  TaskComparisonSettings cmp;    // defaults
  EuclideanSpace space;
  Figure22Task query{vec2(0.0, 0.0), vec2(1.0, 0.0), {0, 0, 1},
                     {0, 0.8, 1.3},  {0.3, 0, 1},    {3, 0, 1}};
  Figure22Task task1{vec2(0.05, 0.0), vec2(1.05, 0.0), {0, 0, 1},
                     {0, 0.8, 1.3},   {0, 0.3, 1},     {-3, 1, 1}};
  Figure22Task task2{vec2(0.3, 0.0),   vec2(1.3, 0.0),  {0.02, 0, 1},
                     {0.02, 0.8, 1.3}, {0.32, 0.02, 1}, {0, 4, 1}};
};

TEST_F(Figure22, ObstacleBOutOfRangeIsIgnoredAndTask2IsChosen) {
  const std::vector<TaskRecord> db = {record_of(task1, frames, 1), record_of(task2, frames, 2)};
  const TaskRecord q = record_of(query, frames, 0);
  // B is in no frame of any task; A only in the init frames.
  for (const TaskRecord* r : {&db[0], &db[1], &q}) {
    ASSERT_EQ(r->obstacles.init.size(), 1u);
    EXPECT_EQ(r->obstacles.init[0].name, "A");
    EXPECT_TRUE(r->obstacles.goal.empty());
  }
  // v1, v2, v3: A in the local frames at the initial configurations.
  const Vec3 v3 = q.obstacles.init[0].p_FO, v1 = db[0].obstacles.init[0].p_FO,
             v2 = db[1].obstacles.init[0].p_FO;
  EXPECT_TRUE(v3.isApprox(Vec3(0.3, 0, 0)));
  EXPECT_LT((v2 - v3).norm(), (v1 - v3).norm());

  const TaskDistance d1 = task_distance(space, q.init(), q.goal(), q.obstacles, db[0], cmp);
  const TaskDistance d2 = task_distance(space, q.init(), q.goal(), q.obstacles, db[1], cmp);
  // Task 1 is closer in configuration (the naive metric of 2.3.3 would pick it) ...
  EXPECT_LT(d1.init + d1.goal, d2.init + d2.goal);
  // ... but the obstacle term makes task 2 the example.
  EXPECT_LT(d2.total, d1.total);
  EXPECT_NEAR(d1.obstacles, cmp.h2 * (v1 - v3).norm(), 1e-12);
  EXPECT_NEAR(d2.obstacles, cmp.h2 * (v2 - v3).norm(), 1e-12);
  EXPECT_NEAR(d2.total, cmp.h1 * 0.3 + cmp.h1 * 0.3 + cmp.h2 * (v2 - v3).norm(), 1e-12);
  double best = 0.0;
  EXPECT_EQ(pick_example_linear(space, q.init(), q.goal(), q.obstacles, db, cmp, &best), 1);
  EXPECT_DOUBLE_EQ(best, d2.total);
  // With the naive metric (h2 = 0), task 1 is picked.
  TaskComparisonSettings naive = cmp;
  naive.h2 = 0.0;
  EXPECT_EQ(pick_example_linear(space, q.init(), q.goal(), q.obstacles, db, naive), 0);
}

TEST_F(Figure22, MovingObstacleBAnywhereOutOfRangeChangesNothing) {
  const std::vector<TaskRecord> db = {record_of(task1, frames, 1), record_of(task2, frames, 2)};
  const TaskRecord q = record_of(query, frames, 0);
  const double d1 = task_distance(space, q.init(), q.goal(), q.obstacles, db[0], cmp).total;
  for (const Vec3& b : {Vec3(0.7, 0.7, 1.0), Vec3(-2, -2, 0), Vec3(0.0, 0.0, 2.0)}) {
    Figure22Task moved = query;
    moved.b = b;
    const TaskRecord qm = record_of(moved, frames, 0);
    EXPECT_EQ(qm.obstacles, q.obstacles);
    EXPECT_EQ(task_distance(space, qm.init(), qm.goal(), qm.obstacles, db[0], cmp).total, d1);
  }
  // Brought within range of the query's hand, B counts.
  Figure22Task near = query;
  near.b = Vec3(0, -0.3, 1.0);
  const TaskRecord qn = record_of(near, frames, 0);
  EXPECT_EQ(qn.obstacles.init.size(), 2u);
  EXPECT_GT(task_distance(space, qn.init(), qn.goal(), qn.obstacles, db[0], cmp).total, d1);
}

TEST(TaskComparison, IsAsymmetric) {
  // The example has an extra obstacle the query lacks: free for the query (2.3.3), but the
  // reverse comparison pays for it.
  EuclideanSpace space;
  TaskComparisonSettings cmp;
  TaskRecord a, b;
  a.c_init = b.c_init = vec2(0, 0);
  a.c_goal = b.c_goal = vec2(1, 1);
  a.obstacles.init = {{"A", Vec3(0.2, 0, 0), 0.05}};
  b.obstacles.init = {{"A", Vec3(0.2, 0, 0), 0.05}, {"C", Vec3(0, 0.3, 0), 0.05}};
  const double ab = task_distance(space, a.init(), a.goal(), a.obstacles, b, cmp).total;
  const double ba = task_distance(space, b.init(), b.goal(), b.obstacles, a, cmp).total;
  EXPECT_EQ(ab, 0.0);
  EXPECT_NEAR(ba, cmp.h2 * (Vec3(0, 0.3, 0) - Vec3(0.2, 0, 0)).norm(), 1e-12);
}

TEST(TaskComparison, EachQueryObstacleTakesItsClosestExampleObstacle) {
  const std::vector<LocalObstacle> q = {{"x", Vec3(0, 0, 0), 0}, {"y", Vec3(1, 0, 0), 0}};
  const std::vector<LocalObstacle> e = {{"u", Vec3(0.1, 0, 0), 0}, {"v", Vec3(5, 0, 0), 0}};
  // Both query obstacles match u (not a one-to-one assignment): 0.1 + 0.9.
  EXPECT_NEAR(obstacle_term(q, e, 7.0), 1.0, 1e-15);
  // An empty example frame costs the missing-obstacle cost per query obstacle.
  EXPECT_EQ(obstacle_term(q, {}, 0.5), 1.0);
  EXPECT_EQ(obstacle_term({}, e, 0.5), 0.0);
}

TEST(TaskComparison, ThresholdAndTies) {
  EuclideanSpace space;
  TaskComparisonSettings cmp;
  cmp.max_distance = 1.0;
  std::vector<TaskRecord> db(3);
  db[0].id = 7;
  db[0].c_init = vec2(0.6, 0);
  db[0].c_goal = vec2(1, 0);
  db[1].id = 3;
  db[1].c_init = vec2(-0.6, 0);
  db[1].c_goal = vec2(1, 0);
  db[2].id = 9;
  db[2].c_init = vec2(3, 0);
  db[2].c_goal = vec2(1, 0);
  const VecX ci = vec2(0, 0), cg = vec2(1, 0);
  const ConfigView i(ci.data(), 2), g(cg.data(), 2);
  // db[0] and db[1] tie at 0.6: the smaller id wins.
  EXPECT_EQ(pick_example_linear(space, i, g, {}, db, cmp), 1);
  // A threshold below 0.6: nothing is similar enough, plain RRT-Connect.
  cmp.max_distance = 0.5;
  double best = 0;
  EXPECT_EQ(pick_example_linear(space, i, g, {}, db, cmp, &best), -1);
  EXPECT_TRUE(std::isinf(best));
  // Exactly at the threshold is accepted.
  cmp.max_distance = 0.6;
  EXPECT_EQ(pick_example_linear(space, i, g, {}, db, cmp), 1);
  EXPECT_EQ(pick_example_linear(space, i, g, {}, std::span<const TaskRecord>(), cmp), -1);
}

TEST(RelevantObstacles, RangeUsesTheBoundingSphereAndTheToolPoseFrame) {
  Environment env;
  Obstacle table;
  table.name = "table";
  table.geometry.type = GeometryType::kBox;
  table.geometry.size = Vec3(2.0, 1.0, 0.1);  // half diagonal ~1.12
  table.geometry.X_LG = at(Vec3(1.5, 0, 0));  // centre 1.5 m away, near edge 0.5 m away
  env.obstacles = {table, sphere("far", Vec3(0, 3, 0), 0.1)};
  ObstacleFrameSettings frames;
  frames.range = 0.5;
  const LocalObstacles lo = relevant_obstacles(env, Iso3::Identity(), at(Vec3(0, 3, 0)), frames);
  ASSERT_EQ(lo.init.size(), 1u);  // the table, through its bounding sphere; not "far"
  EXPECT_EQ(lo.init[0].name, "table");
  EXPECT_NEAR(lo.init[0].radius, 0.5 * std::sqrt(4.0 + 1.0 + 0.01), 1e-12);
  ASSERT_EQ(lo.goal.size(), 1u);
  EXPECT_EQ(lo.goal[0].name, "far");
  EXPECT_TRUE(lo.goal[0].p_FO.isZero());

  // Tool pose frame: the obstacle is expressed with the hand's rotation too.
  Iso3 X_WF = at(Vec3(1, 0, 0));
  X_WF.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix();
  Environment one;
  one.obstacles = {sphere("s", Vec3(1, 0.3, 0), 0.05)};
  frames.frame = ObstacleFrame::kToolPose;
  const LocalObstacles lp = relevant_obstacles(one, X_WF, X_WF, frames);
  ASSERT_EQ(lp.init.size(), 1u);
  EXPECT_TRUE(lp.init[0].p_FO.isApprox(Vec3(0.3, 0, 0)));  // +y in the world is +x of the hand
  frames.frame = ObstacleFrame::kToolPosition;
  const LocalObstacles lq = relevant_obstacles(one, X_WF, X_WF, frames);
  EXPECT_TRUE(lq.init[0].p_FO.isApprox(Vec3(0, 0.3, 0)));
}

TEST(RelevantObstacles, AtMostMaxPerFrameNearestByGap) {
  // Six spheres in range at gaps 0.05 .. 0.30 m, listed out of order.
  Environment env;
  const double gaps[] = {0.30, 0.05, 0.20, 0.10, 0.25, 0.15};
  for (int i = 0; i < 6; ++i) {
    const double g = gaps[i];
    env.obstacles.push_back(sphere("s" + std::to_string(i), Vec3(g + 0.1, 0, 0), 0.1));
  }
  ObstacleFrameSettings frames;
  frames.range = 0.5;
  frames.max_per_frame = 3;
  const LocalObstacles lo = relevant_obstacles(env, Iso3::Identity(), Iso3::Identity(), frames);
  ASSERT_EQ(lo.init.size(), 3u);
  EXPECT_EQ(lo.init[0].name, "s1");  // gap 0.05
  EXPECT_EQ(lo.init[1].name, "s3");  // gap 0.10
  EXPECT_EQ(lo.init[2].name, "s5");  // gap 0.15
  EXPECT_EQ(lo.goal, lo.init);
  frames.max_per_frame = 0;  // no cap: all six, in the environment's order
  const LocalObstacles all = relevant_obstacles(env, Iso3::Identity(), Iso3::Identity(), frames);
  ASSERT_EQ(all.init.size(), 6u);
  frames.max_per_frame = -1;
  EXPECT_THROW(frames.validate(), Error);
}

TEST(BoundingRadius, EveryPrimitive) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.radius = 0.2;
  EXPECT_EQ(bounding_radius(g), 0.2);
  g.type = GeometryType::kCylinder;
  g.length = 0.3;
  EXPECT_NEAR(bounding_radius(g), std::hypot(0.2, 0.15), 1e-15);
  g.type = GeometryType::kCapsule;
  EXPECT_NEAR(bounding_radius(g), 0.35, 1e-15);
  g.type = GeometryType::kBox;
  g.size = Vec3(1, 2, 2);
  EXPECT_NEAR(bounding_radius(g), 1.5, 1e-15);
}

TEST(TaskComparison, SettingsAreValidated) {
  TaskComparisonSettings s;
  EXPECT_NO_THROW(s.validate());
  s.h1 = -1;
  EXPECT_THROW(s.validate(), Error);
  s = {};
  s.h2 = std::nan("");
  EXPECT_THROW(s.validate(), Error);
  s = {};
  s.h1 = s.h2 = 0;
  EXPECT_THROW(s.validate(), Error);
  s = {};
  s.max_distance = std::numeric_limits<double>::infinity();  // "always reuse the closest"
  EXPECT_NO_THROW(s.validate());
  s.missing_obstacle_cost = -0.1;
  EXPECT_THROW(s.validate(), Error);
  ObstacleFrameSettings f;
  f.range = 0;
  EXPECT_THROW(f.validate(), Error);
  EXPECT_THROW(obstacle_frame_from_string("elbow"), Error);
  EXPECT_EQ(obstacle_frame_from_string("tool_pose"), ObstacleFrame::kToolPose);
  EXPECT_EQ(task_source_from_string(to_string(TaskSource::kGuided)), TaskSource::kGuided);
}

}  // namespace
}  // namespace agp
