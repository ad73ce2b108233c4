#include "agp/model/group.hpp"

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"
#include "agp/model/ball_joint.hpp"
#include "agp/model/config_space.hpp"

namespace agp {

namespace {

int joint_link(const Model& model, const std::string& name, const std::string& group_name) {
  const auto k = model.find_joint(name);
  AGP_DEMAND(k.has_value(), "group '" << group_name << "': model '" << model.name()
                                      << "' has no joint '" << name << "'");
  return *k;
}

void finish_group(const Model& model, Group& g) {
  AGP_DEMAND(!g.joints.empty(), "group '" << g.name << "' has no moving joints");
  std::sort(g.joints.begin(), g.joints.end());
  g.joints.erase(std::unique(g.joints.begin(), g.joints.end()), g.joints.end());
  g.q_offsets.clear();
  g.nq = g.nv = 0;
  for (const int k : g.joints) {
    g.q_offsets.push_back(g.nq);
    g.nq += model.joint(k).nq;
    g.nv += model.joint(k).nv;
  }
  g.fixed_posture = model.neutral();
}

}  // namespace

void Group::to_full(const Model& model, ConfigView q_group, Eigen::Ref<VecX> q_full) const {
  AGP_DEMAND(static_cast<int>(q_group.size()) == nq, "group '" << name << "': configuration has "
                                                               << q_group.size()
                                                               << " values, needs " << nq);
  AGP_DEMAND(q_full.size() == model.nq() && fixed_posture.size() == model.nq(),
             "group '" << name << "': full configuration of size " << q_full.size()
                       << " or held posture of size " << fixed_posture.size() << " for model '"
                       << model.name() << "' with nq = " << model.nq());
  q_full = fixed_posture;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = model.joint(joints[i]);
    for (int c = 0; c < j.nq; ++c)
      q_full[j.q_index + c] = q_group[static_cast<std::size_t>(q_offsets[i] + c)];
  }
}

void Group::from_full(const Model& model, const VecX& q_full, ConfigSpan q_group) const {
  AGP_DEMAND(static_cast<int>(q_group.size()) == nq && q_full.size() == model.nq(),
             "group '" << name << "': sizes " << q_group.size() << " (group) and " << q_full.size()
                       << " (full), need " << nq << " and " << model.nq());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = model.joint(joints[i]);
    for (int c = 0; c < j.nq; ++c)
      q_group[static_cast<std::size_t>(q_offsets[i] + c)] = q_full[j.q_index + c];
  }
}

Group make_chain_group(const Model& model, const std::string& group_name,
                       const std::string& first_joint, const std::string& last_joint) {
  const int first = joint_link(model, first_joint, group_name);
  const int last = joint_link(model, last_joint, group_name);
  Group g;
  g.name = group_name;
  int k = last;
  for (; k > 0 && k != first; k = model.parent_link(k))
    if (model.joint(k).nq > 0) g.joints.push_back(k);
  AGP_DEMAND(k == first, "group '" << group_name << "': joint '" << first_joint
                                   << "' is not on the path from the root to joint '" << last_joint
                                   << "'");
  if (model.joint(first).nq > 0) g.joints.push_back(first);
  finish_group(model, g);
  g.end_effector.link = last;  // the chain's last link until set_end_effector says otherwise
  g.end_effector.name = model.link(last).name;
  return g;
}

Group make_group(const Model& model, const std::string& group_name,
                 const std::vector<std::string>& joint_names) {
  Group g;
  g.name = group_name;
  for (const std::string& n : joint_names) {
    const int k = joint_link(model, n, group_name);
    // Fixed joints carry no coordinates (an SRDF group may list them); skipping keeps the
    // group's meaning.
    if (model.joint(k).nq > 0) g.joints.push_back(k);
  }
  finish_group(model, g);
  // Default end effector: the deepest group link when the group is a single chain.
  g.end_effector.link = g.joints.back();
  g.end_effector.name = model.link(g.joints.back()).name;
  return g;
}

void set_end_effector(const Model& model, Group& group, const std::string& link_name,
                      const Iso3& X_LT, const std::string& name) {
  const auto k = model.find_link(link_name);
  AGP_DEMAND(k.has_value(), "group '" << group.name << "': end-effector link '" << link_name
                                      << "' is not a link of model '" << model.name() << "'");
  AGP_DEMAND(X_LT.matrix().allFinite(),
             "group '" << group.name << "': tool frame of '" << link_name << "' is not finite");
  group.end_effector.link = *k;
  group.end_effector.X_LT = X_LT;
  group.end_effector.name = name.empty() ? link_name : name;
}

void set_fixed_posture(const Model& model, Group& group,
                       const std::vector<std::pair<std::string, std::vector<double>>>& values) {
  if (group.fixed_posture.size() != model.nq()) group.fixed_posture = model.neutral();
  for (const auto& [name, v] : values) {
    const int k = joint_link(model, name, group.name);
    const Joint& j = model.joint(k);
    AGP_DEMAND(j.nq > 0,
               "group '" << group.name << "': joint '" << name << "' is fixed and takes no value");
    for (const double x : v)
      AGP_DEMAND(std::isfinite(x),
                 "group '" << group.name << "': joint '" << name << "' value is not finite: " << x);
    const bool merged_component = j.type == JointType::kBall && name != j.name;
    if (j.nq == 1) {
      AGP_DEMAND(v.size() == 1, "group '" << group.name << "': joint '" << name
                                          << "' takes 1 value, got " << v.size());
      AGP_DEMAND(v[0] >= j.lower - 1e-9 && v[0] <= j.upper + 1e-9,
                 "group '" << group.name << "': joint '" << name << "' value " << v[0]
                           << " outside its limits [" << j.lower << ", " << j.upper << "]");
      group.fixed_posture[j.q_index] = v[0];
    } else if (merged_component) {
      AGP_DEMAND(v.size() == 1, "group '" << group.name << "': joint '" << name
                                          << "' (part of ball joint '" << j.name
                                          << "') takes 1 value, got " << v.size());
      const auto it = std::find(j.merged_from.begin(), j.merged_from.end(), name);
      AGP_ASSERT(it != j.merged_from.end(), "merged name not in merged_from");
      const auto c = static_cast<int>(it - j.merged_from.begin());
      Vec3 lo, hi;
      merged_revolute_limits(j, lo, hi);
      AGP_DEMAND(v[0] >= lo[c] - 1e-9 && v[0] <= hi[c] + 1e-9,
                 "group '" << group.name << "': joint '" << name << "' value " << v[0]
                           << " outside its limits [" << lo[c] << ", " << hi[c] << "]");
      const auto qi = j.q_index;
      const Quat q(group.fixed_posture[qi], group.fixed_posture[qi + 1],
                   group.fixed_posture[qi + 2], group.fixed_posture[qi + 3]);
      Vec3 a = ball_to_euler(j, q);
      a[c] = v[0];
      const Quat r = euler_to_ball(j, a);
      group.fixed_posture[qi] = r.w();
      group.fixed_posture[qi + 1] = r.x();
      group.fixed_posture[qi + 2] = r.y();
      group.fixed_posture[qi + 3] = r.z();
    } else {
      AGP_DEMAND(v.size() == 4, "group '" << group.name << "': ball joint '" << name
                                          << "' takes 4 values (w x y z), got " << v.size());
      Quat q(v[0], v[1], v[2], v[3]);
      AGP_DEMAND(q.norm() > 1e-9,
                 "group '" << group.name << "': ball joint '" << name << "' quaternion is zero");
      q.normalize();
      AGP_DEMAND(ball_within_limits(j.ball, q, 1e-9),
                 "group '" << group.name << "': ball joint '" << name
                           << "' rotation (w x y z = " << q.w() << " " << q.x() << " " << q.y()
                           << " " << q.z() << ") is outside its swing-twist limits");
      for (int c = 0; c < 4; ++c) group.fixed_posture[j.q_index + c] = q.coeffs()[(c + 3) % 4];
    }
  }
}

std::vector<int> moving_links(const Model& model, const Group& group) {
  std::vector<char> moving(static_cast<std::size_t>(model.num_links()), 0);
  for (const int k : group.joints) moving[static_cast<std::size_t>(k)] = 1;
  std::vector<int> out;
  for (int k = 1; k < model.num_links(); ++k) {
    auto& m = moving[static_cast<std::size_t>(k)];
    if (moving[static_cast<std::size_t>(model.parent_link(k))]) m = 1;
    if (m) out.push_back(k);
  }
  return out;
}

}  // namespace agp
