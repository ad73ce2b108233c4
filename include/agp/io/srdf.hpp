#pragma once
// Semantic robot description (MoveIt SRDF): planning groups, named group states, disabled
// self-collision pairs and end effectors. Names are checked against the model; errors name the
// file, line and element. Group members follow MoveIt: <link> adds the link's parent joint,
// <joint> the joint, <chain base_link tip_link> the joints from base (exclusive) down to tip,
// <group> a previously or later defined group. With a ball-merged model, the revolute names of
// a merged joint resolve to the ball joint.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct SrdfGroup {
  std::string name;
  std::vector<std::string> joints;  // model joint names (fixed ones included), topological
  std::vector<std::string> links;   // links named by the group (its <link> and chain links)
};

struct SrdfGroupState {
  std::string group;
  std::string name;
  // (joint name, values): one value per 1-DoF joint; ball joints take four (w x y z).
  std::vector<std::pair<std::string, std::vector<double>>> values;
};

struct SrdfDisabledCollision {
  std::string link1, link2;
  std::string reason;  // "Adjacent", "Never", "Default", ... (may be empty)
};

struct SrdfEndEffector {
  std::string name;
  std::string group;         // the end effector's own group (e.g. "hand")
  std::string parent_link;   // link it is attached to (e.g. "panda_link8")
  std::string parent_group;  // the arm group, may be empty
};

struct Srdf {
  std::string robot_name;
  std::string source;
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledCollision> disabled_collisions;
  std::vector<SrdfEndEffector> end_effectors;
  std::vector<std::string> passive_joints;

  const SrdfGroup* find_group(const std::string& name) const;
  const SrdfGroupState* find_group_state(const std::string& group, const std::string& name) const;
};

Srdf load_srdf(const std::string& path, const Model& model);
Srdf load_srdf_string(const std::string& xml, const std::string& source, const Model& model);

// A planning Group from an SRDF group (fixed joints dropped). The end effector is the
// parent_link of an SRDF end effector whose parent_group is this group, if any, else the
// deepest group link.
Group make_srdf_group(const Model& model, const Srdf& srdf, const std::string& group_name);

// Disabled pairs as link indices (first < second), for the collision checker.
std::vector<std::pair<int, int>> disabled_collision_pairs(const Model& model, const Srdf& srdf);

}  // namespace agp
