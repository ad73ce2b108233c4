#pragma once
// Loading a kinematic model from URDF (parsed by urdfdom; the raw XML is validated first because
// urdfdom accepts joint cycles, links with two parents, lower > upper, zero axes, negative
// sizes and drops collision elements it cannot read). Every error names the file, the line and
// the element, e.g. "robot.urdf:12: joint 'j1': lower limit 2 > upper limit 1".
//
// Supported: revolute, continuous, prismatic and fixed joints with limits; collision boxes,
// cylinders, spheres and <capsule radius length> (not URDF 1.0, used by some tools; length
// excludes the caps, like cylinders along z). Collision meshes are rejected (naming the link):
// agp checks collisions on primitives only. Visual elements are ignored. Mimic tags are ignored
// (the follower becomes an independent joint). Floating and planar joints are rejected.
//
// Links are numbered depth first from the root, children in document order, so that a chain's
// links and coordinates are contiguous.

#include <string>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct UrdfOptions {
  // Turn each human-gazebo style 3-DoF joint (three revolute joints with orthogonal axes on two
  // massless, geometry-free intermediate links, the 2nd and 3rd with identity origins) into one
  // ball joint with swing-twist limits (thesis 2.3.1; docs/model.md says how the axes and limits
  // are chosen).
  bool merge_ball_joints = false;
  // Pose of the root link in the world.
  Iso3 base_pose = Iso3::Identity();
};

Model load_urdf(const std::string& path, const UrdfOptions& options = {});

// The same from URDF text; `source` names it in error messages.
Model load_urdf_string(const std::string& xml, const std::string& source,
                       const UrdfOptions& options = {});

}  // namespace agp
