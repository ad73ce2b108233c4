// The OMPL peers on a 2-D toy world: they solve through the gap with OUR checker (its counters
// move by exactly what the result reports), answer bad queries at once, keep experience across
// queries, and never use one checker instance from two threads at a time.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/model/config_space.hpp"
#include "ompl/agp_ompl/ompl_peers.hpp"
#include "ompl/toy_world.hpp"

namespace agp {
namespace {

using test::ToyChecker;
using test::ToyCounters;

class OmplToy : public ::testing::Test {
 protected:
  OmplToy()
      : model_(test::make_xy_model()),
        group_(make_group(model_, "xy", {"x", "y"})),
        space_(model_, group_),
        checker_(space_, 0.01) {}

  OmplPeerSettings settings(double range = 0.2) const {
    OmplPeerSettings s;
    s.range = range;
    s.time_limit_s = 5.0;
    s.seed = 42;
    return s;
  }

  // Every waypoint and every point of every segment at `resolution` is free (an independent
  // check with the closed-form predicate, not the checker).
  void expect_path_free(const OmplPeerResult& r, ConfigView start, ConfigView goal,
                        double resolution) const {
    ASSERT_GE(r.num_waypoints(), 2u);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(r.waypoint(0)[static_cast<std::size_t>(i)], start[static_cast<std::size_t>(i)],
                  1e-9);
      EXPECT_NEAR(r.waypoint(r.num_waypoints() - 1)[static_cast<std::size_t>(i)],
                  goal[static_cast<std::size_t>(i)], 1e-9);
    }
    double length = 0.0;
    std::vector<double> q(2);
    for (std::size_t w = 0; w + 1 < r.num_waypoints(); ++w) {
      const ConfigView a = r.waypoint(w), b = r.waypoint(w + 1);
      const double d = space_.distance(a, b);
      length += d;
      const int n = std::max(1, static_cast<int>(std::ceil(d / resolution)));
      for (int i = 0; i <= n; ++i) {
        space_.interpolate(a, b, static_cast<double>(i) / n, q);
        ASSERT_TRUE(ToyChecker::free(q)) << "segment " << w << " at t = " << i << "/" << n << ": ("
                                         << q[0] << ", " << q[1] << ")";
      }
    }
    EXPECT_NEAR(r.path_length, length, 1e-9);
  }

  Model model_;
  Group group_;
  ConfigSpace space_;
  ToyChecker checker_;
  const std::vector<double> start_ = {0.1, 0.1};
  const std::vector<double> goal_ = {0.9, 0.1};
  // Further tasks through the gap, for the experience tests.
  const std::vector<std::vector<double>> starts_ = {{0.15, 0.2}, {0.1, 0.3}, {0.2, 0.05}};
  const std::vector<std::vector<double>> goals_ = {{0.85, 0.2}, {0.9, 0.35}, {0.8, 0.1}};
};

TEST_F(OmplToy, EachPeerSolvesThroughTheGapOnOurChecker) {
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, space_, checker_, settings());
    const ToyCounters before = checker_.counters();
    const OmplPeerResult r = peer.solve(start_, goal_);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    expect_path_free(r, start_, goal_, 0.002);
    EXPECT_TRUE(r.fine_validated);
    EXPECT_TRUE(r.fine_valid);  // the toy checker's edges are exact
    // OMPL went through OUR validity checker and OUR motion validator ...
    EXPECT_GT(r.ompl_state_checks, 0u);
    EXPECT_GT(r.ompl_motion_checks, 0u);
    EXPECT_GT(r.checks.motion_checks, 0u);
    EXPECT_GT(r.checks.motion_configs, 0u);
    // ... and every check of the checker's primary instance is in the result (Lightning and
    // Thunder also check with per-thread copies, whose counts are added on top).
    const ToyCounters after = checker_.counters();
    if (kind == OmplPeer::kRRTConnect) {
      EXPECT_EQ(r.checks.config_checks, after.config_checks - before.config_checks);
      EXPECT_EQ(r.checks.motion_checks, after.motion_checks - before.motion_checks);
      EXPECT_EQ(r.checks.motion_configs, after.motion_configs - before.motion_configs);
      // Each OMPL motion check reaches the checker's edge test unless its end state failed.
      EXPECT_LE(r.checks.motion_checks, r.ompl_motion_checks);
      EXPECT_GE(r.checks.config_checks, r.ompl_state_checks + 2);  // + our start/goal checks
      EXPECT_GT(r.iterations, 0u);
      EXPECT_GT(r.tree_nodes, 2u);
      EXPECT_FALSE(r.from_recall);
      EXPECT_EQ(r.experience_size, 0u);
    } else {
      EXPECT_GE(r.checks.config_checks, after.config_checks - before.config_checks);
    }
    EXPECT_EQ(r.collision_checks, r.checks.config_checks + r.checks.motion_configs);
    EXPECT_GE(r.time_s, r.plan_time_s);
    EXPECT_EQ(test::concurrent_use_violations().load(), 0);
  }
}

TEST_F(OmplToy, BadQueriesAnswerAtOnceWithoutCallingOmpl) {
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    OmplPlannerPeer peer(kind, space_, checker_, settings());
    const std::vector<double> in_wall = {0.5, 0.2};
    const std::vector<double> outside = {1.5, 0.2};
    const std::vector<double> nan = {std::nan(""), 0.2};
    const std::vector<double> short_q = {0.1};
    struct Case {
      std::vector<double> start, goal;
      PlanStatus expected;
      double time_limit;
    };
    const std::vector<Case> cases = {
        {in_wall, goal_, PlanStatus::kInvalidStart, 5.0},
        {outside, goal_, PlanStatus::kInvalidStart, 5.0},
        {nan, goal_, PlanStatus::kInvalidStart, 5.0},
        {short_q, goal_, PlanStatus::kInvalidStart, 5.0},
        {start_, in_wall, PlanStatus::kInvalidGoal, 5.0},
        {start_, outside, PlanStatus::kInvalidGoal, 5.0},
        {start_, short_q, PlanStatus::kInvalidGoal, 5.0},
        {start_, goal_, PlanStatus::kInvalidInput, 0.0},
        {start_, goal_, PlanStatus::kInvalidInput, std::nan("")},
    };
    for (const Case& c : cases) {
      const OmplPeerResult r = peer.solve(c.start, c.goal, c.time_limit);
      EXPECT_EQ(r.status, c.expected) << r.message;
      EXPECT_FALSE(r.message.empty());
      EXPECT_TRUE(r.path.empty());
      EXPECT_EQ(r.ompl_state_checks, 0u);
      EXPECT_EQ(r.ompl_motion_checks, 0u);
      EXPECT_EQ(r.iterations, 0u);
      EXPECT_LE(r.checks.config_checks, 2u);
    }
    EXPECT_EQ(peer.experience_size(), 0u);
  }
}

TEST_F(OmplToy, IterationBudgetStopsAnUnsolvableQuery) {
  checker_.set_closed(true);
  OmplPeerSettings s = settings();
  s.max_iterations = 200;
  s.time_limit_s = 60.0;  // the budget, not the clock, must end the query
  OmplPlannerPeer peer(OmplPeer::kRRTConnect, space_, checker_, s);
  const OmplPeerResult r = peer.solve(start_, goal_);
  EXPECT_EQ(r.status, PlanStatus::kTimeout) << r.message;
  EXPECT_TRUE(r.path.empty());
  EXPECT_GE(r.iterations, 200u);
  EXPECT_LE(r.iterations, 202u);
  EXPECT_LT(r.plan_time_s, 30.0);
}

TEST_F(OmplToy, SettingsAreValidated) {
  OmplPeerSettings s = settings();
  s.range = -1.0;
  EXPECT_THROW(OmplPlannerPeer(OmplPeer::kRRTConnect, space_, checker_, s), Error);
  s = settings();
  s.time_limit_s = 0.0;
  EXPECT_THROW(OmplPlannerPeer(OmplPeer::kLightning, space_, checker_, s), Error);
  s = settings();
  s.edge_resolution = std::nan("");
  EXPECT_THROW(OmplPlannerPeer(OmplPeer::kThunder, space_, checker_, s), Error);
}

TEST_F(OmplToy, PeerNamesRoundTrip) {
  for (OmplPeer kind : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    EXPECT_EQ(parse_ompl_peer(to_string(kind)), kind);
  }
  EXPECT_EQ(parse_ompl_peer("ompl-prm"), std::nullopt);
}

// Lightning and Thunder keep what they learn across the queries of one peer. OMPL 1.5.2 exposes
// ExperienceSetup::getStats() (how each query was answered) and getExperiencesCount()
// (Lightning: stored paths; Thunder: SPARS roadmap vertices). Which of the two parallel planners
// answers first is a race, so recall is asserted with the scratch planner switched off (OMPL's
// enablePlanningFromScratch(false)).
//
// Lightning stores whole paths and re-checks them: the same task again is always recalled.
// Thunder stores paths as a sparse roadmap (SPARS): guards along the path joined by straight
// edges, which can cut the corners the path went round, and its insertion order is shuffled with
// std::random_device. We measured its recall-only answer to a task seen once failing in about 10%
// of runs (45% for a straight path through the gap, whose guards often end up unconnected), so
// for Thunder the test asks that at least one of four seen tasks is recalled.
class OmplToyExperience : public OmplToy,
                          public ::testing::WithParamInterface<OmplExperienceThreads> {};

TEST_P(OmplToyExperience, LightningRecallsARepeatedTask) {
  OmplPeerSettings s = settings();
  s.experience_threads = GetParam();
  OmplPlannerPeer peer(OmplPeer::kLightning, space_, checker_, s);
  EXPECT_EQ(peer.experience_size(), 0u);
  const OmplPeerResult first = peer.solve(start_, goal_);
  ASSERT_EQ(first.status, PlanStatus::kSolved) << first.message;
  EXPECT_FALSE(first.from_recall);  // nothing to recall yet
  EXPECT_EQ(first.experience_size, 1u);
  EXPECT_EQ(peer.experience_size(), 1u);

  // More tasks through the gap: every path found from scratch is stored.
  for (std::size_t t = 0; t < starts_.size(); ++t) {
    const OmplPeerResult r = peer.solve(starts_[t], goals_[t]);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    expect_path_free(r, starts_[t], goals_[t], 0.002);
  }
  OmplExperienceStats stats = peer.experience_stats();
  EXPECT_EQ(stats.problems, 1 + starts_.size());
  EXPECT_EQ(stats.from_recall + stats.from_scratch, stats.problems);
  // Lightning stores every path found from scratch, and recalled paths it had to change.
  EXPECT_EQ(peer.experience_size(), stats.from_scratch + stats.from_recall_saved);
  const std::uint64_t stored = peer.experience_size();

  peer.set_experience_mode(OmplExperienceMode::kRecallOnly);
  const OmplPeerResult again = peer.solve(start_, goal_);
  ASSERT_EQ(again.status, PlanStatus::kSolved) << again.message;
  EXPECT_TRUE(again.from_recall);
  EXPECT_EQ(again.solution_planner, "LightningRetrieveRepair");
  EXPECT_EQ(again.iterations, 0u);  // no tree grown: the stored path was valid as it is
  expect_path_free(again, start_, goal_, 0.002);
  stats = peer.experience_stats();
  EXPECT_EQ(stats.problems, 2 + starts_.size());
  EXPECT_GE(stats.from_recall, 1u);
  EXPECT_GE(peer.experience_size(), stored);

  // Recall only, and the gap closed: the recalled paths are re-checked, none is valid, and the
  // repair cannot get through, so no (colliding) path comes back.
  checker_.set_closed(true);
  const OmplPeerResult blocked = peer.solve(start_, goal_, 0.5);
  checker_.set_closed(false);
  EXPECT_NE(blocked.status, PlanStatus::kSolved);
  EXPECT_TRUE(blocked.path.empty());
  EXPECT_EQ(test::concurrent_use_violations().load(), 0);
}

TEST_P(OmplToyExperience, ThunderRoadmapGrowsAndRecallsSeenTasks) {
  OmplPeerSettings s = settings();
  s.experience_threads = GetParam();
  OmplPlannerPeer peer(OmplPeer::kThunder, space_, checker_, s);
  EXPECT_EQ(peer.experience_size(), 0u);
  const OmplPeerResult first = peer.solve(start_, goal_);
  ASSERT_EQ(first.status, PlanStatus::kSolved) << first.message;
  EXPECT_FALSE(first.from_recall);
  EXPECT_GT(first.experience_size, 0u);  // the path went into the roadmap
  EXPECT_GT(first.learn_time_s, 0.0);
  std::uint64_t previous = first.experience_size;
  for (std::size_t t = 0; t < starts_.size(); ++t) {
    const OmplPeerResult r = peer.solve(starts_[t], goals_[t]);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << r.message;
    expect_path_free(r, starts_[t], goals_[t], 0.002);
    EXPECT_GE(r.experience_size, previous);  // the roadmap never shrinks
    previous = r.experience_size;
  }
  OmplExperienceStats stats = peer.experience_stats();
  EXPECT_EQ(stats.problems, 1 + starts_.size());
  EXPECT_EQ(stats.from_recall + stats.from_scratch, stats.problems);

  peer.set_experience_mode(OmplExperienceMode::kRecallOnly);
  int recalled = 0;
  for (std::size_t t = 0; t <= starts_.size(); ++t) {
    const ConfigView a = t == 0 ? ConfigView(start_) : ConfigView(starts_[t - 1]);
    const ConfigView b = t == 0 ? ConfigView(goal_) : ConfigView(goals_[t - 1]);
    const OmplPeerResult r = peer.solve(a, b, 1.0);
    if (r.status != PlanStatus::kSolved) continue;
    EXPECT_TRUE(r.from_recall);
    EXPECT_EQ(r.solution_planner, "Thunder_Retrieve_Repair");
    expect_path_free(r, a, b, 0.002);  // edges re-checked after the cache was dropped
    ++recalled;
  }
  EXPECT_GE(recalled, 1);
  RecordProperty("thunder_recalled_of_4", recalled);
  EXPECT_EQ(peer.experience_stats().from_recall, stats.from_recall + recalled);

  // The gap closed: Thunder's cached "this edge is free" must not survive the change (the
  // adapter drops SPARSdb's edge cache before every query), so no colliding path comes back.
  checker_.set_closed(true);
  const OmplPeerResult blocked = peer.solve(start_, goal_, 0.5);
  checker_.set_closed(false);
  EXPECT_NE(blocked.status, PlanStatus::kSolved);
  EXPECT_TRUE(blocked.path.empty());
  EXPECT_EQ(test::concurrent_use_violations().load(), 0);
}

INSTANTIATE_TEST_SUITE_P(Threads, OmplToyExperience,
                         ::testing::Values(OmplExperienceThreads::kClonePerThread,
                                           OmplExperienceThreads::kSerialized),
                         [](const auto& param_info) {
                           return param_info.param == OmplExperienceThreads::kClonePerThread
                                      ? std::string("ClonePerThread")
                                      : std::string("Serialized");
                         });

}  // namespace
}  // namespace agp
