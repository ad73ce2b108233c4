#include "agp/collision/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace agp {

namespace {

double half_length(const Geometry& g) {
  return 0.5 * g.length;
}

// The core of a primitive for GJK: spheres and capsules are a point and a segment grown by a
// radius (their distances then come out exact); boxes and cylinders are their own core.
double core_margin(const Geometry& g) {
  return (g.type == GeometryType::kSphere || g.type == GeometryType::kCapsule) ? g.radius : 0.0;
}

Vec3 core_support_local(const Geometry& g, const Vec3& d) {
  switch (g.type) {
    case GeometryType::kSphere:
      return Vec3::Zero();
    case GeometryType::kCapsule:
      return Vec3(0.0, 0.0, d.z() >= 0.0 ? half_length(g) : -half_length(g));
    case GeometryType::kBox:
    case GeometryType::kCylinder:
      return support_local(g, d);
  }
  return Vec3::Zero();
}

struct PosedCore {
  const Geometry* g;
  Iso3 X_FG;  // pose of the primitive's own frame in F
  Vec3 support(const Vec3& d_F) const {
    const Vec3 d_G = X_FG.linear().transpose() * d_F;
    return X_FG * core_support_local(*g, d_G);
  }
};

// Closest point to the origin of a simplex of 1..4 points; reduces the simplex to the points
// that support it. Returns true when the origin is inside a tetrahedron (intersection).
struct Simplex {
  Vec3 w[4];
  int n = 0;
};

Vec3 closest_segment(Simplex& s) {
  const Vec3 a = s.w[0], b = s.w[1];
  const Vec3 ab = b - a;
  const double denom = ab.squaredNorm();
  const double t = denom > 0.0 ? -a.dot(ab) / denom : 0.0;
  if (t <= 0.0) {
    s.n = 1;
    return a;
  }
  if (t >= 1.0) {
    s.w[0] = b;
    s.n = 1;
    return b;
  }
  return a + t * ab;
}

// Ericson, Real-Time Collision Detection, 5.1.5 (closest point on a triangle), with p = origin.
Vec3 closest_triangle(const Vec3& a, const Vec3& b, const Vec3& c, Simplex& out) {
  const Vec3 ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    out.w[0] = a;
    out.n = 1;
    return a;
  }
  const Vec3 bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    out.w[0] = b;
    out.n = 1;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    out.w[0] = a;
    out.w[1] = b;
    out.n = 2;
    return a + v * ab;
  }
  const Vec3 cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    out.w[0] = c;
    out.n = 1;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    out.w[0] = a;
    out.w[1] = c;
    out.n = 2;
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    out.w[0] = b;
    out.w[1] = c;
    out.n = 2;
    return b + w * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(std::abs(sum) > 0.0)) {  // degenerate triangle: fall back to its edges
    Simplex e1{{a, b}, 2}, e2{{a, c}, 2}, e3{{b, c}, 2};
    const Vec3 p1 = closest_segment(e1), p2 = closest_segment(e2), p3 = closest_segment(e3);
    const double n1 = p1.squaredNorm(), n2 = p2.squaredNorm(), n3 = p3.squaredNorm();
    if (n1 <= n2 && n1 <= n3) {
      out = e1;
      return p1;
    }
    if (n2 <= n3) {
      out = e2;
      return p2;
    }
    out = e3;
    return p3;
  }
  const double denom = 1.0 / sum;
  const double v = vb * denom, w = vc * denom;
  out.w[0] = a;
  out.w[1] = b;
  out.w[2] = c;
  out.n = 3;
  return a + ab * v + ac * w;
}

// Origin and d on opposite sides of plane (a, b, c)?
bool origin_outside_face(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 n = (b - a).cross(c - a);
  const double sign_origin = -a.dot(n);
  const double sign_d = (d - a).dot(n);
  return sign_origin * sign_d < 0.0;
}

Vec3 closest_tetrahedron(Simplex& s, bool& inside) {
  const Vec3 a = s.w[0], b = s.w[1], c = s.w[2], d = s.w[3];
  const Vec3* faces[4][4] = {
      {&a, &b, &c, &d}, {&a, &c, &d, &b}, {&a, &d, &b, &c}, {&b, &d, &c, &a}};
  // A flat tetrahedron has no inside: take the closest of its faces.
  const double scale =
      std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (d - a).squaredNorm()});
  const double vol6 = (b - a).dot((c - a).cross(d - a));
  const bool flat = std::abs(vol6) <= 1e-12 * scale * std::sqrt(scale);
  inside = !flat;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_p = a;
  Simplex best_s = s;
  for (const auto& f : faces) {
    if (flat || origin_outside_face(*f[0], *f[1], *f[2], *f[3])) {
      inside = false;
      Simplex t;
      const Vec3 p = closest_triangle(*f[0], *f[1], *f[2], t);
      const double n = p.squaredNorm();
      if (n < best) {
        best = n;
        best_p = p;
        best_s = t;
      }
    }
  }
  if (!inside) s = best_s;
  return best_p;
}

// GJK distance between the cores (van den Bergen 1999 style with Johnson-free closest-point
// routines). Returns 0 when the cores intersect.
double gjk_core_distance(const PosedCore& A, const PosedCore& B) {
  Vec3 v = A.X_FG.translation() - B.X_FG.translation();
  if (v.squaredNorm() < 1e-24) v = Vec3::UnitX();
  Simplex s;
  // Start from an actual point of the difference set.
  v = A.support(-v) - B.support(v);
  s.w[0] = v;
  s.n = 1;
  for (int iter = 0; iter < 256; ++iter) {
    const double vv = v.squaredNorm();
    if (vv < 1e-28) return 0.0;
    const Vec3 w = A.support(-v) - B.support(v);
    // Converged: the support point does not get closer to the origin than the current estimate
    // (relative gap 1e-13 on the squared distance, i.e. ~5e-14 on the distance).
    if (vv - v.dot(w) <= 1e-13 * vv + 1e-30) break;
    bool repeat = false;
    for (int i = 0; i < s.n; ++i) repeat = repeat || (s.w[i] - w).squaredNorm() < 1e-28;
    if (repeat) break;
    s.w[s.n++] = w;
    bool inside = false;
    switch (s.n) {
      case 2:
        v = closest_segment(s);
        break;
      case 3: {
        Simplex t;
        v = closest_triangle(s.w[0], s.w[1], s.w[2], t);
        s = t;
        break;
      }
      case 4:
        v = closest_tetrahedron(s, inside);
        if (inside) return 0.0;
        break;
      default:
        break;
    }
  }
  return v.norm();
}

}  // namespace

double distance_to_primitive_local(const Geometry& g, const Vec3& p) {
  switch (g.type) {
    case GeometryType::kSphere:
      return std::max(p.norm() - g.radius, 0.0);
    case GeometryType::kBox: {
      const Vec3 d = (p.cwiseAbs() - 0.5 * g.size).cwiseMax(0.0);
      return d.norm();
    }
    case GeometryType::kCylinder: {
      const double rho = std::hypot(p.x(), p.y());
      const double dr = std::max(rho - g.radius, 0.0);
      const double dz = std::max(std::abs(p.z()) - half_length(g), 0.0);
      return std::hypot(dr, dz);
    }
    case GeometryType::kCapsule: {
      const double z = std::clamp(p.z(), -half_length(g), half_length(g));
      return std::max((p - Vec3(0.0, 0.0, z)).norm() - g.radius, 0.0);
    }
  }
  return 0.0;
}

double distance_to_primitive(const Geometry& g, const Iso3& X_FO, const Vec3& p_F) {
  const Iso3 X_FG = X_FO * g.X_LG;
  return distance_to_primitive_local(g, X_FG.inverse() * p_F);
}

bool sphere_meets_primitive(const Geometry& g, const Iso3& X_FO, const Vec3& c_F, double r) {
  return distance_to_primitive(g, X_FO, c_F) <= r;
}

Vec3 support_local(const Geometry& g, const Vec3& d) {
  switch (g.type) {
    case GeometryType::kSphere: {
      const double n = d.norm();
      return n > 0.0 ? Vec3(g.radius * d / n) : Vec3(g.radius, 0.0, 0.0);
    }
    case GeometryType::kBox:
      return Vec3(d.x() >= 0.0 ? 0.5 * g.size.x() : -0.5 * g.size.x(),
                  d.y() >= 0.0 ? 0.5 * g.size.y() : -0.5 * g.size.y(),
                  d.z() >= 0.0 ? 0.5 * g.size.z() : -0.5 * g.size.z());
    case GeometryType::kCylinder: {
      const double rho = std::hypot(d.x(), d.y());
      const double z = d.z() >= 0.0 ? half_length(g) : -half_length(g);
      if (rho > 0.0) return Vec3(g.radius * d.x() / rho, g.radius * d.y() / rho, z);
      return Vec3(g.radius, 0.0, z);
    }
    case GeometryType::kCapsule: {
      const double n = d.norm();
      const Vec3 s = n > 0.0 ? Vec3(g.radius * d / n) : Vec3(g.radius, 0.0, 0.0);
      return s + Vec3(0.0, 0.0, d.z() >= 0.0 ? half_length(g) : -half_length(g));
    }
  }
  return Vec3::Zero();
}

double primitive_distance(const Geometry& a, const Iso3& X_FA, const Geometry& b,
                          const Iso3& X_FB) {
  const PosedCore A{&a, X_FA * a.X_LG};
  const PosedCore B{&b, X_FB * b.X_LG};
  const double core = gjk_core_distance(A, B);
  return std::max(core - core_margin(a) - core_margin(b), 0.0);
}

bool primitives_intersect(const Geometry& a, const Iso3& X_FA, const Geometry& b, const Iso3& X_FB,
                          double tolerance) {
  // Bounding spheres first (each primitive's is centred on its origin): the distance is at least
  // the gap between them, so a pair that far apart needs no GJK. Most pairs of a scene are (a
  // static body's links against the obstacles, set_environment).
  const Vec3 c_a = X_FA * a.X_LG.translation();
  const Vec3 c_b = X_FB * b.X_LG.translation();
  const double gap =
      (c_a - c_b).norm() - primitive_bounding_radius(a) - primitive_bounding_radius(b);
  if (gap > tolerance + 1e-9 * (1.0 + c_a.norm() + c_b.norm())) return false;
  return primitive_distance(a, X_FA, b, X_FB) <= tolerance;
}

double primitive_bounding_radius(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kSphere:
      return g.radius;
    case GeometryType::kBox:
      return 0.5 * g.size.norm();
    case GeometryType::kCylinder:
      return std::hypot(g.radius, half_length(g));
    case GeometryType::kCapsule:
      return half_length(g) + g.radius;
  }
  return 0.0;
}

}  // namespace agp
