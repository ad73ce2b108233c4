// Forward kinematics against independent computations: hand-computed poses of a small chain, and
// for the two real models a naive product of urdfdom's joint transforms computed straight from
// urdf::Model (walking from the root, origin * rotation about the axis). Both forms of the human
// model must give the same body pose. The Jacobian is checked against finite differences.

#include "agp/model/kinematics.hpp"
#include "agp/core/types.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <map>
#include <numbers>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/ball_joint.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/humanoid.hpp"

namespace agp {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

ConfigSpan span(VecX& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

Iso3 rot_z(double a) {
  return Iso3(Eigen::AngleAxisd(a, Vec3::UnitZ()));
}

// ---------------------------------------------------------------- hand-computed chain

Model small_chain() {
  Model::Builder b("chain");
  b.add_root("base");
  Joint j1;
  j1.name = "j1";
  j1.type = JointType::kRevolute;
  j1.X_PJ = Iso3(Eigen::Translation3d(0, 0, 1));
  j1.axis = Vec3::UnitZ();
  j1.lower = -kPi;
  j1.upper = kPi;
  b.add_link("l1", 0, j1);
  Joint j2;
  j2.name = "j2";
  j2.type = JointType::kPrismatic;
  j2.X_PJ = Iso3(Eigen::Translation3d(1, 0, 0)) * rot_z(kPi / 2);
  j2.axis = Vec3::UnitX();
  j2.lower = 0;
  j2.upper = 1;
  b.add_link("l2", 1, j2);
  Joint j3;
  j3.name = "j3";
  j3.type = JointType::kBall;
  j3.X_PJ = Iso3(Eigen::Translation3d(0, 0, 1));
  b.add_link("l3", 2, j3);
  Joint j4;
  j4.name = "tool";
  j4.type = JointType::kFixed;
  j4.X_PJ = Iso3(Eigen::Translation3d(0, 0.5, 0));
  b.add_link("l4", 3, j4);
  return std::move(b).finalize();
}

TEST(Kinematics, HandComputedChain) {
  const Model m = small_chain();
  ASSERT_EQ(m.nq(), 1 + 1 + 4);
  Data d(m);
  VecX q(6);
  // j1 = pi/2 about z, j2 = 0.5 along x, j3 = pi/2 about x (quaternion w x y z).
  q << kPi / 2, 0.5, std::cos(kPi / 4), std::sin(kPi / 4), 0, 0;
  forward_kinematics(m, as_config(q), d);
  // l1: at (0,0,1), rotated pi/2 about z.
  EXPECT_TRUE(d.X_WL[1].translation().isApprox(Vec3(0, 0, 1)));
  EXPECT_TRUE(d.X_WL[1].linear().isApprox(rot_z(kPi / 2).linear()));
  // l2: (0,0,1) + Rz(pi/2) (1,0,0) + Rz(pi) (0.5,0,0) = (-0.5, 1, 1), rotation Rz(pi).
  EXPECT_TRUE(d.X_WL[2].translation().isApprox(Vec3(-0.5, 1, 1)));
  EXPECT_TRUE(d.X_WL[2].linear().isApprox(rot_z(kPi).linear()));
  // l3: l2 + Rz(pi) (0,0,1) = (-0.5, 1, 2); rotation Rz(pi) Rx(pi/2).
  const Mat3 R3 =
      rot_z(kPi).linear() * Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  EXPECT_TRUE(d.X_WL[3].translation().isApprox(Vec3(-0.5, 1, 2)));
  EXPECT_TRUE(d.X_WL[3].linear().isApprox(R3));
  // l4: l3 + R3 (0, 0.5, 0); R3 maps y to Rz(pi) z = z, so (-0.5, 1, 2.5).
  EXPECT_TRUE(d.X_WL[4].translation().isApprox(Vec3(-0.5, 1, 2.5)));
  // X_PL is origin * motion.
  EXPECT_TRUE(d.X_PL[2].isApprox(m.joint(2).X_PJ * joint_transform(m.joint(2), as_config(q))));
}

TEST(Kinematics, BasePoseMovesEverything) {
  const Model m0 = small_chain();
  const Iso3 X_WB = Iso3(Eigen::Translation3d(3, -1, 0.5)) * rot_z(0.3);
  const Model m = m0.with_base_pose(X_WB);
  Data d0(m0), d(m);
  VecX q = m0.neutral();
  q[0] = 0.7;
  forward_kinematics(m0, as_config(q), d0);
  forward_kinematics(m, as_config(q), d);
  for (int k = 0; k < m.num_links(); ++k)
    EXPECT_TRUE(
        d.X_WL[static_cast<std::size_t>(k)].isApprox(X_WB * d0.X_WL[static_cast<std::size_t>(k)]));
}

TEST(Kinematics, WrongSizeThrows) {
  const Model m = small_chain();
  Data d(m);
  VecX q(3);
  EXPECT_THROW(forward_kinematics(m, as_config(q), d), Error);
}

// ---------------------------------------------------------------- naive urdfdom oracle

Iso3 pose_of(const urdf::Pose& p) {
  Iso3 X = Iso3::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return X;
}

// World pose of every urdfdom link for joint values by name (missing: 0).
std::map<std::string, Iso3> naive_fk(const urdf::ModelInterface& um,
                                     const std::map<std::string, double>& values) {
  std::map<std::string, Iso3> out;
  std::vector<urdf::LinkConstSharedPtr> stack{um.getRoot()};
  out[um.getRoot()->name] = Iso3::Identity();
  while (!stack.empty()) {
    const auto l = stack.back();
    stack.pop_back();
    for (const auto& c : l->child_links) {
      const auto& j = *c->parent_joint;
      const Vec3 axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
      const auto it = values.find(j.name);
      const double v = it == values.end() ? 0.0 : it->second;
      Iso3 motion = Iso3::Identity();
      if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
        motion.linear() = Eigen::AngleAxisd(v, axis.normalized()).toRotationMatrix();
      if (j.type == urdf::Joint::PRISMATIC) motion.translation() = axis.normalized() * v;
      out[c->name] = out[l->name] * pose_of(j.parent_to_joint_origin_transform) * motion;
      stack.push_back(c);
    }
  }
  return out;
}

// Random values for urdfdom's moving joints, uniform in their limits (independent of agp).
std::map<std::string, double> random_values(const urdf::ModelInterface& um, Rng& rng) {
  std::map<std::string, double> v;
  for (const auto& [name, j] : um.joints_) {
    if (j->type == urdf::Joint::FIXED) continue;
    const double lo = j->limits ? j->limits->lower : -kPi;
    const double hi = j->limits ? j->limits->upper : kPi;
    v[name] = rng.uniform(lo, hi);
  }
  return v;
}

VecX config_of(const Model& m, const std::map<std::string, double>& values) {
  VecX q = m.neutral();
  for (const auto& [name, v] : values) q[m.joint(*m.find_joint(name)).q_index] = v;
  return q;
}

void expect_same_poses(const Model& m, const Data& d, const std::map<std::string, Iso3>& oracle,
                       int& compared) {
  for (int k = 0; k < m.num_links(); ++k) {
    const auto it = oracle.find(m.link(k).name);
    ASSERT_NE(it, oracle.end()) << m.link(k).name;
    const Iso3& X = d.X_WL[static_cast<std::size_t>(k)];
    EXPECT_LT((X.translation() - it->second.translation()).norm(), 1e-12) << m.link(k).name;
    EXPECT_LT((X.linear() - it->second.linear()).norm(), 1e-12) << m.link(k).name;
    ++compared;
  }
}

void check_against_urdfdom(const std::string& path, int samples) {
  const Model m = load_urdf(path);
  const auto um = urdf::parseURDFFile(path);
  ASSERT_TRUE(um);
  Data d(m);
  Rng rng(42);
  int compared = 0;
  for (int s = 0; s < samples; ++s) {
    const auto values = random_values(*um, rng);
    const VecX q = config_of(m, values);
    forward_kinematics(m, as_config(q), d);
    expect_same_poses(m, d, naive_fk(*um, values), compared);
  }
  EXPECT_EQ(compared, samples * m.num_links());
}

TEST(Kinematics, HumanMatchesUrdfdomProduct) {
  check_against_urdfdom(kHuman, 200);
}
TEST(Kinematics, PandaMatchesUrdfdomProduct) {
  check_against_urdfdom(kPanda, 500);
}

// Ball form: a revolute-form configuration converted with revolute_to_ball gives the same pose
// of every link the two forms share, and the naive product of the revolute joints is the oracle.
TEST(Kinematics, HumanBallFormMatchesRevoluteForm) {
  UrdfOptions o;
  o.merge_ball_joints = true;
  const Model ball = load_urdf(kHuman, o);
  const Model rev = load_urdf(kHuman);
  const auto um = urdf::parseURDFFile(kHuman);
  Data d(ball), dr(rev);
  Rng rng(7);
  int compared = 0;
  for (int s = 0; s < 200; ++s) {
    const auto values = random_values(*um, rng);
    const VecX qr = config_of(rev, values);
    VecX qb(ball.nq());
    revolute_to_ball(rev, as_config(qr), ball, span(qb));
    forward_kinematics(ball, as_config(qb), d);
    expect_same_poses(ball, d, naive_fk(*um, values), compared);
    // And back: ball_to_revolute gives angles (maybe the other Euler solution) with the same FK.
    VecX qr2 = rev.neutral();
    ball_to_revolute(ball, as_config(qb), rev, span(qr2));
    forward_kinematics(rev, as_config(qr2), dr);
    for (int k = 0; k < ball.num_links(); ++k) {
      const int kr = *rev.find_link(ball.link(k).name);
      EXPECT_TRUE(dr.X_WL[static_cast<std::size_t>(kr)].isApprox(
          d.X_WL[static_cast<std::size_t>(k)], 1e-10));
    }
    // Within the revolute limits the recovered angles are the original ones (the second Euler
    // solution lies outside the limits for this model unless the middle angle is near +-pi/2).
    for (const auto& [name, v] : values) {
      const Joint& bj = ball.joint(*ball.find_joint(name));
      if (bj.type != JointType::kBall) continue;
      const Joint& rj = rev.joint(*rev.find_joint(bj.merged_from[1]));
      const double mid = values.at(rj.name);
      if (std::abs(std::abs(mid) - kPi / 2) < 0.05) continue;
      EXPECT_NEAR(qr2[rev.joint(*rev.find_joint(name)).q_index], v, 1e-8) << name;
    }
  }
  EXPECT_EQ(compared, 200 * ball.num_links());
}

// Uniform samples of the ball model (swing-twist limits) converted back to revolute angles
// reproduce the pose; the conversion is exact whatever the limits.
TEST(Kinematics, BallSamplesConvertExactly) {
  UrdfOptions o;
  o.merge_ball_joints = true;
  const Model ball = load_urdf(kHuman, o);
  const Model rev = load_urdf(kHuman);
  const auto um = urdf::parseURDFFile(kHuman);
  Group all = make_group(ball, "all", [&] {
    std::vector<std::string> names;
    for (const Joint& j : ball.joints())
      if (j.nq > 0) names.push_back(j.name);
    return names;
  }());
  const ConfigSpace cs(ball, all);
  Data d(ball);
  Rng rng(11);
  VecX qg(cs.nq()), qb(ball.nq()), qr(rev.nq());
  int compared = 0;
  for (int s = 0; s < 100; ++s) {
    cs.sample_uniform(rng, span(qg));
    all.to_full(ball, as_config(qg), qb);
    ball_to_revolute(ball, as_config(qb), rev, span(qr));
    std::map<std::string, double> values;
    for (const Joint& j : rev.joints())
      if (j.nq == 1) values[j.name] = qr[j.q_index];
    forward_kinematics(ball, as_config(qb), d);
    expect_same_poses(ball, d, naive_fk(*um, values), compared);
  }
  EXPECT_GT(compared, 0);
}

// ---------------------------------------------------------------- subsets, groups, Jacobian

TEST(Kinematics, SubsetUpdateEqualsFullSweep) {
  const Model m = load_urdf(kHuman);
  const Group g = make_humanoid_group(m, "right_arm");
  const std::vector<int> moving = moving_links(m, g);
  Data full(m), part(m);
  Rng rng(3);
  const ConfigSpace cs(m, g);
  VecX qg(g.nq);
  group_forward_kinematics(m, g, as_config(VecX::Zero(g.nq)),
                           part);  // statics for the held posture
  for (int s = 0; s < 50; ++s) {
    cs.sample_uniform(rng, span(qg));
    group_forward_kinematics(m, g, as_config(qg), full);
    g.to_full(m, as_config(qg), part.q_full);
    forward_kinematics(m, moving, as_config(part.q_full), part);
    for (int k = 0; k < m.num_links(); ++k)
      EXPECT_TRUE(full.X_WL[static_cast<std::size_t>(k)].isApprox(
          part.X_WL[static_cast<std::size_t>(k)], 1e-14));
  }
}

// end_effector_pose sweeps the tool's chain only: its pose and the chain's link poses equal
// the full sweep's bit for bit (same products in the same order), for the revolute and the
// ball form of the humanoid and for the Panda; links off the chain are left untouched.
TEST(Kinematics, ToolChainPoseEqualsFullSweep) {
  struct Case {
    Model m;
    Group g;
  };
  std::vector<Case> cases;
  {
    Model m = load_urdf(kHuman);
    Group g = make_humanoid_group(m, "right_arm");
    cases.push_back({std::move(m), std::move(g)});
  }
  {
    UrdfOptions o;
    o.merge_ball_joints = true;
    Model m = load_urdf(kHuman, o);
    Group g = make_humanoid_group(m, "right_arm");
    cases.push_back({std::move(m), std::move(g)});
  }
  {
    Model m = load_urdf(kPanda);
    Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
    set_end_effector(m, g, "panda_hand");
    cases.push_back({std::move(m), std::move(g)});
  }
  Rng rng(8);
  for (const Case& c : cases) {
    const ConfigSpace cs(c.m, c.g);
    Data full(c.m), chain(c.m);
    const Iso3 marker(Eigen::Translation3d(7.0, 7.0, 7.0));
    VecX q(c.g.nq);
    int off_chain = 0;
    for (int s = 0; s < 50; ++s) {
      cs.sample_uniform(rng, span(q));
      std::fill(chain.X_WL.begin(), chain.X_WL.end(), marker);
      const Iso3 X = end_effector_pose(c.m, c.g, as_config(q), chain);
      group_forward_kinematics(c.m, c.g, as_config(q), full);
      const int ee = c.g.end_effector.link;
      EXPECT_TRUE(X.matrix() ==
                  (full.X_WL[static_cast<std::size_t>(ee)] * c.g.end_effector.X_LT).matrix());
      std::vector<bool> on_chain(static_cast<std::size_t>(c.m.num_links()), false);
      for (int k = ee; k >= 0; k = k == 0 ? -1 : c.m.parent_link(k))
        on_chain[static_cast<std::size_t>(k)] = true;
      for (int k = 0; k < c.m.num_links(); ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if (on_chain[ku]) {
          EXPECT_TRUE(chain.X_WL[ku].matrix() == full.X_WL[ku].matrix()) << c.m.link(k).name;
        } else {
          EXPECT_TRUE(chain.X_WL[ku].matrix() == marker.matrix()) << c.m.link(k).name;
          off_chain += s == 0 ? 1 : 0;
        }
      }
    }
    EXPECT_GT(off_chain, 0) << c.m.name();  // the shortcut skips something on every model
  }
}

void check_jacobian(const Model& m, const Group& g, std::uint64_t seed) {
  const ConfigSpace cs(m, g);
  Data d(m);
  Rng rng(seed);
  VecX q(g.nq), qh(g.nq);
  Jacobian6X J(6, g.nv);
  const double h = 1e-6;
  for (int s = 0; s < 20; ++s) {
    cs.sample_uniform(rng, span(q));
    const Iso3 X = end_effector_pose(m, g, as_config(q), d);
    end_effector_jacobian(m, g, d, J);
    for (int c = 0; c < g.nv; ++c) {
      VecX delta = VecX::Zero(g.nv);
      delta[c] = h;
      qh = q;
      cs.integrate(span(qh), std::span<const double>(delta.data(), static_cast<std::size_t>(g.nv)));
      const Iso3 Xh = end_effector_pose(m, g, as_config(qh), d);
      const Vec3 v = (Xh.translation() - X.translation()) / h;
      const Eigen::AngleAxisd aa(Mat3(Xh.linear() * X.linear().transpose()));
      const Vec3 w = aa.angle() * aa.axis() / h;
      EXPECT_LT((v - J.block<3, 1>(0, c)).norm(), 1e-5) << "column " << c;
      EXPECT_LT((w - J.block<3, 1>(3, c)).norm(), 1e-5) << "column " << c;
    }
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesPanda) {
  const Model m = load_urdf(kPanda);
  Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  set_end_effector(m, g, "panda_hand", Iso3(Eigen::Translation3d(0, 0, 0.1)));
  check_jacobian(m, g, 5);
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesHumanBall) {
  UrdfOptions o;
  o.merge_ball_joints = true;
  const Model m = load_urdf(kHuman, o);
  Group g = make_humanoid_group(m, "right_arm_torso");
  set_end_effector(m, g, "RightHand", Iso3(Eigen::Translation3d(0, -0.08, 0)));
  check_jacobian(m, g, 6);
}

TEST(Kinematics, JacobianZeroForJointsOffThePath) {
  const Model m = load_urdf(kHuman);
  // Both arms in one group, tool on the right hand: left-arm columns are zero.
  std::vector<std::string> names;
  for (const Joint& j : m.joints())
    if (j.nq > 0 && (j.name.find("jRight") == 0 || j.name.find("jLeft") == 0) &&
        (j.name.find("Shoulder") != std::string::npos || j.name.find("Elbow") != std::string::npos))
      names.push_back(j.name);
  Group g = make_group(m, "arms", names);
  set_end_effector(m, g, "RightHand");
  Data d(m);
  end_effector_pose(m, g, as_config(VecX::Zero(g.nq)), d);
  Jacobian6X J(6, g.nv);
  end_effector_jacobian(m, g, d, J);
  for (std::size_t i = 0; i < g.joints.size(); ++i) {
    const bool left = m.joint(g.joints[i]).name.find("jLeft") == 0;
    const double n = J.col(static_cast<int>(i)).norm();
    if (left) {
      EXPECT_EQ(n, 0.0);
    } else {
      EXPECT_GT(n, 0.0);
    }
  }
}

}  // namespace
}  // namespace agp
