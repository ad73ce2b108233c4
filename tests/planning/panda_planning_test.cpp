// The planners on the real robot: the spherized Panda (VAMP's model, MoveIt's SRDF) with
// agp::ConfigSpace and agp::CollisionChecker, among a few boxes.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/collision/environment.hpp"
#include "agp/experience/guided_planning.hpp"
#include "agp/io/srdf.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "agp/planning/nearest_neighbors.hpp"
#include "agp/planning/rrt_connect.hpp"

namespace agp {
namespace {

const std::string kPandaDir = std::string(AGP_TEST_DATA_DIR) + "/urdf/panda";

struct Panda {
  Model model = load_urdf(kPandaDir + "/panda_spherized.urdf");
  Srdf srdf = load_srdf(kPandaDir + "/panda.srdf", model);
  Group group = make_srdf_group(model, srdf, "panda_arm");
  ConfigSpace space{model, group};
  CollisionChecker checker{model, group, CollisionSettings{},
                           disabled_collision_pairs(model, srdf)};
  // Start on one side of a wall in front of the robot, goal on the other side.
  std::vector<double> start{-1.2, 0.4, 0.0, -1.8, 0.0, 2.2, 0.785};
  std::vector<double> goal{1.2, 0.4, 0.0, -1.8, 0.0, 2.2, 0.785};

  Panda() {
    Environment env;
    Iso3 X_WO = Iso3::Identity();
    X_WO.translation() = Vec3(0.55, 0.0, 0.35);
    env.add_box("wall", Vec3(0.3, 0.04, 0.7), X_WO);
    X_WO.translation() = Vec3(0.0, 0.0, -0.05);
    env.add_box("floor", Vec3(2.0, 2.0, 0.02), X_WO);
    checker.set_environment(env);
  }
};

PlannerSettings budget(std::uint64_t seed) {
  PlannerSettings s;
  s.seed = seed;
  s.max_iterations = 20000;
  s.time_limit_s = 0.0;
  return s;
}

// A second checker on the same robot and world, at 10x finer edge resolution, re-checks paths
// state by state.
bool independently_valid(Panda& p, const Path& path) {
  CollisionSettings fine;
  fine.edge_resolution = p.checker.edge_resolution() / 10.0;
  CollisionChecker oracle(p.model, p.group, fine, disabled_collision_pairs(p.model, p.srdf));
  Environment env;
  Iso3 X_WO = Iso3::Identity();
  X_WO.translation() = Vec3(0.55, 0.0, 0.35);
  env.add_box("wall", Vec3(0.3, 0.04, 0.7), X_WO);
  X_WO.translation() = Vec3(0.0, 0.0, -0.05);
  env.add_box("floor", Vec3(2.0, 2.0, 0.02), X_WO);
  oracle.set_environment(env);
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!p.space.within_limits(path[i])) return false;
  }
  return is_path_valid(p.space, oracle, path, fine.edge_resolution);
}

TEST(PandaPlanning, NearestMetricIsTheSpaceDistance) {
  Panda p;
  const JointMetric m = make_nearest_metric(p.space);
  Rng rng(5);
  std::vector<double> a(7), b(7);
  for (int k = 0; k < 200; ++k) {
    p.space.sample_uniform(rng, a);
    p.space.sample_uniform(rng, b);
    const double d = p.space.distance(a, b);
    EXPECT_NEAR(std::sqrt(m.distance_squared(a.data(), b.data(), 1e300)), d, 1e-12 * (1 + d));
  }
}

TEST(PandaPlanning, RrtConnectSolvesAroundTheWallDeterministically) {
  Panda p;
  ASSERT_TRUE(p.checker.is_valid(p.start));
  ASSERT_TRUE(p.checker.is_valid(p.goal));
  ASSERT_FALSE(p.checker.is_motion_valid(p.start, p.goal)) << "the wall should block the way";
  const PlannerResult r = rrt_connect(p.space, p.checker, p.start, p.goal, budget(1));
  ASSERT_TRUE(r.solved()) << to_string(r.status) << " " << r.message;
  EXPECT_TRUE(independently_valid(p, r.raw_path));
  EXPECT_TRUE(independently_valid(p, r.path));
  EXPECT_LE(r.length, r.raw_length + 1e-9);
  EXPECT_GT(r.stats.collision_checks, 0u);
  Panda q;
  const PlannerResult r2 = rrt_connect(q.space, q.checker, q.start, q.goal, budget(1));
  EXPECT_TRUE(r.raw_path == r2.raw_path);
  EXPECT_TRUE(r.path == r2.path);
  EXPECT_EQ(r.stats.collision_checks, r2.stats.collision_checks);
}

TEST(PandaPlanning, InvalidStartAndGoal) {
  Panda p;
  PlannerSettings s;
  s.time_limit_s = 1e6;  // a search would hang the test
  std::vector<double> out_of_limits = p.start;
  out_of_limits[3] = 1.0;  // joint 4 upper limit is -0.07
  EXPECT_EQ(rrt_connect(p.space, p.checker, out_of_limits, p.goal, s).status,
            PlanStatus::kInvalidStart);
  EXPECT_EQ(rrt_connect(p.space, p.checker, p.start, out_of_limits, s).status,
            PlanStatus::kInvalidGoal);
  // Folded into the floor.
  std::vector<double> in_floor{0.0, 1.7, 0.0, -0.1, 0.0, 3.0, 0.0};
  ASSERT_TRUE(p.space.within_limits(in_floor));
  ASSERT_FALSE(p.checker.is_valid(in_floor)) << "the posture must be in collision for this check";
  EXPECT_EQ(rrt_connect(p.space, p.checker, in_floor, p.goal, s).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(rrt_connect(p.space, p.checker, p.start, in_floor, s).status, PlanStatus::kInvalidGoal);
}

TEST(PandaPlanning, ReplayWithOwnAttractorsIsFast) {
  Panda p;
  const PlannerResult scratch = rrt_connect(p.space, p.checker, p.start, p.goal, budget(2));
  ASSERT_TRUE(scratch.solved());
  Path attractors(7);
  for (std::size_t i = 1; i + 1 < scratch.path.size(); ++i) attractors.push_back(scratch.path[i]);
  GuidedPlanningSettings g;
  g.planner = budget(3);
  Panda q;
  const PlannerResult replay = guided_plan(q.space, q.checker, q.start, q.goal, attractors, g);
  ASSERT_TRUE(replay.solved()) << to_string(replay.status);
  const double bound =
      2.0 * (scratch.length / g.planner.range + static_cast<double>(attractors.size()) + 2.0);
  EXPECT_LE(static_cast<double>(replay.stats.iterations), bound);
  EXPECT_TRUE(independently_valid(q, replay.path));
}

}  // namespace
}  // namespace agp
