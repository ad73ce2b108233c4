#include <algorithm>
#include <cmath>
#include <limits>

#include "kernel.hpp"

namespace agp::collision_detail {

void ObstacleSet::clear() {
  spheres.clear();
  boxes.clear();
  cylinders.clear();
  capsules.clear();
  nodes.clear();
  items.clear();
}

void ObstacleSet::add(const Geometry& g, const Iso3& X_KG) {
  const Vec3 c = X_KG.translation();
  const Mat3 R = X_KG.linear();
  auto f = [](double x) { return static_cast<float>(x); };
  const double bound = primitive_bounding_radius(g);
  Item item{c, R, Vec3::Zero(), NodeKind::kSphere, 0, bound <= kSmallObstacle};
  switch (g.type) {
    case GeometryType::kSphere:
      item.R = Mat3::Identity();
      item.h = Vec3::Constant(g.radius);
      item.index = num_spheres();
      spheres.push_back({f(c.x()), f(c.y()), f(c.z()), f(g.radius)});
      break;
    case GeometryType::kBox: {
      BoxObstacle b{};
      for (int i = 0; i < 3; ++i) {
        b.c[i] = f(c(i));
        b.h[i] = f(0.5 * g.size(i));
      }
      // Row i of R^T (the box's i-th axis in K) maps K offsets to box coordinates.
      set_axes(b, R);
      b.bound = f(bound);
      item.kind = NodeKind::kBox;
      item.h = 0.5 * g.size;
      item.index = num_boxes();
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
      o.bound = f(bound);
      const bool cyl = g.type == GeometryType::kCylinder;
      item.kind = cyl ? NodeKind::kCylinder : NodeKind::kCapsule;
      item.h = Vec3(g.radius, g.radius, 0.5 * g.length + (cyl ? 0.0 : g.radius));
      item.index = cyl ? num_cylinders() : num_capsules();
      (cyl ? cylinders : capsules).push_back(o);
      break;
    }
  }
  items.push_back(item);
}

namespace {

using Item = ObstacleSet::Item;

// Box in the frame R (columns: axes in K) containing every item: per axis the range of the
// items' support (exact for boxes, conservative for the round primitives' boxes).
struct Bound {
  Mat3 R;
  Vec3 lo, hi;
  double area() const {
    const Vec3 d = hi - lo;
    return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
  }
};

Bound bound_in(const Mat3& R, const Item* const* b, const Item* const* e) {
  Bound out{R, Vec3::Constant(std::numeric_limits<double>::infinity()),
            Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (const Item* const* it = b; it != e; ++it) {
    const Item& x = **it;
    const Mat3 A = (R.transpose() * x.R).cwiseAbs();  // |e_k . axis_j|
    const Vec3 p = R.transpose() * x.c;
    const Vec3 r = A * x.h;
    out.lo = out.lo.cwiseMin(p - r);
    out.hi = out.hi.cwiseMax(p + r);
  }
  return out;
}

// Two frames are the same box frame when one's axes are the other's up to order and sign.
bool same_frame(const Mat3& A, const Mat3& B) {
  const Mat3 P = (A.transpose() * B).cwiseAbs();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::min(std::abs(P(i, j)), std::abs(P(i, j) - 1.0)) > 1e-9) return false;
  return true;
}

// The tightest (by surface area) of the boxes in K's frame and in the items' own frames.
Bound best_bound(const Item* const* b, const Item* const* e) {
  Bound best = bound_in(Mat3::Identity(), b, e);
  std::vector<Mat3> tried{Mat3::Identity()};
  for (const Item* const* it = b; it != e; ++it) {
    const Mat3& R = (*it)->R;
    if (std::any_of(tried.begin(), tried.end(), [&](const Mat3& T) { return same_frame(T, R); }))
      continue;
    tried.push_back(R);
    const Bound cand = bound_in(R, b, e);
    if (cand.area() < best.area()) best = cand;
  }
  return best;
}

void emit_leaf(std::vector<BvhNode>& nodes, const Item& x) {
  BvhNode n;
  n.kind = x.kind;
  n.index = x.index;
  n.precheck = x.small && x.kind != NodeKind::kSphere;
  nodes.push_back(n);
  nodes.back().skip = static_cast<std::int32_t>(nodes.size());
}

// Fewer items than this go in as plain leaves: an inner node over two leaves costs about as
// much as it saves.
constexpr int kMinInner = 3;

void build(std::vector<BvhNode>& nodes, const Item** b, const Item** e) {
  const int n = static_cast<int>(e - b);
  if (n < kMinInner) {
    for (const Item** it = b; it != e; ++it) emit_leaf(nodes, **it);
    return;
  }
  const Bound bd = best_bound(b, e);
  // Float box grown to absorb rounding: of the box parameters (relative 1e-7) and of the
  // kernel's float arithmetic on points within tens of metres.
  const Vec3 mid = 0.5 * (bd.lo + bd.hi);
  const Vec3 half = 0.5 * (bd.hi - bd.lo);
  const Vec3 c = bd.R * mid;
  const double grow = 1e-5 + 1e-6 * (c.cwiseAbs().maxCoeff() + half.maxCoeff());
  BvhNode inner;
  inner.kind = NodeKind::kInner;
  for (int i = 0; i < 3; ++i) {
    inner.box.c[i] = static_cast<float>(c(i));
    inner.box.h[i] = static_cast<float>(half(i) + grow);
  }
  set_axes(inner.box, bd.R);
  inner.box.bound = static_cast<float>(half.norm() + grow);
  const std::size_t at = nodes.size();
  nodes.push_back(inner);

  // Split along the box's longest axis at the cut with the smallest total surface of the two
  // sides' boxes (in this node's frame).
  int axis = 0;
  half.maxCoeff(&axis);
  const Vec3 e_axis = bd.R.col(axis);
  std::sort(b, e,
            [&](const Item* x, const Item* y) { return e_axis.dot(x->c) < e_axis.dot(y->c); });
  // The two sides' boxes for every cut from prefix and suffix sweeps (min and max are exact,
  // so each box is the one bound_in would give for that side).
  std::vector<Bound> prefix;
  prefix.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) prefix.push_back(bound_in(bd.R, b + k, b + k + 1));
  std::vector<Bound> suffix = prefix;
  for (std::size_t k = 1; k < prefix.size(); ++k) {
    prefix[k].lo = prefix[k].lo.cwiseMin(prefix[k - 1].lo);
    prefix[k].hi = prefix[k].hi.cwiseMax(prefix[k - 1].hi);
  }
  for (std::size_t k = suffix.size() - 1; k-- > 0;) {
    suffix[k].lo = suffix[k].lo.cwiseMin(suffix[k + 1].lo);
    suffix[k].hi = suffix[k].hi.cwiseMax(suffix[k + 1].hi);
  }
  int cut = n / 2;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const double cost = prefix[uk - 1].area() * k + suffix[uk].area() * (n - k);
    if (cost < best) {
      best = cost;
      cut = k;
    }
  }
  build(nodes, b, b + cut);
  build(nodes, b + cut, e);
  nodes[at].skip = static_cast<std::int32_t>(nodes.size());
}

}  // namespace

void ObstacleSet::finish() {
  nodes.clear();
  std::vector<const Item*> ptr;
  ptr.reserve(items.size());
  for (const Item& x : items) ptr.push_back(&x);
  build(nodes, ptr.data(), ptr.data() + ptr.size());
}

}  // namespace agp::collision_detail
