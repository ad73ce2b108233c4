#include "agp/experience/guided_planning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "agp/planning/rrt_connect.hpp"
#include "planning/toy_world.hpp"

namespace agp {
namespace {

using test::BoxChecker;
using test::BoxSpace;

// The 7D narrow passage: a wall across coordinate 0 whose gap is 0.08 wide in coordinates
// 1..3 around 0.5; start and goal are on either side, away from the gap.
struct World {
  BoxSpace space{7, 0.0, 1.0};
  std::vector<test::Box> boxes = test::wall_with_gap(7, 0.45, 0.55, 0.04, 3);
  BoxChecker checker{7, boxes, 0.01};
  std::vector<double> start = test::config(7, 0.1, 0.2);
  std::vector<double> goal = test::config(7, 0.9, 0.3);
};

GuidedPlanningSettings settings_for(std::uint64_t seed, std::uint64_t iterations) {
  GuidedPlanningSettings s;
  s.planner.seed = seed;
  s.planner.max_iterations = iterations;
  s.planner.time_limit_s = 0.0;
  s.planner.range = 0.1;
  // The toy world is a unit cube: scale the Gaussian schedule to it.
  s.radius_first = 0.01;
  s.threshold1 = 0.2;
  s.threshold2 = 0.05;
  return s;
}

// The attractors of a solution: the interior waypoints of a path whose straight segments are
// valid (what attractor extraction's validation step guarantees, thesis 2.3.2).
Path interior(const Path& p) {
  Path a(static_cast<int>(p.nq()));
  for (std::size_t i = 1; i + 1 < p.size(); ++i) a.push_back(p[i]);
  return a;
}

TEST(GuidedPlanning, WithoutAttractorsIsRrtConnect) {
  World w1, w2;
  const GuidedPlanningSettings s = settings_for(11, 50000);
  const PlannerResult g = guided_plan(w1.space, w1.checker, w1.start, w1.goal, Path(7), s);
  const PlannerResult r = rrt_connect(w2.space, w2.checker, w2.start, w2.goal, s.planner);
  ASSERT_TRUE(g.solved());
  EXPECT_TRUE(g.raw_path == r.raw_path);
  EXPECT_TRUE(g.path == r.path);
  EXPECT_EQ(g.stats.iterations, r.stats.iterations);
  EXPECT_EQ(g.stats.collision_checks, r.stats.collision_checks);
}

// Thesis 2.3.2: "If we apply the sequence of valid straight segments to the same task in the
// same environment, the solution path will be trivially solved by the attractors."
TEST(GuidedPlanning, ReplayingASolvedTaskWithItsOwnAttractorsIsAlmostImmediate) {
  std::uint64_t scratch_iterations = 0, scratch_checks = 0;
  std::uint64_t replay_iterations[2] = {0, 0}, replay_checks[2] = {0, 0};
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    World w;
    const GuidedPlanningSettings s = settings_for(seed, 50000);
    const PlannerResult scratch = rrt_connect(w.space, w.checker, w.start, w.goal, s.planner);
    ASSERT_TRUE(scratch.solved());
    scratch_iterations += scratch.stats.iterations;
    scratch_checks += scratch.stats.search_collision_checks;
    // The attractors of the simplified path (few) and of the raw path (many).
    for (int which = 0; which < 2; ++which) {
      const Path& solution = which == 0 ? scratch.path : scratch.raw_path;
      const Path attractors = interior(solution);
      World w2;
      GuidedPlanningSettings s2 = s;
      s2.planner.seed = seed + 100;  // not the seed that found the solution
      const PlannerResult replay =
          guided_plan(w2.space, w2.checker, w2.start, w2.goal, attractors, s2);
      ASSERT_TRUE(replay.solved()) << to_string(replay.status);
      // Each tree walks its segments in steps of `range` and the trees meet in the middle:
      // about length / range iterations in all, plus one per attractor switch. Allow twice.
      const double bound = 2.0 * (path_length(w.space, solution) / s.planner.range +
                                  static_cast<double>(attractors.size()) + 2.0);
      EXPECT_LE(static_cast<double>(replay.stats.iterations), bound)
          << "seed " << seed << ", " << attractors.size() << " attractors";
      // Expansions towards an attractor may fail when the closest node to it is off the
      // segment (e.g. a shortcut vertex hugging the wall), but hardly ever.
      EXPECT_LE(replay.stats.radius_increases, 2u);
      replay_iterations[which] += replay.stats.iterations;
      replay_checks[which] += replay.stats.search_collision_checks;
      BoxChecker oracle(7, w.boxes, 0.001);
      EXPECT_TRUE(is_path_valid(w.space, oracle, replay.path, 0.001));
      EXPECT_TRUE(is_path_valid(w.space, oracle, replay.raw_path, 0.001));
    }
  }
  // Much cheaper than planning from scratch (search only: post-processing is common to both).
  for (int which = 0; which < 2; ++which) {
    EXPECT_LT(replay_iterations[which] * 10, scratch_iterations) << which;
    EXPECT_LT(replay_checks[which] * 3, scratch_checks) << which;
  }
}

TEST(GuidedPlanning, SameSeedAndBudgetSamePathBitForBit) {
  World w0;
  const PlannerResult scratch =
      rrt_connect(w0.space, w0.checker, w0.start, w0.goal, settings_for(4, 50000).planner);
  ASSERT_TRUE(scratch.solved());
  Path attractors = interior(scratch.path);
  // Perturb the attractors so that the Gaussians (and the RNG) are exercised.
  for (std::size_t i = 0; i < attractors.size(); ++i) attractors[i][4] += 0.05;
  World w1, w2;
  const GuidedPlanningSettings s = settings_for(8, 50000);
  const PlannerResult a = guided_plan(w1.space, w1.checker, w1.start, w1.goal, attractors, s);
  const PlannerResult b = guided_plan(w2.space, w2.checker, w2.start, w2.goal, attractors, s);
  ASSERT_TRUE(a.solved());
  EXPECT_TRUE(a.raw_path == b.raw_path);
  EXPECT_TRUE(a.path == b.path);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.collision_checks, b.stats.collision_checks);
}

// An obstacle moved onto part of the old solution (thesis 2.3.4: "a large portion of the path
// is still reusable"): the blocked attractors make expansions fail, the radius grows, sampling
// turns uniform, and the task is still solved.
TEST(GuidedPlanning, BlockedAttractorsFallBackToWiderSampling) {
  World w0;
  const GuidedPlanningSettings s = settings_for(5, 100000);
  const PlannerResult scratch = rrt_connect(w0.space, w0.checker, w0.start, w0.goal, s.planner);
  ASSERT_TRUE(scratch.solved());
  const Path attractors = interior(scratch.raw_path);
  ASSERT_GE(attractors.size(), 3u);
  // A box around an attractor away from the wall (so the passage stays open) and from the
  // start and goal.
  World w;
  test::Box block{std::vector<double>(7), std::vector<double>(7)};
  bool found = false;
  for (std::size_t k = 0; k < attractors.size() && !found; ++k) {
    const ConfigView a = attractors[k];
    for (std::size_t i = 0; i < 7; ++i) {
      block.lo[i] = a[i] - 0.03;
      block.hi[i] = a[i] + 0.03;
    }
    found = !(block.hi[0] > 0.44 && block.lo[0] < 0.56) && !block.contains(w.start) &&
            !block.contains(w.goal);
  }
  ASSERT_TRUE(found);
  w.boxes.push_back(block);
  w.checker = BoxChecker(7, w.boxes, 0.01);
  const PlannerResult r = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
  ASSERT_TRUE(r.solved()) << to_string(r.status);
  EXPECT_GT(r.stats.radius_increases, 0u);
  BoxChecker oracle(7, w.boxes, 0.001);
  EXPECT_TRUE(is_path_valid(w.space, oracle, r.path, 0.001));
}

// Thin walls that the coarse edge check can step over, and attractors from a path found
// without fine re-validation (so they lead across the walls): the fine re-validation rejects
// candidates and prunes tree branches. A pruned branch must stay pruned: no node may be grown
// from a node the rejection removed (it would bring the same invalid edge back on every
// candidate, which once made a guided query spin until its time limit). Every query is solved
// within its budget and its path is valid for an exact oracle.
TEST(GuidedPlanning, PrunedBranchesAreNeverGrownAgain) {
  const double resolution = 0.05;
  BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> walls = test::thin_walls_2d();
  const std::vector<double> start{0.1, 0.1}, goal{0.9, 0.1};
  std::uint64_t fine_failures = 0, pruned = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    BoxChecker coarse(2, walls, resolution);
    GuidedPlanningSettings s = settings_for(seed, 20000);
    s.planner.range = 0.2;
    s.planner.validation.resolution_divisor = 1.0;  // no fine re-validation: may cross walls
    const PlannerResult example = rrt_connect(space, coarse, start, goal, s.planner);
    ASSERT_TRUE(example.solved()) << "seed " << seed;
    const Path attractors = interior(example.raw_path);
    if (attractors.empty()) continue;

    BoxChecker checker(2, walls, resolution);
    s.planner.validation.resolution_divisor = 4.0;
    s.planner.seed = seed + 100;
    DefaultWorkspace<BoxSpace> ws;
    const PlannerResult r = guided_plan(space, checker, start, goal, attractors, s, ws);
    ASSERT_TRUE(r.solved()) << "seed " << seed << ": " << to_string(r.status) << ", "
                            << r.stats.fine_validation_failures << " fine failures";
    fine_failures += r.stats.fine_validation_failures;
    pruned += r.stats.pruned_nodes;
    for (const Tree& tree : ws.trees) {
      for (std::size_t i = 1; i < tree.size(); ++i) {
        const auto node = static_cast<NodeIndex>(i);
        if (tree.alive(node)) {
          EXPECT_TRUE(tree.alive(tree.parent(node)))
              << "seed " << seed << ": node " << i << " alive under pruned " << tree.parent(node);
        }
      }
    }
    EXPECT_FALSE(test::path_hits_boxes(r.path, walls, resolution / 8.0)) << "seed " << seed;
  }
  EXPECT_GT(fine_failures, 0u);  // the situation under test happened
  EXPECT_GT(pruned, 0u);
}

TEST(GuidedPlanning, InterpolationTestSolvesAVisibleGoalAtTheFirstIteration) {
  BoxSpace space(3, -1.0, 1.0);
  BoxChecker checker(3, {}, 0.05);
  const std::vector<double> start(3, -0.5), goal(3, 0.5);
  Path attractors(3);
  attractors.push_back(std::vector<double>{0.9, -0.9, 0.0});
  const PlannerResult r = guided_plan(space, checker, start, goal, attractors, settings_for(0, 10));
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.stats.iterations, 1u);
  EXPECT_EQ(r.raw_path.size(), 2u);  // MAKEPATH(root, root): the straight edge
  EXPECT_EQ(r.stats.interpolation_tests, 1u);
}

// An attractor inside the wall: every expansion towards it fails, the radius grows past
// threshold1 and the tree samples uniformly. Those iterations are RRT-Connect's (extend, then
// connect) and skip line 11's bridge test; Algorithm 2 taken literally tests every iteration.
TEST(GuidedPlanning, UniformPhaseIterationsAreRrtConnectIterations) {
  World w;
  Path attractors(7);
  attractors.push_back(test::config(7, 0.5, 0.2));
  ASSERT_FALSE(w.checker.is_valid(attractors[0]));
  GuidedPlanningSettings s = settings_for(3, 100000);
  const PlannerResult r = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
  ASSERT_TRUE(r.solved()) << to_string(r.status);
  EXPECT_GT(r.stats.radius_increases, 0u);
  EXPECT_GT(r.stats.interpolation_tests, 0u);
  EXPECT_LT(r.stats.interpolation_tests, r.stats.iterations);
  s.connect_when_uniform = false;
  const PlannerResult literal = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
  ASSERT_TRUE(literal.solved()) << to_string(literal.status);
  EXPECT_EQ(literal.stats.interpolation_tests, literal.stats.iterations);
}

// Iteration counts of the same queries (one per seed) by two planners: the first needs fewer
// in the median and in the worst query (heavy tails make a mean meaningless here).
void expect_fewer_iterations(std::vector<std::uint64_t> a, std::vector<std::uint64_t> b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_LT(a[a.size() / 2], b[b.size() / 2]);
  EXPECT_LT(a.back(), b.back());
}

// Two waypoints of the World's passage: in front of the gap and behind it, aligned with it (the
// straight segment between them is collision-free).
std::pair<std::vector<double>, std::vector<double>> gap_waypoints() {
  std::vector<double> entrance = test::config(7, 0.4, 0.25), exit = test::config(7, 0.6, 0.25);
  for (std::size_t i = 1; i <= 3; ++i) entrance[i] = exit[i] = 0.5;
  return {entrance, exit};
}

// Each tree's first attractor lies inside the wall, away from the gap (an example whose
// obstacles were elsewhere); the next ones lead through the gap. With skip_blocked a tree gives
// its blocked attractor up after blocked_uniform_iterations uniform iterations and follows the
// others through the passage; Algorithm 2 taken literally leaves both trees sampling uniformly
// for the rest of the query (RRT-Connect through the narrow passage), and never skips.
TEST(GuidedPlanning, BlockedAttractorIsGivenUpForTheNextOne) {
  World w;
  const auto [entrance, exit] = gap_waypoints();
  Path attractors(7);
  attractors.push_back(test::config(7, 0.5, 0.2));  // in the wall: the start tree's first
  attractors.push_back(entrance);
  attractors.push_back(exit);
  attractors.push_back(test::config(7, 0.5, 0.8));  // in the wall: the goal tree's first
  ASSERT_FALSE(w.checker.is_valid(attractors[0]));
  ASSERT_TRUE(w.checker.is_motion_valid(attractors[1], attractors[2]));
  ASSERT_FALSE(w.checker.is_valid(attractors[3]));
  std::vector<std::uint64_t> skipping_iterations, literal_iterations;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    GuidedPlanningSettings s = settings_for(seed, 100000);
    ASSERT_TRUE(s.skip_blocked);  // the default
    s.blocked_uniform_iterations = 4;
    const PlannerResult skipping = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
    ASSERT_TRUE(skipping.solved()) << "seed " << seed;
    EXPECT_GE(skipping.stats.attractor_skips, 1u) << "seed " << seed;
    BoxChecker oracle(7, w.boxes, 0.001);
    EXPECT_TRUE(is_path_valid(w.space, oracle, skipping.path, 0.001));
    s.skip_blocked = false;
    const PlannerResult literal = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
    ASSERT_TRUE(literal.solved()) << "seed " << seed;
    EXPECT_EQ(literal.stats.attractor_skips, 0u);
    skipping_iterations.push_back(skipping.stats.iterations);
    literal_iterations.push_back(literal.stats.iterations);
  }
  expect_fewer_iterations(skipping_iterations, literal_iterations);
}

// Two examples: every attractor of the closest lies in the wall; the second one's lead through
// the gap. A tree that has given up every target of the first example (its attractors, then
// the other root after blocked_uniform_iterations uniform iterations) takes the second; with
// the first example alone the trees end as plain RRT-Connect through the narrow passage.
TEST(GuidedPlanning, ATreeMovesOnToTheNextExample) {
  World w;
  const auto [entrance, exit] = gap_waypoints();
  Path examples[2] = {Path(7), Path(7)};
  examples[0].push_back(test::config(7, 0.5, 0.2));
  examples[0].push_back(test::config(7, 0.5, 0.8));
  examples[1].push_back(entrance);
  examples[1].push_back(exit);
  for (std::size_t i = 0; i < 2; ++i) ASSERT_FALSE(w.checker.is_valid(examples[0][i]));
  std::vector<std::uint64_t> two, one;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    GuidedPlanningSettings s = settings_for(seed, 100000);
    s.blocked_uniform_iterations = 4;
    DefaultWorkspace<BoxSpace> ws;
    const PlannerResult both =
        guided_plan(w.space, w.checker, w.start, w.goal, std::span<const Path>(examples, 2), s, ws);
    ASSERT_TRUE(both.solved()) << "seed " << seed;
    if (both.stats.iterations > 100) {
      EXPECT_GE(both.stats.examples_switched, 1u) << "seed " << seed;
    }
    BoxChecker oracle(7, w.boxes, 0.001);
    EXPECT_TRUE(is_path_valid(w.space, oracle, both.path, 0.001));
    s.recycle_iterations = 0;  // the first example alone, once: then plain RRT-Connect
    const PlannerResult first = guided_plan(w.space, w.checker, w.start, w.goal, examples[0], s);
    ASSERT_TRUE(first.solved()) << "seed " << seed;
    EXPECT_EQ(first.stats.examples_switched, 0u);
    two.push_back(both.stats.iterations);
    one.push_back(first.stats.iterations);
  }
  expect_fewer_iterations(two, one);
}

// The example leads through the gap, but a shield in front of each root blocks the straight way
// from the root to its tree's first attractor, so both trees give every target up before they
// have grown round their shields. With recycle_iterations a tree that gave every example up
// takes it again after a uniform phase (doubling), and by then it has grown round its shield;
// without, both trees end as plain RRT-Connect through the narrow passage.
TEST(GuidedPlanning, AnExhaustedTreeTakesTheExamplesAgain) {
  World w;
  const auto [entrance, exit] = gap_waypoints();
  const auto shield = [](double x0, double x1, double lo, double hi) {
    return test::Box{{x0, lo, lo, lo}, {x1, hi, hi, hi}};
  };
  w.boxes.push_back(shield(0.2, 0.3, 0.25, 0.45));  // between the start and the entrance
  w.boxes.push_back(shield(0.7, 0.8, 0.32, 0.48));  // between the goal and the exit
  w.checker = BoxChecker(7, w.boxes, 0.01);
  ASSERT_FALSE(w.checker.is_motion_valid(w.start, entrance));
  ASSERT_FALSE(w.checker.is_motion_valid(w.goal, exit));
  ASSERT_TRUE(w.checker.is_motion_valid(entrance, exit));
  Path attractors(7);
  attractors.push_back(entrance);
  attractors.push_back(exit);
  std::vector<std::uint64_t> recycling, once;
  std::uint64_t recycles = 0;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    GuidedPlanningSettings s = settings_for(seed, 100000);
    s.blocked_uniform_iterations = 4;
    s.recycle_iterations = 16;
    const PlannerResult again = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
    ASSERT_TRUE(again.solved()) << "seed " << seed;
    BoxChecker oracle(7, w.boxes, 0.001);
    EXPECT_TRUE(is_path_valid(w.space, oracle, again.path, 0.001));
    s.recycle_iterations = 0;
    const PlannerResult single = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
    ASSERT_TRUE(single.solved()) << "seed " << seed;
    EXPECT_EQ(single.stats.examples_recycled, 0u);
    recycles += again.stats.examples_recycled;
    recycling.push_back(again.stats.iterations);
    once.push_back(single.stats.iterations);
  }
  EXPECT_GE(recycles, 9u);  // most queries outlive both trees' first pass
  expect_fewer_iterations(recycling, once);
}

// BoxChecker recording the edges it is asked about (from, to).
class EdgeRecordingChecker : public BoxChecker {
 public:
  using BoxChecker::BoxChecker;
  bool is_motion_valid(ConfigView a, ConfigView b) {
    edges.emplace_back(std::vector<double>(a.begin(), a.end()),
                       std::vector<double>(b.begin(), b.end()));
    return BoxChecker::is_motion_valid(a, b);
  }
  std::vector<std::pair<std::vector<double>, std::vector<double>>> edges;
};

// Algorithm 2, lines 3-6 and 26: the start tree aims at a_1 first, the goal tree at a_k (the
// attractors reversed), and the trees take turns. The first EXTENDs (edges of at most `range`
// from a root: line 11's bridge test joins the two roots, farther apart) are from the start
// towards a_1, then from the goal towards a_3.
TEST(GuidedPlanning, StartTreeAimsAtTheFirstAttractorGoalTreeAtTheLast) {
  World w;
  EdgeRecordingChecker checker(7, w.boxes, 0.01);
  Path attractors(7);
  const std::vector<double> a1 = test::config(7, 0.3, 0.5), a2 = test::config(7, 0.5, 0.5),
                            a3 = test::config(7, 0.7, 0.5);
  for (const auto* a : {&a1, &a2, &a3}) attractors.push_back(*a);
  const GuidedPlanningSettings s = settings_for(3, 2);  // two iterations: one per tree
  const PlannerResult r = guided_plan(w.space, checker, w.start, w.goal, attractors, s);
  EXPECT_EQ(r.stats.iterations, 2u);
  const double range = s.planner.range;
  // The unit direction from `from` to `to`.
  auto direction = [](const std::vector<double>& from, const std::vector<double>& to) {
    std::vector<double> d(from.size());
    double n = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      d[i] = to[i] - from[i];
      n += d[i] * d[i];
    }
    for (double& x : d) x /= std::sqrt(n);
    return d;
  };
  auto cosine = [](const std::vector<double>& u, const std::vector<double>& v) {
    double c = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) c += u[i] * v[i];
    return c;
  };
  std::vector<std::pair<std::vector<double>, std::vector<double>>> extends;
  for (const auto& [from, to] : checker.edges)
    if (w.space.distance(from, to) <= range + 1e-12) extends.emplace_back(from, to);
  ASSERT_EQ(extends.size(), 2u);
  EXPECT_TRUE(extends[0].first == w.start);
  EXPECT_NEAR(w.space.distance(extends[0].first, extends[0].second), range, 1e-12);
  EXPECT_GT(cosine(direction(w.start, extends[0].second), direction(w.start, a1)), 1.0 - 1e-9);
  EXPECT_TRUE(extends[1].first == w.goal);
  const std::vector<double> step = direction(w.goal, extends[1].second);
  EXPECT_GT(cosine(step, direction(w.goal, a3)), 1.0 - 1e-9);
  EXPECT_LT(cosine(step, direction(w.goal, a1)), 0.99);  // not the attractors in their order
}

TEST(GuidedPlanning, StartEqualToTheGoalIsSolvedWithoutSearch) {
  World w;
  Path attractors(7);
  attractors.push_back(test::config(7, 0.5, 0.5));
  const PlannerResult r =
      guided_plan(w.space, w.checker, w.start, w.start, attractors, settings_for(1, 100));
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_EQ(r.stats.iterations, 0u);
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.length, 0.0);
  EXPECT_TRUE(std::equal(w.start.begin(), w.start.end(), r.path.back().begin()));
}

TEST(GuidedPlanning, InvalidInputsAnswerAtOnce) {
  World w;
  GuidedPlanningSettings s = settings_for(0, 0);
  s.planner.time_limit_s = 1e6;  // a search would hang the test
  Path good(7);
  good.push_back(test::config(7, 0.5, 0.5));
  Path nan_attractor(7);
  nan_attractor.push_back(test::config(7, std::numeric_limits<double>::quiet_NaN(), 0.5));
  Path outside(7);
  outside.push_back(test::config(7, 2.0, 0.5));
  Path wrong(3);
  wrong.push_back(std::vector<double>{0.5, 0.5, 0.5});
  const std::vector<double> in_wall = test::config(7, 0.5, 0.2);
  auto expect = [&](const std::vector<double>& start, const std::vector<double>& goal,
                    const Path& a, const GuidedPlanningSettings& gs, PlanStatus status) {
    const PlannerResult r = guided_plan(w.space, w.checker, start, goal, a, gs);
    EXPECT_EQ(r.status, status) << r.message;
    EXPECT_EQ(r.stats.iterations, 0u);
    EXPECT_FALSE(r.message.empty());
  };
  expect(w.start, w.goal, nan_attractor, s, PlanStatus::kInvalidInput);
  expect(w.start, w.goal, outside, s, PlanStatus::kInvalidInput);
  expect(w.start, w.goal, wrong, s, PlanStatus::kInvalidInput);
  expect(in_wall, w.goal, good, s, PlanStatus::kInvalidStart);
  expect(w.start, in_wall, good, s, PlanStatus::kInvalidGoal);
  expect(in_wall, w.goal, Path(7), s, PlanStatus::kInvalidStart);  // via RRT-Connect
  GuidedPlanningSettings bad = s;
  bad.threshold2 = 0.0;
  expect(w.start, w.goal, good, bad, PlanStatus::kInvalidInput);
  bad = s;
  bad.radius_factor = 1.0;
  expect(w.start, w.goal, good, bad, PlanStatus::kInvalidInput);
  bad = s;
  bad.radius_growth = RadiusGrowth::kAdditive;
  bad.radius_increment = -1.0;
  expect(w.start, w.goal, good, bad, PlanStatus::kInvalidInput);
  EXPECT_THROW(bad.validate(), Error);
  // Attractors as vectors.
  const std::vector<VecX> vectors{VecX::Constant(3, 0.5)};
  const PlannerResult r =
      guided_plan(w.space, w.checker, w.start, w.goal, std::span<const VecX>(vectors), s);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
}

TEST(GuidedPlanning, AdditiveScheduleAndUniformAfterLastAlsoSolve) {
  World w0;
  GuidedPlanningSettings s = settings_for(6, 100000);
  const PlannerResult scratch = rrt_connect(w0.space, w0.checker, w0.start, w0.goal, s.planner);
  ASSERT_TRUE(scratch.solved());
  Path attractors = interior(scratch.path);
  for (std::size_t i = 0; i < attractors.size(); ++i) attractors[i][5] += 0.1;
  s.radius_growth = RadiusGrowth::kAdditive;
  s.radius_increment = 0.02;
  s.after_last = AfterLastAttractor::kUniform;
  World w;
  const PlannerResult r = guided_plan(w.space, w.checker, w.start, w.goal, attractors, s);
  ASSERT_TRUE(r.solved());
  BoxChecker oracle(7, w.boxes, 0.001);
  EXPECT_TRUE(is_path_valid(w.space, oracle, r.path, 0.001));
}

// Line 11's test looks at the midpoint alone first (internal::interpolation_valid): a blocked
// midpoint answers at once, with one state and no edge check; it never accepts an edge the
// checker's edge check refuses, and it refuses a thin wall the checker's samples step over
// when the wall is at the middle.
TEST(GuidedPlanning, InterpolationTestChecksTheMidpointFirst) {
  World w;
  std::vector<double> mid(7);
  // Across the wall away from its gap: the midpoint (x = 0.5) is inside it.
  const std::vector<double> a = test::config(7, 0.1, 0.2), b = test::config(7, 0.9, 0.2);
  EXPECT_FALSE(internal::interpolation_valid(w.space, w.checker, a, b, ConfigSpan(mid)));
  EXPECT_EQ(w.checker.counters().config_checks, 1u);
  EXPECT_EQ(w.checker.counters().motion_checks, 0u);
  // Through the gap: the edge check runs and decides.
  const std::vector<double> c = test::config(7, 0.1, 0.5), d = test::config(7, 0.9, 0.5);
  EXPECT_TRUE(internal::interpolation_valid(w.space, w.checker, c, d, ConfigSpan(mid)));
  EXPECT_EQ(w.checker.counters().motion_checks, 1u);

  // A wall 0.002 thick at x = 0.5: the edge from x = 0.1 to 0.9 has 27 segments at resolution
  // 0.03 (states at k / 27, the two nearest 0.4815 and 0.5185), so the edge check passes it.
  test::Box thin;
  thin.lo = {0.499};
  thin.hi = {0.501};
  BoxChecker sparse(7, {thin}, 0.03);
  EXPECT_TRUE(sparse.is_motion_valid(a, b));
  EXPECT_FALSE(internal::interpolation_valid(w.space, sparse, a, b, ConfigSpan(mid)));

  // Random pairs in the narrow-passage world: accepted only when the edge check accepts.
  Rng rng(5);
  std::vector<double> p(7), q(7);
  int accepted = 0, refused_by_edge = 0;
  for (int i = 0; i < 500; ++i) {
    w.space.sample_uniform(rng, ConfigSpan(p));
    w.space.sample_uniform(rng, ConfigSpan(q));
    const bool edge = w.checker.is_motion_valid(p, q);
    const bool test = internal::interpolation_valid(w.space, w.checker, p, q, ConfigSpan(mid));
    EXPECT_TRUE(!test || edge) << "pair " << i;
    accepted += test ? 1 : 0;
    refused_by_edge += edge ? 0 : 1;
  }
  EXPECT_GT(accepted, 0);  // both outcomes occur, so the comparison says something
  EXPECT_GT(refused_by_edge, 0);
}

}  // namespace
}  // namespace agp
