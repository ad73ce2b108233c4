// Inverse kinematics: targets produced by FK of random configurations are reachable; the solver
// must reach them (fixed seeds) and the answer is verified by an independent FK call.

#include "agp/model/inverse_kinematics.hpp"
#include "agp/core/types.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "agp/core/error.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/humanoid.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {
namespace {

const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

ConfigSpan span(VecX& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

struct Outcome {
  int converged = 0;
  int total = 0;
  int iterations = 0;
  int attempts = 0;
};

Outcome run(const Model& m, const Group& g, const IkSettings& s, int targets, std::uint64_t seed) {
  const ConfigSpace cs(m, g);
  Data d(m), check(m);
  Rng rng(seed);
  VecX truth(g.nq), q(g.nq);
  Outcome out;
  for (int t = 0; t < targets; ++t) {
    cs.sample_uniform(rng, span(truth));
    const Iso3 target = end_effector_pose(m, g, as_config(truth), d);
    // Start from the neutral group configuration.
    g.from_full(m, m.neutral(), span(q));
    const IkResult r = solve_ik(m, g, cs, target, s, rng, span(q), d);
    ++out.total;
    out.iterations += r.iterations;
    out.attempts += r.attempts;
    EXPECT_TRUE(cs.within_limits(as_config(q), 1e-9));
    const Iso3 X = end_effector_pose(m, g, as_config(q), check);
    const double pos = (X.translation() - target.translation()).norm();
    const double rot = Eigen::AngleAxisd(Mat3(X.linear() * target.linear().transpose())).angle();
    EXPECT_NEAR(pos, r.position_error, 1e-9);
    EXPECT_NEAR(rot, r.rotation_error, 1e-7);
    if (r.converged) {
      ++out.converged;
      EXPECT_LE(pos, s.position_tolerance);
      if (s.rotation_weight > 0) {
        EXPECT_LE(rot, s.rotation_tolerance);
      }
    }
  }
  std::printf("  %s: %d/%d converged, %.1f iterations and %.2f attempts per target\n",
              g.name.c_str(), out.converged, out.total, double(out.iterations) / out.total,
              double(out.attempts) / out.total);
  return out;
}

TEST(InverseKinematics, PandaFullPose) {
  const Model m = load_urdf(kPanda);
  Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  set_end_effector(m, g, "panda_hand", Iso3(Eigen::Translation3d(0, 0, 0.1)));
  const Outcome o = run(m, g, IkSettings{}, 40, 21);
  EXPECT_GE(o.converged, 39) << o.converged << "/" << o.total;
}

TEST(InverseKinematics, HumanRightArmRevolute) {
  const Model m = load_urdf(kHuman);
  const Group g = make_humanoid_group(m, "right_arm");
  const Outcome o = run(m, g, IkSettings{}, 30, 22);
  EXPECT_GE(o.converged, 29) << o.converged << "/" << o.total;
}

TEST(InverseKinematics, HumanRightArmBall) {
  UrdfOptions opt;
  opt.merge_ball_joints = true;
  const Model m = load_urdf(kHuman, opt);
  const Group g = make_humanoid_group(m, "right_arm");
  const Outcome o = run(m, g, IkSettings{}, 30, 23);
  EXPECT_GE(o.converged, 29) << o.converged << "/" << o.total;
}

TEST(InverseKinematics, PositionOnly) {
  UrdfOptions opt;
  opt.merge_ball_joints = true;
  const Model m = load_urdf(kHuman, opt);
  const Group g = make_humanoid_group(m, "right_arm_torso");
  IkSettings s;
  s.rotation_weight = 0.0;
  const Outcome o = run(m, g, s, 30, 24);
  EXPECT_GE(o.converged, 29) << o.converged << "/" << o.total;
}

TEST(InverseKinematics, UnreachableTargetReportsFailure) {
  const Model m = load_urdf(kPanda);
  const Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  const ConfigSpace cs(m, g);
  Data d(m);
  Rng rng(25);
  VecX q(g.nq);
  g.from_full(m, m.neutral(), span(q));
  IkSettings s;
  s.max_restarts = 3;
  const IkResult r = solve_ik(m, g, cs, Iso3(Eigen::Translation3d(5, 0, 0)), s, rng, span(q), d);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error, 3.0);
  EXPECT_EQ(r.attempts, 4);
  EXPECT_TRUE(cs.within_limits(as_config(q)));
}

TEST(InverseKinematics, BadInputThrows) {
  const Model m = load_urdf(kPanda);
  const Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  const ConfigSpace cs(m, g);
  Data d(m);
  Rng rng(26);
  VecX q(3);
  EXPECT_THROW(solve_ik(m, g, cs, Iso3::Identity(), IkSettings{}, rng, span(q), d), Error);
  VecX q7(7);
  IkSettings s;
  s.damping = -1;
  EXPECT_THROW(solve_ik(m, g, cs, Iso3::Identity(), s, rng, span(q7), d), Error);
}

}  // namespace
}  // namespace agp
