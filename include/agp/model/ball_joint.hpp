#pragma once
// Ball joints merged from three revolute joints (agp/io/urdf.hpp, UrdfOptions::merge_ball_joints)
// and conversions between the two forms of the same body (thesis 2.3.1 models the shoulder and
// the other 3-DoF joints of the human as quaternion joints).
//
// A ball joint merged from revolute joints with unit axes e1, e2, e3 (chain order, stored in
// Joint::merged_axes, all expressed in the ball's joint frame because the second and third
// origins are identities) has the rotation R = Rot(e1, a1) Rot(e2, a2) Rot(e3, a3). Going back,
// the angles are the intrinsic Euler angles about (e1, e2, e3); there are two solutions (a
// second one with a2 -> pi - a2), and the one closer to the revolute limits is returned.

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Rotation of the merged ball joint `ball` for the revolute angles (chain order).
Quat euler_to_ball(const Joint& ball, const Vec3& angles);

// Revolute angles (chain order) giving the rotation q. Of the two Euler solutions, the one with
// the smaller violation of the revolute limits (recovered from the ball's limit box) is chosen;
// angles are wrapped by 2 pi into the limits where that helps.
Vec3 ball_to_euler(const Joint& ball, const Quat& q);

// The revolute limits (lower, upper per chain axis) a merged ball joint was built from.
void merged_revolute_limits(const Joint& ball, Vec3& lower, Vec3& upper);

// Converts a full configuration of the revolute-form model into one of the ball-form model of
// the same body (joints matched by name; merged revolute names by Joint::merged_from), and back.
// Throws agp::Error naming a joint that has no counterpart or a size mismatch.
void revolute_to_ball(const Model& revolute_model, ConfigView q_revolute, const Model& ball_model,
                      ConfigSpan q_ball);
void ball_to_revolute(const Model& ball_model, ConfigView q_ball, const Model& revolute_model,
                      ConfigSpan q_revolute);

}  // namespace agp
