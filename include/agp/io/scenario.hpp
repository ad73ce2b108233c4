#pragma once
// Scenario files (YAML, docs/scenarios.md): a robot (URDF, SRDF, base pose, group, end effector,
// held posture, attached object), obstacles, and a task generator that says how start, goal and
// obstacle poses vary from task to task, so that N consecutive tasks are reproduced exactly
// from a seed. MoveIt PlanningScene / MotionPlanRequest YAML are imported by agp/io/moveit.hpp.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agp/collision/collision_settings.hpp"
#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

// One planning query of a sequence.
struct Task {
  int index = 0;
  VecX start;               // group configuration
  VecX goal;                // group configuration
  Environment environment;  // obstacles for this task (same names in every task)
  // The tool pose (world frame) the IK solved for, when the start / goal is an `ee_target`.
  std::optional<Iso3> start_target;
  std::optional<Iso3> goal_target;
  int problem = -1;  // index of the MoveIt problem the task came from (tasks.problems), or -1
};

struct TaskGeneratorSpec;  // agp/io/scenario_spec.hpp

struct Scenario {
  std::string name;
  std::string description;
  std::string source;  // path of the file
  std::string urdf_path;
  std::string srdf_path;    // empty if none
  Model model;              // with the scenario's base pose
  Group group;              // includes the end effector and the held posture
  Environment environment;  // obstacles at their nominal poses
  std::optional<AttachedObject> attached;
  CollisionSettings collision;
  // Link pairs never checked against each other (the SRDF's disable_collisions), by link name,
  // as CollisionChecker takes them.
  std::vector<std::pair<std::string, std::string>> disabled_collisions;
  std::uint64_t default_seed = 0;
  int task_count = 1;  // tasks.count: the sequence length run by default
  // The file's `agp:` map as "KEY=VALUE" texts, in file order: AGP settings tuned for this
  // scene (keys of `agp bench --agp`, applied before the command line's). Numbers checked
  // here, keys when a planner is made.
  std::vector<std::string> agp_settings;
  // How tasks vary (agp/io/scenario_spec.hpp); shared so Scenario stays cheap to copy.
  std::shared_ptr<const TaskGeneratorSpec> generator;
};

// Loads and validates a scenario; paths inside are relative to the file. Errors name the file,
// line and key.
Scenario load_scenario(const std::string& path);
// The same from text; relative paths are resolved against the directory of `source_name`.
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name);

// Draws the tasks of a scenario. Keeps a collision checker, a configuration space and
// kinematics workspaces, so that drawing many tasks costs only the sampling. Task `index` of
// the sequence drawn with `seed` depends only on (scenario, seed, index) through
// Rng::derive(seed, index): any task can be regenerated alone, bit for bit (the generator's
// caches never change a result). It keeps its own copy of the scenario. Failures (no free
// configuration within the attempt budget, an IK target never reached, a fixed start in
// collision) throw agp::Error naming the file, the task and the key.
class TaskGenerator {
 public:
  explicit TaskGenerator(const Scenario& scenario);
  ~TaskGenerator();
  TaskGenerator(const TaskGenerator&) = delete;
  TaskGenerator& operator=(const TaskGenerator&) = delete;
  TaskGenerator(TaskGenerator&&) noexcept;
  TaskGenerator& operator=(TaskGenerator&&) noexcept;

  Task make(std::uint64_t seed, int index);
  // Tasks first .. first + count - 1.
  std::vector<Task> make_range(std::uint64_t seed, int first, int count);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Task `index` of the sequence drawn with `seed` (builds a TaskGenerator: for many tasks use
// one TaskGenerator or make_tasks).
Task make_task(const Scenario& scenario, std::uint64_t seed, int index);
// Tasks 0 .. count - 1.
std::vector<Task> make_tasks(const Scenario& scenario, std::uint64_t seed, int count);

}  // namespace agp
