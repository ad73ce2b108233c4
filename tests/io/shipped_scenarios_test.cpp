// The shipped scenarios (scenarios/*.yaml, docs/scenarios.md "Shipped scenarios"): every file
// loads; task sequences are reproduced bit for bit from a seed; the first tasks have free starts
// and goals; the thesis 2.4 scenes (a)-(d) have their defining properties; and they are hard:
// plain RRT-Connect needs thousands of collision checks per task (a machine-independent count,
// with a fixed seed and iteration budget).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/types.hpp"
#include "agp/experience/agp_setting_keys.hpp"
#include "agp/io/scenario.hpp"
#include "agp/model/config_space.hpp"
#include "agp/planning/rrt_connect.hpp"

namespace agp {
namespace {

const std::string kScenarios = std::string(AGP_SOURCE_DIR) + "/scenarios/";
const std::vector<std::string> kThesis = {"thesis_a", "thesis_b", "thesis_c", "thesis_d"};
const std::vector<std::string> kNew = {"thesis_a", "thesis_b", "thesis_c", "thesis_d",
                                       "unstructured"};
const std::vector<std::string> kWithBook = {"thesis_c", "thesis_d"};

std::vector<std::string> shipped_files() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(kScenarios))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

const Obstacle& obstacle(const Environment& env, const std::string& name) {
  for (const auto& o : env.obstacles)
    if (o.name == name) return o;
  ADD_FAILURE() << "no obstacle " << name;
  return env.obstacles.front();
}

// The first tasks of each new scene (seed: the file's), drawn once per test process and only
// as many as asked for: the IK-drawn goals of (c) and (d) cost about 0.1-0.2 s a task.
constexpr int kFirstTasks = 10;  // IK goals with an orientation cone cost ~0.1 s a task in (c), (d)
struct Drawn {
  Scenario scenario;
  std::vector<Task> tasks;
};
const Drawn& drawn(const std::string& name, int count = kFirstTasks) {
  static std::map<std::string, Drawn> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Drawn d;
    d.scenario = load_scenario(kScenarios + name + ".yaml");
    it = cache.emplace(name, std::move(d)).first;
  }
  Drawn& d = it->second;
  if (static_cast<int>(d.tasks.size()) < count)
    d.tasks = make_tasks(d.scenario, d.scenario.default_seed, count);
  return d;
}

bool same_pose(const Iso3& a, const Iso3& b) {
  return a.matrix() == b.matrix();
}

// Bitwise equality of start, goal, targets and every obstacle pose.
void expect_same_tasks(const std::vector<Task>& a, const std::vector<Task>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start, b[i].start) << "task " << i;
    EXPECT_EQ(a[i].goal, b[i].goal) << "task " << i;
    ASSERT_EQ(a[i].goal_target.has_value(), b[i].goal_target.has_value());
    if (a[i].goal_target) {
      EXPECT_TRUE(same_pose(*a[i].goal_target, *b[i].goal_target));
    }
    ASSERT_EQ(a[i].environment.obstacles.size(), b[i].environment.obstacles.size());
    for (std::size_t k = 0; k < a[i].environment.obstacles.size(); ++k) {
      EXPECT_EQ(a[i].environment.obstacles[k].name, b[i].environment.obstacles[k].name);
      EXPECT_TRUE(same_pose(a[i].environment.obstacles[k].geometry.X_LG,
                            b[i].environment.obstacles[k].geometry.X_LG))
          << "task " << i << " obstacle " << a[i].environment.obstacles[k].name;
    }
  }
}

TEST(ShippedScenarios, AllLoadAndTheThesisScenesAreThere) {
  const auto files = shipped_files();
  for (const auto& name : kNew)
    EXPECT_TRUE(std::find(files.begin(), files.end(), kScenarios + name + ".yaml") != files.end())
        << name;
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(f));
    EXPECT_GE(s.task_count, 1);
    EXPECT_GT(s.group.nq, 0);
  }
  for (const auto& name : kThesis) {
    const Scenario s = load_scenario(kScenarios + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.task_count, 200);
    EXPECT_EQ(s.group.name, "right_arm");
    EXPECT_EQ(s.group.nq, 8);
    EXPECT_EQ(s.model.link(s.group.end_effector.link).name, "RightHand");
  }
  for (const auto& name : kWithBook) {
    const Scenario s = load_scenario(kScenarios + name + ".yaml");
    ASSERT_TRUE(s.attached.has_value()) << name;
    EXPECT_EQ(s.attached->name, "book");
  }
}

// Every scene's `agp:` settings name known keys with valid values (agp bench would refuse
// them at its start otherwise), and the tuned thresholds are the ones docs/agp.md gives.
TEST(ShippedScenarios, AgpSettingsApply) {
  for (const auto& f : shipped_files()) {
    SCOPED_TRACE(f);
    const Scenario s = load_scenario(f);
    AgpSettings settings;
    TaskDatabaseOptions db;
    for (const std::string& kv : s.agp_settings)
      ASSERT_NO_THROW(apply_agp_setting(kv, settings, db));
    EXPECT_NO_THROW(settings.validate());
  }
  const std::map<std::string, double> tuned = {{"thesis_a", 2.0},
                                               {"thesis_b", 16.0},
                                               {"thesis_c", 8.0},
                                               {"thesis_d", 16.0},
                                               {"unstructured", 2.0}};
  for (const auto& [name, max_distance] : tuned) {
    AgpSettings settings;
    TaskDatabaseOptions db;
    for (const std::string& kv : load_scenario(kScenarios + name + ".yaml").agp_settings)
      apply_agp_setting(kv, settings, db);
    EXPECT_EQ(settings.comparison.max_distance, max_distance) << name;
    EXPECT_EQ(settings.comparison.h2, name == "thesis_c" ? 1.0 : TaskComparisonSettings{}.h2)
        << name;
    EXPECT_EQ(settings.conciseness.guided_insert_fraction,
              name == "thesis_d" ? 0.25 : ConcisenessSettings{}.guided_insert_fraction)
        << name;
    EXPECT_EQ(settings.max_examples,
              name == "thesis_c" || name == "thesis_d" ? 6u : AgpSettings{}.max_examples)
        << name;
  }
  AgpSettings settings;
  TaskDatabaseOptions db;
  for (const auto& [key, help] : agp_setting_keys()) {
    EXPECT_NO_THROW(apply_agp_setting(key + "=1", settings, db)) << key;
    EXPECT_FALSE(help.empty()) << key;
  }
  // The flag of the thesis-literal reading past the last attractor (blocked block's row).
  {
    AgpSettings literal;
    TaskDatabaseOptions literal_db;
    apply_agp_setting("aim_at_other_root=0", literal, literal_db);
    EXPECT_EQ(literal.planning.after_last, AfterLastAttractor::kUniform);
    apply_agp_setting("aim_at_other_root=1", literal, literal_db);
    EXPECT_EQ(literal.planning.after_last, AfterLastAttractor::kOtherRoot);
  }
  // One key for Algorithm 2 as written: the four departures of the defaults undone, the other
  // settings (a scene's threshold) kept, and keys after it still apply.
  {
    AgpSettings a;
    TaskDatabaseOptions a_db;
    apply_agp_setting("max_distance=8", a, a_db);
    ASSERT_TRUE(a.planning.skip_blocked && a.planning.connect_when_uniform && a.max_examples > 1 &&
                a.planning.after_last == AfterLastAttractor::kOtherRoot);
    AgpSettings unchanged = a;
    apply_agp_setting("algorithm2=0", unchanged, a_db);
    EXPECT_TRUE(unchanged.planning.skip_blocked);
    EXPECT_EQ(unchanged.max_examples, a.max_examples);
    apply_agp_setting("algorithm2=1", a, a_db);
    EXPECT_FALSE(a.planning.skip_blocked);
    EXPECT_EQ(a.max_examples, 1u);
    EXPECT_EQ(a.planning.after_last, AfterLastAttractor::kUniform);
    EXPECT_FALSE(a.planning.connect_when_uniform);
    EXPECT_EQ(a.comparison.max_distance, 8.0);
    EXPECT_NO_THROW(a.validate());
    apply_agp_setting("max_examples=2", a, a_db);
    EXPECT_EQ(a.max_examples, 2u);
  }
  try {
    apply_agp_setting("max_distanse=3", settings, db);
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'max_distanse'"), std::string::npos)
        << e.what();
  }
  // Malformed texts and values of the wrong kind are refused, naming what was given; the
  // settings keep their values.
  const AgpSettings before = settings;
  const TaskDatabaseOptions db_before = db;
  const std::pair<const char*, const char*> bad_texts[] = {
      {"h1", "'h1'"},
      {"=3", "'=3'"},
      {"h1=", "'h1='"},
      {"h1=abc", "'abc' is not a number"},
      {"h1=2x", "'2x' is not a number"},
      {"max_per_frame=1.5", "max_per_frame must be a whole number"},
      {"max_per_frame=-1", "got -1"},
      {"max_per_frame=nan", "got nan"},
      {"min_search_iterations=inf", "got inf"},
      {"connect_when_uniform=2", "must be 0 or 1, got 2"},
      {"connect_when_uniform=nan", "got nan"}};
  for (const auto& [bad, says] : bad_texts) {
    try {
      apply_agp_setting(bad, settings, db);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(settings.comparison.h1, before.comparison.h1);
  EXPECT_EQ(db.frames.max_per_frame, db_before.frames.max_per_frame);
  EXPECT_EQ(settings.planning.connect_when_uniform, before.planning.connect_when_uniform);
  // A number of the right kind but out of range is caught by the settings' own check.
  AgpSettings nan_h1;
  TaskDatabaseOptions nan_db;
  apply_agp_setting("h1=nan", nan_h1, nan_db);
  EXPECT_THROW(nan_h1.validate(), Error);
}

// The new scenes: same seed, same tasks (bit for bit); their first 10 tasks are valid.
TEST(ShippedScenarios, DeterministicAndFirstTasksFree) {
  for (const auto& name : kNew) {
    SCOPED_TRACE(name);
    const Scenario& s = drawn(name).scenario;
    const auto& tasks = drawn(name).tasks;
    // Drawn again with the same seed (a shorter sequence: its tasks are the same).
    const auto again = make_tasks(s, s.default_seed, 3);
    expect_same_tasks(again, std::vector<Task>(tasks.begin(), tasks.begin() + 3));
    CollisionChecker checker(s.model, s.group, s.collision, s.disabled_collisions);
    checker.set_attached(s.attached);
    const ConfigSpace space(s.model, s.group);
    for (const Task& t : tasks) {
      EXPECT_TRUE(space.within_limits(as_config(t.start))) << "task " << t.index;
      EXPECT_TRUE(space.within_limits(as_config(t.goal))) << "task " << t.index;
      checker.set_environment(t.environment);
      EXPECT_TRUE(checker.is_valid(as_config(t.start))) << "task " << t.index;
      EXPECT_TRUE(checker.is_valid(as_config(t.goal))) << "task " << t.index;
    }
  }
}

TEST(ShippedScenarios, ThesisAFixedQueryThreeMovingObstacles) {
  const Scenario& s = drawn("thesis_a").scenario;
  ASSERT_EQ(s.environment.obstacles.size(), 3u);
  const auto& tasks = drawn("thesis_a").tasks;
  for (const Task& t : tasks) {
    EXPECT_EQ(t.start, tasks[0].start);
    EXPECT_EQ(t.goal, tasks[0].goal);
    ASSERT_EQ(t.environment.obstacles.size(), 3u);
  }
  for (const auto& o : s.environment.obstacles) {
    int moved = 0;  // every obstacle moves: poses differ between consecutive tasks
    for (std::size_t i = 1; i < tasks.size(); ++i)
      moved +=
          !obstacle(tasks[i].environment, o.name)
               .geometry.X_LG.isApprox(obstacle(tasks[i - 1].environment, o.name).geometry.X_LG);
    EXPECT_EQ(moved, static_cast<int>(tasks.size()) - 1) << o.name;
  }
}

TEST(ShippedScenarios, ThesisBStaticEnvironmentRandomQueries) {
  const auto& tasks = drawn("thesis_b").tasks;
  for (const Task& t : tasks) {
    ASSERT_EQ(t.environment.obstacles.size(), tasks[0].environment.obstacles.size());
    for (std::size_t k = 0; k < t.environment.obstacles.size(); ++k)
      EXPECT_TRUE(same_pose(t.environment.obstacles[k].geometry.X_LG,
                            tasks[0].environment.obstacles[k].geometry.X_LG));
  }
  EXPECT_NE(tasks[0].start, tasks[1].start);
  EXPECT_NE(tasks[0].goal, tasks[1].goal);
}

// Hardness, machine-independent: RRT-Connect with a fixed seed and iteration budget (no
// clock) on the first tasks of each thesis scene needs a median of >= 1000 collision checks
// in its search (post-processing and re-validation not counted).
TEST(ShippedScenarios, ThesisScenesAreHardForRrtConnect) {
  constexpr std::size_t kTasks = 5;
  for (const auto& name : kThesis) {
    SCOPED_TRACE(name);
    const Drawn& d = drawn(name, static_cast<int>(kTasks));
    const Scenario& s = d.scenario;
    const std::vector<Task> tasks(d.tasks.begin(), d.tasks.begin() + kTasks);
    CollisionChecker checker(s.model, s.group, s.collision, s.disabled_collisions);
    checker.set_attached(s.attached);
    DefaultWorkspace<ConfigSpace> ws;
    std::array<std::uint64_t, kTasks> checks{};
    for (const Task& t : tasks) {
      checker.set_environment(t.environment);
      PlannerSettings ps;
      ps.seed = 1000 + static_cast<std::uint64_t>(t.index);
      ps.max_iterations = 20000;
      ps.time_limit_s = 0.0;  // iteration budget only: deterministic
      const PlannerResult r =
          rrt_connect(checker.space(), checker, as_config(t.start), as_config(t.goal), ps, ws);
      checks[static_cast<std::size_t>(t.index)] = r.stats.search_collision_checks;
    }
    std::sort(checks.begin(), checks.end());
    const std::uint64_t median = checks[kTasks / 2];
    EXPECT_GE(median, std::uint64_t{1000}) << "median search collision checks";
  }
}

}  // namespace
}  // namespace agp
