#include "agp/collision/environment.hpp"

#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace {

void demand_size(double x, const std::string& what, const char* field) {
  AGP_DEMAND(std::isfinite(x) && x > 0.0,
             what << ": " << field << " must be positive and finite, got " << x);
}

Obstacle& add(Environment& env, const std::string& name, Geometry g, const Iso3& X_WO) {
  g.X_LG = X_WO;
  validate_geometry(g, "obstacle '" + name + "'");
  env.obstacles.push_back({name, g});
  return env.obstacles.back();
}

}  // namespace

void validate_geometry(const Geometry& g, const std::string& what) {
  AGP_DEMAND(g.X_LG.matrix().allFinite(), what << ": pose is not finite");
  const Mat3 R = g.X_LG.linear();
  const double orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  AGP_DEMAND(orthogonality < 1e-6 && R.determinant() > 0.0,
             what << ": pose rotation is not a rotation matrix (|R^T R - I| = " << orthogonality
                  << ", det = " << R.determinant() << ")");
  switch (g.type) {
    case GeometryType::kBox:
      demand_size(g.size.x(), what, "box size x");
      demand_size(g.size.y(), what, "box size y");
      demand_size(g.size.z(), what, "box size z");
      break;
    case GeometryType::kSphere:
      demand_size(g.radius, what, "sphere radius");
      break;
    case GeometryType::kCylinder:
      demand_size(g.radius, what, "cylinder radius");
      demand_size(g.length, what, "cylinder length");
      break;
    case GeometryType::kCapsule:
      demand_size(g.radius, what, "capsule radius");
      AGP_DEMAND(std::isfinite(g.length) && g.length >= 0.0,
                 what << ": capsule length must be non-negative and finite, got " << g.length);
      break;
  }
}

Obstacle& Environment::add_box(const std::string& name, const Vec3& size, const Iso3& X_WO) {
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = size;
  return add(*this, name, g, X_WO);
}

Obstacle& Environment::add_sphere(const std::string& name, double radius, const Iso3& X_WO) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.radius = radius;
  return add(*this, name, g, X_WO);
}

Obstacle& Environment::add_cylinder(const std::string& name, double radius, double length,
                                    const Iso3& X_WO) {
  Geometry g;
  g.type = GeometryType::kCylinder;
  g.radius = radius;
  g.length = length;
  return add(*this, name, g, X_WO);
}

Obstacle& Environment::add_capsule(const std::string& name, double radius, double length,
                                   const Iso3& X_WO) {
  Geometry g;
  g.type = GeometryType::kCapsule;
  g.radius = radius;
  g.length = length;
  return add(*this, name, g, X_WO);
}

}  // namespace agp
