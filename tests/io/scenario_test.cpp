// Scenario files and the task generator: the shipped scenarios load and give valid tasks
// (checked against a second checker and, when built, the FCL oracle on the exact primitives),
// task sequences are reproduced bit for bit from a seed, every query kind and obstacle motion
// does what docs/scenarios.md says (verified by recomputing it from the task), and bad files
// fail with the file, line and key.

#include "agp/io/scenario.hpp"
#include "agp/core/types.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/io/moveit.hpp"
#include "agp/io/scenario_spec.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/kinematics.hpp"
#ifdef AGP_HAVE_FCL
// The adapter's include directory is adapters/ (CMakeLists.txt); its header sits one level down.
#if __has_include("agp_fcl/fcl_checker.hpp")
#include "agp_fcl/fcl_checker.hpp"
#else
#include "fcl/agp_fcl/fcl_checker.hpp"
#endif
#endif

namespace agp {
namespace {

using ::testing::HasSubstr;

const std::string kSource = AGP_SOURCE_DIR;
const std::string kScenarios = kSource + "/scenarios/";
// Inline scenarios are "located" in tests/io/data so that their relative paths resolve there.
const std::string kInline = kSource + "/tests/io/data/inline.yaml";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string parse_error(const std::string& text) {
  return error_of([&] { (void)parse_scenario(text, kInline); });
}

// Every byte of a task that a planner sees: configurations, targets and obstacles.
std::string task_bytes(const Task& t) {
  std::string out;
  auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  auto put_vec = [&](const VecX& v) {
    const auto n = static_cast<std::size_t>(v.size());
    put(&n, sizeof n);
    put(v.data(), n * sizeof(double));
  };
  auto put_iso = [&](const Iso3& X) { put(X.matrix().data(), 16 * sizeof(double)); };
  put(&t.index, sizeof t.index);
  put(&t.problem, sizeof t.problem);
  put_vec(t.start);
  put_vec(t.goal);
  for (const auto* target : {&t.start_target, &t.goal_target}) {
    const char has = target->has_value() ? 1 : 0;
    put(&has, 1);
    if (*target) put_iso(**target);
  }
  for (const Obstacle& o : t.environment.obstacles) {
    out += o.name;
    out += '\0';
    put(&o.geometry.type, sizeof o.geometry.type);
    put(o.geometry.size.data(), 3 * sizeof(double));
    put(&o.geometry.radius, sizeof(double));
    put(&o.geometry.length, sizeof(double));
    put_iso(o.geometry.X_LG);
  }
  for (const auto& a : t.environment.allowed) out += a.obstacle + '\0' + a.link + '\0';
  return out;
}

const Obstacle& obstacle(const Environment& env, const std::string& name) {
  for (const auto& o : env.obstacles)
    if (o.name == name) return o;
  ADD_FAILURE() << "no obstacle " << name;
  return env.obstacles.front();
}

// A scenario's tasks checked by an independent checker (and FCL): start and goal within the
// limits and free.
void expect_tasks_valid(const Scenario& s, const std::vector<Task>& tasks) {
  CollisionChecker checker(s.model, s.group, s.collision, s.disabled_collisions);
  checker.set_attached(s.attached);
#ifdef AGP_HAVE_FCL
  FclChecker fcl(checker);
#endif
  const ConfigSpace space(s.model, s.group);
  for (const Task& t : tasks) {
    ASSERT_EQ(t.start.size(), s.group.nq);
    ASSERT_EQ(t.goal.size(), s.group.nq);
    EXPECT_TRUE(space.within_limits(as_config(t.start))) << "task " << t.index;
    EXPECT_TRUE(space.within_limits(as_config(t.goal))) << "task " << t.index;
    checker.set_environment(t.environment);
    EXPECT_TRUE(checker.is_valid(as_config(t.start))) << "task " << t.index;
    EXPECT_TRUE(checker.is_valid(as_config(t.goal))) << "task " << t.index;
#ifdef AGP_HAVE_FCL
    fcl.set_environment(t.environment);
    EXPECT_FALSE(fcl.in_collision(as_config(t.start))) << "task " << t.index;
    EXPECT_FALSE(fcl.in_collision(as_config(t.goal))) << "task " << t.index;
#endif
  }
}

// ------------------------------------------------------------------------- shipped scenarios

TEST(Scenario, HumanoidBookshelfLoads) {
  const Scenario s = load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  EXPECT_EQ(s.name, "humanoid_bookshelf");
  EXPECT_EQ(s.group.name, "right_arm");
  EXPECT_EQ(s.group.nq, 8);
  EXPECT_EQ(s.model.link(s.group.end_effector.link).name, "RightHand");
  EXPECT_GE(s.environment.obstacles.size(), 20u);
  int boxes = 0;
  for (const auto& o : s.environment.obstacles) boxes += o.geometry.type == GeometryType::kBox;
  EXPECT_GE(boxes, 20);
  EXPECT_EQ(s.task_count, 200);
  EXPECT_EQ(s.default_seed, 1u);
  // The base pose and the held posture: pelvis at 0.94 m, left arm down.
  EXPECT_NEAR(base_pose(s.model).translation().z(), 0.94, 1e-12);
  const int left = *s.model.find_joint("jLeftShoulder_rotx");
  EXPECT_EQ(s.group.fixed_posture[s.model.joint(left).q_index], -1.35);
  // The shelf is at reachable distance: its front 26 cm ahead of the pelvis.
  EXPECT_NEAR(obstacle(s.environment, "board_2").geometry.X_LG.translation().x(), 0.26 + 0.16,
              1e-12);
}

TEST(Scenario, HumanoidBookshelfTasksAreValidAndSomeGoalsAreInsideTheShelf) {
  const Scenario s = load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  TaskGenerator gen(s);
  const auto tasks = gen.make_range(s.default_seed, 0, 40);
  expect_tasks_valid(s, tasks);
  Data data(s.model);
  int inside = 0;
  for (const Task& t : tasks) {
    if (!t.goal_target) continue;
    // The IK reached the target, and the target is between the boards, behind the front edge,
    // in the frame of the shelf as it stands in this task (recovered from the board's pose).
    const Iso3 X_WT = end_effector_pose(s.model, s.group, as_config(t.goal), data);
    EXPECT_LT((X_WT.translation() - t.goal_target->translation()).norm(), 2e-3) << t.index;
    Iso3 X_FB = Iso3::Identity();
    X_FB.translation() = Vec3(0.16, 0.0, 1.05);
    const Iso3 X_WF = obstacle(t.environment, "board_2").geometry.X_LG * X_FB.inverse();
    const Vec3 p_F = X_WF.inverse() * t.goal_target->translation();
    EXPECT_GE(p_F.x(), 0.03 - 1e-9);
    EXPECT_LE(p_F.x(), 0.10 + 1e-9);
    EXPECT_GE(p_F.y(), -0.15 - 1e-9);
    EXPECT_LE(p_F.y(), 0.15 + 1e-9);
    const bool lower = p_F.z() >= 1.15 - 1e-9 && p_F.z() <= 1.25 + 1e-9;
    const bool upper = p_F.z() >= 1.45 - 1e-9 && p_F.z() <= 1.55 + 1e-9;
    EXPECT_TRUE(lower || upper) << p_F.transpose();
    ++inside;
  }
  EXPECT_GE(inside, 10);  // 4/5 of the goals on average
  EXPECT_LT(inside, 40);  // and some free goals in front of the shelf
}

TEST(Scenario, BallScenarioIsTheSameBodyAsTheRevoluteOne) {
  const Scenario rev = load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  const Scenario ball = load_scenario(kScenarios + "humanoid_bookshelf_ball.yaml");
  EXPECT_EQ(ball.group.nq, 9);  // clavicle 1 + shoulder quaternion 4 + elbow 2 + wrist 2
  EXPECT_EQ(ball.environment.obstacles.size(), rev.environment.obstacles.size());
  // The start, given by revolute joint names in both files, puts the wrist at the same place.
  const auto& rs = rev.generator->start.config;
  const auto& bs = ball.generator->start.config;
  Data dr(rev.model), db(ball.model);
  const Iso3 Xr = end_effector_pose(rev.model, rev.group, as_config(rs), dr);
  const Iso3 Xb = end_effector_pose(ball.model, ball.group, as_config(bs), db);
  EXPECT_TRUE(Xr.isApprox(Xb, 1e-9));
  const auto tasks = TaskGenerator(ball).make_range(ball.default_seed, 0, 15);
  expect_tasks_valid(ball, tasks);
}

TEST(Scenario, PandaTasksAreTheShippedMotionBenchMakerProblems) {
  const Scenario s = load_scenario(kScenarios + "panda_bookshelf_tall.yaml");
  EXPECT_EQ(s.group.name, "panda_arm");
  EXPECT_EQ(s.group.nq, 7);
  EXPECT_FALSE(s.disabled_collisions.empty());
  EXPECT_EQ(s.task_count, 10);
  TaskGenerator gen(s);
  const auto tasks = gen.make_range(s.default_seed, 0, 12);  // 10 and 11 wrap to 0 and 1
  expect_tasks_valid(s, tasks);
  for (const Task& t : tasks) {
    const int p = t.index % 10;
    EXPECT_EQ(t.problem, p);
    char name[64];
    std::snprintf(name, sizeof name, "/data/mbm/bookshelf_tall/request%04d.yaml", p + 1);
    const YAML::Node raw = YAML::LoadFile(kSource + name);
    const auto start = raw["start_state"]["joint_state"]["position"].as<std::vector<double>>();
    for (int j = 0; j < 7; ++j) EXPECT_EQ(t.start[j], start[static_cast<std::size_t>(j)]);
    for (const auto& c : raw["goal_constraints"][0]["joint_constraints"]) {
      const int j = std::stoi(c["joint_name"].as<std::string>().substr(11)) - 1;  // panda_jointN
      EXPECT_EQ(t.goal[j], c["position"].as<double>());
    }
    std::snprintf(name, sizeof name, "/data/mbm/bookshelf_tall/scene%04d.yaml", p + 1);
    const Environment env = load_planning_scene(kSource + name);
    ASSERT_EQ(env.obstacles.size(), t.environment.obstacles.size());
    for (std::size_t k = 0; k < env.obstacles.size(); ++k) {
      EXPECT_EQ(env.obstacles[k].name, t.environment.obstacles[k].name);
      EXPECT_TRUE(
          env.obstacles[k].geometry.X_LG.isApprox(t.environment.obstacles[k].geometry.X_LG));
    }
  }
}

// ------------------------------------------------------------------------- determinism

TEST(Scenario, SameSeedSameTasksBitForBit) {
  const Scenario s = load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  std::vector<std::string> a, b;
  {
    TaskGenerator g(s);
    for (int i = 0; i < 25; ++i) a.push_back(task_bytes(g.make(7, i)));
  }
  {
    // A second generator, drawing the same tasks in another order.
    TaskGenerator g(s);
    b.resize(25);
    for (int i = 24; i >= 0; --i) b[static_cast<std::size_t>(i)] = task_bytes(g.make(7, i));
  }
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i]) << "task " << i;
  // A task regenerated alone by the free function, and from a reloaded scenario.
  const Scenario again = load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  EXPECT_TRUE(task_bytes(make_task(again, 7, 13)) == a[13]);
  // Another seed gives other tasks; consecutive tasks differ.
  TaskGenerator g(s);
  int same = 0;
  for (int i = 0; i < 25; ++i) same += task_bytes(g.make(8, i)) == a[static_cast<std::size_t>(i)];
  EXPECT_EQ(same, 0);
  EXPECT_FALSE(a[0] == a[1]);
}

// ------------------------------------------------------------------------- inline scenarios
// The Panda (spheres, 7 joints) keeps these fast. Paths are relative to tests/io/data.

const std::string kPandaRobot =
    "robot:\n"
    "  urdf: ../../../data/panda/panda_spherized.urdf\n"
    "  srdf: ../../../data/panda/panda.srdf\n"
    "  group: {srdf_group: panda_arm}\n"
    "  end_effector: {link: panda_grasptarget}\n";

std::string panda(const std::string& rest) {
  return kPandaRobot + rest;
}

const std::string kReadyTask =
    "tasks:\n"
    "  count: 5\n"
    "  start: {kind: named, state: ready}\n"
    "  goal: {kind: named, state: extended}\n";

TEST(Scenario, ConfigurationsByNameByArrayAndNamedStatesAgree) {
  const Scenario s = parse_scenario(
      panda("tasks:\n"
            "  start:\n"
            "    kind: config\n"
            "    values: {panda_joint1: 0, panda_joint2: -0.785, panda_joint3: 0,\n"
            "             panda_joint4: -2.356, panda_joint5: 0, panda_joint6: 1.571,\n"
            "             panda_joint7: 0.785}\n"
            "  goal: {kind: config, values: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}\n"),
      kInline);
  EXPECT_EQ(s.generator->start.config, s.generator->goal.config);
  const Scenario n = parse_scenario(panda(kReadyTask), kInline);
  EXPECT_EQ(n.generator->start.config, s.generator->start.config);
  EXPECT_EQ(n.generator->goal.config[3], 0.0);  // 'extended'
  EXPECT_EQ(n.task_count, 5);
  EXPECT_EQ(n.name, "inline");  // the file's stem when no name is given
}

TEST(Scenario, ObstacleMotionsStayInTheirRangesAndMoveFramesRigidly) {
  const Scenario s = parse_scenario(
      panda("frames:\n"
            "  table: {position: [0.6, 0.0, 0.0], rpy: [0, 0, 0.3]}\n"
            "obstacles:\n"
            "  - {name: top, frame: table, box: [0.4, 0.6, 0.02], pose: {position: [0, 0, 0.3]}}\n"
            "  - {name: leg, frame: table, cylinder: {radius: 0.02, length: 0.29},\n"
            "     pose: {position: [0.15, 0.25, 0.145]}}\n"
            "  - {name: ball, sphere: {radius: 0.05}, pose: {position: [0.3, -0.5, 0.8]}}\n"
            "  - {name: can, capsule: {radius: 0.03, length: 0.1},\n"
            "     pose: {position: [0.3, 0.5, 0.8], quaternion: {w: 2, x: 0, y: 0, z: 0}}}\n" +
            kReadyTask +
            "  obstacle_motion:\n"
            "    - frame: table\n"
            "      translation: {x: [-0.1, 0.1], y: [0.0, 0.2]}\n"
            "      yaw: [-0.5, 0.5]\n"
            "    - obstacles: [ball, can]\n"
            "      translation: {z: [-0.2, 0.0]}\n"
            "      yaw: [1.0, 1.0]\n"
            "      pivot: [0.3, 0.0, 0.8]\n"),
      kInline);
  EXPECT_NEAR(Quat(obstacle(s.environment, "can").geometry.X_LG.linear()).w(), 1.0, 1e-15);
  TaskGenerator gen(s);
  const Iso3 X_WT0 = s.generator->frames[0].X_WF;
  Iso3 X_TT = Iso3::Identity();
  X_TT.translation() = Vec3(0, 0, 0.3);
  double min_dx = 1, max_dx = -1;
  for (int i = 0; i < 60; ++i) {
    const Task t = gen.make(3, i);
    // The table frame recovered from its top; the leg keeps its place in it.
    const Iso3 X_WT = obstacle(t.environment, "top").geometry.X_LG * X_TT.inverse();
    Iso3 X_TL = Iso3::Identity();
    X_TL.translation() = Vec3(0.15, 0.25, 0.145);
    EXPECT_TRUE(obstacle(t.environment, "leg").geometry.X_LG.isApprox(X_WT * X_TL, 1e-12));
    // Rotation about world z only, within the yaw range; the origin moved within the box
    // (the pivot is the frame's origin).
    const Mat3 R = X_WT0.linear().transpose() * X_WT.linear();
    EXPECT_NEAR(R(2, 2), 1.0, 1e-12);
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    EXPECT_LE(std::abs(yaw), 0.5 + 1e-12);
    const Vec3 d = X_WT.translation() - X_WT0.translation();
    EXPECT_LE(std::abs(d.x()), 0.1 + 1e-12);
    EXPECT_GE(d.y(), -1e-12);
    EXPECT_LE(d.y(), 0.2 + 1e-12);
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
    min_dx = std::min(min_dx, d.x());
    max_dx = std::max(max_dx, d.x());
    // Ball and can: turned by exactly 1 rad about the vertical through the pivot, then lowered
    // by the same amount.
    const Vec3 pb = obstacle(t.environment, "ball").geometry.X_LG.translation();
    const Vec3 pc = obstacle(t.environment, "can").geometry.X_LG.translation();
    const Mat3 Rz = Eigen::AngleAxisd(1.0, Vec3::UnitZ()).toRotationMatrix();
    const double dz = pb.z() - 0.8;
    EXPECT_TRUE(pb.isApprox(Vec3(0.3, 0, 0.8) + Rz * Vec3(0, -0.5, 0) + Vec3(0, 0, dz), 1e-12));
    EXPECT_TRUE(pc.isApprox(Vec3(0.3, 0, 0.8) + Rz * Vec3(0, 0.5, 0) + Vec3(0, 0, dz), 1e-12));
    EXPECT_GE(dz, -0.2 - 1e-12);
    EXPECT_LE(dz, 1e-12);
  }
  EXPECT_LT(min_dx, -0.05);  // the draws cover the range
  EXPECT_GT(max_dx, 0.05);
}

// A box that sweeps through the ready posture: without keep_free some tasks put it on the
// start (the generator refuses them), with keep_free every start is clear.
const std::string kSweepingBox =
    "obstacles:\n"
    "  - {name: block, box: [0.1, 0.1, 0.1], pose: {position: [0.3, 0.0, 0.6]}}\n"
    "tasks:\n"
    "  start: {kind: named, state: ready}\n"
    "  goal: {kind: random_free}\n"
    "  obstacle_motion:\n"
    "    - obstacles: [block]\n"
    "      translation: {x: [-0.2, 0.2], y: [-0.2, 0.2], z: [-0.3, 0.3]}\n";

TEST(Scenario, KeepFreeRedrawsObstaclesOffTheStart) {
  const Scenario loose = parse_scenario(panda(kSweepingBox), kInline);
  TaskGenerator g1(loose);
  int refused = 0;
  std::string message;
  for (int i = 0; i < 40; ++i) {
    try {
      (void)g1.make(1, i);
    } catch (const Error& e) {
      ++refused;
      message = e.what();
    }
  }
  ASSERT_GT(refused, 0);
  EXPECT_THAT(message, HasSubstr("the start (tasks.start, named) is in collision"));
  EXPECT_THAT(message, HasSubstr("'block'"));
  EXPECT_THAT(message, HasSubstr("keep_free"));

  const Scenario kept = parse_scenario(panda(kSweepingBox + "      keep_free: [start]\n"), kInline);
  TaskGenerator g2(kept);
  const auto tasks = g2.make_range(1, 0, 40);
  expect_tasks_valid(kept, tasks);
}

TEST(Scenario, RandomFreeInARegionAndEeTargetsWithOrientation) {
  const Scenario s = parse_scenario(
      panda(
          "frames:\n"
          "  shelf: {position: [0.5, 0.0, 0.4], rpy: [0, 0, 0.2]}\n"
          "obstacles:\n"
          "  - {name: board, frame: shelf, box: [0.3, 0.6, 0.02], pose: {position: [0.1, 0, 0]}}\n"
          "tasks:\n"
          "  start:\n"
          "    kind: random_free\n"
          "    ee_region: {min: [0.3, -0.3, 0.5], max: [0.6, 0.3, 0.8]}\n"
          "  goal:\n"
          "    kind: ee_target\n"
          "    frame: shelf\n"
          "    position: {min: [0.0, -0.1, 0.1], max: [0.1, 0.1, 0.2]}\n"
          "    orientation: {rpy: [3.141592653589793, 0, 0]}\n"
          "    orientation_tolerance: 0.3\n"
          "  obstacle_motion:\n"
          "    - {frame: shelf, translation: {x: [-0.05, 0.05]}, yaw: [-0.1, 0.1]}\n"),
      kInline);
  TaskGenerator gen(s);
  const auto tasks = gen.make_range(5, 0, 20);
  expect_tasks_valid(s, tasks);
  Data data(s.model);
  const Quat R_FT(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()));
  double largest_turn = 0.0;
  for (const Task& t : tasks) {
    const Iso3 X_start = end_effector_pose(s.model, s.group, as_config(t.start), data);
    const Box3 region{Vec3(0.3, -0.3, 0.5), Vec3(0.6, 0.3, 0.8)};
    EXPECT_TRUE(region.contains(X_start.translation()));
    EXPECT_FALSE(t.start_target.has_value());
    ASSERT_TRUE(t.goal_target.has_value());
    const Iso3 X_goal = end_effector_pose(s.model, s.group, as_config(t.goal), data);
    EXPECT_LT((X_goal.translation() - t.goal_target->translation()).norm(), 1.5e-3);
    EXPECT_LT(Quat(X_goal.linear()).angularDistance(Quat(t.goal_target->linear())), 2e-2);
    // The target in the shelf frame of the task (recovered from the board).
    Iso3 X_FB = Iso3::Identity();
    X_FB.translation() = Vec3(0.1, 0, 0);
    const Iso3 X_WF = obstacle(t.environment, "board").geometry.X_LG * X_FB.inverse();
    const Iso3 X_FT = X_WF.inverse() * *t.goal_target;
    const Box3 box{Vec3(0.0, -0.1, 0.1), Vec3(0.1, 0.1, 0.2)};
    EXPECT_TRUE(box.contains(X_FT.translation(), 1e-9));
    const double turn = Quat(X_FT.linear()).angularDistance(R_FT);
    EXPECT_LE(turn, 0.3 + 1e-9);
    largest_turn = std::max(largest_turn, turn);
  }
  EXPECT_GT(largest_turn, 0.1);  // the tolerance cone is used
}

TEST(Scenario, PreviousGoalChainsTasks) {
  const Scenario s = parse_scenario(panda("tasks:\n"
                                          "  start:\n"
                                          "    kind: previous_goal\n"
                                          "    first: {kind: named, state: ready}\n"
                                          "  goal: {kind: random_free}\n"),
                                    kInline);
  TaskGenerator gen(s);
  const auto tasks = gen.make_range(11, 0, 8);
  EXPECT_EQ(tasks[0].start, s.generator->start.first->config);
  for (std::size_t i = 1; i < tasks.size(); ++i) EXPECT_EQ(tasks[i].start, tasks[i - 1].goal);
  // Random access (a fresh generator, task 6 first) gives the same task.
  EXPECT_TRUE(task_bytes(make_task(s, 11, 6)) == task_bytes(tasks[6]));
}

TEST(Scenario, ChoiceDrawsEveryOptionByWeight) {
  const Scenario s = parse_scenario(panda("tasks:\n"
                                          "  start: {kind: named, state: ready}\n"
                                          "  goal:\n"
                                          "    kind: choice\n"
                                          "    weights: [3, 1]\n"
                                          "    options:\n"
                                          "      - {kind: named, state: extended}\n"
                                          "      - {kind: named, state: transport}\n"),
                                    kInline);
  TaskGenerator gen(s);
  int extended = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) extended += gen.make(2, i).goal[3] == 0.0;
  // 150 expected; the seed is fixed, the bound is 5 standard deviations wide.
  EXPECT_GT(extended, 120);
  EXPECT_LT(extended, 180);
}

TEST(Scenario, AttachedObjectAndTouchLinks) {
  const Scenario s = parse_scenario(
      panda("  attached:\n"
            "    name: book\n"
            "    link: panda_hand\n"
            "    box: [0.03, 0.15, 0.2]\n"
            "    pose: {position: [0, 0, 0.2]}\n"
            "    touch_links: [panda_leftfinger, panda_rightfinger]\n"
            "obstacles:\n"
            "  - {name: floor, box: [2, 2, 0.02], pose: {position: [0, 0, -0.011]},\n"
            "     touch_links: [panda_link0]}\n" +
            kReadyTask),
      kInline);
  ASSERT_TRUE(s.attached.has_value());
  EXPECT_EQ(s.attached->name, "book");
  EXPECT_EQ(s.model.link(s.attached->link).name, "panda_hand");
  EXPECT_EQ(s.attached->geometry.type, GeometryType::kBox);
  EXPECT_EQ(s.attached->geometry.size, Vec3(0.03, 0.15, 0.2));
  EXPECT_EQ(s.attached->touch_links.size(), 2u);
  ASSERT_EQ(s.environment.allowed.size(), 1u);
  EXPECT_EQ(s.environment.allowed[0].obstacle, "floor");
  EXPECT_EQ(s.environment.allowed[0].link, "panda_link0");
  const auto tasks = make_tasks(s, 0, 2);
  EXPECT_EQ(tasks[0].environment.allowed.size(), 1u);
  expect_tasks_valid(s, tasks);
}

TEST(Scenario, MoveItImportsAsObstaclesAndRequestFile) {
  const Scenario s =
      parse_scenario(panda("obstacles:\n"
                           "  - moveit_scene: ../../../data/mbm/bookshelf_tall/scene0002.yaml\n"
                           "    prefix: mbm_\n"
                           "tasks:\n"
                           "  start: {kind: moveit_request, file: "
                           "../../../data/mbm/bookshelf_tall/request0002.yaml}\n"
                           "  goal: {kind: moveit_request, file: "
                           "../../../data/mbm/bookshelf_tall/request0002.yaml}\n"),
                     kInline);
  EXPECT_EQ(s.environment.obstacles.size(), 15u);
  EXPECT_EQ(s.environment.obstacles.front().name.rfind("mbm_", 0), 0u);
  const MoveItMotionPlanRequest r =
      load_motion_plan_request(kSource + "/data/mbm/bookshelf_tall/request0002.yaml");
  const Task t = make_task(s, 0, 0);
  for (int j = 0; j < 7; ++j)
    EXPECT_EQ(t.goal[j], r.goal.at("panda_joint" + std::to_string(j + 1)));
  EXPECT_EQ(t.start[3], -2.356);
}

// ------------------------------------------------------------------------- thesis scenarios
// Thesis 2.4's scenarios (a)-(c) written as scenario files (tests/io/data/thesis_*.yaml, the
// examples of docs/scenarios.md): each loads and draws valid tasks with its defining property.

TEST(Scenario, ThesisScenariosAreExpressible) {
  const std::string dir = kSource + "/tests/io/data/";
  {
    const Scenario a = load_scenario(dir + "thesis_a.yaml");
    const auto tasks = make_tasks(a, 1, 10);
    expect_tasks_valid(a, tasks);
    for (const Task& t : tasks) {
      EXPECT_EQ(t.start, tasks[0].start);  // same query, obstacles moving
      EXPECT_EQ(t.goal, tasks[0].goal);
    }
    EXPECT_FALSE(
        obstacle(tasks[0].environment, "ball_1")
            .geometry.X_LG.isApprox(obstacle(tasks[1].environment, "ball_1").geometry.X_LG));
  }
  {
    const Scenario b = load_scenario(dir + "thesis_b.yaml");
    const auto tasks = make_tasks(b, 1, 10);
    expect_tasks_valid(b, tasks);
    Data data(b.model);
    for (const Task& t : tasks) {  // the wall is the plane y = -0.42: start outside, goal inside
      EXPECT_LT(end_effector_pose(b.model, b.group, as_config(t.start), data).translation().y(),
                -0.42);
      EXPECT_GT(end_effector_pose(b.model, b.group, as_config(t.goal), data).translation().y(),
                -0.42);
    }
    EXPECT_TRUE(obstacle(tasks[0].environment, "wall_below")
                    .geometry.X_LG.isApprox(
                        obstacle(tasks[9].environment, "wall_below").geometry.X_LG));  // static
  }
  {
    const Scenario c = load_scenario(dir + "thesis_c.yaml");
    ASSERT_TRUE(c.attached.has_value());
    const auto tasks = make_tasks(c, 1, 10);
    expect_tasks_valid(c, tasks);
    for (std::size_t i = 1; i < tasks.size(); ++i) EXPECT_EQ(tasks[i].start, tasks[i - 1].goal);
    for (const Task& t : tasks) EXPECT_TRUE(t.goal_target.has_value());
  }
}

// ------------------------------------------------------------------------- errors

// The `agp:` map keeps the scene's tuned AGP settings as KEY=VALUE texts, in file order;
// a value that is not a number is refused with the file, line and key.
TEST(Scenario, AgpSettingsOfTheScene) {
  const Scenario s =
      parse_scenario(panda(kReadyTask + "agp:\n  max_distance: 8\n  h2: 2.5\n"), kInline);
  EXPECT_EQ(s.agp_settings, (std::vector<std::string>{"max_distance=8", "h2=2.5"}));
  EXPECT_TRUE(parse_scenario(panda(kReadyTask), kInline).agp_settings.empty());
  const std::string e = parse_error(panda(kReadyTask + "agp:\n  max_distance: far\n"));
  EXPECT_THAT(e, HasSubstr("inline.yaml:"));
  EXPECT_THAT(e, HasSubstr("agp.max_distance"));
  EXPECT_THAT(e, HasSubstr("expected a number, got 'far'"));
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  // A typo: file, line (1-based), key path and a suggestion.
  std::string e = parse_error(
      "robot:\n"
      "  urdf: ../../../data/human_gazebo/humanSubject01_48dof.urdf\n"
      "  group:\n"
      "    chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotz}\n"
      "  fixed_postur: {}\n");
  EXPECT_THAT(e, HasSubstr("inline.yaml:5:3: key 'robot.fixed_postur': unknown key"));
  EXPECT_THAT(e, HasSubstr("did you mean 'fixed_posture'"));
  // An unknown joint in the chain, with a suggestion.
  e = parse_error(
      "robot:\n"
      "  urdf: ../../../data/human_gazebo/humanSubject01_48dof.urdf\n"
      "  group:\n"
      "    chain: {first_joint: jRightC7Shoulder_rotx, last_joint: jRightWrist_rotzz}\n");
  EXPECT_THAT(e, HasSubstr("inline.yaml:4:"));
  EXPECT_THAT(e, HasSubstr("key 'robot.group.chain.last_joint'"));
  EXPECT_THAT(e, HasSubstr("did you mean 'jRightWrist_rotz'"));

  EXPECT_THAT(parse_error("robot:\n  urdf: nowhere.urdf\n"), HasSubstr("key 'robot.urdf'"));
  EXPECT_THAT(parse_error("robot:\n  urdf: nowhere.urdf\n"), HasSubstr("nowhere.urdf"));
  EXPECT_THAT(parse_error(kPandaRobot), HasSubstr("missing required key 'tasks'"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: named, state: redy}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("did you mean 'ready'"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: confg, values: []}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("unknown kind 'confg'"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: config, values: [0, 0, 0]}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("has 7 coordinates, got 3 values"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: config, values: {panda_joint4: 1.0}}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("outside its limits"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: config, values: {panda_joint9: 1.0}}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("no joint 'panda_joint9'"));
  EXPECT_THAT(
      parse_error(panda("tasks:\n  start: {kind: config, values: [0, 0, 0, -1, 0, 1, .inf]}\n"
                        "  goal: {kind: named, state: ready}\n")),
      HasSubstr("expected a finite number"));
  EXPECT_THAT(parse_error(panda(kReadyTask + "  goal: {kind: named, state: ready}\n")),
              HasSubstr("duplicate key 'goal'"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: previous_goal, first: {kind: named, "
                                "state: ready}}\n  goal: {kind: previous_goal}\n")),
              HasSubstr("only for the start"));
  EXPECT_THAT(parse_error(panda("tasks:\n  start: {kind: moveit_request}\n"
                                "  goal: {kind: named, state: ready}\n")),
              HasSubstr("needs 'tasks.problems'"));
  // Geometry and poses.
  auto obstacle_error = [&](const std::string& o) {
    return parse_error(panda("obstacles:\n  - " + o + "\n" + kReadyTask));
  };
  EXPECT_THAT(obstacle_error("{name: b, box: [0.1, 0, 0.1]}"), HasSubstr("must be positive"));
  EXPECT_THAT(obstacle_error("{name: b, box: [0.1, 0.1, 0.1], sphere: {radius: 1}}"),
              HasSubstr("give only one of 'box' and 'sphere'"));
  EXPECT_THAT(obstacle_error("{name: b}"), HasSubstr("expected one of: 'box'"));
  EXPECT_THAT(obstacle_error("{name: b, sphere: {radius: 0.1}, pose: {quaternion: {w: 0, x: 0, "
                             "y: 0, z: 0}}}"),
              HasSubstr("zero norm"));
  EXPECT_THAT(obstacle_error("{name: b, sphere: {radius: 0.1}, pose: {quaternion: [1, 0, 0, 0]}}"),
              HasSubstr("ambiguous"));
  EXPECT_THAT(obstacle_error("{name: b, sphere: {radius: 0.1}, pose: {rpy: [0, 0, 0], "
                             "quaternion: {w: 1, x: 0, y: 0, z: 0}}}"),
              HasSubstr("either 'rpy' or 'quaternion'"));
  EXPECT_THAT(obstacle_error("{name: b, frame: shelf, sphere: {radius: 0.1}}"),
              HasSubstr("no frame 'shelf'"));
  EXPECT_THAT(obstacle_error("{name: b, sphere: {radius: 0.1}, touch_links: [panda_link11]}"),
              HasSubstr("did you mean 'panda_link1'"));
  EXPECT_THAT(parse_error(panda("obstacles:\n  - {name: b, sphere: {radius: 0.1}}\n"
                                "  - {name: b, sphere: {radius: 0.2}}\n" +
                                kReadyTask)),
              HasSubstr("obstacle 'b' defined twice"));
  // Motions.
  auto motion_error = [&](const std::string& m,
                          const std::string& start = "{kind: named, state: ready}") {
    return parse_error(panda(
        "obstacles:\n  - {name: b, sphere: {radius: 0.1}}\n"
        "tasks:\n  start: " +
        start + "\n  goal: {kind: named, state: ready}\n  obstacle_motion:\n    - " + m + "\n"));
  };
  EXPECT_THAT(motion_error("{obstacles: [b], translation: {x: [0.1, -0.1]}}"),
              HasSubstr("lower > upper"));
  EXPECT_THAT(motion_error("{obstacles: [c]}"), HasSubstr("no obstacle 'c'"));
  EXPECT_THAT(motion_error("{obstacles: [b], keep_free: [middle]}"),
              HasSubstr("expected 'start' or 'goal'"));
  EXPECT_THAT(motion_error("{obstacles: [b], keep_free: [start]}", "{kind: random_free}"),
              HasSubstr("drawn free already"));
  EXPECT_THAT(motion_error("{obstacles: [b], translaton: {x: [0, 1]}}"),
              HasSubstr("did you mean 'translation'"));
  // Ranges of the collision settings.
  EXPECT_THAT(parse_error(panda("collision: {edge_resolution: -1}\n" + kReadyTask)),
              HasSubstr("key 'collision.edge_resolution': must be positive, got -1"));
  EXPECT_THAT(parse_error(panda("seed: -3\n" + kReadyTask)), HasSubstr("non-negative integer"));
}

TEST(Scenario, GenerationFailuresAreClearErrors) {
  // A target out of reach (3 m away): the error names the task, key and kind, and does not hang.
  const Scenario far = parse_scenario(
      panda("tasks:\n"
            "  start: {kind: named, state: ready}\n"
            "  goal: {kind: ee_target, position: [3, 0, 0.5], max_attempts: 3, ik_restarts: 2}\n"),
      kInline);
  const std::string e = error_of([&] { (void)make_task(far, 0, 4); });
  EXPECT_THAT(e, HasSubstr("task 4: tasks.goal (ee_target)"));
  EXPECT_THAT(e, HasSubstr("3 not reached"));
  // A tool region out of reach.
  const Scenario none = parse_scenario(
      panda("tasks:\n"
            "  start: {kind: random_free, ee_region: {min: [5, 5, 5], max: [6, 6, 6]},\n"
            "          max_attempts: 50}\n"
            "  goal: {kind: named, state: ready}\n"),
      kInline);
  EXPECT_THAT(error_of([&] { (void)make_task(none, 0, 0); }),
              HasSubstr("task 0: tasks.start (random_free): no collision-free configuration in 50 "
                        "draws (0 with the tool in ee_region"));
  EXPECT_THAT(error_of([&] { (void)make_task(none, 0, -1); }), HasSubstr("must be >= 0"));
  // An obstacle swallowing the robot's base: every configuration is in collision.
  const Scenario cage = parse_scenario(
      panda("obstacles:\n  - {name: cage, sphere: {radius: 2.0}, pose: {position: [0, 0, 0.5]}}\n" +
            kReadyTask),
      kInline);
  EXPECT_THAT(error_of([&] { (void)make_task(cage, 0, 0); }),
              HasSubstr("every configuration is in collision"));
}

}  // namespace
}  // namespace agp
