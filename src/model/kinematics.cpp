#include "agp/model/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace {

// Rotation by `angle` about the unit `axis` (Rodrigues), written out so that FK does not pay for
// Eigen's general AngleAxis conversion.
inline Mat3 axis_rotation(const Vec3& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  Mat3 R;
  R(0, 0) = c + t * a.x() * a.x();
  R(0, 1) = t * a.x() * a.y() - s * a.z();
  R(0, 2) = t * a.x() * a.z() + s * a.y();
  R(1, 0) = t * a.x() * a.y() + s * a.z();
  R(1, 1) = c + t * a.y() * a.y();
  R(1, 2) = t * a.y() * a.z() - s * a.x();
  R(2, 0) = t * a.x() * a.z() - s * a.y();
  R(2, 1) = t * a.y() * a.z() + s * a.x();
  R(2, 2) = c + t * a.z() * a.z();
  return R;
}

inline Quat ball_quaternion(const double* q) {
  Quat Q(q[0], q[1], q[2], q[3]);
  const double n2 = Q.squaredNorm();
  if (n2 > 0.0 && std::isfinite(n2)) {
    Q.coeffs() /= std::sqrt(n2);
  } else {
    Q = Quat::Identity();
  }
  return Q;
}

// X_PL = X_PJ * X_J(q) for link k >= 1, without forming X_J when it is a pure rotation.
inline void link_in_parent(const Joint& j, const double* q, Iso3& X_PL) {
  switch (j.type) {
    case JointType::kFixed:
      X_PL = j.X_PJ;
      return;
    case JointType::kRevolute:
    case JointType::kContinuous:
      X_PL.linear().noalias() = j.X_PJ.linear() * axis_rotation(j.axis, q[j.q_index]);
      X_PL.translation() = j.X_PJ.translation();
      return;
    case JointType::kPrismatic:
      X_PL.linear() = j.X_PJ.linear();
      X_PL.translation().noalias() =
          j.X_PJ.translation() + j.X_PJ.linear() * (j.axis * q[j.q_index]);
      return;
    case JointType::kBall:
      X_PL.linear().noalias() = j.X_PJ.linear() * ball_quaternion(q + j.q_index).toRotationMatrix();
      X_PL.translation() = j.X_PJ.translation();
      return;
  }
}

inline void compose(const Iso3& X_WP, const Iso3& X_PL, Iso3& X_WL) {
  X_WL.linear().noalias() = X_WP.linear() * X_PL.linear();
  X_WL.translation().noalias() = X_WP.linear() * X_PL.translation();
  X_WL.translation() += X_WP.translation();
}

// One step of the forward sweep. Fast paths (the common case in URDFs, e.g. every joint of the
// human model): a revolute joint about +-x, +-y or +-z only mixes two columns of the joint
// frame's rotation, and an origin without rotation needs no matrix product at all.
inline void update_link(const Joint& j, const double* q, const Iso3& X_WP, Iso3& X_PL, Iso3& X_WL) {
  const bool axis_aligned =
      (j.type == JointType::kRevolute || j.type == JointType::kContinuous) && j.axis_code != 0;
  if (axis_aligned) {
    const double angle = q[j.q_index];
    const double c = std::cos(angle);
    const double s = j.axis_code > 0 ? std::sin(angle) : -std::sin(angle);
    const int a = (j.axis_code > 0 ? j.axis_code : -j.axis_code) - 1;
    const int i = (a + 1) % 3, k = (a + 2) % 3;
    // Rot(e_a, angle): e_i -> c e_i + s e_k, e_k -> -s e_i + c e_k.
    X_PL.translation() = j.X_PJ.translation();
    X_WL.translation().noalias() = X_WP.linear() * j.X_PJ.translation();
    X_WL.translation() += X_WP.translation();
    Mat3 R_WJ;
    if (j.origin_rotation_identity) {
      X_PL.linear().setIdentity();
      X_PL.linear()(i, i) = c;
      X_PL.linear()(k, i) = s;
      X_PL.linear()(i, k) = -s;
      X_PL.linear()(k, k) = c;
      R_WJ = X_WP.linear();
    } else {
      const Mat3& R_PJ = j.X_PJ.linear();
      X_PL.linear().col(a) = R_PJ.col(a);
      X_PL.linear().col(i) = c * R_PJ.col(i) + s * R_PJ.col(k);
      X_PL.linear().col(k) = c * R_PJ.col(k) - s * R_PJ.col(i);
      R_WJ.noalias() = X_WP.linear() * R_PJ;
    }
    X_WL.linear().col(a) = R_WJ.col(a);
    X_WL.linear().col(i) = c * R_WJ.col(i) + s * R_WJ.col(k);
    X_WL.linear().col(k) = c * R_WJ.col(k) - s * R_WJ.col(i);
    return;
  }
  if (j.type == JointType::kFixed && j.origin_rotation_identity) {
    X_PL = j.X_PJ;
    X_WL.linear() = X_WP.linear();
    X_WL.translation().noalias() = X_WP.linear() * j.X_PJ.translation();
    X_WL.translation() += X_WP.translation();
    return;
  }
  link_in_parent(j, q, X_PL);
  compose(X_WP, X_PL, X_WL);
}

}  // namespace

Iso3 joint_transform(const Joint& joint, ConfigView q_full) {
  Iso3 X = Iso3::Identity();
  if (joint.nq > 0) {
    AGP_DEMAND(
        joint.q_index >= 0 && static_cast<std::size_t>(joint.q_index + joint.nq) <= q_full.size(),
        "joint '" << joint.name << "': configuration of size " << q_full.size()
                  << " has no coordinates at " << joint.q_index);
  }
  switch (joint.type) {
    case JointType::kFixed:
      break;
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = axis_rotation(joint.axis, q_full[static_cast<std::size_t>(joint.q_index)]);
      break;
    case JointType::kPrismatic:
      X.translation() = joint.axis * q_full[static_cast<std::size_t>(joint.q_index)];
      break;
    case JointType::kBall:
      X.linear() = ball_quaternion(q_full.data() + joint.q_index).toRotationMatrix();
      break;
  }
  return X;
}

void forward_kinematics(const Model& model, ConfigView q, Data& data) {
  AGP_DEMAND(static_cast<int>(q.size()) == model.nq(),
             "forward_kinematics: configuration has " << q.size() << " values, model '"
                                                      << model.name() << "' needs " << model.nq());
  AGP_DEBUG_ASSERT(static_cast<int>(data.X_WL.size()) == model.num_links(),
                   "Data of another model");
  const int n = model.num_links();
  const auto& joints = model.joints();
  data.X_PL[0] = joints[0].X_PJ;
  data.X_WL[0] = joints[0].X_PJ;
  for (int k = 1; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const Joint& j = joints[ku];
    update_link(j, q.data(), data.X_WL[static_cast<std::size_t>(j.parent_link)], data.X_PL[ku],
                data.X_WL[ku]);
  }
}

void forward_kinematics(const Model& model, std::span<const int> links, ConfigView q, Data& data) {
  AGP_DEMAND(static_cast<int>(q.size()) == model.nq(),
             "forward_kinematics: configuration has " << q.size() << " values, model '"
                                                      << model.name() << "' needs " << model.nq());
  const auto& joints = model.joints();
  for (const int k : links) {
    AGP_DEBUG_ASSERT(k >= 0 && k < model.num_links(), "link index " << k);
    const auto ku = static_cast<std::size_t>(k);
    const Joint& j = joints[ku];
    if (k == 0) {
      data.X_PL[0] = j.X_PJ;
      data.X_WL[0] = j.X_PJ;
      continue;
    }
    update_link(j, q.data(), data.X_WL[static_cast<std::size_t>(j.parent_link)], data.X_PL[ku],
                data.X_WL[ku]);
  }
}

void group_forward_kinematics(const Model& model, const Group& group, ConfigView q_group,
                              Data& data) {
  group.to_full(model, q_group, data.q_full);
  forward_kinematics(
      model, ConfigView(data.q_full.data(), static_cast<std::size_t>(data.q_full.size())), data);
}

namespace {

// Link k and its ancestors, root first (each from its parent's pose, computed just before).
void chain_forward_kinematics(const Model& model, int k, const double* q_full, Data& data) {
  const auto ku = static_cast<std::size_t>(k);
  const Joint& j = model.joints()[ku];
  if (k == 0) {
    data.X_PL[0] = j.X_PJ;
    data.X_WL[0] = j.X_PJ;
    return;
  }
  chain_forward_kinematics(model, j.parent_link, q_full, data);
  update_link(j, q_full, data.X_WL[static_cast<std::size_t>(j.parent_link)], data.X_PL[ku],
              data.X_WL[ku]);
}

}  // namespace

Iso3 end_effector_pose(const Model& model, const Group& group, ConfigView q_group, Data& data) {
  AGP_DEMAND(group.end_effector.link >= 0 && group.end_effector.link < model.num_links(),
             "group '" << group.name << "' has no end effector");
  // Only the tool's chain: on the 48-DoF humanoid 15 of its links (IK, the task comparison's
  // local frames and the wrist path call this once per configuration).
  group.to_full(model, q_group, data.q_full);
  chain_forward_kinematics(model, group.end_effector.link, data.q_full.data(), data);
  return data.X_WL[static_cast<std::size_t>(group.end_effector.link)] * group.end_effector.X_LT;
}

void end_effector_jacobian(const Model& model, const Group& group, const Data& data,
                           Eigen::Ref<Jacobian6X> J) {
  const int ee = group.end_effector.link;
  AGP_DEMAND(ee >= 0 && ee < model.num_links(), "group '" << group.name << "' has no end effector");
  AGP_DEMAND(J.cols() == group.nv, "end_effector_jacobian: J has "
                                       << J.cols() << " columns, group '" << group.name
                                       << "' has nv = " << group.nv);
  J.setZero();
  const Iso3 X_WT = data.X_WL[static_cast<std::size_t>(ee)] * group.end_effector.X_LT;
  const Vec3 p_WT = X_WT.translation();
  // Tangent offsets: group coordinates are ordered like group.joints, nv per joint.
  // Only ancestors of the end-effector link (and the link itself) move the tool.
  for (int k = ee; k > 0; k = model.parent_link(k)) {
    const auto it = std::lower_bound(group.joints.begin(), group.joints.end(), k);
    if (it == group.joints.end() || *it != k) continue;
    const auto i = static_cast<std::size_t>(it - group.joints.begin());
    int v = 0;  // tangent offset of joint i
    for (std::size_t m = 0; m < i; ++m) v += model.joint(group.joints[m]).nv;
    const Joint& j = model.joint(k);
    const Iso3& X_WL = data.X_WL[static_cast<std::size_t>(k)];
    const Vec3 p_WL = X_WL.translation();
    switch (j.type) {
      case JointType::kRevolute:
      case JointType::kContinuous: {
        const Vec3 a_W = X_WL.linear() * j.axis;
        J.block<3, 1>(0, v) = a_W.cross(p_WT - p_WL);
        J.block<3, 1>(3, v) = a_W;
        break;
      }
      case JointType::kPrismatic:
        J.block<3, 1>(0, v) = X_WL.linear() * j.axis;
        break;
      case JointType::kBall:
        for (int c = 0; c < 3; ++c) {
          const Vec3 a_W = X_WL.linear().col(c);
          J.block<3, 1>(0, v + c) = a_W.cross(p_WT - p_WL);
          J.block<3, 1>(3, v + c) = a_W;
        }
        break;
      case JointType::kFixed:
        break;
    }
  }
}

}  // namespace agp
