// MoveIt PlanningScene / MotionPlanRequest YAML import (see agp/io/moveit.hpp). Every field of
// the ROS messages is known here: the ones that matter are read, the cosmetic ones (colours,
// padding, stamps) are accepted and ignored, and the ones that would change the problem but are
// not supported (meshes, Cartesian goals, path constraints, ...) are rejected by name.

#include "agp/io/moveit.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "agp/core/error.hpp"
#include "scenario_yaml.hpp"

namespace agp {

using io_detail::YNode;

namespace {

// An all-zero quaternion is what an unset ROS message holds; MoveIt reads it as the identity
// (with a warning), so we do too. Any other quaternion is normalised.
Quat ros_quaternion(const YNode& n) {
  double x = 0, y = 0, z = 0, w = 0;
  if (n.is_seq()) {
    const auto v = n.as_doubles(4);  // geometry_msgs order: x, y, z, w
    x = v[0];
    y = v[1];
    z = v[2];
    w = v[3];
  } else {
    n.allow_keys({"x", "y", "z", "w"});
    x = n.get_double("x", 0.0);
    y = n.get_double("y", 0.0);
    z = n.get_double("z", 0.0);
    w = n.get_double("w", 0.0);
  }
  if (x == 0.0 && y == 0.0 && z == 0.0 && w == 0.0) return Quat::Identity();
  return io_detail::normalized_quaternion(n, w, x, y, z);
}

Vec3 ros_vector3(const YNode& n) {
  if (n.is_seq()) return n.as_vec3();
  n.allow_keys({"x", "y", "z"});
  return Vec3(n.get_double("x", 0.0), n.get_double("y", 0.0), n.get_double("z", 0.0));
}

Iso3 ros_pose(const YNode& n) {  // geometry_msgs/Pose
  n.allow_keys({"position", "orientation"});
  Iso3 X = Iso3::Identity();
  if (n.has("position")) X.translation() = ros_vector3(n.child("position"));
  if (n.has("orientation")) X.linear() = ros_quaternion(n.child("orientation")).toRotationMatrix();
  return X;
}

Iso3 ros_transform(const YNode& n) {  // geometry_msgs/Transform
  n.allow_keys({"translation", "rotation"});
  Iso3 X = Iso3::Identity();
  if (n.has("translation")) X.translation() = ros_vector3(n.child("translation"));
  if (n.has("rotation")) X.linear() = ros_quaternion(n.child("rotation")).toRotationMatrix();
  return X;
}

std::string header_frame(const YNode& parent) {  // std_msgs/Header
  if (!parent.has("header")) return {};
  const YNode h = parent.child("header");
  h.allow_keys({"seq", "stamp", "frame_id"});
  return h.get_string("frame_id", "");
}

bool is_world_frame(const std::string& f) {
  return f.empty() || f == "world" || f == "/world";
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Fails if `key` holds a non-empty sequence: content we do not support must not vanish.
void reject_nonempty(const YNode& parent, const std::string& key, const std::string& why) {
  if (!parent.has(key)) return;
  const YNode c = parent.child(key);
  if (c.is_seq() && c.size() == 0) return;
  if (c.is_map() && c.keys().empty()) return;
  c.fail(why);
}

// Frames a header may name: the world and the fixed_frame_transforms children.
struct Frames {
  std::vector<std::pair<std::string, Iso3>> fixed;
  Iso3 lookup(const YNode& where, const std::string& frame) const {
    if (is_world_frame(frame)) return Iso3::Identity();
    for (const auto& [name, X] : fixed)
      if (name == frame) return X;
    where.fail("unknown frame '" + frame +
               "' (known: world and the fixed_frame_transforms children; frames of robot links "
               "are not supported)");
  }
};

std::map<std::string, double> read_joint_state(const YNode& n) {  // sensor_msgs/JointState
  n.allow_keys({"header", "name", "position", "velocity", "effort"});
  std::map<std::string, double> out;
  if (!n.has("name")) return out;
  const auto names = n.child("name").as_strings();
  std::vector<double> pos;
  if (n.has("position")) pos = n.child("position").as_doubles();
  if (pos.empty() && names.empty()) return out;
  if (pos.size() != names.size()) {
    std::ostringstream os;
    os << "has " << pos.size() << " positions for " << names.size() << " names";
    n.child("position").fail(os.str());
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!out.emplace(names[i], pos[i]).second)
      n.child("name").at(i).fail("joint '" + names[i] + "' appears twice");
  }
  return out;
}

// moveit_msgs/RobotState. Returns the joint state; fills the virtual joint's transform.
std::map<std::string, double> read_robot_state(const YNode& n, Iso3* X_W_virtual) {
  n.allow_keys({"joint_state", "multi_dof_joint_state", "attached_collision_objects", "is_diff"});
  reject_nonempty(n, "attached_collision_objects",
                  "attached collision objects are not imported; declare the held object as "
                  "robot.attached in the scenario file");
  if (n.has("is_diff")) (void)n.child("is_diff").as_bool();
  std::map<std::string, double> joints;
  if (n.has("joint_state")) joints = read_joint_state(n.child("joint_state"));
  if (n.has("multi_dof_joint_state")) {
    const YNode m = n.child("multi_dof_joint_state");
    m.allow_keys({"header", "joint_names", "transforms", "twist", "wrench"});
    std::size_t names = m.has("joint_names") ? m.child("joint_names").as_strings().size() : 0;
    if (m.has("transforms")) {
      const YNode t = m.child("transforms");
      if (t.size() != names) {
        std::ostringstream os;
        os << "has " << t.size() << " transforms for " << names << " joint_names";
        t.fail(os.str());
      }
      if (t.size() > 0 && X_W_virtual != nullptr) *X_W_virtual = ros_transform(t.at(0));
      for (std::size_t i = 1; i < t.size(); ++i) (void)ros_transform(t.at(i));
    }
  }
  return joints;
}

void add_primitive(Environment& env, const YNode& prim, const std::string& name, const Iso3& X_WP) {
  prim.allow_keys({"type", "dimensions", "polygon"});
  const YNode type_node = prim.required("type");
  std::string type = lower(type_node.as_string());
  // shape_msgs/SolidPrimitive constants: BOX=1, SPHERE=2, CYLINDER=3, CONE=4, PRISM=5.
  if (type == "1") type = "box";
  if (type == "2") type = "sphere";
  if (type == "3") type = "cylinder";
  if (type == "4") type = "cone";
  if (type == "5") type = "prism";
  const YNode dims = prim.required("dimensions");
  auto positive_dims = [&](std::size_t n) {
    const auto d = dims.as_doubles(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(d[i] > 0.0)) {
        std::ostringstream os;
        os << "dimension " << i << " of " << type << " must be positive, got " << d[i];
        dims.fail(os.str());
      }
    }
    return d;
  };
  if (type == "box") {
    const auto d = positive_dims(3);
    env.add_box(name, Vec3(d[0], d[1], d[2]), X_WP);
  } else if (type == "sphere") {
    const auto d = positive_dims(1);
    env.add_sphere(name, d[0], X_WP);
  } else if (type == "cylinder") {
    const auto d = positive_dims(2);  // [height, radius]
    env.add_cylinder(name, d[1], d[0], X_WP);
  } else {
    type_node.fail("primitive type '" + type_node.as_string() +
                   "' is not supported (box, sphere and cylinder are)");
  }
}

void read_collision_object(const YNode& o, const Frames& frames, std::vector<std::string>& ids,
                           Environment& env) {
  o.allow_keys({"header", "pose", "id", "type", "primitives", "primitive_poses", "meshes",
                "mesh_poses", "planes", "plane_poses", "subframe_names", "subframe_poses",
                "operation"});
  const YNode id_node = o.required("id");
  const std::string id = id_node.as_string();
  if (id.empty()) id_node.fail("collision object id is empty");
  if (std::find(ids.begin(), ids.end(), id) != ids.end())
    id_node.fail("collision object '" + id + "' appears twice");
  ids.push_back(id);
  if (o.has("operation")) {
    const YNode op = o.child("operation");
    const std::string s = lower(op.as_string());
    // ADD = 0, REMOVE = 1, APPEND = 2, MOVE = 3; a whole scene only adds.
    if (!(s == "0" || s == "add" || s == "2" || s == "append"))
      op.fail("operation '" + op.as_string() + "' is not supported in a scene file (only ADD)");
  }
  reject_nonempty(o, "meshes", "meshes are not supported (primitives only)");
  reject_nonempty(o, "planes", "planes are not supported (primitives only)");
  if (o.has("type")) o.child("type").allow_keys({"key", "db"});

  const Iso3 X_WH = frames.lookup(o, header_frame(o));
  const Iso3 X_HO = o.has("pose") ? ros_pose(o.child("pose")) : Iso3::Identity();
  if (!o.has("primitives")) return;
  const YNode prims = o.child("primitives");
  const std::size_t n = prims.size();
  if (n == 0) return;
  if (!o.has("primitive_poses")) o.fail("has primitives but no primitive_poses");
  const YNode poses = o.child("primitive_poses");
  if (poses.size() != n) {
    std::ostringstream os;
    os << "has " << poses.size() << " poses for " << n << " primitives";
    poses.fail(os.str());
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::string name = n == 1 ? id : id + "/" + std::to_string(k);
    add_primitive(env, prims.at(k), name, X_WH * X_HO * ros_pose(poses.at(k)));
  }
}

// ACM entries between a world object and a robot link become allowed contacts of the
// environment (every primitive of the object); pairs of robot links are kept as names.
void read_acm(const YNode& acm, const std::vector<std::string>& ids, MoveItPlanningScene& scene) {
  acm.allow_keys({"entry_names", "entry_values", "default_entry_names", "default_entry_values"});
  if (!acm.has("entry_names")) return;
  const auto names = acm.child("entry_names").as_strings();
  if (!acm.has("entry_values")) return;
  const YNode rows = acm.child("entry_values");
  if (rows.size() != names.size()) {
    std::ostringstream os;
    os << "has " << rows.size() << " rows for " << names.size() << " entry_names";
    rows.fail(os.str());
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const YNode row0 = rows.at(i);
    // Either a plain list of booleans or the message form {enabled: [...]}.
    const YNode row =
        row0.is_map() ? (row0.allow_keys({"enabled"}), row0.required("enabled")) : rows.at(i);
    if (row.size() != names.size()) {
      std::ostringstream os;
      os << "has " << row.size() << " entries, expected " << names.size();
      row.fail(os.str());
    }
    for (std::size_t j = 0; j < names.size(); ++j) {
      const bool allowed = row.at(j).as_bool();
      if (j <= i || !allowed) continue;
      const bool obj_i = std::find(ids.begin(), ids.end(), names[i]) != ids.end();
      const bool obj_j = std::find(ids.begin(), ids.end(), names[j]) != ids.end();
      if (!obj_i && !obj_j) {
        scene.allowed_collisions.emplace_back(names[i], names[j]);
      } else if (obj_i != obj_j) {
        const std::string& id = obj_i ? names[i] : names[j];
        const std::string& link = obj_i ? names[j] : names[i];
        for (const auto& o : scene.environment.obstacles)
          if (o.name == id || o.name.rfind(id + "/", 0) == 0)
            scene.environment.allowed.push_back({o.name, link});
      }
    }
  }
}

MoveItPlanningScene read_scene(const YNode& root) {
  root.allow_keys({"name", "robot_state", "robot_model_name", "fixed_frame_transforms",
                   "allowed_collision_matrix", "link_padding", "link_scale", "object_colors",
                   "world", "is_diff"});
  MoveItPlanningScene scene;
  scene.name = root.get_string("name", "");
  scene.robot_model_name = root.get_string("robot_model_name", "");
  if (root.has("is_diff")) (void)root.child("is_diff").as_bool();
  if (root.has("robot_state"))
    scene.robot_joint_state = read_robot_state(root.child("robot_state"), &scene.X_W_virtual);

  Frames frames;
  if (root.has("fixed_frame_transforms")) {
    const YNode ft = root.child("fixed_frame_transforms");
    for (std::size_t i = 0; i < ft.size(); ++i) {
      const YNode t = ft.at(i);
      t.allow_keys({"header", "child_frame_id", "transform"});
      const std::string child = t.required("child_frame_id").as_string();
      const Iso3 X_WP = frames.lookup(t, header_frame(t));
      const Iso3 X_PC = t.has("transform") ? ros_transform(t.child("transform")) : Iso3::Identity();
      if (is_world_frame(child)) {
        // MBM lists the world itself (identity); anything else would move the world.
        if (!(X_WP * X_PC).isApprox(Iso3::Identity(), 1e-9))
          t.fail("the transform of the world frame must be the identity");
        continue;
      }
      frames.fixed.emplace_back(child, X_WP * X_PC);
    }
  }
  std::vector<std::string> ids;
  if (root.has("world")) {
    const YNode world = root.child("world");
    world.allow_keys({"collision_objects", "octomap"});
    if (world.has("octomap")) {
      const YNode om = world.child("octomap");
      om.allow_keys({"header", "origin", "octomap"});
      if (om.has("octomap")) {
        const YNode inner = om.child("octomap");
        inner.allow_keys({"header", "binary", "id", "resolution", "data"});
        reject_nonempty(inner, "data", "octomaps are not supported (primitives only)");
      }
    }
    if (world.has("collision_objects")) {
      const YNode objs = world.child("collision_objects");
      for (std::size_t i = 0; i < objs.size(); ++i)
        read_collision_object(objs.at(i), frames, ids, scene.environment);
    }
  }
  if (root.has("allowed_collision_matrix"))
    read_acm(root.child("allowed_collision_matrix"), ids, scene);
  return scene;
}

void reject_constraints(const YNode& c, const std::string& what) {  // moveit_msgs/Constraints
  c.allow_keys({"name", "joint_constraints", "position_constraints", "orientation_constraints",
                "visibility_constraints"});
  for (const char* key : {"joint_constraints", "position_constraints", "orientation_constraints",
                          "visibility_constraints"})
    reject_nonempty(c, key, what + " are not supported");
}

MoveItMotionPlanRequest read_request(const YNode& root) {
  root.allow_keys({"workspace_parameters", "start_state", "goal_constraints", "path_constraints",
                   "trajectory_constraints", "reference_trajectories", "pipeline_id", "planner_id",
                   "group_name", "num_planning_attempts", "allowed_planning_time",
                   "max_velocity_scaling_factor", "max_acceleration_scaling_factor",
                   "cartesian_speed_end_effector_link", "cartesian_speed_limited_link",
                   "max_cartesian_speed"});
  MoveItMotionPlanRequest req;
  req.group_name = root.get_string("group_name", "");
  req.planner_id = root.get_string("planner_id", "");
  if (root.has("allowed_planning_time"))
    req.allowed_planning_time = root.child("allowed_planning_time").as_non_negative();
  if (root.has("num_planning_attempts"))
    req.num_planning_attempts = root.child("num_planning_attempts").as_int_in(0, 1 << 30);
  for (const char* k : {"max_velocity_scaling_factor", "max_acceleration_scaling_factor"})
    if (root.has(k)) (void)root.child(k).as_double_in(0.0, 1.0);
  if (root.has("workspace_parameters")) {
    const YNode w = root.child("workspace_parameters");
    w.allow_keys({"header", "min_corner", "max_corner"});
    if (w.has("min_corner")) req.workspace_min = ros_vector3(w.child("min_corner"));
    if (w.has("max_corner")) req.workspace_max = ros_vector3(w.child("max_corner"));
  }
  if (root.has("start_state")) req.start = read_robot_state(root.child("start_state"), nullptr);
  if (root.has("path_constraints"))
    reject_constraints(root.child("path_constraints"), "path constraints");
  if (root.has("trajectory_constraints")) {
    const YNode t = root.child("trajectory_constraints");
    t.allow_keys({"constraints"});
    reject_nonempty(t, "constraints", "trajectory constraints are not supported");
  }
  reject_nonempty(root, "reference_trajectories", "reference trajectories are not supported");

  const YNode goals = root.required("goal_constraints");
  if (goals.size() != 1) {
    std::ostringstream os;
    os << "has " << goals.size() << " entries; exactly one joint-space goal is supported";
    goals.fail(os.str());
  }
  const YNode g = goals.at(0);
  g.allow_keys({"name", "joint_constraints", "position_constraints", "orientation_constraints",
                "visibility_constraints"});
  for (const char* key :
       {"position_constraints", "orientation_constraints", "visibility_constraints"})
    reject_nonempty(g, key, "only joint-space goals are supported");
  const YNode jc = g.required("joint_constraints");
  if (jc.size() == 0) jc.fail("the goal has no joint constraints");
  for (std::size_t i = 0; i < jc.size(); ++i) {
    const YNode c = jc.at(i);
    c.allow_keys({"joint_name", "position", "tolerance_above", "tolerance_below", "weight"});
    const std::string name = c.required("joint_name").as_string();
    const double value = c.required("position").as_double();
    const double above =
        c.has("tolerance_above") ? c.child("tolerance_above").as_non_negative() : 0;
    const double below =
        c.has("tolerance_below") ? c.child("tolerance_below").as_non_negative() : 0;
    if (c.has("weight")) (void)c.child("weight").as_double();
    if (!req.goal.emplace(name, value).second) c.fail("joint '" + name + "' is constrained twice");
    req.goal_tolerance.emplace(name, std::make_pair(above, below));
  }
  return req;
}

}  // namespace

MoveItPlanningScene load_moveit_planning_scene(const std::string& path) {
  return read_scene(io_detail::load_yaml_file(path));
}

MoveItPlanningScene parse_moveit_planning_scene(const std::string& yaml_text,
                                                const std::string& source_name) {
  return read_scene(io_detail::parse_yaml_string(yaml_text, source_name));
}

Environment load_planning_scene(const std::string& path) {
  return load_moveit_planning_scene(path).environment;
}

MoveItMotionPlanRequest load_motion_plan_request(const std::string& path) {
  return read_request(io_detail::load_yaml_file(path));
}

MoveItMotionPlanRequest parse_motion_plan_request(const std::string& yaml_text,
                                                  const std::string& source_name) {
  return read_request(io_detail::parse_yaml_string(yaml_text, source_name));
}

}  // namespace agp
