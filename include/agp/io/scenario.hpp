#pragma once
// Scenario files (YAML, docs/scenarios.md): a robot (URDF, SRDF, base pose, group, end effector,
// held posture, attached object), obstacles, and a task generator that says how start, goal and
// obstacle poses vary from task to task, so that N consecutive tasks are reproduced exactly
// from a seed. MoveIt PlanningScene / MotionPlanRequest YAML are imported by agp/io/moveit.hpp.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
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
  Environment environment;  // obstacles for this task
};

struct TaskGeneratorSpec;  // defined in scenario.cpp's companion header, opaque here

struct Scenario {
  std::string name;
  std::string source;  // path of the file
  Model model;
  Group group;  // includes the end effector and the held posture
  Environment environment;  // obstacles at their nominal poses
  std::optional<AttachedObject> attached;
  CollisionSettings collision;
  std::uint64_t default_seed = 0;
  // Opaque description of how tasks vary (see scenario.cpp); shared so Scenario stays copyable.
  std::shared_ptr<const TaskGeneratorSpec> generator;
};

// Loads and validates a scenario; paths inside are relative to the file. Errors name the file
// and the key.
Scenario load_scenario(const std::string& path);

// Task `index` of the sequence drawn with `seed`: depends only on (scenario, seed, index), so
// any task can be regenerated alone, bit for bit.
Task make_task(const Scenario& scenario, std::uint64_t seed, int index);

}  // namespace agp
