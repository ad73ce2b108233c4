#pragma once
// The planners `agp plan` and `agp bench` can run, behind one interface chosen once per run
// (one virtual call per query, never per state): rrtconnect, agp, and the OMPL peers.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/status.hpp"
#include "agp/experience/agp_planner.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/io/bench_results.hpp"
#include "agp/io/scenario.hpp"
#include "agp/planning/path.hpp"

namespace agp::cli {

struct QueryOutcome {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string message;
  double time_s = 0.0;
  std::uint64_t collision_checks = 0;
  std::uint64_t search_collision_checks = 0;      // of them, the tree search's (0: not known)
  std::uint64_t validation_collision_checks = 0;  // of those, the fine re-validation's
  double search_time_s = 0.0;                     // of time_s, the tree search's (0: not known)
  double simplify_time_s = 0.0;                   // of time_s, post-processing's (0: not known)
  std::uint64_t nodes = 0;
  std::uint64_t iterations = 0;
  Path raw_path;
  Path path;
  double path_length_joint = 0.0;
  std::uint64_t db_entries = 0;
  bool used_example = false;
  ExperienceRecord experience;  // AGP only
};

struct PlannerOptions {
  double time_limit_s = 5.0;
  std::uint64_t max_iterations = 0;
  double range = 1.0;
  // rrtconnect, agp: smooth the path after shortcutting (SimplifySettings::smooth); the OMPL
  // peers always run OMPL's own PathSimplifier.
  bool smooth = false;
  // rrtconnect, agp: partial shortcuts after the vertex shortcutting
  // (SimplifySettings::partial_shortcut_attempts; 0: none).
  std::uint64_t partial_shortcuts = 0;
  std::string db_path;           // agp: SQLite file ("" or ":memory:" for a transient database)
  bool fresh_db = false;         // agp: delete the file first (benchmarks start from empty)
  bool durable_db = true;        // agp: synchronous=FULL
  bool write_behind_db = false;  // agp: TaskDatabaseOptions::write_behind
  // agp: KEY=VALUE overrides of AgpSettings (see agp_setting_keys()), e.g. for the sensitivity
  // table of docs/benchmarks.md.
  std::vector<std::string> agp_settings;
};

// AGP's settings for a scenario: defaults, then the scenario file's agp: map, then the command
// line's --agp; also fills the database options. Throws agp::Error on a bad key or value.
AgpSettings agp_settings_for(const Scenario& scenario, const PlannerOptions& options,
                             TaskDatabaseOptions& db_options);

class QueryPlanner {
 public:
  virtual ~QueryPlanner() = default;
  virtual const std::string& name() const = 0;
  // The checker's environment is already set to the task's.
  virtual QueryOutcome solve(const Task& task, std::uint64_t seed) = 0;
  // After the last task: waits for any background work (agp: the database writer), throws
  // its error, and returns the time it took outside solve().
  virtual double finish() { return 0.0; }
};

// Known names: rrtconnect, agp, ompl-rrtconnect, ompl-lightning, ompl-thunder (the OMPL ones
// only when built with OMPL). Throws agp::Error for an unknown name.
std::unique_ptr<QueryPlanner> make_planner(const std::string& name, const Scenario& scenario,
                                           CollisionChecker& checker,
                                           const PlannerOptions& options);
std::vector<std::string> known_planners();

// Tool-frame travel along a path, metres, with edges densified at the checker's resolution.
double end_effector_path_length(const Scenario& scenario, const ConfigSpace& space,
                                const Path& path, double resolution);

// Machine description (CPU model, cores) and the source tree's git revision, for result files.
std::string machine_description();
std::string git_revision();

}  // namespace agp::cli
