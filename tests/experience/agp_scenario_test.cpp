// Algorithm 1 on a shipped scenario with the real collision checker: the human-gazebo right arm
// reaching into the moving bookshelf (scenarios/humanoid_bookshelf.yaml), a file database that
// is reopened half way. Fixed seeds and iteration budgets.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/experience/agp_planner.hpp"
#include "agp/io/scenario.hpp"

namespace agp {
namespace {

TEST(AgpScenario, HumanoidBookshelfSequenceWithAFileDatabase) {
  const Scenario sc =
      load_scenario(std::string(AGP_SOURCE_DIR) + "/scenarios/humanoid_bookshelf.yaml");
  const std::vector<Task> tasks = make_tasks(sc, sc.default_seed, 16);
  CollisionChecker checker(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  checker.set_attached(sc.attached);
  const ConfigSpace space(sc.model, sc.group);
  const ModelSignature sig = model_signature(sc.model, sc.group);

  const auto dir =
      std::filesystem::temp_directory_path() / ("agp_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "tasks.db").string();

  AgpSettings settings;
  settings.scenario = sc.name;
  settings.planning.planner.time_limit_s = 0.0;
  settings.planning.planner.max_iterations = 20000;
  // The bookshelf's goals spread over two compartments and free postures, so under the default
  // threshold (2.0) few of 16 tasks are close enough to reuse one another (6 of 100 measured).
  // This test is about reuse across a reopened file, so it widens the threshold.
  settings.comparison.max_distance = 6.0;
  int solved = 0, guided = 0;
  std::vector<std::size_t> entries;
  std::vector<std::int64_t> examples;
  for (int half = 0; half < 2; ++half) {
    TaskDatabase db(file, space, sig);  // the second half starts from what the first stored
    if (half == 1) {
      EXPECT_EQ(db.size(), entries.back());
    }
    AgpPlanner agp(sc.model, sc.group, db, settings);
    for (int i = 8 * half; i < 8 * half + 8; ++i) {
      const Task& t = tasks[static_cast<std::size_t>(i)];
      checker.set_environment(t.environment);
      const AgpResult r =
          agp.plan(checker, t.environment, ConfigView(t.start.data(), t.start.size()),
                   ConfigView(t.goal.data(), t.goal.size()), 1000 + static_cast<std::uint64_t>(i));
      solved += r.solved();
      guided += r.guided();
      entries.push_back(r.db_entries);
      examples.push_back(r.example_id);
      if (r.solved()) {
        // The attractors are waypoints of the raw path, in path order.
        for (std::size_t k = 1; k < r.extraction.indices.size(); ++k) {
          EXPECT_LT(r.extraction.indices[k - 1], r.extraction.indices[k]);
        }
        if (!r.extraction.indices.empty()) {
          EXPECT_LT(r.extraction.indices.back(), r.plan.raw_path.size());
        }
      }
      EXPECT_NE(r.decision, InsertDecision::kFailed) << r.db_error;
    }
  }
  std::string curve;
  for (std::size_t e : entries) curve += std::to_string(e) + " ";
  RecordProperty("db_entries_after_each_task", curve);
  EXPECT_GE(solved, 15) << "entries: " << curve;
  EXPECT_GT(guided, 0) << "entries: " << curve;  // examples were reused
  EXPECT_GE(entries.front(), 1u);
  EXPECT_LT(entries.back(), 16u) << curve;  // concise: not one entry per task
  std::filesystem::remove_all(dir);
}

// Thesis 2.3.2: a task replayed with the attractors extracted from its own solution is
// "trivially solved". On thesis_b (random queries through the narrow window) the search from
// scratch takes hundreds to thousands of iterations; the replay, whatever the planner seed,
// takes no more than a walk along the attractor chain: ceil(length / range) EXTENDs per
// segment, the chain no longer than the raw path, the two trees taking turns.
TEST(AgpScenario, ReplayingAThesisTaskIsAWalkAlongItsAttractors) {
  const Scenario sc = load_scenario(std::string(AGP_SOURCE_DIR) + "/scenarios/thesis_b.yaml");
  const std::vector<Task> tasks = make_tasks(sc, sc.default_seed, 6);
  CollisionChecker checker(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  checker.set_attached(sc.attached);
  const ConfigSpace space(sc.model, sc.group);
  AgpSettings settings;
  settings.scenario = sc.name;
  settings.planning.planner.time_limit_s = 0.0;
  settings.planning.planner.max_iterations = 200000;
  const double range = settings.planning.planner.range;
  int hard = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Task& t = tasks[i];
    const ConfigView start(t.start.data(), t.start.size()), goal(t.goal.data(), t.goal.size());
    TaskDatabase db(":memory:", space, model_signature(sc.model, sc.group));
    AgpPlanner agp(sc.model, sc.group, db, settings);
    checker.set_environment(t.environment);
    const AgpResult first = agp.plan(checker, t.environment, start, goal, 50 + i);
    ASSERT_TRUE(first.solved()) << "task " << i;
    if (!first.inserted()) continue;  // an easy task is not stored (conciseness rule)
    const auto k = static_cast<double>(first.extraction.indices.size());
    const double bound = 2.0 * (first.plan.raw_length / range + k + 2.0) + 2.0;
    hard += static_cast<double>(first.plan.stats.iterations) > 4.0 * bound;
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      const AgpResult r = agp.plan(checker, t.environment, start, goal, 1000 + seed);
      ASSERT_TRUE(r.solved()) << "task " << i << " seed " << seed;
      EXPECT_EQ(r.example_id, first.inserted_id) << "task " << i;
      EXPECT_LE(static_cast<double>(r.plan.stats.iterations), bound)
          << "task " << i << " seed " << seed << ": " << r.plan.stats.iterations
          << " iterations; from scratch " << first.plan.stats.iterations << ", "
          << first.extraction.indices.size() << " attractors";
    }
  }
  EXPECT_GE(hard, 3) << "the searches from scratch must be long, or the bound says nothing";
}

}  // namespace
}  // namespace agp
