#pragma once
// A planning group: the joints that move (MoveIt's JointModelGroup), the posture at which every
// other joint is held, and an end effector. Group configurations hold only the moving joints'
// coordinates, in the order of `joints` (topological), each joint's nq values contiguous.

#include <string>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct EndEffector {
  std::string name;              // e.g. "right_hand"
  int link = -1;                 // link index, e.g. of "RightHand"
  Iso3 X_LT = Iso3::Identity();  // tool frame in the link frame
};

struct Group {
  std::string name;
  std::vector<int> joints;     // link indices k whose joint joints()[k] moves, ascending
  std::vector<int> q_offsets;  // offset of joints[i]'s coordinates in the group configuration
  int nq = 0;                  // group configuration size
  int nv = 0;                  // group tangent size
  VecX fixed_posture;          // full configuration (model.nq()) giving the held joints
  EndEffector end_effector;

  // Full configuration from a group configuration: fixed_posture with the group's coordinates
  // overwritten. `q_full` must have model.nq() entries.
  void to_full(const Model& model, ConfigView q_group, Eigen::Ref<VecX> q_full) const;
  // Group configuration read out of a full configuration.
  void from_full(const Model& model, const VecX& q_full, ConfigSpan q_group) const;
};

// Builds the group of the chain of joints from `first_joint` to `last_joint` (names; the chain
// must run from first down to last), e.g. jRightC7Shoulder_rotx .. jRightWrist_rotz. Names of
// revolute joints merged into a ball joint name that ball joint.
Group make_chain_group(const Model& model, const std::string& group_name,
                       const std::string& first_joint, const std::string& last_joint);

// Builds a group from an explicit list of joint names (any order; sorted topologically).
Group make_group(const Model& model, const std::string& group_name,
                 const std::vector<std::string>& joint_names);

// Sets the end effector by link name and tool frame.
void set_end_effector(const Model& model, Group& group, const std::string& link_name,
                      const Iso3& X_LT = Iso3::Identity(), const std::string& name = {});

// Sets the held posture from (joint name, value) pairs; unnamed joints keep model.neutral().
// Ball joints take four values (w, x, y, z); a merged revolute name sets its Euler component.
void set_fixed_posture(const Model& model, Group& group,
                       const std::vector<std::pair<std::string, std::vector<double>>>& values);

// The links whose world pose depends on the group's coordinates (descendants of a group joint),
// ascending. All other links are static for a given fixed posture.
std::vector<int> moving_links(const Model& model, const Group& group);

}  // namespace agp
