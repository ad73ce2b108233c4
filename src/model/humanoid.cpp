#include "agp/model/humanoid.hpp"

#include "agp/core/error.hpp"

namespace agp {

const std::vector<NamedChain>& humanoid_groups() {
  static const std::vector<NamedChain> groups = {
      {"right_arm", "jRightC7Shoulder_rotx", "jRightWrist_rotz", "RightHand"},
      {"right_arm_torso", "jL5S1_rotx", "jRightWrist_rotz", "RightHand"},
      {"left_arm", "jLeftC7Shoulder_rotx", "jLeftWrist_rotz", "LeftHand"},
      {"left_arm_torso", "jL5S1_rotx", "jLeftWrist_rotz", "LeftHand"},
  };
  return groups;
}

Group make_humanoid_group(const Model& model, const std::string& name) {
  std::string known;
  for (const NamedChain& c : humanoid_groups()) {
    if (c.name == name) {
      Group g = make_chain_group(model, c.name, c.first_joint, c.last_joint);
      set_end_effector(model, g, c.end_effector_link, Iso3::Identity(), c.end_effector_link);
      return g;
    }
    known += (known.empty() ? "" : ", ") + c.name;
  }
  AGP_THROW("unknown humanoid group '" << name << "' (known: " << known << ")");
}

}  // namespace agp
