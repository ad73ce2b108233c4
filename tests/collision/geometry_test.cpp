// Exact primitive geometry: the GJK distance agrees with closed forms (sphere against anything
// reduces to a point distance, axis-aligned boxes), is symmetric, never exceeds the distance of
// sampled point pairs, and (with FCL) gives the same intersection answers as FCL.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agp/collision/geometry.hpp"
#include "agp/core/random.hpp"
#include "test_models.hpp"

#ifdef AGP_HAVE_FCL
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#endif

namespace agp {
namespace {

Iso3 random_pose(Rng& rng, double extent) {
  Iso3 X = Iso3::Identity();
  Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Vec3(rng.uniform(-extent, extent), rng.uniform(-extent, extent),
                         rng.uniform(-extent, extent));
  return X;
}

Geometry random_primitive(Rng& rng) {
  switch (rng.uniform_index(4)) {
    case 0:
      return test::box(
          Vec3(rng.uniform(0.02, 0.4), rng.uniform(0.02, 0.4), rng.uniform(0.02, 0.4)));
    case 1:
      return test::sphere(rng.uniform(0.02, 0.2));
    case 2:
      return test::cylinder(rng.uniform(0.02, 0.2), rng.uniform(0.02, 0.4));
    default:
      return test::capsule(rng.uniform(0.02, 0.2), rng.uniform(0.0, 0.4));
  }
}

// A point of the solid primitive (rejection from its bounding box), in its own frame.
Vec3 point_in(const Geometry& g, Rng& rng) {
  const double b = primitive_bounding_radius(g);
  for (;;) {
    const Vec3 p(rng.uniform(-b, b), rng.uniform(-b, b), rng.uniform(-b, b));
    if (distance_to_primitive_local(g, p) == 0.0) return p;
  }
}

TEST(Geometry, PointDistances) {
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::box(Vec3(2, 2, 2)), Vec3(2, 0, 0)), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::box(Vec3(2, 2, 2)), Vec3(2, 2, 1)),
                   std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::box(Vec3(2, 2, 2)), Vec3(0.5, 0.5, 0.5)), 0.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::cylinder(1, 2), Vec3(3, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::cylinder(1, 2), Vec3(0, 0, 3)), 2.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::cylinder(1, 2), Vec3(4, 0, 5)), 5.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::capsule(1, 2), Vec3(0, 0, 3)), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::capsule(1, 2), Vec3(3, 0, 0.5)), 2.0);
  EXPECT_DOUBLE_EQ(distance_to_primitive_local(test::sphere(1), Vec3(0, 3, 0)), 2.0);
  // The owner pose is applied: a box at x = 10.
  EXPECT_DOUBLE_EQ(distance_to_primitive(test::box(Vec3(2, 2, 2), test::at(10, 0, 0)),
                                         Iso3::Identity(), Vec3(12, 0, 0)),
                   1.0);
}

TEST(Geometry, GjkAgreesWithPointDistancesForSpheres) {
  // Sphere cores are points: GJK on (point, primitive) must equal the closed-form distance.
  Rng rng(3);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Geometry a = random_primitive(rng);
    const Iso3 X_a = random_pose(rng, 0.3);
    const Geometry s = test::sphere(rng.uniform(0.01, 0.1));
    const Iso3 X_s = random_pose(rng, 0.6);
    const double closed =
        std::max(distance_to_primitive(a, X_a, X_s.translation()) - s.radius, 0.0);
    const double gjk = primitive_distance(a, X_a, s, X_s);
    worst = std::max(worst, std::abs(gjk - closed));
    ASSERT_NEAR(gjk, closed, 1e-7) << "case " << i << " type " << static_cast<int>(a.type);
  }
  std::printf("  worst |GJK - closed form| = %.3g m\n", worst);
}

TEST(Geometry, GjkAxisAlignedBoxes) {
  Rng rng(4);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 ha(rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3));
    const Vec3 hb(rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3));
    const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double exact = (c.cwiseAbs() - ha - hb).cwiseMax(0.0).norm();
    const double gjk = primitive_distance(test::box(2 * ha), Iso3::Identity(), test::box(2 * hb),
                                          test::at(c.x(), c.y(), c.z()));
    ASSERT_NEAR(gjk, exact, 1e-9) << "case " << i;
  }
}

TEST(Geometry, GjkIsSymmetricAndBelowSampledPairs) {
  Rng rng(5);
  for (int i = 0; i < 3000; ++i) {
    const Geometry a = random_primitive(rng), b = random_primitive(rng);
    const Iso3 Xa = random_pose(rng, 0.4), Xb = random_pose(rng, 0.4);
    const double dab = primitive_distance(a, Xa, b, Xb);
    const double dba = primitive_distance(b, Xb, a, Xa);
    ASSERT_NEAR(dab, dba, 1e-7) << "case " << i;
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 50; ++k)
      sampled = std::min(sampled, ((Xa * point_in(a, rng)) - (Xb * point_in(b, rng))).norm());
    ASSERT_LE(dab, sampled + 1e-9) << "case " << i;
  }
}

// primitives_intersect answers pairs whose bounding spheres are apart without GJK: it must
// say what the distance says, for primitives placed off their link origin (X_LG) and at every
// range, both tolerances, far pairs (screened) and near ones (GJK) alike.
TEST(Geometry, IntersectionAgreesWithTheDistance) {
  Rng rng(7);
  int far = 0, hits = 0;
  for (int i = 0; i < 20000; ++i) {
    Geometry a = random_primitive(rng), b = random_primitive(rng);
    a.X_LG = random_pose(rng, 0.2);
    b.X_LG = random_pose(rng, 0.2);
    const Iso3 Xa = random_pose(rng, 0.6), Xb = random_pose(rng, 0.6);
    const double d = primitive_distance(a, Xa, b, Xb);
    for (const double tolerance : {0.0, 0.05}) {
      ASSERT_EQ(primitives_intersect(a, Xa, b, Xb, tolerance), d <= tolerance)
          << "case " << i << ", distance " << d << ", tolerance " << tolerance;
      hits += d <= tolerance ? 1 : 0;
    }
    const Vec3 gap = Xa * a.X_LG.translation() - Xb * b.X_LG.translation();
    far += gap.norm() > primitive_bounding_radius(a) + primitive_bounding_radius(b) + 0.05 ? 1 : 0;
  }
  EXPECT_GT(far, 5000);   // the screen answered these
  EXPECT_GT(hits, 1000);  // and GJK found these in contact
}

#ifdef AGP_HAVE_FCL
std::shared_ptr<fcl::CollisionGeometryd> fcl_shape(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kBox:
      return std::make_shared<fcl::Boxd>(g.size.x(), g.size.y(), g.size.z());
    case GeometryType::kSphere:
      return std::make_shared<fcl::Sphered>(g.radius);
    case GeometryType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(g.radius, g.length);
    case GeometryType::kCapsule:
      return std::make_shared<fcl::Capsuled>(g.radius, g.length);
  }
  return nullptr;
}

TEST(Geometry, IntersectionAgreesWithFcl) {
  Rng rng(6);
  int intersecting = 0, disagreements = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Geometry a = random_primitive(rng), b = random_primitive(rng);
    const Iso3 Xa = random_pose(rng, 0.3), Xb = random_pose(rng, 0.3);
    fcl::CollisionObjectd oa(fcl_shape(a), Xa), ob(fcl_shape(b), Xb);
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(&oa, &ob, req, res);
    const double d = primitive_distance(a, Xa, b, Xb);
    const bool ours = d <= 1e-9;
    intersecting += ours ? 1 : 0;
    if (ours != res.isCollision()) {
      // Only near-contacts may differ (FCL's GJK/EPA tolerances are about 1e-6).
      ++disagreements;
      EXPECT_LT(d, 1e-5) << "case " << i << ": ours " << ours << " (distance " << d << "), FCL "
                         << res.isCollision();
    }
  }
  EXPECT_GT(intersecting, n / 10);
  EXPECT_LT(intersecting, n * 9 / 10);
  EXPECT_LE(disagreements, 5);
}
#endif

}  // namespace
}  // namespace agp
