// SRDF: the Panda's groups, states, disabled pairs and end effector; malformed files rejected
// with the file, line and element named.

#include "agp/io/srdf.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "agp/core/error.hpp"
#include "agp/io/urdf.hpp"

namespace agp {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kPandaUrdf = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";
const std::string kPandaSrdf = std::string(AGP_SOURCE_DIR) + "/data/panda/panda.srdf";

const Model& panda() {
  static const Model m = load_urdf(kPandaUrdf);
  return m;
}

TEST(Srdf, Panda) {
  const Srdf s = load_srdf(kPandaSrdf, panda());
  EXPECT_EQ(s.robot_name, "panda");
  const SrdfGroup* arm = s.find_group("panda_arm");
  ASSERT_NE(arm, nullptr);
  // The chain panda_link0 -> panda_link8 holds joints 1..7 and the fixed joint8.
  EXPECT_THAT(arm->joints,
              ElementsAre("panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                          "panda_joint5", "panda_joint6", "panda_joint7", "panda_joint8"));
  const SrdfGroup* both = s.find_group("panda_arm_hand");
  ASSERT_NE(both, nullptr);
  EXPECT_EQ(both->joints.size(), 8u + 3u);  // + hand joint, two finger joints (fixed here)
  const Group g = make_srdf_group(panda(), s, "panda_arm");
  EXPECT_EQ(g.joints.size(), 7u);
  EXPECT_EQ(g.nq, 7);
  EXPECT_EQ(panda().link(g.end_effector.link).name, "panda_link8");
  EXPECT_EQ(g.end_effector.name, "hand");

  const SrdfGroupState* ready = s.find_group_state("panda_arm", "ready");
  ASSERT_NE(ready, nullptr);
  ASSERT_EQ(ready->values.size(), 7u);
  EXPECT_EQ(ready->values[3].first, "panda_joint4");
  EXPECT_DOUBLE_EQ(ready->values[3].second[0], -2.356);
  // Finger states name joints that are fixed in the spherized URDF: kept without values.
  const SrdfGroupState* open = s.find_group_state("hand", "open");
  ASSERT_NE(open, nullptr);
  EXPECT_TRUE(open->values.empty());

  EXPECT_EQ(s.disabled_collisions.size(), 34u);
  EXPECT_EQ(s.disabled_collisions[0].link1, "panda_link0");
  EXPECT_EQ(s.disabled_collisions[0].reason, "Adjacent");
  const auto pairs = disabled_collision_pairs(panda(), s);
  EXPECT_EQ(pairs.size(), 34u);
  for (const auto& [a, b] : pairs) EXPECT_LT(a, b);
  ASSERT_EQ(s.end_effectors.size(), 1u);
  EXPECT_EQ(s.end_effectors[0].parent_group, "panda_arm");
}

std::string error_of(const std::string& srdf) {
  try {
    load_srdf_string(srdf, "bad.srdf", panda());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Srdf, Malformed) {
  EXPECT_THAT(
      error_of(
          "<robot name=\"p\">\n<disable_collisions link1=\"panda_link0\" link2=\"nope\"/></robot>"),
      HasSubstr(
          "bad.srdf:2: disable_collisions 'panda_link0'/'nope': link 'nope' is not in model"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group name=\"g\"><joint name=\"jx\"/></group></robot>"),
              HasSubstr("bad.srdf:1: group 'g': joint 'jx' is not in model 'panda'"));
  EXPECT_THAT(
      error_of("<robot name=\"p\"><group name=\"g\"><chain base_link=\"panda_link5\" "
               "tip_link=\"panda_link2\"/></group></robot>"),
      HasSubstr("chain base_link 'panda_link5' is not an ancestor of tip_link 'panda_link2'"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group name=\"g\"><group name=\"h\"/></group></robot>"),
              HasSubstr("group 'h' is not defined"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group name=\"g\"><group name=\"h\"/></group>"
                       "<group name=\"h\"><group name=\"g\"/></group></robot>"),
              HasSubstr("includes itself"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group name=\"g\"/><group name=\"g\"/></robot>"),
              HasSubstr("group 'g' defined twice"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group_state name=\"s\" group=\"none\"/></robot>"),
              HasSubstr("group 'none' is not defined"));
  EXPECT_THAT(
      error_of("<robot name=\"p\"><group name=\"g\"><joint name=\"panda_joint1\"/></group>"
               "<group_state name=\"s\" group=\"g\"><joint name=\"panda_joint1\" value=\"1 2\"/>"
               "</group_state></robot>"),
      HasSubstr("joint 'panda_joint1' takes 1 value(s), got 2"));
  EXPECT_THAT(
      error_of("<robot name=\"p\"><group name=\"g\"><joint name=\"panda_joint1\"/></group>"
               "<group_state name=\"s\" group=\"g\"><joint name=\"panda_joint1\" value=\"nan\"/>"
               "</group_state></robot>"),
      HasSubstr("value is not finite"));
  EXPECT_THAT(error_of("<robot name=\"p\"><end_effector name=\"e\" group=\"g\" "
                       "parent_link=\"panda_link8\"/></robot>"),
              HasSubstr("end_effector 'e': group 'g' is not defined"));
  EXPECT_THAT(error_of("<robot name=\"p\"><group name=\"g\">"), HasSubstr("malformed XML"));
  EXPECT_THROW(load_srdf("/nonexistent.srdf", panda()), Error);
}

TEST(Srdf, HumanWithBallJointsResolvesRevoluteNames) {
  UrdfOptions o;
  o.merge_ball_joints = true;
  const Model m =
      load_urdf(std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf", o);
  const Srdf s = load_srdf_string(
      "<robot name=\"h\"><group name=\"arm\"><chain base_link=\"T8\" "
      "tip_link=\"RightHand\"/></group>"
      "<group name=\"shoulder\"><joint name=\"jRightShoulder_rotx\"/><joint "
      "name=\"jRightShoulder_roty\"/></group>"
      "<group_state name=\"up\" group=\"shoulder\"><joint name=\"jRightShoulder_rotz\" "
      "value=\"0.5\"/></group_state>"
      "</robot>",
      "h.srdf", m);
  EXPECT_THAT(s.find_group("shoulder")->joints, ElementsAre("jRightShoulder"));
  const Group g = make_srdf_group(m, s, "arm");
  EXPECT_EQ(g.joints.size(), 6u);
  EXPECT_EQ(g.nv, 8);
}

}  // namespace
}  // namespace agp
