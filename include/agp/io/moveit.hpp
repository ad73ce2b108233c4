#pragma once
// Import of MoveIt YAML messages as MotionBenchMaker (Chamzas et al., RA-L 2022) and VAMP ship
// them: a moveit_msgs/PlanningScene (obstacles) and a moveit_msgs/MotionPlanRequest (start state
// and joint-space goal).
//
// PlanningScene: world.collision_objects with SolidPrimitive box [x, y, z], sphere [r] and
// cylinder [height, radius]; poses as position [x, y, z] + orientation [x, y, z, w] (lists, as
// in MBM) or the maps ROS writes ({x:, y:, z:} / {x:, y:, z:, w:}). Both pose conventions are
// read: MoveIt 1 files give primitive_poses in the header frame; newer ones (MoveIt >= 1.1,
// ROS 2) add an object `pose` and give primitive_poses relative to it. The world pose of a
// primitive is therefore X_WH * X_HO * X_OP with X_HO = pose (identity when absent). Header
// frames may be "", "world" or a child frame of `fixed_frame_transforms`.
// Unsupported content (meshes, planes, cones, octomaps, attached objects, REMOVE operations) is
// rejected with an error, never dropped silently.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"

namespace agp {

struct MoveItPlanningScene {
  std::string name;
  std::string robot_model_name;
  // One obstacle per primitive: "id", or "id/k" for the k-th of several. ACM entries that let
  // a world object touch a robot link become environment.allowed contacts.
  Environment environment;
  std::map<std::string, double> robot_joint_state;  // robot_state.joint_state (name -> value)
  Iso3 X_W_virtual = Iso3::Identity();  // robot_state.multi_dof_joint_state's first transform
  // Pairs of robot links the allowed_collision_matrix allows to touch (i < j in entry order).
  std::vector<std::pair<std::string, std::string>> allowed_collisions;
};

struct MoveItMotionPlanRequest {
  std::string group_name;
  std::string planner_id;
  std::map<std::string, double> start;  // start_state.joint_state (name -> value)
  std::map<std::string, double> goal;   // goal_constraints[0].joint_constraints (name -> value)
  // Per-joint goal tolerances (tolerance_above, tolerance_below); 0 when absent.
  std::map<std::string, std::pair<double, double>> goal_tolerance;
  double allowed_planning_time = 0.0;  // seconds, 0 if absent
  int num_planning_attempts = 0;
  Vec3 workspace_min = Vec3::Zero();
  Vec3 workspace_max = Vec3::Zero();
};

// Full parse of a PlanningScene YAML file. Errors name the file, line and key.
MoveItPlanningScene load_moveit_planning_scene(const std::string& path);
MoveItPlanningScene parse_moveit_planning_scene(const std::string& yaml_text,
                                                const std::string& source_name);
// The obstacles only.
Environment load_planning_scene(const std::string& path);

MoveItMotionPlanRequest load_motion_plan_request(const std::string& path);
MoveItMotionPlanRequest parse_motion_plan_request(const std::string& yaml_text,
                                                  const std::string& source_name);

}  // namespace agp
