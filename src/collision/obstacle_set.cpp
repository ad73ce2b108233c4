#include "kernel.hpp"

namespace agp::collision_detail {

void ObstacleSet::clear() {
  for (auto* v : {&sp_x, &sp_y, &sp_z, &sp_r, &bx_x, &bx_y, &bx_z, &bx_hx, &bx_hy, &bx_hz, &cy_x, &cy_y,
                  &cy_z, &cy_ux, &cy_uy, &cy_uz, &cy_h, &cy_r, &ca_x, &ca_y, &ca_z, &ca_ux, &ca_uy,
                  &ca_uz, &ca_h, &ca_r})
    v->clear();
  for (auto& v : bx_a) v.clear();
}

void ObstacleSet::add(const Geometry& g, const Iso3& X_KG) {
  const Vec3 c = X_KG.translation();
  const Mat3 R = X_KG.linear();
  auto f = [](double x) { return static_cast<float>(x); };
  switch (g.type) {
    case GeometryType::kSphere:
      sp_x.push_back(f(c.x()));
      sp_y.push_back(f(c.y()));
      sp_z.push_back(f(c.z()));
      sp_r.push_back(f(g.radius));
      break;
    case GeometryType::kBox:
      bx_x.push_back(f(c.x()));
      bx_y.push_back(f(c.y()));
      bx_z.push_back(f(c.z()));
      // Row i of R^T (the box's i-th axis in K) maps K offsets to box coordinates.
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) bx_a[3 * i + j].push_back(f(R(j, i)));
      bx_hx.push_back(f(0.5 * g.size.x()));
      bx_hy.push_back(f(0.5 * g.size.y()));
      bx_hz.push_back(f(0.5 * g.size.z()));
      break;
    case GeometryType::kCylinder:
    case GeometryType::kCapsule: {
      const Vec3 u = R.col(2);
      const bool cyl = g.type == GeometryType::kCylinder;
      (cyl ? cy_x : ca_x).push_back(f(c.x()));
      (cyl ? cy_y : ca_y).push_back(f(c.y()));
      (cyl ? cy_z : ca_z).push_back(f(c.z()));
      (cyl ? cy_ux : ca_ux).push_back(f(u.x()));
      (cyl ? cy_uy : ca_uy).push_back(f(u.y()));
      (cyl ? cy_uz : ca_uz).push_back(f(u.z()));
      (cyl ? cy_h : ca_h).push_back(f(0.5 * g.length));
      (cyl ? cy_r : ca_r).push_back(f(g.radius));
      break;
    }
  }
}

}  // namespace agp::collision_detail
