#pragma once
// Conservative sphere covers of collision primitives (issue 2, item 4).
//
// A cover of primitive P with excess e is a set of balls whose union CONTAINS P and whose every
// point lies within e of P. The first property makes the sphere model conservative (no missed
// collision); the second bounds its false positives. Spheres (and the spheres of a spherized
// URDF) are kept as they are.
//
// Each ball is the circumscribed ball of one cell of a partition of P, so containment holds by
// construction; the excess of every ball is computed exactly from the support function of P
// (excess of ball (c, R) over convex P = max(0, R + max_|n|=1 (n.c - h_P(n)))), and the cell
// sizes are searched for the fewest balls whose excess is at most e:
//   box       a uniform grid of cells (nx, ny, nz);
//   cylinder  uniform slabs along the axis, each slab a central disk plus rings cut into
//             sectors; the ball of a ring sector sits on the sector's bisector;
//   capsule   balls on the axis segment, radius sqrt(r^2 + h^2), plus the two end-cap balls.
// docs/collision.md gives the derivations.

#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct Sphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

// Covers in the primitive's own frame (centred, cylinder and capsule along z). Throw agp::Error
// for non-positive sizes or excess, or when the cover would need more than kMaxCoverSpheres.
std::vector<Sphere> cover_box(const Vec3& size, double max_excess);
std::vector<Sphere> cover_cylinder(double radius, double length, double max_excess);
std::vector<Sphere> cover_capsule(double radius, double length, double max_excess);

// Cover of g in its owner's frame (g.X_LG applied). A sphere primitive is returned as is.
std::vector<Sphere> sphere_cover(const Geometry& g, double max_excess);

// Largest distance from a point of the ball (center_G, radius) to the solid primitive, computed
// exactly from the support function (see above); center in the primitive's own frame.
double ball_excess(const Geometry& g, const Vec3& center_G, double radius);

constexpr int kMaxCoverSpheres = 4096;

}  // namespace agp
