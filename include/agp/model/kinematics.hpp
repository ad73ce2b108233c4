#pragma once
// Forward kinematics and the end-effector pose as free functions over (Model, Data).

#include "agp/core/types.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Fills data.X_WL and data.X_PL for the full configuration q (model.nq() values).
void forward_kinematics(const Model& model, ConfigView q, Data& data);

// Pose of joint k's motion X_J(q) (joint frame to child link frame).
Iso3 joint_transform(const Joint& joint, ConfigView q_full);

// Pose of the group's tool frame in the world for a group configuration (uses data as scratch).
Iso3 end_effector_pose(const Model& model, const Group& group, ConfigView q_group, Data& data);

}  // namespace agp
