// MoveIt PlanningScene / MotionPlanRequest import: the shipped MotionBenchMaker files against an
// independent reading of the same YAML, the two pose conventions against each other, and every
// rejected input with the file, line and key in the message.

#include "agp/io/moveit.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>

#include "agp/core/error.hpp"

namespace agp {
namespace {

using ::testing::HasSubstr;

const std::string kMbm = std::string(AGP_SOURCE_DIR) + "/data/mbm/bookshelf_tall/";
const std::string kFixtures = std::string(AGP_SOURCE_DIR) + "/tests/io/data/";

const Obstacle* find(const Environment& env, const std::string& name) {
  for (const auto& o : env.obstacles)
    if (o.name == name) return &o;
  return nullptr;
}

// The obstacle's geometry (a default one, with a test failure, when it is missing).
Geometry geometry(const Environment& env, const std::string& name) {
  const Obstacle* o = find(env, name);
  if (o == nullptr) {
    ADD_FAILURE() << "no obstacle " << name;
    return {};
  }
  return o->geometry;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string scene_error(const std::string& text) {
  return error_of([&] { (void)parse_moveit_planning_scene(text, "scene.yaml"); });
}
std::string request_error(const std::string& text) {
  return error_of([&] { (void)parse_motion_plan_request(text, "request.yaml"); });
}

// Every shipped MBM scene, read by the importer and independently with plain yaml-cpp: same
// objects, same shapes, same poses.
TEST(MoveIt, ShippedBookshelfScenesMatchRawYaml) {
  for (int i = 1; i <= 10; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "scene%04d.yaml", i);
    const std::string path = kMbm + name;
    const Environment env = load_planning_scene(path);
    const YAML::Node raw = YAML::LoadFile(path);
    const YAML::Node objs = raw["world"]["collision_objects"];
    ASSERT_EQ(env.obstacles.size(), objs.size()) << path;
    int boxes = 0, cylinders = 0;
    for (const auto& o : objs) {
      const std::string id = o["id"].as<std::string>();
      ASSERT_NE(find(env, id), nullptr) << id;
      const Geometry g = geometry(env, id);
      ASSERT_EQ(o["primitives"].size(), 1u);
      const auto type = o["primitives"][0]["type"].as<std::string>();
      const auto dims = o["primitives"][0]["dimensions"].as<std::vector<double>>();
      if (type == "box") {
        ++boxes;
        EXPECT_EQ(g.type, GeometryType::kBox);
        EXPECT_EQ(g.size, Vec3(dims[0], dims[1], dims[2]));
      } else {
        ++cylinders;
        ASSERT_EQ(type, "cylinder");
        EXPECT_EQ(g.type, GeometryType::kCylinder);
        EXPECT_EQ(g.length, dims[0]);  // [height, radius]
        EXPECT_EQ(g.radius, dims[1]);
      }
      const auto p = o["primitive_poses"][0]["position"].as<std::vector<double>>();
      const auto q = o["primitive_poses"][0]["orientation"].as<std::vector<double>>();  // xyzw
      const Iso3& X = g.X_LG;
      EXPECT_TRUE(X.translation().isApprox(Vec3(p[0], p[1], p[2]), 1e-15)) << id;
      const Quat expected = Quat(q[3], q[0], q[1], q[2]).normalized();
      EXPECT_LT(Quat(X.linear()).angularDistance(expected), 1e-9) << id;
    }
    EXPECT_EQ(boxes, 6) << path;  // four shelves and two sides
    EXPECT_EQ(cylinders, 9) << path;
  }
}

TEST(MoveIt, ShippedSceneNumbersAndMetadata) {
  const MoveItPlanningScene s = load_moveit_planning_scene(kMbm + "scene0001.yaml");
  EXPECT_EQ(s.robot_model_name, "panda");
  const Geometry shelf = geometry(s.environment, "shelf_bottom");
  EXPECT_EQ(shelf.size, Vec3(1.2, 1.0, 0.04));
  EXPECT_NEAR(shelf.X_LG.translation().x(), 0.4876412092940867, 1e-15);
  EXPECT_NEAR(shelf.X_LG.translation().y(), 1.092670818098482, 1e-15);
  // Yaw of the shelf: 2 atan2(z, w) of the file's quaternion.
  const double yaw = 2.0 * std::atan2(0.5307980692936275, 0.8474983242662828);
  const Mat3 R = shelf.X_LG.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), yaw, 1e-12);
  EXPECT_EQ(s.robot_joint_state.size(), 9u);
  EXPECT_EQ(s.robot_joint_state.at("panda_joint4"), 0.0);
  EXPECT_TRUE(s.X_W_virtual.isApprox(Iso3::Identity()));
  // The ACM of scene0001: panda_hand row allows panda_leftfinger (j = 1), link4 (5), link5 (6)..
  ASSERT_FALSE(s.allowed_collisions.empty());
  EXPECT_EQ(s.allowed_collisions.front(),
            std::make_pair(std::string("panda_hand"), std::string("panda_leftfinger")));
}

TEST(MoveIt, ShippedRequests) {
  for (int i = 1; i <= 10; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "request%04d.yaml", i);
    const std::string path = kMbm + name;
    const MoveItMotionPlanRequest r = load_motion_plan_request(path);
    const YAML::Node raw = YAML::LoadFile(path);
    EXPECT_EQ(r.group_name, "panda_arm");
    ASSERT_EQ(r.start.size(), 9u);
    EXPECT_EQ(r.start.at("panda_joint4"), -2.356);
    EXPECT_EQ(r.start.at("panda_finger_joint1"), 0.065);
    const YAML::Node jc = raw["goal_constraints"][0]["joint_constraints"];
    ASSERT_EQ(r.goal.size(), jc.size());
    for (const auto& c : jc)
      EXPECT_EQ(r.goal.at(c["joint_name"].as<std::string>()), c["position"].as<double>());
    EXPECT_EQ(r.allowed_planning_time, 60.0);
    EXPECT_EQ(r.workspace_min, Vec3(-1, -1, -1));
  }
}

// The ROS 2 fixture: object pose in a fixed frame, primitive poses relative to it, map-form
// vectors. Its world poses must equal the compositions computed here by hand.
TEST(MoveIt, ObjectPoseConventionAndFixedFrames) {
  const MoveItPlanningScene s = load_moveit_planning_scene(kFixtures + "moveit_scene_ros2.yaml");
  EXPECT_EQ(s.name, "ros2_style");
  ASSERT_EQ(s.environment.obstacles.size(), 4u);
  const double h = std::sqrt(0.5);
  Iso3 X_WT = Iso3::Identity();
  X_WT.translation() = Vec3(0.5, 0.0, 0.4);
  X_WT.linear() = Quat(h, 0, 0, h).toRotationMatrix();
  Iso3 X_TO = Iso3::Identity();
  X_TO.translation() = Vec3(0.1, 0.2, 0.0);
  X_TO.linear() = Quat(0.9238795325112867, 0, 0, 0.3826834323650898).toRotationMatrix();
  auto expect_pose = [&](const std::string& name, const Vec3& p_OP) {
    Iso3 X_OP = Iso3::Identity();
    X_OP.translation() = p_OP;
    EXPECT_TRUE(geometry(s.environment, name).X_LG.isApprox(X_WT * X_TO * X_OP, 1e-12)) << name;
  };
  expect_pose("tray/0", Vec3(0.0, 0.0, 0.01));
  expect_pose("tray/1", Vec3(0.1, -0.05, 0.07));  // all-zero quaternion read as identity
  expect_pose("tray/2", Vec3(-0.1, 0.05, 0.07));  // orientation absent
  EXPECT_EQ(geometry(s.environment, "tray/1").type, GeometryType::kCylinder);
  EXPECT_EQ(geometry(s.environment, "tray/1").radius, 0.02);
  EXPECT_EQ(geometry(s.environment, "tray/1").length, 0.1);
  EXPECT_EQ(geometry(s.environment, "tray/2").type, GeometryType::kSphere);
  EXPECT_EQ(geometry(s.environment, "tray/2").radius, 0.05);
  const Geometry post = geometry(s.environment, "post");  // numeric type 3 = CYLINDER
  EXPECT_EQ(post.type, GeometryType::kCylinder);
  EXPECT_TRUE(post.X_LG.translation().isApprox(Vec3(-0.3, 0.4, 0.5)));
  EXPECT_EQ(s.robot_joint_state.at("panda_joint2"), -0.2);
  EXPECT_TRUE(s.X_W_virtual.translation().isApprox(Vec3(0, 0, 0.1)));
  ASSERT_EQ(s.allowed_collisions.size(), 2u);
  EXPECT_EQ(s.allowed_collisions[0], std::make_pair(std::string("a"), std::string("b")));
  EXPECT_EQ(s.allowed_collisions[1], std::make_pair(std::string("b"), std::string("c")));
}

// The same obstacle written in both conventions gives the same world pose.
TEST(MoveIt, BothConventionsAgree) {
  const Iso3 X_WO = [] {
    Iso3 X = Iso3::Identity();
    X.translation() = Vec3(0.3, -0.2, 0.7);
    X.linear() = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized())).toRotationMatrix();
    return X;
  }();
  const Iso3 X_OP = [] {
    Iso3 X = Iso3::Identity();
    X.translation() = Vec3(0.05, 0.0, -0.1);
    X.linear() = Quat(Eigen::AngleAxisd(-1.1, Vec3(0, 1, 1).normalized())).toRotationMatrix();
    return X;
  }();
  auto pose_text = [](const Iso3& X) {
    const Quat q(X.linear());
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "{position: [%.17g, %.17g, %.17g], orientation: [%.17g, %.17g, %.17g, %.17g]}",
                  X.translation().x(), X.translation().y(), X.translation().z(), q.x(), q.y(),
                  q.z(), q.w());
    return std::string(buf);
  };
  const std::string relative =
      "world:\n  collision_objects:\n    - id: o\n      pose: " + pose_text(X_WO) +
      "\n      primitives: [{type: box, dimensions: [0.1, 0.2, 0.3]}]\n      primitive_poses: [" +
      pose_text(X_OP) + "]\n";
  const std::string absolute =
      "world:\n  collision_objects:\n    - id: o\n      primitives: [{type: box, dimensions: "
      "[0.1, 0.2, 0.3]}]\n      primitive_poses: [" +
      pose_text(X_WO * X_OP) + "]\n";
  const auto a = parse_moveit_planning_scene(relative, "relative.yaml").environment;
  const auto b = parse_moveit_planning_scene(absolute, "absolute.yaml").environment;
  ASSERT_EQ(a.obstacles.size(), 1u);
  ASSERT_EQ(b.obstacles.size(), 1u);
  EXPECT_TRUE(a.obstacles[0].geometry.X_LG.isApprox(b.obstacles[0].geometry.X_LG, 1e-12));
  EXPECT_TRUE(a.obstacles[0].geometry.X_LG.isApprox(X_WO * X_OP, 1e-12));
}

TEST(MoveIt, NonUnitQuaternionIsNormalised) {
  const auto s = parse_moveit_planning_scene(
      "world: {collision_objects: [{id: o, primitives: [{type: sphere, dimensions: [0.1]}], "
      "primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 2, 2]}]}]}",
      "s.yaml");
  const Mat3 R = s.environment.obstacles[0].geometry.X_LG.linear();
  EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), std::numbers::pi / 2, 1e-12);
}

TEST(MoveIt, SmallRequestFixture) {
  const auto r = load_motion_plan_request(kFixtures + "moveit_request_small.yaml");
  EXPECT_EQ(r.planner_id, "RRTConnect");
  EXPECT_EQ(r.num_planning_attempts, 1);
  EXPECT_EQ(r.allowed_planning_time, 5.0);
  EXPECT_EQ(r.start.size(), 7u);
  EXPECT_EQ(r.goal.at("panda_joint4"), -2.0);
  EXPECT_EQ(r.goal_tolerance.at("panda_joint1"), std::make_pair(0.001, 0.002));
  EXPECT_EQ(r.goal_tolerance.at("panda_joint2"), std::make_pair(0.0, 0.0));
}

const char* kObject =
    "world:\n"
    "  collision_objects:\n"
    "    - id: o\n"
    "      primitives:\n"
    "        - type: box\n"
    "          dimensions: [0.1, 0.2, 0.3]\n"
    "      primitive_poses:\n"
    "        - position: [0, 0, 0]\n"
    "          orientation: [0, 0, 0, 1]\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(MoveIt, SceneErrorsNameFileLineAndKey) {
  // The baseline parses.
  EXPECT_EQ(parse_moveit_planning_scene(kObject, "scene.yaml").environment.obstacles.size(), 1u);
  // A typo in a key: line 7 (1-based), a suggestion, the path.
  std::string e = scene_error(replace(kObject, "primitive_poses", "primitve_poses"));
  EXPECT_THAT(e, HasSubstr("scene.yaml:7:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'primitve_poses'"));
  EXPECT_THAT(e, HasSubstr("did you mean 'primitive_poses'"));
  EXPECT_THAT(e, HasSubstr("world.collision_objects[0].primitve_poses"));

  EXPECT_THAT(scene_error(replace(kObject, "type: box", "type: cone")),
              HasSubstr("primitive type 'cone' is not supported"));
  EXPECT_THAT(scene_error(replace(kObject, "[0.1, 0.2, 0.3]", "[0.1, -0.2, 0.3]")),
              HasSubstr("must be positive, got -0.2"));
  EXPECT_THAT(scene_error(replace(kObject, "[0.1, 0.2, 0.3]", "[0.1, 0.2]")),
              HasSubstr("expected 3 numbers, got 2"));
  EXPECT_THAT(scene_error(replace(kObject, "[0.1, 0.2, 0.3]", "[0.1, .nan, 0.3]")),
              HasSubstr("expected a finite number"));
  EXPECT_THAT(scene_error(replace(kObject, "[0, 0, 0, 1]", "[0, 0, 0, x]")),
              HasSubstr("scene.yaml:9:"));
  EXPECT_THAT(scene_error(replace(kObject, "    - id: o\n",
                                  "    - id: o\n      header: {frame_id: "
                                  "shelf}\n")),
              HasSubstr("unknown frame 'shelf'"));
  EXPECT_THAT(scene_error(replace(kObject, "    - id: o\n", "    - id: o\n      meshes: [{}]\n")),
              HasSubstr("meshes are not supported"));
  EXPECT_THAT(scene_error(replace(kObject, "    - id: o\n", "    - id: o\n      operation: 1\n")),
              HasSubstr("only ADD"));
  EXPECT_THAT(scene_error(replace(kObject,
                                  "        - position: [0, 0, 0]\n          orientation: "
                                  "[0, 0, 0, 1]\n",
                                  "        []\n")),
              HasSubstr("has 0 poses for 1 primitives"));
  EXPECT_THAT(scene_error(std::string(kObject) + "    - id: o\n"),
              HasSubstr("collision object 'o' appears twice"));
  EXPECT_THAT(scene_error("world: {collision_objects: [{id: o}]}\nworld: {}\n"),
              HasSubstr("duplicate key 'world'"));
  EXPECT_THAT(scene_error("world: [\n"), HasSubstr("YAML syntax error"));
  EXPECT_THAT(scene_error("- 1\n- 2\n"), HasSubstr("expected a map"));
  EXPECT_THAT(scene_error("robot_state: {attached_collision_objects: [{object: {id: x}}]}"),
              HasSubstr("attached collision objects are not imported"));
  EXPECT_THAT(scene_error("world: {octomap: {octomap: {data: [1, 2]}}}"),
              HasSubstr("octomaps are not supported"));
  EXPECT_THAT(error_of([] { (void)load_planning_scene(kFixtures + "does_not_exist.yaml"); }),
              HasSubstr("does_not_exist.yaml: cannot open file"));
}

TEST(MoveIt, RequestErrors) {
  const std::string ok =
      "group_name: arm\n"
      "goal_constraints:\n"
      "  - joint_constraints:\n"
      "      - {joint_name: j1, position: 0.5}\n";
  EXPECT_EQ(parse_motion_plan_request(ok, "request.yaml").goal.at("j1"), 0.5);
  EXPECT_THAT(request_error("group_name: arm\n"),
              HasSubstr("missing required key 'goal_constraints'"));
  EXPECT_THAT(request_error(ok + "  - joint_constraints: [{joint_name: j1, position: 0.1}]\n"),
              HasSubstr("exactly one joint-space goal"));
  EXPECT_THAT(request_error(ok + "      - {joint_name: j1, position: 0.7}\n"),
              HasSubstr("joint 'j1' is constrained twice"));
  EXPECT_THAT(request_error(replace(ok, "position: 0.5", "position: .inf")),
              HasSubstr("request.yaml:4:"));
  EXPECT_THAT(request_error(ok + "    position_constraints: [{link_name: hand}]\n"),
              HasSubstr("only joint-space goals are supported"));
  EXPECT_THAT(request_error(ok + "path_constraints: {joint_constraints: [{joint_name: j1}]}\n"),
              HasSubstr("path constraints are not supported"));
  EXPECT_THAT(request_error(ok + "start_state: {joint_state: {name: [a, b], position: [1]}}\n"),
              HasSubstr("has 1 positions for 2 names"));
  EXPECT_THAT(request_error(ok + "start_state: {joint_state: {name: [a, a], position: [1, 2]}}\n"),
              HasSubstr("joint 'a' appears twice"));
  EXPECT_THAT(request_error(ok + "planer_id: RRT\n"), HasSubstr("did you mean 'planner_id'"));
  EXPECT_THAT(request_error(ok + "max_velocity_scaling_factor: 2\n"),
              HasSubstr("must be in [0, 1], got 2"));
}

}  // namespace
}  // namespace agp
