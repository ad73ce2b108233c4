#pragma once
// Small hand-built models for the collision tests, whose answers are known by construction.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp::test {

inline Geometry box(const Vec3& size, const Iso3& X = Iso3::Identity()) {
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = size;
  g.X_LG = X;
  return g;
}
inline Geometry sphere(double r, const Iso3& X = Iso3::Identity()) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.radius = r;
  g.X_LG = X;
  return g;
}
inline Geometry cylinder(double r, double length, const Iso3& X = Iso3::Identity()) {
  Geometry g;
  g.type = GeometryType::kCylinder;
  g.radius = r;
  g.length = length;
  g.X_LG = X;
  return g;
}
inline Geometry capsule(double r, double length, const Iso3& X = Iso3::Identity()) {
  Geometry g;
  g.type = GeometryType::kCapsule;
  g.radius = r;
  g.length = length;
  g.X_LG = X;
  return g;
}
inline Iso3 at(double x, double y, double z) {
  Iso3 X = Iso3::Identity();
  X.translation() = Vec3(x, y, z);
  return X;
}
// A primitive along x (cylinders and capsules are built along z).
inline Iso3 along_x(double x, double y, double z) {
  Iso3 X = at(x, y, z);
  X.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  return X;
}

inline Joint revolute(const std::string& name, const Iso3& X_PJ, const Vec3& axis,
                      double lo = -std::numbers::pi, double hi = std::numbers::pi) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.X_PJ = X_PJ;
  j.axis = axis;
  j.lower = lo;
  j.upper = hi;
  return j;
}
inline Joint fixed(const std::string& name, const Iso3& X_PJ) {
  Joint j;
  j.name = name;
  j.type = JointType::kFixed;
  j.X_PJ = X_PJ;
  return j;
}

// A three-joint arm on a static base, with a pair of each self-collision kind:
//   base (box, static) -j1 (yaw)- l1 (cylinder along x, 0.5 m) -fixed- stub (sphere at the j1
//   axis, always inside the base box) ; l1 -j2 (yaw at x = 0.5)- mid (no geometry) -j3 (pitch)-
//   l2 (capsule along x, reaching back over the base when folded) ; base -fixed- far (sphere 5 m
//   away, static).
// Pairs with a moving link: base-l1 adjacent, base-stub always, base-l2 sometimes, l1-stub
// adjacent, l1-l2 adjacent (through the geometry-less mid), l1-far / stub-far / l2-far never,
// stub-l2 sometimes.
inline Model toy_arm(const Iso3& base_pose = Iso3::Identity()) {
  Model::Builder b("toy_arm");
  const int base = b.add_root("base", base_pose);
  b.add_geometry(base, box(Vec3(0.2, 0.2, 0.1), at(0, 0, 0.05)));
  const int l1 = b.add_link("l1", base, revolute("j1", at(0, 0, 0.1), Vec3::UnitZ()));
  b.add_geometry(l1, cylinder(0.03, 0.5, along_x(0.25, 0, 0)));
  const int stub = b.add_link("stub", l1, fixed("j_stub", Iso3::Identity()));
  b.add_geometry(stub, sphere(0.04));
  const int mid = b.add_link("mid", l1, revolute("j2", at(0.5, 0, 0), Vec3::UnitZ()));
  const int l2 = b.add_link("l2", mid, revolute("j3", Iso3::Identity(), Vec3::UnitY(), -1.5, 1.5));
  b.add_geometry(l2, capsule(0.03, 0.4, along_x(0.25, 0, 0)));
  const int far = b.add_link("far", base, fixed("j_far", at(5, 0, 0)));
  b.add_geometry(far, sphere(0.1));
  return std::move(b).finalize();
}

inline Group toy_group(const Model& m) { return make_group(m, "arm", {"j1", "j2", "j3"}); }

// A one-joint pendulum: a small sphere 1 m from a yaw joint at the origin.
inline Model pendulum(double sphere_radius) {
  Model::Builder b("pendulum");
  b.add_root("base");
  const int rod = b.add_link("rod", 0, revolute("j", Iso3::Identity(), Vec3::UnitZ(), -3.0, 3.0));
  b.add_geometry(rod, sphere(sphere_radius, at(1, 0, 0)));
  return std::move(b).finalize();
}

}  // namespace agp::test
