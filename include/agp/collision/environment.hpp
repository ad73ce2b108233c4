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

// A contact the checker ignores (MoveIt's allowed collision matrix entry for a world object):
// obstacle `obstacle` may touch the robot link or attached object named `link`, e.g. a table the
// held object rests on, or the floor under the feet.
struct AllowedContact {
  std::string obstacle;
  std::string link;
};

struct Environment {
  std::vector<Obstacle> obstacles;
  std::vector<AllowedContact> allowed;  // names are checked when given to a checker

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

// Checks a primitive's numbers (finite pose whose linear part is a rotation, positive finite
// sizes; a capsule's length may be 0); throws naming `what` and the value.
void validate_geometry(const Geometry& g, const std::string& what);

}  // namespace agp
