// The OMPL peers on real robots with agp's collision checker: the Panda in MotionBenchMaker's
// bookshelf_tall scenes (scenarios/panda_bookshelf_tall.yaml) and the human-gazebo right arm
// with a ball shoulder (scenarios/humanoid_bookshelf_ball.yaml). The counters prove OMPL checked
// with OUR checker.
//
// Paths are re-checked state by state with our checker's is_valid (not its edge routine):
//  - at the checker's own edge samples (t = i/n, n = motion_segments): what OMPL was told is
//    valid must be valid;
//  - at a quarter of the edge resolution: OMPL's paths, shortcut until they graze obstacles, do
//    fail this finer check now and then (a collision between two of the checker's samples).
//    agp's planners re-validate at that resolution and search on; OMPL cannot, so the peer
//    reports fine_valid, and the test checks that the report agrees with an independent fine
//    check (the measured rates are in docs/ompl.md).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/types.hpp"
#include "agp/io/scenario.hpp"
#include "agp/model/config_space.hpp"
#include "ompl/agp_ompl/ompl_peers.hpp"

namespace agp {
namespace {

// Queries end on an iteration budget (uniform samples; RRTConnect needed at most ~17 000 on these
// tasks); the time limit only guards against a hang, so that a slow (sanitized, loaded) machine
// gives the same answers. The assertions are on success and validity, never on time.
constexpr double kTimeLimit = 20.0;
constexpr std::uint64_t kIterations = 100000;

struct RobotWorld {
  explicit RobotWorld(const std::string& scenario_file)
      : scenario(load_scenario(std::string(AGP_SOURCE_DIR) + "/scenarios/" + scenario_file)),
        space(scenario.model, scenario.group),
        checker(scenario.model, scenario.group, scenario.collision, scenario.disabled_collisions),
        generator(scenario) {}

  Task task(int index) {
    Task t = generator.make(scenario.default_seed, index);
    checker.set_environment(t.environment);
    checker.set_attached(scenario.attached);
    return t;
  }

  Scenario scenario;
  ConfigSpace space;
  CollisionChecker checker;
  TaskGenerator generator;
};

// Waypoints and edge states checked one by one with the checker's is_valid. `resolution` 0: at
// the checker's own edge samples t = i/n, n = motion_segments(a, b); else n = ceil(d /
// resolution). Returns the first bad edge (i: waypoint i to i+1; a bad waypoint i > 0 reports
// edge i - 1), or -1.
int first_bad_edge(const ConfigSpace& space, CollisionChecker& checker, const OmplPeerResult& r,
                   double resolution) {
  std::vector<double> q(static_cast<std::size_t>(space.nq()));
  for (std::size_t w = 0; w < r.num_waypoints(); ++w) {
    if (!space.within_limits(r.waypoint(w), 1e-6) || !checker.is_valid(r.waypoint(w))) {
      return w == 0 ? 0 : static_cast<int>(w) - 1;
    }
  }
  for (std::size_t w = 0; w + 1 < r.num_waypoints(); ++w) {
    const ConfigView a = r.waypoint(w), b = r.waypoint(w + 1);
    const int n = resolution > 0.0
                      ? std::max(1, static_cast<int>(std::ceil(space.distance(a, b) / resolution)))
                      : checker.motion_segments(a, b);
    for (int i = 1; i < n; ++i) {
      space.interpolate(a, b, static_cast<double>(i) / n, q);
      if (!checker.is_valid(q)) return static_cast<int>(w);
    }
  }
  return -1;
}

// Valid at the checker's own samples; the peer's fine re-validation agrees with ours.
void expect_valid_path(const ConfigSpace& space, CollisionChecker& checker,
                       const OmplPeerResult& r) {
  EXPECT_EQ(first_bad_edge(space, checker, r, 0.0), -1);
  ASSERT_TRUE(r.fine_validated);
  const int fine = first_bad_edge(space, checker, r, checker.edge_resolution() / 4.0);
  EXPECT_EQ(r.fine_valid, fine == -1);
  if (!r.fine_valid) {
    EXPECT_EQ(static_cast<int>(r.first_invalid_edge), fine);
  }
}

void expect_endpoints(const OmplPeerResult& r, ConfigView start, ConfigView goal) {
  ASSERT_GE(r.num_waypoints(), 2u);
  const ConfigView first = r.waypoint(0), last = r.waypoint(r.num_waypoints() - 1);
  for (std::size_t i = 0; i < start.size(); ++i) {
    EXPECT_NEAR(first[i], start[i], 1e-9) << i;
    EXPECT_NEAR(last[i], goal[i], 1e-9) << i;
  }
}

OmplPeerSettings robot_settings() {
  OmplPeerSettings s;
  s.range = 1.0;  // agp's PlannerSettings default
  s.time_limit_s = kTimeLimit;
  s.max_iterations = kIterations;
  s.seed = 7;
  return s;
}

class PandaPeers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = std::make_unique<RobotWorld>("panda_bookshelf_tall.yaml");
  }
  static void TearDownTestSuite() { world_.reset(); }
  static std::unique_ptr<RobotWorld> world_;
};
std::unique_ptr<RobotWorld> PandaPeers::world_;

TEST_F(PandaPeers, EachPeerSolvesABookshelfTaskOnOurChecker) {
  RobotWorld& w = *world_;
  const Task task = w.task(0);
  ASSERT_TRUE(w.checker.is_valid(as_config(task.start)));
  ASSERT_TRUE(w.checker.is_valid(as_config(task.goal)));
  ASSERT_FALSE(w.checker.is_motion_valid(as_config(task.start), as_config(task.goal)))
      << "the task must need a search";
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, w.space, w.checker, robot_settings());
    const CollisionCounters before = w.checker.counters();
    const OmplPeerResult r = peer.solve(as_config(task.start), as_config(task.goal));
    const CollisionCounters after = w.checker.counters();
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    expect_endpoints(r, as_config(task.start), as_config(task.goal));
    expect_valid_path(w.space, w.checker, r);
    RecordProperty(std::string(to_string(kind)) + "_fine_valid", r.fine_valid ? 1 : 0);
    // Our checker did the work: its counters moved, and for the single-threaded RRTConnect by
    // exactly what the result reports.
    EXPECT_GT(r.ompl_state_checks + r.ompl_motion_checks, 0u);
    EXPECT_GT(r.checks.motion_checks, 0u);
    EXPECT_GT(r.checks.motion_configs, r.checks.motion_checks);
    if (kind == OmplPeer::kRRTConnect) {
      EXPECT_EQ(r.checks.config_checks, after.config_checks - before.config_checks);
      EXPECT_EQ(r.checks.motion_checks, after.motion_checks - before.motion_checks);
      EXPECT_EQ(r.checks.motion_configs, after.motion_configs - before.motion_configs);
      EXPECT_GT(r.iterations, 0u);
      EXPECT_GT(r.tree_nodes, 2u);
    } else {
      EXPECT_GE(r.checks.config_checks, after.config_checks - before.config_checks);
      EXPECT_GT(r.experience_size, 0u);
    }
    EXPECT_NEAR(
        r.path_length,
        [&] {
          double len = 0.0;
          for (std::size_t i = 0; i + 1 < r.num_waypoints(); ++i) {
            len += w.space.distance(r.waypoint(i), r.waypoint(i + 1));
          }
          return len;
        }(),
        1e-9);
  }
}

TEST_F(PandaPeers, StartOrGoalInCollisionAnswersAtOnce) {
  RobotWorld& w = *world_;
  const Task task = w.task(1);
  // A configuration in collision: sample until one is found (fixed seed).
  Rng rng(3);
  std::vector<double> bad(static_cast<std::size_t>(w.space.nq()));
  do {
    w.space.sample_uniform(rng, bad);
  } while (w.checker.is_valid(bad));
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, w.space, w.checker, robot_settings());
    const OmplPeerResult rs = peer.solve(bad, as_config(task.goal));
    EXPECT_EQ(rs.status, PlanStatus::kInvalidStart);
    EXPECT_EQ(rs.ompl_state_checks + rs.ompl_motion_checks, 0u);
    const OmplPeerResult rg = peer.solve(as_config(task.start), bad);
    EXPECT_EQ(rg.status, PlanStatus::kInvalidGoal);
    EXPECT_EQ(rg.checks.config_checks, 2u);        // start, then goal
    EXPECT_EQ(rs.iterations + rg.iterations, 0u);  // answered before any search
  }
}

// A sequence of tasks as `agp bench` runs it: the environment changes between tasks, experience
// accumulates in the peer, every answer is valid in ITS task's environment.
TEST_F(PandaPeers, ExperiencePeersLearnAlongASequence) {
  RobotWorld& w = *world_;
  for (OmplPeer kind : {OmplPeer::kLightning, OmplPeer::kThunder}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, w.space, w.checker, robot_settings());
    std::uint64_t previous = 0;
    int solved = 0;
    const int n = 4;
    for (int i = 0; i < n; ++i) {
      const Task task = w.task(i);
      const OmplPeerResult r = peer.solve(as_config(task.start), as_config(task.goal));
      if (r.status != PlanStatus::kSolved) continue;
      ++solved;
      expect_endpoints(r, as_config(task.start), as_config(task.goal));
      SCOPED_TRACE("task " + std::to_string(i));
      expect_valid_path(w.space, w.checker, r);
      EXPECT_GE(r.experience_size, previous);
      previous = r.experience_size;
    }
    EXPECT_EQ(solved, n);
    const OmplExperienceStats stats = peer.experience_stats();
    EXPECT_EQ(stats.problems, static_cast<std::uint64_t>(n));
    EXPECT_EQ(stats.from_recall + stats.from_scratch, static_cast<std::uint64_t>(solved));
    EXPECT_GT(peer.experience_size(), 0u);
    RecordProperty(std::string(to_string(kind)) + "_recalled", static_cast<int>(stats.from_recall));

    // Task 0 again (its environment back): Lightning recalls it (recall only).
    if (kind == OmplPeer::kLightning) {
      peer.set_experience_mode(OmplExperienceMode::kRecallOnly);
      const Task task = w.task(0);
      const OmplPeerResult r = peer.solve(as_config(task.start), as_config(task.goal));
      ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
      EXPECT_TRUE(r.from_recall);
      expect_valid_path(w.space, w.checker, r);
    }
  }
}

// Ball joints: the compound space (SO3 shoulder), limits enforced by the validity checker.
TEST(HumanoidBallPeers, RRTConnectAndLightningSolveWithABallShoulder) {
  RobotWorld w("humanoid_bookshelf_ball.yaml");
  bool has_ball = false;
  for (const auto& c : w.space.coordinates()) has_ball = has_ball || c.type == JointType::kBall;
  ASSERT_TRUE(has_ball);
  const Task task = w.task(0);
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, w.space, w.checker, robot_settings());
    const OmplPeerResult r = peer.solve(as_config(task.start), as_config(task.goal));
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    expect_endpoints(r, as_config(task.start), as_config(task.goal));
    // Every waypoint within the swing-twist limits and collision-free, edges too.
    expect_valid_path(w.space, w.checker, r);
    for (std::size_t i = 0; i < r.num_waypoints(); ++i) {
      EXPECT_TRUE(w.space.within_limits(r.waypoint(i), 1e-6)) << "waypoint " << i;
    }
  }
}

}  // namespace
}  // namespace agp
