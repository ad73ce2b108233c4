#include "agp/planning/rrt_connect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "planning/toy_world.hpp"

namespace agp {
namespace {

using test::BoxChecker;
using test::BoxSpace;

PlannerSettings budget_settings(std::uint64_t seed, std::uint64_t iterations, double range) {
  PlannerSettings s;
  s.seed = seed;
  s.max_iterations = iterations;
  s.time_limit_s = 0.0;  // iteration budget only: deterministic
  s.range = range;
  return s;
}

// The 2D and 7D narrow passages: a wall at x in [0.45, 0.55] with a gap of half-width 0.04
// around 0.5 in the gap coordinates. The goal is off the gap's axis, so the straight line from
// the start crosses the wall (tested below): the tree must find the gap.
struct Passage {
  int nq;
  BoxSpace space;
  BoxChecker checker;
  std::vector<double> start, goal;
  explicit Passage(int n, double resolution = 0.01, int gap_dims = 1)
      : nq(n),
        space(n, 0.0, 1.0),
        checker(n, test::wall_with_gap(n, 0.45, 0.55, 0.04, gap_dims), resolution),
        start(test::config(n, 0.1, 0.2)),
        goal(test::config(n, 0.9, 0.3)) {}
};

void expect_valid_solution(const PlannerResult& r, const Passage& w, double resolution) {
  ASSERT_TRUE(r.solved()) << to_string(r.status) << ": " << r.message;
  for (const Path* p : {&r.raw_path, &r.path}) {
    ASSERT_GE(p->size(), 2u);
    EXPECT_TRUE(std::equal(w.start.begin(), w.start.end(), p->front().begin()));
    EXPECT_TRUE(std::equal(w.goal.begin(), w.goal.end(), p->back().begin()));
    // An independent check at a resolution 10x finer than the checker's.
    BoxChecker oracle = w.checker;
    EXPECT_TRUE(is_path_valid(w.space, oracle, *p, resolution / 10.0));
  }
  EXPECT_LE(r.length, r.raw_length + 1e-12);
}

TEST(RrtConnect, SolvesTheNarrowPassage2DAnd7D) {
  for (int nq : {2, 7}) {
    Passage w(nq, 0.01, nq == 2 ? 1 : 2);
    {
      BoxChecker probe = w.checker;
      ASSERT_FALSE(probe.is_motion_valid(w.start, w.goal)) << "the straight line must be blocked";
    }
    const PlannerResult r =
        rrt_connect(w.space, w.checker, w.start, w.goal, budget_settings(1, 20000, 0.1));
    expect_valid_solution(r, w, 0.01);
    EXPECT_GT(r.stats.iterations, 0u);
    EXPECT_EQ(r.stats.nodes, r.stats.nodes_start + r.stats.nodes_goal);
    EXPECT_GE(r.stats.nodes, r.raw_path.size());
    EXPECT_EQ(r.stats.collision_checks,
              w.checker.counters().config_checks + w.checker.counters().motion_configs);
    EXPECT_LE(r.stats.search_collision_checks, r.stats.collision_checks);
    EXPECT_GE(r.stats.time_s, r.stats.search_time_s);
    // The validation share, against the raw path re-validated apart with a fresh checker:
    // equal when no candidate was rejected before it, more otherwise.
    Passage fresh(nq, 0.01, nq == 2 ? 1 : 2);
    std::vector<double> scratch(static_cast<std::size_t>(nq));
    const double fine = PathValidationSettings{}.fine_resolution(fresh.checker);
    ASSERT_EQ(first_invalid_edge(fresh.space, fresh.checker, r.raw_path, fine, ConfigSpan(scratch),
                                 CheckEveryEdge{}, PathHistory::kCheckerAccepted),
              r.raw_path.size());
    const std::uint64_t apart =
        fresh.checker.counters().config_checks + fresh.checker.counters().motion_configs;
    EXPECT_GT(apart, 0u);
    if (r.stats.fine_validation_failures == 0) {
      EXPECT_EQ(r.stats.validation_collision_checks, apart);
    } else {
      EXPECT_GT(r.stats.validation_collision_checks, apart);
    }
    EXPECT_LT(r.stats.validation_collision_checks, r.stats.search_collision_checks);
  }
}

TEST(RrtConnect, SameSeedAndBudgetSamePathBitForBit) {
  Passage w1(7, 0.01, 2), w2(7, 0.01, 2);
  const PlannerResult a =
      rrt_connect(w1.space, w1.checker, w1.start, w1.goal, budget_settings(99, 20000, 0.1));
  const PlannerResult b =
      rrt_connect(w2.space, w2.checker, w2.start, w2.goal, budget_settings(99, 20000, 0.1));
  ASSERT_TRUE(a.solved());
  // A search and a shortcut with something to do: the straight line is blocked, so the
  // simplified path keeps a waypoint in the gap.
  ASSERT_GT(a.raw_path.size(), a.path.size());
  ASSERT_GE(a.path.size(), 3u);
  EXPECT_GT(a.stats.iterations, 10u);
  EXPECT_TRUE(a.raw_path == b.raw_path);
  EXPECT_TRUE(a.path == b.path);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  EXPECT_EQ(a.stats.collision_checks, b.stats.collision_checks);
  // A reused workspace gives the same answer as a fresh one.
  DefaultWorkspace<BoxSpace> ws;
  Passage w3(7, 0.01, 2);
  (void)rrt_connect(w3.space, w3.checker, w3.goal, w3.start, budget_settings(5, 20000, 0.1), ws);
  const PlannerResult c =
      rrt_connect(w3.space, w3.checker, w3.start, w3.goal, budget_settings(99, 20000, 0.1), ws);
  EXPECT_TRUE(a.raw_path == c.raw_path);
  EXPECT_TRUE(a.path == c.path);
  // Another seed explores differently.
  Passage w4(7, 0.01, 2);
  const PlannerResult d =
      rrt_connect(w4.space, w4.checker, w4.start, w4.goal, budget_settings(100, 20000, 0.1));
  ASSERT_TRUE(d.solved());
  EXPECT_FALSE(a.raw_path == d.raw_path);
}

TEST(RrtConnect, KdTreeWorkspaceFindsTheSameTrees) {
  // The kd-tree returns the same nearest nodes (no ties with random doubles), so the search
  // runs identically.
  Passage w1(7, 0.01, 3), w2(7, 0.01, 3);
  PlannerWorkspace<KdTreeNearest<JointMetric>> kd;
  const PlannerResult a =
      rrt_connect(w1.space, w1.checker, w1.start, w1.goal, budget_settings(21, 20000, 0.1), kd);
  const PlannerResult b =
      rrt_connect(w2.space, w2.checker, w2.start, w2.goal, budget_settings(21, 20000, 0.1));
  ASSERT_TRUE(a.solved());
  EXPECT_GT(a.stats.nodes, 50u);
  EXPECT_TRUE(a.raw_path == b.raw_path);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
}

TEST(RrtConnect, InvalidStartAndGoalAnswerAtOnce) {
  // No iteration budget and a huge time limit: a search would hang the test.
  PlannerSettings s;
  s.time_limit_s = 1e6;
  s.max_iterations = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Passage w(2);
  const std::vector<double> in_wall{0.5, 0.1}, outside{1.5, 0.5}, not_finite{nan, 0.5},
      wrong_size{0.1, 0.2, 0.3};
  struct Case {
    std::vector<double> start, goal;
    PlanStatus expected;
  };
  const std::vector<Case> cases = {
      {in_wall, w.goal, PlanStatus::kInvalidStart},
      {outside, w.goal, PlanStatus::kInvalidStart},
      {not_finite, w.goal, PlanStatus::kInvalidStart},
      {wrong_size, w.goal, PlanStatus::kInvalidStart},
      {w.start, in_wall, PlanStatus::kInvalidGoal},
      {w.start, outside, PlanStatus::kInvalidGoal},
      {w.start, not_finite, PlanStatus::kInvalidGoal},
      {w.start, wrong_size, PlanStatus::kInvalidGoal},
      {in_wall, in_wall, PlanStatus::kInvalidStart},
  };
  for (const Case& c : cases) {
    const PlannerResult r = rrt_connect(w.space, w.checker, c.start, c.goal, s);
    EXPECT_EQ(r.status, c.expected) << r.message;
    EXPECT_FALSE(r.message.empty());
    EXPECT_EQ(r.stats.iterations, 0u);
    EXPECT_LE(r.stats.collision_checks, 2u);
    EXPECT_TRUE(r.raw_path.empty());
    EXPECT_TRUE(r.path.empty());
  }
}

TEST(RrtConnect, InvalidSettingsAnswerInvalidInput) {
  Passage w(2);
  auto run = [&](PlannerSettings s) {
    return rrt_connect(w.space, w.checker, w.start, w.goal, s).status;
  };
  PlannerSettings s = budget_settings(0, 100, 0.1);
  s.range = 0.0;
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s.range = -1.0;
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s.range = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s.range = std::numeric_limits<double>::infinity();
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s = budget_settings(0, 0, 0.1);  // neither a time limit nor a budget
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s = budget_settings(0, 100, 0.1);
  s.validation.resolution_divisor = 0.5;
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  s = budget_settings(0, 100, 0.1);
  s.simplification.smooth = true;
  s.simplification.smoothing_fraction = 2.0;
  EXPECT_EQ(run(s), PlanStatus::kInvalidInput);
  EXPECT_THROW(s.validate(), Error);
  // A checker with a nonsensical resolution.
  w.checker.set_resolution(-1.0);
  EXPECT_EQ(run(budget_settings(0, 100, 0.1)), PlanStatus::kInvalidInput);
}

TEST(RrtConnect, TimesOutOnTheIterationBudget) {
  // A wall with no gap: unsolvable.
  BoxSpace space(2, 0.0, 1.0);
  BoxChecker checker(2, {test::Box{{0.45}, {0.55}}}, 0.01);
  const std::vector<double> start{0.1, 0.5}, goal{0.9, 0.5};
  const PlannerResult r = rrt_connect(space, checker, start, goal, budget_settings(3, 500, 0.1));
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_EQ(r.stats.iterations, 500u);
  EXPECT_GT(r.stats.nodes, 2u);
  EXPECT_TRUE(r.path.empty());
}

TEST(RrtConnect, StartEqualToTheGoalIsSolvedWithoutSearch) {
  Passage w(7, 0.01, 2);
  PlannerSettings s = budget_settings(4, 1000, 0.1);
  const PlannerResult r = rrt_connect(w.space, w.checker, w.start, w.start, s);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_EQ(r.stats.iterations, 0u);
  EXPECT_EQ(r.stats.nodes, 2u);             // the two roots
  EXPECT_EQ(r.stats.collision_checks, 2u);  // check_query's start and goal
  ASSERT_EQ(r.raw_path.size(), 2u);
  EXPECT_TRUE(r.raw_path == r.path);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_TRUE(std::equal(w.start.begin(), w.start.end(), r.path[i].begin()));
  EXPECT_EQ(r.length, 0.0);
  // A start in collision is still refused first.
  const std::vector<double> in_wall = test::config(7, 0.5, 0.1);
  EXPECT_EQ(rrt_connect(w.space, w.checker, in_wall, in_wall, s).status, PlanStatus::kInvalidStart);
}

TEST(RrtConnect, FreeSpaceIsSolvedInOneIteration) {
  BoxSpace space(7, -1.0, 1.0);
  BoxChecker checker(7, {}, 0.05);
  const std::vector<double> start(7, -0.5), goal(7, 0.5);
  const PlannerResult r = rrt_connect(space, checker, start, goal, budget_settings(0, 100, 0.5));
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.stats.iterations, 1u);
  EXPECT_EQ(r.path.size(), 2u);  // shortcut to the straight edge
  EXPECT_NEAR(r.length, space.distance(start, goal), 1e-12);
}

// Thin obstacles that the checker's edge sampling can step over (walls half its resolution
// thick). Every returned path must be valid at the fine resolution s = resolution / 4, checked
// by an exact oracle: no edge meets a wall shrunk by s/2 (see test::segment_hits_box). The
// same oracle must catch the planner when its fine re-validation is disabled (divisor 1), so
// the test can fail.
std::uint64_t thin_wall_violations(double divisor, std::uint64_t* fine_failures) {
  const double resolution = 0.05;
  BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> walls = test::thin_walls_2d();
  const std::vector<double> start{0.1, 0.1}, goal{0.9, 0.1};
  const double erosion = resolution / 4.0 / 2.0;
  std::uint64_t violations = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    BoxChecker checker(2, walls, resolution);
    PlannerSettings s = budget_settings(seed, 20000, 0.2);
    s.validation.resolution_divisor = divisor;
    const PlannerResult r = rrt_connect(space, checker, start, goal, s);
    EXPECT_TRUE(r.solved()) << "seed " << seed;
    *fine_failures += r.stats.fine_validation_failures;
    violations += test::path_hits_boxes(r.raw_path, walls, erosion) ? 1 : 0;
    violations += test::path_hits_boxes(r.path, walls, erosion) ? 1 : 0;
  }
  return violations;
}

TEST(RrtConnect, ReturnedPathsAreValidAtAFinerResolution) {
  std::uint64_t caught = 0, caught_coarse = 0;
  EXPECT_EQ(thin_wall_violations(4.0, &caught), 0u);
  EXPECT_GT(caught, 0u);  // the fine re-validation rejected candidate paths
  EXPECT_GT(thin_wall_violations(1.0, &caught_coarse), 0u);  // the oracle can fail
}

}  // namespace
}  // namespace agp
