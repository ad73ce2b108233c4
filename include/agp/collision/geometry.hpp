#pragma once
// Exact geometry of the collision primitives (box, sphere, cylinder, capsule) in double
// precision: point distances, sphere tests and a GJK distance between two primitives. These are
// the slow, exact references: the checker uses them once per environment (static links against
// obstacles) and when classifying self-collision pairs; the tests use them as an oracle that
// does not depend on FCL.
//
// Conventions (agp/model/model.hpp): a primitive's own frame G is centred on it, cylinders and
// capsules along its z axis; `Geometry::X_LG` poses G in its owner's frame (a link, or the world
// for an obstacle). The functions below take an extra pose X_FO of the owner in a common frame F.

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Distance from point p_G (in the primitive's own frame G) to the solid primitive; 0 inside.
double distance_to_primitive_local(const Geometry& g, const Vec3& p_G);

// Distance from p_F to the solid primitive owned by a frame posed at X_FO; 0 inside.
double distance_to_primitive(const Geometry& g, const Iso3& X_FO, const Vec3& p_F);

// True when the closed ball (c_F, r) meets the solid primitive (distance <= r).
bool sphere_meets_primitive(const Geometry& g, const Iso3& X_FO, const Vec3& c_F, double r);

// Support point of the solid primitive in its own frame: argmax over the primitive of <x, d>.
Vec3 support_local(const Geometry& g, const Vec3& d_G);

// Distance between two solid primitives owned by frames posed at X_FA and X_FB (GJK on the
// primitives' cores, spheres and capsules as a point and a segment with a radius, so their
// distances are exact). 0 when they intersect. Accurate to about 1e-9 m for boxes, spheres and
// capsules; curved cylinders converge to 1e-9 relative within the iteration budget.
double primitive_distance(const Geometry& a, const Iso3& X_FA, const Geometry& b, const Iso3& X_FB);

// primitive_distance(...) <= tolerance.
bool primitives_intersect(const Geometry& a, const Iso3& X_FA, const Geometry& b, const Iso3& X_FB,
                          double tolerance = 1e-9);

// Radius of the smallest ball centred at the primitive's centre (origin of G) containing it.
double primitive_bounding_radius(const Geometry& g);

}  // namespace agp
