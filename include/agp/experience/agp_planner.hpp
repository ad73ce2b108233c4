#pragma once
// The Attractor Guided Planner, Algorithm 1 of Jiang 2007 (thesis 2.3.1):
//
//   1: attractors    <- DBPICKTASK(c_init, c_goal, obstacles)      task_comparison, TaskIndex
//   2: solution_path <- GUIDEDPLANNING(c_init, c_goal, attractors) guided_planning (Algorithm 2)
//   3: current_task  <- ATTRACTOREXTRACTION(solution_path)          attractor_extraction
//   4: DBINSERTTASK(current_task)                                   TaskDatabase, conciseness rule
//   5: return solution_path
//
// Line 1 finds no example when the database is empty or the closest task is farther than
// TaskComparisonSettings::max_distance; line 2 is then plain RRT-Connect (Algorithm 2, line 2).
// Line 3 runs on the raw path (thesis 2.4), and only for a task that line 4 will store (its
// only use). Line 4 follows the conciseness rule below.
//
// Conciseness rule (thesis 2.3.1: "to keep the database concise ... tasks that are generated
// from scratch always have the priority to be stored"):
//   * a task that was not solved is never stored;
//   * a task whose raw path yields no attractor (start and goal joined by one straight edge, or
//     a path LineTracking finds straight) is not stored: guided planning with no attractor is
//     plain RRT-Connect, so the entry could never guide anything, and its SQLite insert would
//     cost more than the query (unstructured scenes, where most tasks are this easy);
//   * a task whose search took fewer than min_search_iterations iterations is not stored:
//     guidance can save at most the search it replaces, and for such a task that search costs
//     less than the insert and than the comparison the entry would add to every later pick
//     (thesis_d: a third of the tasks need fewer than 20 iterations; unstructured: 90 %);
//   * a task planned from scratch (no example close enough) is otherwise stored: by construction
//     it is farther than max_distance from every stored task, so it covers new ground;
//   * a guided task is stored when its example was far, i.e. dist(T, T') >
//     guided_insert_fraction * max_distance (default 0.5): the new task then lies in the outer
//     half of its example's neighbourhood and gives its own neighbours a closer example;
//   * a guided task is also stored when its search took at least unguided_search_iterations
//     iterations: its examples did not guide it (the search was, in effect, from scratch, which
//     the thesis gives priority), so its own attractors cover a place the stored ones do not;
//   * other tasks close to their example are not stored: their attractors are, largely, the
//     example's again (they were sampled around them) and would only duplicate it;
//   * with max_entries > 0 nothing is stored once the database holds that many tasks.
// The database therefore grows like a covering of the tasks seen at the scale of max_distance,
// not like the number of queries (measured in tests/experience/agp_planner_test.cpp and by
// `agp bench`, which reports db_entries).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/error.hpp"
#include "agp/core/types.hpp"
#include "agp/experience/attractor_extraction.hpp"
#include "agp/experience/guided_planning.hpp"
#include "agp/experience/task.hpp"
#include "agp/experience/task_comparison.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/path.hpp"
#include "agp/planning/planner_result.hpp"
#include "agp/planning/tree_search.hpp"

namespace agp {

struct ConcisenessSettings {
  // Guided tasks are stored when their distance to the example exceeds this fraction of
  // TaskComparisonSettings::max_distance. Values >= 1 store scratch tasks only.
  double guided_insert_fraction = 0.5;
  // Cap on the number of stored tasks (0: none). When full, nothing more is stored.
  std::size_t max_entries = 0;
  // Tasks whose search (Algorithm 2's loop) ended in fewer iterations are not stored: reuse
  // could save at most that search. 20 iterations of the thesis scenes cost about one
  // SQLite insert (~0.1 ms on the benchmark machine); 0 stores every task.
  std::uint64_t min_search_iterations = 20;
  // Guided tasks whose search took at least this many iterations are stored however close
  // their example was (0: never on that ground). 300: a long search on the thesis scenes
  // (AGP's mean there: 60 iterations per task on thesis_d, 600 on thesis_c; docs/agp.md).
  std::uint64_t unguided_search_iterations = 300;
  void validate() const;
};

struct AgpSettings {
  TaskComparisonSettings comparison;
  AttractorExtractionSettings extraction;
  GuidedPlanningSettings planning;  // includes the RRT-Connect settings and the seed
  ConcisenessSettings conciseness;
  // Line 1 hands guided planning the attractors of up to this many examples within
  // max_distance, closest first; a tree that has given up every target of one example takes
  // the next (guided_planning.hpp). 1: the thesis's single example.
  std::size_t max_examples = 3;
  std::string scenario;   // stored with every task (provenance)
  void validate() const;  // throws agp::Error naming the field
};

// What line 4 did with the task.
enum class InsertDecision : std::uint8_t {
  kInsertedScratch,   // planned from scratch: stored (priority)
  kInsertedNovel,     // guided, example far enough: stored
  kInsertedUnguided,  // guided, but the search was as long as unguided_search_iterations: stored
  kSkippedUnsolved,   // not solved: nothing to store
  kSkippedSimilar,    // guided, close to its example: not stored (conciseness)
  kSkippedTrivial,    // no attractor to store (the path is straight)
  kSkippedEasy,       // solved in fewer than min_search_iterations: nothing worth reusing
  kSkippedFull,       // max_entries reached
  kSkippedReadOnly,   // the database is read-only
  kFailed,            // the database refused the write (db_error says why); nothing stored
};
std::string_view to_string(InsertDecision d);

struct AgpResult {
  PlannerResult plan;    // of guided planning (or RRT-Connect without an example)
  ExampleMatch example;  // line 1; example.found() == false: planned from scratch
  std::int64_t example_id = 0;
  int example_attractors = 0;      // attractors of that example handed to guided planning
  int examples = 0;                // examples handed to guided planning (closest first)
  AttractorExtraction extraction;  // line 3 (empty unless the rule let the task be stored)
  InsertDecision decision = InsertDecision::kSkippedUnsolved;
  std::int64_t inserted_id = 0;
  std::string db_error;
  std::size_t db_entries = 0;  // tasks in the database after this query
  double pick_time_s = 0.0, extract_time_s = 0.0, insert_time_s = 0.0;
  // Configurations line 3's validation step checked (not in plan.stats, which ends with the
  // path): the query's checks are plan.stats.collision_checks + extract_collision_checks.
  std::uint64_t extract_collision_checks = 0;
  std::uint64_t collision_checks() const {
    return plan.stats.collision_checks + extract_collision_checks;
  }

  bool solved() const { return plan.solved(); }
  bool guided() const { return example.found(); }
  bool inserted() const {
    return decision == InsertDecision::kInsertedScratch ||
           decision == InsertDecision::kInsertedNovel ||
           decision == InsertDecision::kInsertedUnguided;
  }
};

// Line 4's rule, on its own (see the header comment). `search_iterations`: of the query's
// search; `has_attractors`: the solution yielded at least one attractor (besides any
// endpoints).
InsertDecision insertion_decision(bool solved, std::uint64_t search_iterations, bool has_attractors,
                                  const ExampleMatch& example, std::size_t db_size,
                                  bool db_writable, const TaskComparisonSettings& comparison,
                                  const ConcisenessSettings& conciseness);

class AgpPlanner {
 public:
  // `model` and `group` must outlive the planner and be the ones the database was opened for
  // (checked by signature). The planner plans in the database's configuration space.
  AgpPlanner(const Model& model, const Group& group, TaskDatabase& database, AgpSettings settings);

  const AgpSettings& settings() const { return settings_; }
  AgpSettings& settings() { return settings_; }
  const ConfigSpace& space() const { return database_.index().space(); }
  TaskDatabase& database() { return database_; }

  // Algorithm 1 for one task. `checker` must be set to `environment` (the obstacles of this
  // task) by the caller; `seed` replaces settings.planning.planner.seed for this query. Never
  // throws on a bad query: the status says what was wrong.
  template <ValidityChecker C>
  AgpResult plan(C& checker, const Environment& environment, ConfigView start, ConfigView goal,
                 std::uint64_t seed);

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }
  bool query_usable(ConfigView start, ConfigView goal) const;
  // Line 3 (FK part) and the record of line 4.
  TaskRecord make_record(ConfigView start, ConfigView goal, LocalObstacles obstacles,
                         const Path& raw_path, const AttractorExtraction& extraction,
                         const ExampleMatch& example);
  void insert(AgpResult& result, TaskRecord record);

  const Model& model_;
  const Group& group_;
  TaskDatabase& database_;
  AgpSettings settings_;
  Data data_;
  DefaultWorkspace<ConfigSpace> workspace_;  // reused across queries
  std::vector<Path> examples_;               // the examples' attractors, closest first
  std::vector<ExampleMatch> picked_;         // the examples (line 1), closest first
};

template <ValidityChecker C>
AgpResult AgpPlanner::plan(C& checker, const Environment& environment, ConfigView start,
                           ConfigView goal, std::uint64_t seed) {
  AgpResult result;
  GuidedPlanningSettings planning = settings_.planning;
  planning.planner.seed = seed;
  const ConfigSpace& cs = space();
  const auto nq = static_cast<std::size_t>(cs.nq());
  if (examples_.size() < settings_.max_examples)
    examples_.resize(settings_.max_examples, Path(cs.nq()));
  for (Path& p : examples_) p.reset(nq);
  picked_.clear();

  // Line 1: DBPICKTASK. A query the planner will refuse (wrong size, not finite) skips it.
  // In two stages: with no query obstacles the obstacle term is 0, a lower bound of every
  // distance; when no stored task is within max_distance even then (TaskIndex::pick_any, which
  // stops at the first it meets), none is, and the relevant obstacles (two forward kinematics
  // and every obstacle's transform) are not computed (a task that is stored computes them at
  // line 4). Same answer as one pick; this is what keeps a database that never matches
  // (unstructured tasks) next to free. The second stage takes the max_examples closest in one
  // search (TaskIndex::pick_nearest).
  LocalObstacles obstacles;
  bool have_obstacles = false;
  const auto compute_obstacles = [&] {
    obstacles =
        relevant_obstacles(model_, group_, data_, environment, start, goal, database_.frames());
    have_obstacles = true;
  };
  const bool usable = query_usable(start, goal);
  if (usable) {
    const auto t0 = Clock::now();
    result.example = database_.pick_any(start, goal, LocalObstacles{}, settings_.comparison);
    if (result.example.found()) {
      compute_obstacles();
      database_.pick_nearest(start, goal, obstacles, settings_.comparison, settings_.max_examples,
                             picked_);
      // None may be left within max_distance once the obstacles count.
      result.example = picked_.empty() ? ExampleMatch{} : picked_.front();
    }
    for (std::size_t k = 0; k < picked_.size(); ++k) {
      const TaskRecord& ex = database_.index().record(static_cast<std::size_t>(picked_[k].index));
      for (int i = 0; i < ex.num_attractors(); ++i) examples_[k].push_back(ex.attractor(i));
    }
    if (!picked_.empty()) {
      result.example_id = picked_.front().id;
      result.example_attractors = static_cast<int>(examples_.front().size());
    }
    result.examples = static_cast<int>(picked_.size());
    result.pick_time_s = seconds_since(t0);
  }

  // Line 2: GUIDEDPLANNING (plain RRT-Connect when no example was picked).
  result.plan =
      guided_plan(cs, checker, start, goal, std::span<const Path>(examples_.data(), picked_.size()),
                  planning, workspace_);

  // Line 3: ATTRACTOREXTRACTION on the raw path, for a task line 4 would store if it has
  // attractors (the rule's other clauses do not depend on them).
  const auto decide = [&](bool has_attractors) {
    return insertion_decision(result.plan.solved(), result.plan.stats.iterations, has_attractors,
                              result.example, database_.size(), database_.writable(),
                              settings_.comparison, settings_.conciseness);
  };
  result.decision = decide(true);
  if (result.inserted()) {
    const auto t0 = Clock::now();
    const std::uint64_t checks0 = agp::collision_checks(checker);
    const std::vector<Vec3> p_WE = wrist_path(model_, group_, result.plan.raw_path, data_);
    result.extraction =
        extract_attractors(result.plan.raw_path, p_WE, checker, settings_.extraction);
    result.extract_collision_checks = agp::collision_checks(checker) - checks0;
    result.extract_time_s = seconds_since(t0);
    const std::size_t endpoints = settings_.extraction.include_endpoints ? 2 : 0;
    result.decision = decide(result.extraction.indices.size() > endpoints);
  }

  // Line 4: DBINSERTTASK under the conciseness rule.
  if (result.inserted()) {
    if (!have_obstacles) compute_obstacles();
    insert(result, make_record(start, goal, std::move(obstacles), result.plan.raw_path,
                               result.extraction, result.example));
  }
  result.db_entries = database_.size();
  return result;  // line 5
}

}  // namespace agp
