#pragma once
// The task generator of a scenario (docs/scenarios.md, "tasks"): how the start, the goal and
// the obstacle poses of task i are drawn. load_scenario() fills it from the file, with every
// name resolved to an index and every fixed configuration checked; make_task() and
// TaskGenerator (agp/io/scenario.hpp) read it. It is plain data so that tools can print it and
// tests can build one by hand.
//
// Thesis 2.4 scenarios in these terms: (a) start and goal `config`, three obstacle motions;
// (b) start and goal `random_free` with end-effector regions on either side of a passage, no
// motion; (c), (d) an attached book, goal `ee_target` in the frame of a moving shelf or table,
// start `config` or `previous_goal`; "unstructured": motions with ranges over the whole
// workspace and `random_free` / `ee_target` queries.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"

namespace agp {

// Axis-aligned box [lower, upper] (lower == upper on an axis fixes that coordinate).
struct Box3 {
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Zero();
  bool contains(const Vec3& p, double tolerance = 0.0) const {
    return (p.array() >= lower.array() - tolerance).all() &&
           (p.array() <= upper.array() + tolerance).all();
  }
};

// How a start or a goal is obtained.
enum class QueryKind : std::uint8_t {
  kConfig,         // an explicit group configuration
  kNamed,          // an SRDF group_state
  kRandomFree,     // uniform within the joint limits, collision-free, optionally with the tool
                   // origin inside a box (rejection sampling)
  kEeTarget,       // a tool pose drawn in a box (and orientation cone), solved by IK,
                   // collision-free
  kMoveItRequest,  // the start_state / goal of a MoveIt MotionPlanRequest
  kPreviousGoal,   // (start only) the goal of task i - 1; task 0 uses `first`
  kChoice,         // one of `options`, drawn with probabilities proportional to `weights`
};

std::string_view to_string(QueryKind kind);

struct QuerySpec {
  QueryKind kind = QueryKind::kConfig;
  std::string key;  // where it was written, e.g. "tasks.goal", for error messages
  // kConfig, kNamed: the group configuration, checked against the limits at load time.
  VecX config;
  std::string state_name;  // kNamed: the group_state's name
  // kRandomFree: the tool origin must lie in `region` (if has_region). kEeTarget: the tool
  // origin target is drawn uniformly in `region`. Both in frame `frame` of the generator
  // (-1: the world), at that frame's pose in the task, so targets can follow a moving shelf.
  bool has_region = false;
  int frame = -1;
  Box3 region;
  // kEeTarget: the tool orientation target in the frame, R_FT, turned by a uniformly random
  // rotation of angle at most `orientation_tolerance` (radians) about a uniformly random axis.
  // Without an orientation only the position is solved for.
  bool has_orientation = false;
  Quat R_FT = Quat::Identity();
  double orientation_tolerance = 0.0;
  double position_tolerance = 1e-3;  // metres, IK convergence
  double angle_tolerance = 1e-2;     // radians, IK convergence (with an orientation)
  int ik_restarts = 10;              // IK runs from random seeds per drawn target
  int ik_iterations = 200;           // iterations per IK run
  // kRandomFree: configurations drawn; kEeTarget: targets drawn. Then the task fails with an
  // error naming `key`.
  int max_attempts = 1000;
  // kMoveItRequest: index into TaskGeneratorSpec::requests, or -1 for the request of the task's
  // problem (TaskGeneratorSpec::problems).
  int request = -1;
  // kPreviousGoal: how the start of task 0 is drawn (never kPreviousGoal).
  std::shared_ptr<const QuerySpec> first;
  // kChoice: the alternatives (never kPreviousGoal) and their weights (> 0).
  std::vector<std::shared_ptr<const QuerySpec>> options;
  std::vector<double> weights;

  // True when the result does not depend on the task's obstacles (drawn before them).
  bool is_fixed() const {
    if (kind == QueryKind::kChoice) {
      for (const auto& o : options)
        if (!o->is_fixed()) return false;
      return true;
    }
    return kind == QueryKind::kConfig || kind == QueryKind::kNamed ||
           kind == QueryKind::kMoveItRequest || kind == QueryKind::kPreviousGoal;
  }
};

// A named frame obstacles can be placed in (a bookshelf, a table), X_WF at its nominal pose.
struct FrameSpec {
  std::string name;
  Iso3 X_WF = Iso3::Identity();
};

// An obstacle of the scenario file. obstacle.geometry.X_LG is its pose in `frame` (X_FO),
// or in the world when frame == -1.
struct PlacedObstacle {
  Obstacle obstacle;
  int frame = -1;
  // Robot links (or the attached object) allowed to touch it: Environment::allowed entries.
  std::vector<std::string> touch_links;
};

// A random rigid motion applied to a frame (and all obstacles placed in it) or to a set of
// obstacles, drawn anew for every task: a rotation by yaw about the world z axis through
// `pivot` followed by a translation, both uniform in their ranges.
//   X_WF' = Translation(t) * Translation(pivot) * Rz(yaw) * Translation(-pivot) * X_WF
struct ObstacleMotion {
  std::string key;             // e.g. "tasks.obstacle_motion[1]"
  int frame = -1;              // the frame moved, or -1 and `obstacles`
  std::vector<int> obstacles;  // indices into TaskGeneratorSpec::obstacles
  Box3 translation;            // metres, along the axes of `translation_frame`
  int translation_frame = -1;  // -1: world axes; else a frame's axes at its pose in the task
  double yaw_lower = 0.0;      // radians
  double yaw_upper = 0.0;
  // World point the yaw turns about. Default (pivot_given false): the frame's nominal origin,
  // or the centroid of the obstacles' positions in the task (after their frames moved).
  Vec3 pivot = Vec3::Zero();
  bool pivot_given = false;
  // Draw again until the moved obstacles are clear of the task's start / goal (which must
  // then not depend on the obstacles: config, named, moveit_request, previous_goal).
  bool keep_free_start = false;
  bool keep_free_goal = false;
  int max_attempts = 100;
};

// A MotionBenchMaker-style problem: a PlanningScene and a MotionPlanRequest, converted.
struct MoveItProblem {
  std::string scene_path;
  std::string request_path;
  Environment environment;  // the scene's obstacles (world frame)
  VecX start;               // group configurations of the request
  VecX goal;
};

// A MotionPlanRequest used by a query with an explicit `file`.
struct MoveItRequestSpec {
  std::string path;
  VecX start;
  VecX goal;
};

struct TaskGeneratorSpec {
  int count = 1;  // tasks.count: length of the sequence `agp check` / benchmarks run
  QuerySpec start;
  QuerySpec goal;
  std::vector<FrameSpec> frames;
  std::vector<PlacedObstacle> obstacles;  // the file's own obstacles, imports included
  std::vector<ObstacleMotion> motions;
  // Task i uses problems[i % size] (obstacles added to the file's own) when not empty.
  std::vector<MoveItProblem> problems;
  std::vector<MoveItRequestSpec> requests;
  // Check that every task's start and goal are within limits and collision-free; a violation
  // is an error naming the task (a generated task is meant to be solvable).
  bool validate = true;
};

}  // namespace agp
