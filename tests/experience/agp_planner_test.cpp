// The Attractor Guided Planner, Algorithm 1 (thesis 2.3.1), end to end on a toy arm among
// spheres: examples are picked, guided planning runs, attractors are extracted and the
// database grows by the conciseness rule. Fixed seeds and iteration budgets only.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/types.hpp"
#include "agp/experience/agp_planner.hpp"
#include "agp/model/kinematics.hpp"
#include "experience_test_util.hpp"

namespace agp {
namespace {

// The toy arm's links as segments shoulder-elbow-wrist-tool against sphere obstacles; edges
// checked state by state at `resolution` in the space metric.
class ArmSphereChecker {
 public:
  ArmSphereChecker(const Model& model, const Group& group, double resolution = 0.02)
      : model_(model),
        group_(group),
        space_(model, group),
        data_(model),
        resolution_(resolution),
        scratch_(static_cast<std::size_t>(group.nq)) {}

  void set_environment(const Environment& env) {
    centres_.clear();
    radii_.clear();
    for (const Obstacle& o : env.obstacles) {
      centres_.push_back(o.geometry.X_LG.translation());
      radii_.push_back(o.geometry.radius);
    }
  }
  bool is_valid(ConfigView q) {
    ++checks_;
    const Vec3 tool = end_effector_pose(model_, group_, q, data_).translation();
    const Vec3 points[4] = {data_.X_WL[1].translation(), data_.X_WL[2].translation(),
                            data_.X_WL[3].translation(), tool};
    for (std::size_t s = 0; s < centres_.size(); ++s)
      for (int i = 0; i < 3; ++i) {
        const Vec3 a = points[i], ab = points[i + 1] - a;
        const double t = std::clamp((centres_[s] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if ((a + t * ab - centres_[s]).norm() <= radii_[s]) return false;
      }
    return true;
  }
  bool is_motion_valid(ConfigView a, ConfigView b) {
    const int n = static_cast<int>(std::ceil(space_.distance(a, b) / resolution_));
    for (int k = 1; k < n; ++k) {
      space_.interpolate(a, b, static_cast<double>(k) / n, scratch_);
      if (!is_valid(scratch_)) return false;
    }
    return true;
  }
  double edge_resolution() const { return resolution_; }
  std::uint64_t collision_checks() const { return checks_; }

 private:
  const Model& model_;
  const Group& group_;
  ConfigSpace space_;
  Data data_;
  double resolution_;
  std::vector<double> scratch_;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  std::uint64_t checks_ = 0;
};

struct ToyTask {
  VecX start, goal;
  Environment env;
};

VecX arm_config(double yaw, double pitch, double elbow, double wrist) {
  const Quat r =
      Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY()));
  VecX q(6);
  q << r.w(), r.x(), r.y(), r.z(), elbow, wrist;
  return q;
}

class AgpPlannerTest : public ::testing::Test {
 protected:
  Model model = test::make_arm();
  Group group = test::make_arm_group(model);
  ModelSignature signature = model_signature(model, group);
  ConfigSpace space{model, group};

  static Environment scene(Rng& rng) {
    // A sphere between the reaching postures, moving a few centimetres from task to task.
    Environment env;
    Obstacle o;
    o.name = "ball";
    o.geometry.type = GeometryType::kSphere;
    o.geometry.radius = 0.12;
    o.geometry.X_LG.translation() =
        Vec3(0.38, 0.0, 0.55) + Vec3(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 0.0);
    env.obstacles.push_back(o);
    return env;
  }

  // Task i: start on the left (two postures), goal on the right (twelve postures: yaw, pitch,
  // elbow), jittered; the obstacle moves a little. Postures differ by up to ~2 rad, so some
  // tasks are beyond the similarity threshold of others and the database must grow a little.
  ToyTask make_task(int i) {
    Rng rng = Rng::derive(1234, static_cast<std::uint64_t>(i));
    ToyTask t;
    t.env = scene(rng);
    ArmSphereChecker checker(model, group);
    checker.set_environment(t.env);
    const double start_yaw = rng.uniform01() < 0.5 ? 0.9 : 1.4;
    const double goal_yaw = rng.uniform01() < 0.5 ? -0.9 : -1.4;
    const double goal_pitch = 0.5 + 0.5 * static_cast<double>(rng.uniform_index(3));
    const double goal_elbow = rng.uniform01() < 0.5 ? 0.3 : 1.2;
    for (int attempt = 0; attempt < 100; ++attempt) {
      t.start = arm_config(start_yaw + rng.uniform(-0.05, 0.05), 1.0 + rng.uniform(-0.05, 0.05),
                           0.6, 0.0);
      t.goal =
          arm_config(goal_yaw + rng.uniform(-0.05, 0.05), goal_pitch + rng.uniform(-0.05, 0.05),
                     goal_elbow + rng.uniform(-0.05, 0.05), 0.0);
      if (space.within_limits(as_config(t.start)) && space.within_limits(as_config(t.goal)) &&
          checker.is_valid(as_config(t.start)) && checker.is_valid(as_config(t.goal)))
        return t;
    }
    ADD_FAILURE() << "no valid task " << i;
    return t;
  }

  static AgpSettings settings() {
    AgpSettings s;
    s.planning.planner.range = 0.3;
    s.planning.planner.time_limit_s = 0.0;  // iteration budget only
    s.planning.planner.max_iterations = 20000;
    s.scenario = "toy";
    // The toy arm's tasks take a few iterations each; these tests are about the database and
    // the rule's other clauses (the effort clause: EasyTasksAreNotStored).
    s.conciseness.min_search_iterations = 0;
    return s;
  }
};

TEST_F(AgpPlannerTest, SequenceReusesExamplesAndTheDatabaseStaysConcise) {
  TaskDatabase db(":memory:", space, signature);
  AgpPlanner agp(model, group, db, settings());
  ArmSphereChecker checker(model, group);
  const int n = 60;
  int guided = 0, scratch = 0;
  std::vector<std::size_t> growth;
  for (int i = 0; i < n; ++i) {
    const ToyTask t = make_task(i);
    checker.set_environment(t.env);
    const std::uint64_t checks0 = checker.collision_checks();
    const AgpResult r = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 100 + i);
    ASSERT_TRUE(r.solved()) << "task " << i << ": " << to_string(r.plan.status) << " "
                            << r.plan.message;
    // Every configuration the query checked is counted: planning's and extraction's.
    EXPECT_EQ(r.collision_checks(), checker.collision_checks() - checks0) << "task " << i;
    // Extraction runs for a task the rule would store given attractors: stored, or found to
    // have none.
    EXPECT_EQ(r.extract_collision_checks > 0,
              r.inserted() || r.decision == InsertDecision::kSkippedTrivial)
        << "task " << i;
    if (i == 0) {
      EXPECT_FALSE(r.guided());
      EXPECT_EQ(r.decision, InsertDecision::kInsertedScratch);
      EXPECT_EQ(r.inserted_id, 1);
    }
    (r.guided() ? guided : scratch)++;
    // Line 1 hands over up to max_examples examples, the first being the one reported.
    EXPECT_EQ(r.examples > 0, r.guided()) << "task " << i;
    EXPECT_LE(r.examples, static_cast<int>(agp.settings().max_examples)) << "task " << i;
    EXPECT_LE(static_cast<std::size_t>(r.examples), r.db_entries) << "task " << i;
    // The rule, checked against the result. Extraction runs only for a task the rule would
    // store, so a task without attractors is exactly one decided kSkippedTrivial.
    const bool has_attractors = r.decision != InsertDecision::kSkippedTrivial;
    EXPECT_EQ(r.decision,
              insertion_decision(true, r.plan.stats.iterations, has_attractors, r.example,
                                 r.db_entries - (r.inserted() ? 1 : 0), true,
                                 agp.settings().comparison, agp.settings().conciseness));
    if (r.inserted()) {
      EXPECT_FALSE(r.extraction.indices.empty()) << "task " << i;
    }
    // The extraction ran on the raw path and its chain is collision-free (validation step).
    if (r.inserted()) {
      const Path& raw = r.plan.raw_path;
      std::vector<std::size_t> chain = {0};
      chain.insert(chain.end(), r.extraction.indices.begin(), r.extraction.indices.end());
      chain.push_back(raw.size() - 1);
      for (std::size_t k = 0; k + 1 < chain.size(); ++k)
        EXPECT_TRUE(checker.is_motion_valid(raw[chain[k]], raw[chain[k + 1]])) << "task " << i;
    }
    growth.push_back(r.db_entries);
  }
  // Examples were reused, and the database grew far slower than the number of tasks.
  EXPECT_GT(guided, n / 2);
  EXPECT_GE(db.size(), 2u);  // the task set spans more than one neighbourhood
  EXPECT_LT(db.size(), static_cast<std::size_t>(n / 3));
  // Growth slows down: the second half of the sequence adds fewer tasks than the first.
  EXPECT_LT(growth[n - 1] - growth[n / 2 - 1], growth[n / 2 - 1]);
  std::string curve;
  for (std::size_t g : growth) curve += std::to_string(g) + " ";
  RecordProperty("db_entries_after_each_task", curve);
  std::printf("db entries after each of %d tasks: %s(scratch %d, guided %d)\n", n, curve.c_str(),
              scratch, guided);
  // Stored tasks carry what Algorithm 1 line 4 needs.
  std::size_t with_obstacles = 0;
  for (const TaskRecord& rec : db.index().records()) {
    EXPECT_EQ(rec.scenario, "toy");
    EXPECT_EQ(rec.source == TaskSource::kGuided, rec.example_id != 0);
    with_obstacles += !(rec.obstacles.init.empty() && rec.obstacles.goal.empty());
  }
  EXPECT_GT(with_obstacles, 0u);
}

// With the default effort clause, a task solved in fewer than 20 search iterations is neither
// extracted nor stored, and the database holds only tasks whose search was longer.
TEST_F(AgpPlannerTest, EasyTasksAreNotStored) {
  TaskDatabase db(":memory:", space, signature);
  AgpSettings s = settings();
  s.conciseness.min_search_iterations = ConcisenessSettings{}.min_search_iterations;
  ASSERT_EQ(s.conciseness.min_search_iterations, 20u);
  AgpPlanner agp(model, group, db, s);
  ArmSphereChecker checker(model, group);
  int easy = 0, stored = 0;
  for (int i = 0; i < 40; ++i) {
    const ToyTask t = make_task(i);
    checker.set_environment(t.env);
    const std::size_t before = db.size();
    const AgpResult r = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 100 + i);
    ASSERT_TRUE(r.solved()) << "task " << i;
    if (r.decision == InsertDecision::kSkippedEasy) {
      ++easy;
      EXPECT_LT(r.plan.stats.iterations, 20u) << "task " << i;
      EXPECT_TRUE(r.extraction.indices.empty()) << "task " << i;
      EXPECT_EQ(r.extract_time_s, 0.0) << "task " << i;
      EXPECT_EQ(db.size(), before) << "task " << i;
    }
    if (r.inserted()) {
      ++stored;
      EXPECT_GE(r.plan.stats.iterations, 20u) << "task " << i;
    }
  }
  EXPECT_GT(easy, 0);
  EXPECT_GT(stored, 0);
}

TEST_F(AgpPlannerTest, ReplayingAStoredTaskPicksItAndStoresNothing) {
  TaskDatabase db(":memory:", space, signature);
  AgpPlanner agp(model, group, db, settings());
  ArmSphereChecker checker(model, group);
  const ToyTask t = make_task(3);
  checker.set_environment(t.env);
  const AgpResult first = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 7);
  ASSERT_TRUE(first.solved());
  ASSERT_EQ(first.decision, InsertDecision::kInsertedScratch);
  const AgpResult again = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 8);
  ASSERT_TRUE(again.solved());
  EXPECT_TRUE(again.guided());
  EXPECT_EQ(again.example_id, first.inserted_id);
  EXPECT_NEAR(again.example.distance.total, 0.0, 1e-6);
  EXPECT_EQ(again.example_attractors, static_cast<int>(first.extraction.indices.size()));
  EXPECT_EQ(again.decision, InsertDecision::kSkippedSimilar);
  EXPECT_EQ(db.size(), 1u);
  // Its own attractors solve it within a walk along them (2.3.2: "trivially solved by the
  // attractors"): the chain start, a_1 .. a_k, goal is no longer than the raw path it was taken
  // from, and a tree walks a segment in ceil(length / range) EXTENDs, the trees taking turns.
  // Over several planner seeds. The toy task is easy from scratch too; the same bound against
  // searches of hundreds of iterations: AgpScenario.ReplayingAThesisTaskIsAWalkAlongItsAttractors.
  const double range = settings().planning.planner.range;
  const auto k = static_cast<double>(first.extraction.indices.size());
  const double bound = 2.0 * (first.plan.raw_length / range + k + 2.0) + 2.0;
  for (std::uint64_t seed = 8; seed < 16; ++seed) {
    const AgpResult r = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), seed);
    ASSERT_TRUE(r.solved()) << "seed " << seed;
    EXPECT_TRUE(r.guided()) << "seed " << seed;
    EXPECT_LE(static_cast<double>(r.plan.stats.iterations), bound)
        << "seed " << seed << ": " << r.plan.stats.iterations << " iterations, from scratch "
        << first.plan.stats.iterations;
  }
  EXPECT_EQ(db.size(), 1u);
}

TEST_F(AgpPlannerTest, SameSeedsSameDecisionsAndPaths) {
  auto run = [&] {
    TaskDatabase db(":memory:", space, signature);
    AgpPlanner agp(model, group, db, settings());
    ArmSphereChecker checker(model, group);
    std::vector<AgpResult> out;
    for (int i = 0; i < 8; ++i) {
      const ToyTask t = make_task(i);
      checker.set_environment(t.env);
      out.push_back(agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 500 + i));
    }
    return out;
  };
  const std::vector<AgpResult> a = run(), b = run();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].plan.raw_path, b[i].plan.raw_path) << i;
    EXPECT_EQ(a[i].plan.path, b[i].plan.path) << i;
    EXPECT_EQ(a[i].decision, b[i].decision) << i;
    EXPECT_EQ(a[i].example_id, b[i].example_id) << i;
    EXPECT_EQ(a[i].extraction.indices, b[i].extraction.indices) << i;
  }
}

TEST_F(AgpPlannerTest, BadQueriesAnswerAStatusAndStoreNothing) {
  TaskDatabase db(":memory:", space, signature);
  AgpPlanner agp(model, group, db, settings());
  ArmSphereChecker checker(model, group);
  const ToyTask t = make_task(0);
  checker.set_environment(t.env);
  VecX nan_start = t.start;
  nan_start[4] = std::nan("");
  AgpResult r;
  ASSERT_NO_THROW(r = agp.plan(checker, t.env, as_config(nan_start), as_config(t.goal), 1));
  EXPECT_EQ(r.plan.status, PlanStatus::kInvalidStart);
  EXPECT_EQ(r.decision, InsertDecision::kSkippedUnsolved);
  const double short_goal[3] = {1, 0, 0};
  ASSERT_NO_THROW(r = agp.plan(checker, t.env, as_config(t.start), ConfigView(short_goal, 3), 1));
  EXPECT_FALSE(r.solved());
  // A goal inside the obstacle.
  Environment blocked = t.env;
  Data data(model);
  blocked.obstacles[0].geometry.X_LG.translation() =
      end_effector_pose(model, group, as_config(t.goal), data).translation();
  checker.set_environment(blocked);
  ASSERT_NO_THROW(r = agp.plan(checker, blocked, as_config(t.start), as_config(t.goal), 1));
  EXPECT_EQ(r.plan.status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(db.size(), 0u);
  // An iteration budget too small to solve: timeout, nothing stored.
  AgpSettings tiny = settings();
  tiny.planning.planner.max_iterations = 1;
  AgpPlanner agp_tiny(model, group, db, tiny);
  checker.set_environment(t.env);
  r = agp_tiny.plan(checker, t.env, as_config(t.start), as_config(t.goal), 1);
  EXPECT_EQ(r.plan.status, PlanStatus::kTimeout);
  EXPECT_EQ(r.decision, InsertDecision::kSkippedUnsolved);
  EXPECT_EQ(db.size(), 0u);
}

TEST_F(AgpPlannerTest, DatabaseFailuresDoNotFailTheQuery) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("agp_planner_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "tasks.db").string();
  std::filesystem::remove(file);
  { TaskDatabase create(file, space, signature); }
  const ToyTask t = make_task(1);
  ArmSphereChecker checker(model, group);
  checker.set_environment(t.env);
  {
    TaskDatabaseOptions ro;
    ro.read_only = true;
    TaskDatabase db(file, space, signature, ro);
    AgpPlanner agp(model, group, db, settings());
    const AgpResult r = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 3);
    EXPECT_TRUE(r.solved());
    EXPECT_EQ(r.decision, InsertDecision::kSkippedReadOnly);
  }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw,
                           "CREATE TRIGGER no BEFORE INSERT ON tasks BEGIN SELECT RAISE(ABORT, "
                           "'injected failure'); END;",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
    TaskDatabase db(file, space, signature);
    AgpPlanner agp(model, group, db, settings());
    const AgpResult r = agp.plan(checker, t.env, as_config(t.start), as_config(t.goal), 3);
    EXPECT_TRUE(r.solved());
    EXPECT_EQ(r.decision, InsertDecision::kFailed);
    EXPECT_NE(r.db_error.find("injected failure"), std::string::npos) << r.db_error;
    EXPECT_EQ(db.size(), 0u);
  }
  std::filesystem::remove_all(dir);
}

TEST_F(AgpPlannerTest, RefusesADatabaseOfAnotherModel) {
  const Model other = test::make_arm("other_arm");
  const Group other_group = test::make_arm_group(other);
  TaskDatabase db(":memory:", ConfigSpace(other, other_group), model_signature(other, other_group));
  EXPECT_THROW(AgpPlanner(model, group, db, settings()), Error);
  AgpSettings bad = settings();
  bad.comparison.h1 = -1.0;
  TaskDatabase mine(":memory:", space, signature);
  EXPECT_THROW(AgpPlanner(model, group, mine, bad), Error);
}

TEST(InsertionDecision, TheConcisenessRule) {
  TaskComparisonSettings cmp;  // max_distance 2
  ConcisenessSettings c;       // fraction 0.5: guided tasks farther than 1.0 are stored
  ExampleMatch none;
  ExampleMatch near;
  near.index = 0;
  near.distance.total = 0.9;
  ExampleMatch far = near;
  far.distance.total = 1.1;
  EXPECT_EQ(insertion_decision(false, 100, true, none, 0, true, cmp, c),
            InsertDecision::kSkippedUnsolved);
  // A straight path leaves nothing to guide with: not stored, scratch or not.
  EXPECT_EQ(insertion_decision(true, 100, false, none, 0, true, cmp, c),
            InsertDecision::kSkippedTrivial);
  EXPECT_EQ(insertion_decision(true, 100, false, far, 5, true, cmp, c),
            InsertDecision::kSkippedTrivial);
  EXPECT_EQ(insertion_decision(true, 100, true, none, 0, true, cmp, c),
            InsertDecision::kInsertedScratch);
  // A search shorter than min_search_iterations (20) leaves nothing worth reusing.
  EXPECT_EQ(c.min_search_iterations, 20u);
  EXPECT_EQ(insertion_decision(true, 19, true, none, 0, true, cmp, c),
            InsertDecision::kSkippedEasy);
  EXPECT_EQ(insertion_decision(true, 20, true, none, 0, true, cmp, c),
            InsertDecision::kInsertedScratch);
  EXPECT_EQ(insertion_decision(true, 19, true, far, 5, true, cmp, c), InsertDecision::kSkippedEasy);
  EXPECT_EQ(insertion_decision(true, 19, true, near, 5, true, cmp, c),
            InsertDecision::kSkippedSimilar);
  EXPECT_EQ(insertion_decision(true, 100, true, near, 5, true, cmp, c),
            InsertDecision::kSkippedSimilar);
  EXPECT_EQ(insertion_decision(true, 100, true, far, 5, true, cmp, c),
            InsertDecision::kInsertedNovel);
  EXPECT_EQ(insertion_decision(true, 100, true, none, 5, false, cmp, c),
            InsertDecision::kSkippedReadOnly);
  c.max_entries = 5;
  EXPECT_EQ(insertion_decision(true, 100, true, none, 5, true, cmp, c),
            InsertDecision::kSkippedFull);
  c.max_entries = 0;
  c.guided_insert_fraction = 1.0;  // scratch tasks only
  EXPECT_EQ(insertion_decision(true, 100, true, far, 5, true, cmp, c),
            InsertDecision::kSkippedSimilar);
  cmp.max_distance = std::numeric_limits<double>::infinity();
  c.guided_insert_fraction = 0.5;
  EXPECT_EQ(insertion_decision(true, 100, true, far, 5, true, cmp, c),
            InsertDecision::kSkippedSimilar);
  // A guided task whose search was long is stored although its example was close.
  cmp.max_distance = 2.0;
  c.unguided_search_iterations = 100;
  EXPECT_EQ(insertion_decision(true, 99, true, near, 5, true, cmp, c),
            InsertDecision::kSkippedSimilar);
  EXPECT_EQ(insertion_decision(true, 100, true, near, 5, true, cmp, c),
            InsertDecision::kInsertedUnguided);
  EXPECT_EQ(insertion_decision(true, 100, true, far, 5, true, cmp, c),
            InsertDecision::kInsertedNovel);
  EXPECT_EQ(insertion_decision(true, 100, true, none, 5, true, cmp, c),
            InsertDecision::kInsertedScratch);
  EXPECT_EQ(insertion_decision(true, 100, false, near, 5, true, cmp, c),
            InsertDecision::kSkippedTrivial);
  EXPECT_EQ(to_string(InsertDecision::kInsertedUnguided), "inserted_unguided");
  EXPECT_EQ(to_string(InsertDecision::kInsertedNovel), "inserted_novel");
  EXPECT_EQ(to_string(InsertDecision::kSkippedEasy), "skipped_easy");
}

}  // namespace
}  // namespace agp
