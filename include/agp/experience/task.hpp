#pragma once
// The task record of the Attractor Guided Planner (Jiang 2007, thesis 2.3.1): a solved reaching
// task T = (c_init, c_goal, A, O), where A is the attractor sequence extracted from its solution
// path (2.3.2) and O the relevant obstacles, expressed in local frames at the initial and goal
// configurations (2.3.3). This is what the task database stores, one row per task.
//
// (agp::Task in agp/io/scenario.hpp is a planning *query* of a scenario; a TaskRecord is a
// *solved* task kept as experience.)

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Where the local frames of thesis 2.3.3 sit and how they are oriented.
enum class ObstacleFrame : std::uint8_t {
  // Origin at the tool (wrist) point at c_init / c_goal, axes of the world (the base is fixed per
  // scenario, so these are the robot base's axes up to a constant rotation). Default: the
  // obstacle's position relative to the reaching hand, insensitive to wrist roll.
  kToolPosition,
  // The full tool pose at c_init / c_goal (origin and axes): obstacles in the hand's own frame.
  kToolPose,
};

std::string_view to_string(ObstacleFrame frame);
ObstacleFrame obstacle_frame_from_string(std::string_view text);  // throws naming the text

// How relevant obstacles are selected and expressed (thesis 2.3.3: "obstacles that are too far
// away from an origin are not included in the respective coordinate system"). These settings
// are a property of a task database: tasks compared with each other must use the same frames.
struct ObstacleFrameSettings {
  ObstacleFrame frame = ObstacleFrame::kToolPosition;
  // An obstacle belongs to a frame when the gap between the frame origin and its bounding
  // sphere is at most `range` (metres). Default 0.5 m: about two thirds of a human arm's or the
  // Panda's reach, so obstacles the arm can touch on its way out of c_init (or into c_goal)
  // count, and furniture across the room does not (figure 2.2's obstacle B).
  double range = 0.5;
  // At most this many obstacles per frame, the nearest by gap (0: no cap). Which obstacles are
  // relevant is a choice the thesis leaves open; its scenes had three. In a cluttered scene
  // (a 22-box bookshelf) every board and book in reach would otherwise enter the sum of 2.3.3,
  // so the obstacle term, and with it the meaning of the similarity threshold, would grow with
  // the clutter rather than with how much the surroundings of the hand changed. Default 4: the
  // few surfaces closest to the hand, which shape the path's start and end.
  int max_per_frame = 4;
  void validate() const;  // throws agp::Error naming the field and value
  bool operator==(const ObstacleFrameSettings&) const = default;
};

// An obstacle in a local frame F (F = the frame at c_init or at c_goal).
struct LocalObstacle {
  std::string name;
  Vec3 p_FO = Vec3::Zero();  // obstacle centre in F
  double radius = 0.0;       // bounding-sphere radius of the obstacle (metres)
  bool operator==(const LocalObstacle&) const = default;
};

// The relevant obstacles of a task: those in range of the init frame (in that frame) and those
// in range of the goal frame (in that frame). An obstacle may appear in both lists.
struct LocalObstacles {
  std::vector<LocalObstacle> init;
  std::vector<LocalObstacle> goal;
  bool operator==(const LocalObstacles&) const = default;
};

// Whether a stored task was planned from scratch (plain RRT-Connect, no example) or guided by an
// example's attractors; the conciseness rule (docs/agp.md) gives scratch tasks priority.
enum class TaskSource : std::uint8_t { kScratch, kGuided };
std::string_view to_string(TaskSource source);
TaskSource task_source_from_string(std::string_view text);  // throws naming the text

struct TaskRecord {
  std::int64_t id = 0;  // database row id; 0 until stored
  VecX c_init;          // group configuration (nq)
  VecX c_goal;          // group configuration (nq)
  // Attractors a_1..a_k, flat (k * nq doubles), in path order from c_init to c_goal. By default
  // they exclude c_init and c_goal (see AttractorExtractionSettings::include_endpoints).
  std::vector<double> attractors;
  LocalObstacles obstacles;
  std::string scenario;    // name of the scenario the task came from (may be empty)
  std::string created_at;  // ISO 8601 UTC time stamp, set by the database on insert
  TaskSource source = TaskSource::kScratch;
  std::int64_t example_id = 0;    // the example that guided it (0: none)
  int validation_insertions = 0;  // attractors added by the validation step (2.3.2)

  int nq() const { return static_cast<int>(c_init.size()); }
  int num_attractors() const {
    return c_init.size() == 0 ? 0 : static_cast<int>(attractors.size() / c_init.size());
  }
  ConfigView attractor(int i) const {
    const auto n = static_cast<std::size_t>(c_init.size());
    return ConfigView(attractors).subspan(static_cast<std::size_t>(i) * n, n);
  }
  ConfigView init() const { return {c_init.data(), static_cast<std::size_t>(c_init.size())}; }
  ConfigView goal() const { return {c_goal.data(), static_cast<std::size_t>(c_goal.size())}; }
  // Checks sizes and finiteness; throws agp::Error naming `what` and the offending value.
  void validate(int expected_nq, const std::string& what) const;
};

// Identity of the model and planning group a database was made for. A database of another
// model or group is refused, because its configurations mean nothing for this one.
struct ModelSignature {
  std::string model_name;
  std::string group_name;
  int nq = 0;
  // FNV-1a 64 over a canonical text of: model name; every joint's name, type, nq and limits
  // (ball joints: axes and swing-twist limits); the group name, its joints' names and nq; the
  // end-effector link name and tool frame (the local frames of 2.3.3 hang on it). Not hashed:
  // the held posture, base pose and collision geometry, which scenarios may vary.
  std::uint64_t hash = 0;

  std::string hash_hex() const;  // 16 lowercase hex digits
  bool operator==(const ModelSignature&) const = default;
};

ModelSignature model_signature(const Model& model, const Group& group);

}  // namespace agp
