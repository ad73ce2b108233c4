// Planning groups of the two real models: the expected joints, conversions between group and
// full configurations, held postures and the moving links (checked against FK: exactly those
// links move when the group configuration changes).

#include "agp/model/group.hpp"
#include "agp/core/types.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/humanoid.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {
namespace {

using ::testing::HasSubstr;

const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

ConfigSpan span(VecX& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

const Model& human() {
  static const Model m = load_urdf(kHuman);
  return m;
}
const Model& human_ball() {
  static const Model m = [] {
    UrdfOptions o;
    o.merge_ball_joints = true;
    return load_urdf(kHuman, o);
  }();
  return m;
}

std::vector<std::string> joint_names(const Model& m, const Group& g) {
  std::vector<std::string> out;
  for (const int k : g.joints) out.push_back(m.joint(k).name);
  return out;
}

TEST(Group, HumanRightArmRevolute) {
  const Group g = make_humanoid_group(human(), "right_arm");
  EXPECT_THAT(
      joint_names(human(), g),
      ::testing::ElementsAre("jRightC7Shoulder_rotx", "jRightShoulder_rotx", "jRightShoulder_roty",
                             "jRightShoulder_rotz", "jRightElbow_roty", "jRightElbow_rotz",
                             "jRightWrist_rotx", "jRightWrist_rotz"));
  EXPECT_EQ(g.nq, 8);
  EXPECT_EQ(g.nv, 8);
  EXPECT_EQ(human().link(g.end_effector.link).name, "RightHand");
  for (std::size_t i = 0; i < g.joints.size(); ++i) EXPECT_EQ(g.q_offsets[i], static_cast<int>(i));
}

TEST(Group, HumanRightArmBall) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");
  EXPECT_THAT(joint_names(m, g),
              ::testing::ElementsAre("jRightC7Shoulder_rotx", "jRightShoulder", "jRightElbow_roty",
                                     "jRightElbow_rotz", "jRightWrist_rotx", "jRightWrist_rotz"));
  std::vector<JointType> types;
  for (const int k : g.joints) types.push_back(m.joint(k).type);
  EXPECT_THAT(types, ::testing::ElementsAre(JointType::kRevolute, JointType::kBall,
                                            JointType::kRevolute, JointType::kRevolute,
                                            JointType::kRevolute, JointType::kRevolute));
  EXPECT_EQ(g.nq, 1 + 4 + 4);
  EXPECT_EQ(g.nv, 8);
  EXPECT_THAT(g.q_offsets, ::testing::ElementsAre(0, 1, 5, 6, 7, 8));
}

TEST(Group, HumanRightArmTorso) {
  const Group g = make_humanoid_group(human(), "right_arm_torso");
  EXPECT_EQ(g.joints.size(), 17u);
  const auto names = joint_names(human(), g);
  for (const char* n :
       {"jL5S1_rotx", "jL5S1_roty", "jL4L3_rotx", "jL4L3_roty", "jL1T12_rotx", "jL1T12_roty",
        "jT9T8_rotx", "jT9T8_roty", "jT9T8_rotz", "jRightWrist_rotz"})
    EXPECT_THAT(names, ::testing::Contains(n));
  const Group gb = make_humanoid_group(human_ball(), "right_arm_torso");
  EXPECT_EQ(gb.joints.size(), 13u);  // 2+2+2 spine, T9T8 ball, C7, shoulder ball, 2+2
  EXPECT_EQ(gb.nv, 17);
}

TEST(Group, UnknownHumanoidGroupListsKnown) {
  try {
    make_humanoid_group(human(), "tail");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("right_arm_torso"));
  }
}

TEST(Group, PandaChain) {
  const Model m = load_urdf(kPanda);
  const Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  EXPECT_EQ(g.joints.size(), 7u);
  EXPECT_EQ(g.nq, 7);
}

TEST(Group, ChainErrors) {
  EXPECT_THAT(
      [] {
        try {
          make_chain_group(human(), "g", "jLeftShoulder_rotx", "jRightWrist_rotz");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("'jLeftShoulder_rotx' is not on the path"));
  EXPECT_THROW(make_chain_group(human(), "g", "nope", "jRightWrist_rotz"), Error);
  EXPECT_THROW(make_group(human(), "g", {}), Error);
  EXPECT_THROW(make_group(human(), "g", {"jRightHandCOM"}), Error);  // only a fixed joint
}

TEST(Group, FullRoundTripAndHeldPosture) {
  const Model& m = human_ball();
  Group g = make_humanoid_group(m, "right_arm");
  set_fixed_posture(m, g, {{"jLeftElbow_rotz", {-1.0}}, {"jRightHip", {0.98, 0.05, -0.15, 0.1}}});
  const ConfigSpace cs(m, g);
  Rng rng(1);
  VecX qg(g.nq), back(g.nq), full(m.nq());
  cs.sample_uniform(rng, span(qg));
  g.to_full(m, as_config(qg), full);
  g.from_full(m, full, span(back));
  EXPECT_EQ(qg, back);
  EXPECT_DOUBLE_EQ(full[m.joint(*m.find_joint("jLeftElbow_rotz")).q_index], -1.0);
  const int hip = m.joint(*m.find_joint("jRightHip")).q_index;
  EXPECT_NEAR(Vec4(full[hip], full[hip + 1], full[hip + 2], full[hip + 3]).norm(), 1.0, 1e-12);
  // Errors name the joint and the value.
  try {
    set_fixed_posture(m, g, {{"jLeftElbow_rotz", {1.0}}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'jLeftElbow_rotz' value 1 outside its limits"));
  }
  EXPECT_THROW(set_fixed_posture(m, g, {{"jRightHandCOM", {0.0}}}), Error);
  EXPECT_THROW(set_fixed_posture(m, g, {{"jRightHip", {1.0}}}), Error);
  EXPECT_THROW(set_fixed_posture(m, g, {{"jRightHip", {0.9, 0.1, 0.2, 0.3}}}),
               Error);  // swing y > 0.26
  EXPECT_THROW(set_fixed_posture(m, g, {{"nope", {1.0}}}), Error);
  VecX wrong(3);
  EXPECT_THROW(g.to_full(m, as_config(wrong), full), Error);
}

TEST(Group, MergedComponentPostureMatchesRevoluteModel) {
  const Model& mb = human_ball();
  const Model& mr = human();
  Group gb = make_humanoid_group(mb, "right_arm");
  Group gr = make_humanoid_group(mr, "right_arm");
  const std::vector<std::pair<std::string, std::vector<double>>> posture = {
      {"jLeftShoulder_rotx", {0.4}},
      {"jLeftShoulder_roty", {-0.3}},
      {"jLeftShoulder_rotz", {-0.7}}};
  set_fixed_posture(mb, gb, posture);
  set_fixed_posture(mr, gr, posture);
  Data db(mb), dr(mr);
  VecX zb = VecX::Zero(gb.nq);
  zb[1] = 1.0;  // identity quaternion for the shoulder ball
  group_forward_kinematics(mb, gb, as_config(zb), db);
  group_forward_kinematics(mr, gr, as_config(VecX::Zero(gr.nq).eval()), dr);
  const int kb = *mb.find_link("LeftHand");
  const int kr = *mr.find_link("LeftHand");
  EXPECT_TRUE(
      db.X_WL[static_cast<std::size_t>(kb)].isApprox(dr.X_WL[static_cast<std::size_t>(kr)], 1e-12));
}

TEST(Group, MovingLinksAreExactlyThoseThatMove) {
  for (const Model* m : {&human(), &human_ball()}) {
    const Group g = make_humanoid_group(*m, "right_arm_torso");
    const std::vector<int> moving = moving_links(*m, g);
    const ConfigSpace cs(*m, g);
    Data a(*m), b(*m);
    Rng rng(9);
    VecX qa(g.nq), qb(g.nq);
    std::vector<char> moved(static_cast<std::size_t>(m->num_links()), 0);
    for (int s = 0; s < 20; ++s) {
      cs.sample_uniform(rng, span(qa));
      cs.sample_uniform(rng, span(qb));
      group_forward_kinematics(*m, g, as_config(qa), a);
      group_forward_kinematics(*m, g, as_config(qb), b);
      for (int k = 0; k < m->num_links(); ++k)
        if (!a.X_WL[static_cast<std::size_t>(k)].isApprox(b.X_WL[static_cast<std::size_t>(k)],
                                                          1e-12))
          moved[static_cast<std::size_t>(k)] = 1;
    }
    std::vector<int> observed;
    for (int k = 0; k < m->num_links(); ++k)
      if (moved[static_cast<std::size_t>(k)]) observed.push_back(k);
    EXPECT_EQ(observed, moving);
    EXPECT_TRUE(std::find(moving.begin(), moving.end(), *m->find_link("Head")) != moving.end());
    EXPECT_TRUE(std::find(moving.begin(), moving.end(), *m->find_link("LeftHand")) != moving.end());
    EXPECT_TRUE(std::find(moving.begin(), moving.end(), *m->find_link("RightFoot")) ==
                moving.end());
  }
}

TEST(Group, EndEffectorToolFrame) {
  const Model& m = human();
  Group g = make_humanoid_group(m, "right_arm");
  const Iso3 X_LT(Eigen::Translation3d(0, -0.1, 0));
  set_end_effector(m, g, "RightHand", X_LT, "palm");
  EXPECT_EQ(g.end_effector.name, "palm");
  Data d(m);
  const Iso3 X = end_effector_pose(m, g, as_config(VecX::Zero(g.nq).eval()), d);
  EXPECT_TRUE(X.isApprox(d.X_WL[static_cast<std::size_t>(*m.find_link("RightHand"))] * X_LT));
  EXPECT_THROW(set_end_effector(m, g, "Tail"), Error);
}

}  // namespace
}  // namespace agp
