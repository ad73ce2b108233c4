#pragma once
// Shared helpers of the experience tests: a small arm with a ball shoulder (so configuration
// spaces mix quaternion and real coordinates) and random task records.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/experience/task.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp::test {

// base -(ball shoulder)- upper -(revolute elbow)- fore -(continuous wrist)- hand, plus a revolute
// "extra" joint off the base that is not in the group. Links 0.3 m long along z.
inline Model make_arm(const std::string& name = "toy_arm", double elbow_upper = 2.5) {
  Model::Builder b(name);
  b.add_root("base");
  Joint shoulder;
  shoulder.name = "shoulder";
  shoulder.type = JointType::kBall;
  shoulder.X_PJ.translation() = Vec3(0, 0, 0.3);
  shoulder.ball.swing1_lower = shoulder.ball.swing2_lower = -2.0;
  shoulder.ball.swing1_upper = shoulder.ball.swing2_upper = 2.0;
  shoulder.ball.twist_lower = -1.5;
  shoulder.ball.twist_upper = 1.5;
  const int upper = b.add_link("upper", 0, shoulder);
  Joint elbow;
  elbow.name = "elbow";
  elbow.type = JointType::kRevolute;
  elbow.axis = Vec3::UnitY();
  elbow.X_PJ.translation() = Vec3(0, 0, 0.3);
  elbow.lower = -0.1;
  elbow.upper = elbow_upper;
  const int fore = b.add_link("fore", upper, elbow);
  Joint wrist = elbow;  // continuous: distances wrap around the circle
  wrist.name = "wrist";
  wrist.type = JointType::kContinuous;
  wrist.axis = Vec3::UnitX();
  b.add_link("hand", fore, wrist);
  Joint extra = elbow;
  extra.name = "extra";
  extra.X_PJ.translation() = Vec3(0.2, 0, 0);
  b.add_link("other", 0, extra);
  return std::move(b).finalize();
}

inline Group make_arm_group(const Model& model, const std::string& name = "arm") {
  Group g = make_group(model, name, {"shoulder", "elbow", "wrist"});
  set_end_effector(model, g, "hand", Iso3(Eigen::Translation3d(0, 0, 0.1)), "hand");
  return g;
}

// A random group configuration of the toy arm: quaternion (unit, either sign) then the elbow
// within limits and the continuous wrist anywhere in [-4, 4] (past +-pi: wrapping matters).
inline VecX random_arm_config(Rng& rng) {
  VecX q(6);
  Quat r(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  r.normalize();
  q << r.w(), r.x(), r.y(), r.z(), rng.uniform(-0.1, 2.5), rng.uniform(-4.0, 4.0);
  return q;
}

// Near `centre`: small rotation and joint offsets of size ~sigma.
inline VecX perturbed_arm_config(Rng& rng, const VecX& centre, double sigma) {
  VecX q = centre;
  const Quat c(centre[0], centre[1], centre[2], centre[3]);
  const Vec3 w(rng.normal(0, sigma), rng.normal(0, sigma), rng.normal(0, sigma));
  const double angle = w.norm();
  const Quat d = angle > 0 ? Quat(Eigen::AngleAxisd(angle, w / angle)) : Quat::Identity();
  const Quat r = (c * d).normalized();
  q[0] = r.w();
  q[1] = r.x();
  q[2] = r.y();
  q[3] = r.z();
  q[4] = centre[4] + rng.normal(0, sigma);
  q[5] = centre[5] + rng.normal(0, sigma);
  return q;
}

inline LocalObstacles random_obstacles(Rng& rng, int max_per_frame) {
  LocalObstacles o;
  for (auto* list : {&o.init, &o.goal}) {
    const auto n =
        static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(max_per_frame) + 1));
    for (int i = 0; i < n; ++i) {
      std::string name = "o";
      name += std::to_string(i);
      const Vec3 p(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
      list->push_back({name, p, rng.uniform(0.02, 0.2)});
    }
  }
  return o;
}

inline TaskRecord random_task(Rng& rng, int num_attractors, int max_obstacles) {
  TaskRecord r;
  r.c_init = random_arm_config(rng);
  r.c_goal = random_arm_config(rng);
  for (int a = 0; a < num_attractors; ++a) {
    const VecX q = random_arm_config(rng);
    for (Eigen::Index j = 0; j < q.size(); ++j)
      r.attractors.push_back(q[j]);  // insert: GCC 12 -Wstringop-overflow false positive
  }
  r.obstacles = random_obstacles(rng, max_obstacles);
  r.scenario = "toy";
  return r;
}

}  // namespace agp::test
