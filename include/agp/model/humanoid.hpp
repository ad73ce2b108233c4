#pragma once
// Named planning groups of the default humanoid (data/human_gazebo/humanSubject01_48dof.urdf),
// usable with either form of the model (revolute or ball-merged: the revolute names of a merged
// joint resolve to the ball joint).
//
//   right_arm        jRightC7Shoulder_rotx .. jRightWrist_rotz, end effector RightHand
//                    (8 revolute joints; merged: 1 revolute + shoulder ball + 2 + 2)
//   right_arm_torso  jL5S1_rotx .. jRightWrist_rotz: right_arm plus the spine jL5S1_*, jL4L3_*,
//                    jL1T12_*, jT9T8_* (17 revolute joints)
//   left_arm, left_arm_torso   the mirror images, end effector LeftHand

#include <string>
#include <vector>

#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct NamedChain {
  std::string name;
  std::string first_joint;
  std::string last_joint;
  std::string end_effector_link;
};

const std::vector<NamedChain>& humanoid_groups();

// The named humanoid group with its end effector; throws naming the known groups otherwise.
Group make_humanoid_group(const Model& model, const std::string& name);

}  // namespace agp
