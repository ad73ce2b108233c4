#pragma once
// Forward kinematics, the end-effector pose and its Jacobian as free functions over
// (Model, Data). None of them allocates.

#include <span>

#include "agp/core/types.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Fills data.X_WL and data.X_PL for the full configuration q (model.nq() values). Ball joint
// quaternions are normalised on the fly (a slightly denormalised input still gives a rotation).
void forward_kinematics(const Model& model, ConfigView q, Data& data);

// Recomputes only the links in `links` (ascending, closed under "child of a listed link", e.g.
// moving_links(model, group)) for the full configuration q. The poses of all other links must
// already be in `data` from an earlier forward_kinematics with the same held posture: this is
// the planner's fast path, where the held joints never change between queries.
void forward_kinematics(const Model& model, std::span<const int> links, ConfigView q, Data& data);

// Full forward kinematics for a group configuration (held joints from group.fixed_posture);
// data.q_full receives the full configuration.
void group_forward_kinematics(const Model& model, const Group& group, ConfigView q_group,
                              Data& data);

// Pose of joint k's motion X_J(q) (joint frame to child link frame).
Iso3 joint_transform(const Joint& joint, ConfigView q_full);

// Pose of the group's tool frame in the world for a group configuration. Computes the poses of
// the tool's link and its ancestors only: afterwards data holds those (what
// end_effector_jacobian reads) and data.q_full the full configuration; other links' poses are
// left as they were.
Iso3 end_effector_pose(const Model& model, const Group& group, ConfigView q_group, Data& data);

// Geometric Jacobian of the tool frame, expressed in the world frame, for the configuration
// whose forward kinematics is in `data` (e.g. right after end_effector_pose). Rows 0-2: linear
// velocity of the tool origin, rows 3-5: angular velocity; one column per group tangent
// coordinate (group.nv). A ball joint's three columns are for the rotation vector applied on the
// right, q <- q * exp(delta), delta in the child link's frame (how ConfigSpace and the IK step
// ball joints). Joints that do not move the end effector get zero columns.
using Jacobian6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
void end_effector_jacobian(const Model& model, const Group& group, const Data& data,
                           Eigen::Ref<Jacobian6X> J);

}  // namespace agp
