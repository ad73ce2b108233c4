#include <algorithm>

#include "kernel.hpp"

namespace agp::collision_detail {

void ObstacleSet::clear() {
  spheres.clear();
  boxes.clear();
  cylinders.clear();
  capsules.clear();
  small_boxes = small_cylinders = small_capsules = 0;
}

void ObstacleSet::add(const Geometry& g, const Iso3& X_KG) {
  const Vec3 c = X_KG.translation();
  const Mat3 R = X_KG.linear();
  auto f = [](double x) { return static_cast<float>(x); };
  const float bound = f(primitive_bounding_radius(g));
  switch (g.type) {
    case GeometryType::kSphere:
      spheres.push_back({f(c.x()), f(c.y()), f(c.z()), f(g.radius)});
      break;
    case GeometryType::kBox: {
      BoxObstacle b{};
      for (int i = 0; i < 3; ++i) {
        b.c[i] = f(c(i));
        b.h[i] = f(0.5 * g.size(i));
        // Row i of R^T (the box's i-th axis in K) maps K offsets to box coordinates.
        for (int j = 0; j < 3; ++j) b.a[3 * i + j] = f(R(j, i));
      }
      b.bound = bound;
      boxes.push_back(b);
      break;
    }
    case GeometryType::kCylinder:
    case GeometryType::kCapsule: {
      AxisObstacle o{};
      const Vec3 u = R.col(2);
      for (int i = 0; i < 3; ++i) {
        o.c[i] = f(c(i));
        o.u[i] = f(u(i));
      }
      o.h = f(0.5 * g.length);
      o.r = f(g.radius);
      o.bound = bound;
      (g.type == GeometryType::kCylinder ? cylinders : capsules).push_back(o);
      break;
    }
  }
}

namespace {
template <class T>
int small_first(std::vector<T>& v) {
  const auto it = std::stable_partition(v.begin(), v.end(), [](const T& o) {
    return static_cast<double>(o.bound) <= ObstacleSet::kSmallObstacle;
  });
  return static_cast<int>(it - v.begin());
}
}  // namespace

void ObstacleSet::finish() {
  small_boxes = small_first(boxes);
  small_cylinders = small_first(cylinders);
  small_capsules = small_first(capsules);
}

}  // namespace agp::collision_detail
