#pragma once
// The world the robot moves in: obstacles as primitives with poses (box, sphere, cylinder,
// capsule). Obstacles move between tasks; the environment is cheap to rebuild.

#include <string>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct Obstacle {
  std::string name;
  Geometry geometry;  // geometry.X_LG is the pose of the obstacle in the world, X_WO
};

struct Environment {
  std::vector<Obstacle> obstacles;

  // Convenience builders; sizes are checked (positive, finite) and the error names `name`.
  Obstacle& add_box(const std::string& name, const Vec3& size, const Iso3& X_WO);
  Obstacle& add_sphere(const std::string& name, double radius, const Iso3& X_WO);
  Obstacle& add_cylinder(const std::string& name, double radius, double length, const Iso3& X_WO);
  Obstacle& add_capsule(const std::string& name, double radius, double length, const Iso3& X_WO);
};

// An object held by the robot (the thesis's book or cup): a primitive fixed to a link. It
// collides with the world and with every link but `link` and `touch_links`.
struct AttachedObject {
  std::string name;
  int link = -1;
  Geometry geometry;  // geometry.X_LG is the pose of the object in the link frame
  std::vector<int> touch_links;
};

// Checks a primitive's numbers (finite pose, positive finite sizes); throws naming `what`.
void validate_geometry(const Geometry& g, const std::string& what);

}  // namespace agp
