// Sphere covers: the union contains the primitive (points sampled inside it, on its surface,
// edges and corners, are covered) and every sphere point is within the excess of the
// primitive (points sampled on every sphere's surface); the closed-form excess agrees with the
// sampled one.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agp/collision/geometry.hpp"
#include "agp/collision/sphere_cover.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "test_models.hpp"

namespace agp {
namespace {

Vec3 random_unit(Rng& rng) {
  Vec3 v(rng.normal(), rng.normal(), rng.normal());
  return v.normalized();
}

// A point of the solid primitive: uniform inside, or on its boundary (faces, edges, corners).
Vec3 sample_in(const Geometry& g, Rng& rng, bool boundary) {
  const double h = 0.5 * g.length;
  switch (g.type) {
    case GeometryType::kBox: {
      Vec3 p(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      if (boundary) {
        // Push 1, 2 or 3 coordinates to the faces: faces, edges and corners.
        const int n = 1 + static_cast<int>(rng.uniform_index(3));
        for (int i = 0; i < n; ++i) {
          const int axis = static_cast<int>(rng.uniform_index(3));
          p[axis] = rng.uniform01() < 0.5 ? -1.0 : 1.0;
        }
      }
      return p.cwiseProduct(0.5 * g.size);
    }
    case GeometryType::kCylinder: {
      const double theta = rng.uniform(0, 2 * std::numbers::pi);
      double rho = g.radius * std::sqrt(rng.uniform01());
      double z = rng.uniform(-h, h);
      if (boundary) {
        const auto k = rng.uniform_index(3);
        if (k != 1) rho = g.radius;                                   // side or rim
        if (k != 0) z = rng.uniform01() < 0.5 ? -h : h;               // cap or rim
      }
      return Vec3(rho * std::cos(theta), rho * std::sin(theta), z);
    }
    case GeometryType::kCapsule: {
      if (boundary) return Vec3(0, 0, rng.uniform(-h, h)) + g.radius * random_unit(rng);
      for (;;) {
        const Vec3 p(rng.uniform(-g.radius, g.radius), rng.uniform(-g.radius, g.radius),
                     rng.uniform(-h - g.radius, h + g.radius));
        if (distance_to_primitive_local(g, p) == 0.0) return p;
      }
    }
    case GeometryType::kSphere:
      return g.radius * std::cbrt(rng.uniform01()) * random_unit(rng);
  }
  return Vec3::Zero();
}

struct CoverCase {
  const char* name;
  Geometry geometry;
  double excess;
};

std::vector<CoverCase> cases() {
  using test::box;
  using test::capsule;
  using test::cylinder;
  return {
      {"human hand box", box(Vec3(0.11145, 0.16718, 0.039266)), 0.01},
      {"human pelvis box", box(Vec3(0.13815, 0.24914, 0.097469)), 0.01},
      {"book box", box(Vec3(0.2, 0.15, 0.03)), 0.01},
      {"tiny box", box(Vec3(0.004, 0.006, 0.002)), 0.01},
      {"cube tight", box(Vec3(0.1, 0.1, 0.1)), 0.005},
      {"human forearm cylinder", cylinder(0.019633, 0.22247), 0.01},
      {"human upper arm cylinder", cylinder(0.029449, 0.26994), 0.01},
      {"human shoulder cylinder", cylinder(0.023574, 0.13047), 0.01},
      {"cup cylinder", cylinder(0.04, 0.12), 0.01},
      {"fat cylinder", cylinder(0.15, 0.3), 0.01},
      {"disk cylinder", cylinder(0.1, 0.01), 0.005},
      {"capsule", capsule(0.05, 0.3), 0.01},
      {"short capsule", capsule(0.02, 0.0), 0.01},
  };
}

TEST(SphereCover, ContainsThePrimitiveAndStaysWithinTheExcess) {
  Rng rng(7);
  for (const CoverCase& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<Sphere> cover = sphere_cover(c.geometry, c.excess);
    ASSERT_FALSE(cover.empty());
    // Containment: 20000 points inside and 20000 on the boundary.
    int uncovered = 0;
    for (int i = 0; i < 40000; ++i) {
      const Vec3 p = sample_in(c.geometry, rng, i % 2 == 1);
      bool covered = false;
      for (const Sphere& s : cover) covered = covered || (p - s.center).norm() <= s.radius + 1e-12;
      uncovered += covered ? 0 : 1;
    }
    EXPECT_EQ(uncovered, 0);
    // Excess: points on every sphere's surface.
    double worst = 0.0;
    for (const Sphere& s : cover) {
      double sampled = 0.0;
      for (int i = 0; i < 2000; ++i) {
        const Vec3 p = s.center + s.radius * random_unit(rng);
        sampled = std::max(sampled, distance_to_primitive_local(c.geometry, p));
      }
      for (int a = 0; a < 3; ++a)
        for (double sign : {-1.0, 1.0}) {
          const Vec3 p = s.center + sign * s.radius * Vec3::Unit(a);
          sampled = std::max(sampled, distance_to_primitive_local(c.geometry, p));
        }
      const double formula = ball_excess(c.geometry, s.center, s.radius);
      // The closed form is the exact maximum: never below the sampled one, and close to it.
      EXPECT_GE(formula + 1e-12, sampled);
      EXPECT_LE(formula - sampled, 0.05 * formula + 2e-4);
      worst = std::max(worst, sampled);
    }
    EXPECT_LE(worst, c.excess + 1e-12);
    std::printf("  %-26s %4zu spheres, worst sampled excess %.4f m (bound %.4f m)\n", c.name,
                cover.size(), worst, c.excess);
  }
}

TEST(SphereCover, FewSpheresForTheHumanArm) {
  // Regression guard on the search: the thin arm cylinders need only a row of spheres.
  EXPECT_LE(cover_cylinder(0.019633, 0.22247, 0.01).size(), 8u);
  EXPECT_LE(cover_cylinder(0.029449, 0.26994, 0.01).size(), 30u);
  EXPECT_LE(cover_box(Vec3(0.11145, 0.16718, 0.039266), 0.01).size(), 72u);
  // A sphere is its own cover.
  const auto s = sphere_cover(test::sphere(0.3, test::at(1, 2, 3)), 0.01);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].radius, 0.3);
  EXPECT_TRUE(s[0].center.isApprox(Vec3(1, 2, 3)));
}

TEST(SphereCover, AppliesTheGeometryPose) {
  Iso3 X = test::along_x(0.3, -0.2, 0.1);
  const Geometry g = test::cylinder(0.03, 0.4, X);
  const auto cover = sphere_cover(g, 0.01);
  const auto local = cover_cylinder(0.03, 0.4, 0.01);
  ASSERT_EQ(cover.size(), local.size());
  for (std::size_t i = 0; i < cover.size(); ++i) {
    EXPECT_TRUE(cover[i].center.isApprox(X * local[i].center, 1e-12));
    EXPECT_EQ(cover[i].radius, local[i].radius);
  }
}

TEST(SphereCover, BallExcessClosedForms) {
  // A ball centred in a box of half extents (1, 2, 3) with radius 1.5 protrudes by 0.5 along x.
  EXPECT_NEAR(ball_excess(test::box(Vec3(2, 4, 6)), Vec3::Zero(), 1.5), 0.5, 1e-12);
  // Centred at a corner: protrusion R along the diagonal.
  EXPECT_NEAR(ball_excess(test::box(Vec3(2, 2, 2)), Vec3(1, 1, 1), 0.5), 0.5, 1e-12);
  // Inside: no excess.
  EXPECT_EQ(ball_excess(test::box(Vec3(2, 2, 2)), Vec3::Zero(), 0.5), 0.0);
  // Cylinder: a ball on the axis at the cap centre protrudes by R above the cap.
  EXPECT_NEAR(ball_excess(test::cylinder(1, 2), Vec3(0, 0, 1), 0.25), 0.25, 1e-12);
  // Capsule: ball on the axis, radius r + 0.1.
  EXPECT_NEAR(ball_excess(test::capsule(0.2, 1), Vec3(0, 0, 0.3), 0.3), 0.1, 1e-12);
  // Sphere.
  EXPECT_NEAR(ball_excess(test::sphere(1), Vec3(0.5, 0, 0), 1), 0.5, 1e-12);
}

TEST(SphereCover, RejectsBadInput) {
  EXPECT_THROW(cover_box(Vec3(0.1, -0.1, 0.1), 0.01), Error);
  EXPECT_THROW(cover_box(Vec3(0.1, 0.1, 0.1), 0.0), Error);
  EXPECT_THROW(cover_cylinder(0.1, std::nan(""), 0.01), Error);
  EXPECT_THROW(cover_capsule(-1, 0.1, 0.01), Error);
  // More than kMaxCoverSpheres: the message says what to do.
  try {
    cover_box(Vec3(2, 2, 2), 0.001);
    FAIL() << "expected agp::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("raise max_sphere_excess"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace agp
