#pragma once
// The fused forward-kinematics + collision kernel (private to src/collision), templated on the
// lane type: V = float checks one configuration (the scalar reference path), V = F8 checks
// eight, one per SIMD lane. Both instantiations run the same arithmetic.
//
// Data layout (all in the checker frame K, single precision, structure of arrays):
//  - bodies: one per moving group joint, in topological order; a body's frame F is
//    F_parent * C * M(q) with C constant and M a rotation about z (revolute: the joint axis is
//    turned onto z once, at construction), a translation along z (prismatic) or a quaternion
//    rotation (ball). Links rigidly attached below a joint belong to its body.
//  - links: each moving link with geometry (and the attached object) is a run of spheres in its
//    body's frame plus a bounding sphere;
//  - spheres: x[], y[], z[], r[] (radii grown by the numeric margin);
//  - obstacles: one ObstacleSet per link, struct of arrays by primitive type: the world
//    obstacles that link may touch (within its reach) and the exact primitives of the static
//    links it is checked against.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "agp/collision/geometry.hpp"
#include "agp/core/types.hpp"
#include "agp/model/model.hpp"
#include "simd.hpp"

namespace agp::collision_detail {

enum class Motion : std::uint8_t { kRevolute, kPrismatic, kBall };

struct BodyProgram {
  int parent = -1;  // body index, or -1 when the parent link is static
  Motion motion = Motion::kRevolute;
  int q = 0;  // first coordinate in the group configuration
  // C: rotation row-major (9) then translation (3): the joint frame (turned so that the axis
  // is z) in the parent body's frame, or in K when the parent is static.
  float C[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
};

struct LinkProgram {
  int link = -1;  // model link index, -1 for the attached object
  int body = 0;
  int s0 = 0, s1 = 0;  // spheres [s0, s1)
  float bs[4] = {0, 0, 0, 0};  // bounding sphere in the body frame: x, y, z, r
};

struct SphereArrays {
  std::vector<float> x, y, z, r;
  int size() const { return static_cast<int>(x.size()); }
  void push(const Vec3& c, double radius) {
    x.push_back(static_cast<float>(c.x()));
    y.push_back(static_cast<float>(c.y()));
    z.push_back(static_cast<float>(c.z()));
    r.push_back(static_cast<float>(radius));
  }
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    r.clear();
  }
};

// Obstacles of one type are stored contiguously, one small record each (one base pointer, the
// fields of a record on one or two cache lines; the kernel broadcasts them to the lanes).
struct SphereObstacle {
  float x, y, z, r;
};
struct BoxObstacle {
  float c[3];  // centre
  float a[9];  // rows: the box axes in K (R^T), so a * (p - c) is p in box coordinates
  float h[3];  // half extents
  float bound;  // bounding radius
};
struct AxisObstacle {  // cylinder or capsule
  float c[3];  // centre
  float u[3];  // unit axis
  float h;     // half length (capsule: of the segment)
  float r;     // radius
  float bound;  // bounding radius
  float pad[3];
};

struct ObstacleSet {
  std::vector<SphereObstacle> spheres;
  std::vector<BoxObstacle> boxes;
  std::vector<AxisObstacle> cylinders, capsules;
  // The first small_* records of each type are small (bounding radius <= kSmallObstacle): the
  // kernel tests a link's bounding sphere against their bounding sphere first, which is cheaper
  // than the exact test and rejects most of them (books, cans); large ones (shelf boards, walls)
  // would pass it anyway.
  int small_boxes = 0, small_cylinders = 0, small_capsules = 0;
  static constexpr double kSmallObstacle = 0.25;

  int num_spheres() const { return static_cast<int>(spheres.size()); }
  int num_boxes() const { return static_cast<int>(boxes.size()); }
  int num_cylinders() const { return static_cast<int>(cylinders.size()); }
  int num_capsules() const { return static_cast<int>(capsules.size()); }
  int size() const { return num_spheres() + num_boxes() + num_cylinders() + num_capsules(); }

  void clear();
  // Adds primitive g whose own frame is posed at X_KG in K.
  void add(const Geometry& g, const Iso3& X_KG);
  // Puts the small records of each type first; call once after the adds.
  void finish();
};

// Everything the kernel reads, as flat views.
struct KernelInput {
  const BodyProgram* bodies = nullptr;
  int num_bodies = 0;
  const LinkProgram* links = nullptr;
  int num_links = 0;
  const float *sx = nullptr, *sy = nullptr, *sz = nullptr, *sr = nullptr;
  const ObstacleSet* sets = nullptr;  // one per link
  // Self-collision pairs, CSR over links: link i is tested against links
  // pair_other[pair_begin[i] .. pair_begin[i + 1]), all earlier than i.
  const int* pair_begin = nullptr;
  const int* pair_other = nullptr;
  int num_spheres = 0;
  int nq = 0;
};

template <class V>
struct Workspace {
  std::vector<V> frames;      // 12 per body
  std::vector<V> wx, wy, wz;  // world (K) sphere centres
  std::vector<V> bx, by, bz;  // world (K) link bounding sphere centres
  std::vector<V> q;           // configuration coordinates
  std::vector<char> ready;    // per link: sphere centres computed in this run
  void resize(int bodies, int spheres, int links, int nq) {
    ready.resize(static_cast<std::size_t>(links));
    frames.resize(static_cast<std::size_t>(12 * bodies));
    wx.resize(static_cast<std::size_t>(spheres));
    wy.resize(static_cast<std::size_t>(spheres));
    wz.resize(static_cast<std::size_t>(spheres));
    bx.resize(static_cast<std::size_t>(links));
    by.resize(static_cast<std::size_t>(links));
    bz.resize(static_cast<std::size_t>(links));
    q.resize(static_cast<std::size_t>(nq));
  }
};

struct KernelCounts {
  std::uint64_t link_tests = 0;    // vector tests (multiply by active lanes)
  std::uint64_t sphere_tests = 0;  // vector tests
};

// ------------------------------------------------------------------ primitive tests
// Each returns the lanes where the sphere (p, r) meets the primitive (closed sets: touching
// counts as contact).

template <class V>
inline auto sphere_sphere(const V& px, const V& py, const V& pz, float r, float ox, float oy, float oz,
                          float orad) {
  const V dx = px - ox, dy = py - oy, dz = pz - oz;
  const float rr = r + orad;
  return dx * dx + dy * dy + dz * dz <= Lanes<V>::splat(rr * rr);
}

template <class V>
inline auto sphere_sphere_v(const V& px, const V& py, const V& pz, float r, const V& ox, const V& oy,
                            const V& oz, float orad) {
  const V dx = px - ox, dy = py - oy, dz = pz - oz;
  const float rr = r + orad;
  return dx * dx + dy * dy + dz * dz <= Lanes<V>::splat(rr * rr);
}

template <class V>
inline auto sphere_box(const V& px, const V& py, const V& pz, float r, const BoxObstacle& b) {
  const V dx = px - b.c[0], dy = py - b.c[1], dz = pz - b.c[2];
  const V lx = dx * b.a[0] + dy * b.a[1] + dz * b.a[2];
  const V ly = dx * b.a[3] + dy * b.a[4] + dz * b.a[5];
  const V lz = dx * b.a[6] + dy * b.a[7] + dz * b.a[8];
  const V zero = Lanes<V>::splat(0.0f);
  const V ex = vmax(vabs(lx) - b.h[0], zero);
  const V ey = vmax(vabs(ly) - b.h[1], zero);
  const V ez = vmax(vabs(lz) - b.h[2], zero);
  return ex * ex + ey * ey + ez * ez <= Lanes<V>::splat(r * r);
}

template <class V>
inline auto sphere_cylinder(const V& px, const V& py, const V& pz, float r, const AxisObstacle& o) {
  const V dx = px - o.c[0], dy = py - o.c[1], dz = pz - o.c[2];
  const V t = dx * o.u[0] + dy * o.u[1] + dz * o.u[2];
  // Radial vector formed explicitly: |d|^2 - t^2 would cancel catastrophically near the axis.
  const V wx = dx - t * o.u[0], wy = dy - t * o.u[1], wz = dz - t * o.u[2];
  const V zero = Lanes<V>::splat(0.0f);
  const V da = vmax(vabs(t) - o.h, zero);
  const V dr = vmax(vsqrt(wx * wx + wy * wy + wz * wz) - o.r, zero);
  return da * da + dr * dr <= Lanes<V>::splat(r * r);
}

template <class V>
inline auto sphere_capsule(const V& px, const V& py, const V& pz, float r, const AxisObstacle& o) {
  const V dx = px - o.c[0], dy = py - o.c[1], dz = pz - o.c[2];
  const V t = vmin(vmax(dx * o.u[0] + dy * o.u[1] + dz * o.u[2], Lanes<V>::splat(-o.h)), Lanes<V>::splat(o.h));
  const V wx = dx - t * o.u[0], wy = dy - t * o.u[1], wz = dz - t * o.u[2];
  const float rr = r + o.r;
  return wx * wx + wy * wy + wz * wz <= Lanes<V>::splat(rr * rr);
}

// ------------------------------------------------------------------ forward kinematics
template <class V>
inline void body_frame(const KernelInput& in, Workspace<V>& ws, int bi) {
  using L = Lanes<V>;
  const BodyProgram& b = in.bodies[bi];
  V A[12];
  if (b.parent < 0) {
    for (int k = 0; k < 12; ++k) A[k] = L::splat(b.C[k]);
  } else {
    const V* P = &ws.frames[static_cast<std::size_t>(12 * b.parent)];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        A[3 * i + j] = P[3 * i] * b.C[j] + P[3 * i + 1] * b.C[3 + j] + P[3 * i + 2] * b.C[6 + j];
      }
      A[9 + i] = P[3 * i] * b.C[9] + P[3 * i + 1] * b.C[10] + P[3 * i + 2] * b.C[11] + P[9 + i];
    }
  }
  V* F = &ws.frames[static_cast<std::size_t>(12 * bi)];
  const V* q = ws.q.data() + b.q;
  switch (b.motion) {
    case Motion::kRevolute: {
      V s, c;
      sincos(q[0], s, c);
      for (int i = 0; i < 3; ++i) {
        const V a0 = A[3 * i], a1 = A[3 * i + 1];
        F[3 * i] = c * a0 + s * a1;
        F[3 * i + 1] = c * a1 - s * a0;
        F[3 * i + 2] = A[3 * i + 2];
        F[9 + i] = A[9 + i];
      }
      break;
    }
    case Motion::kPrismatic: {
      const V d = q[0];
      for (int i = 0; i < 3; ++i) {
        F[3 * i] = A[3 * i];
        F[3 * i + 1] = A[3 * i + 1];
        F[3 * i + 2] = A[3 * i + 2];
        F[9 + i] = A[9 + i] + d * A[3 * i + 2];
      }
      break;
    }
    case Motion::kBall: {
      const V w = q[0], x = q[1], y = q[2], z = q[3];
      // Rotation of the normalised quaternion (so a slightly denormalised input is still a
      // rotation): s = 2 / |q|^2.
      const V s = L::splat(2.0f) / (w * w + x * x + y * y + z * z);
      const V one = L::splat(1.0f);
      V R[9];
      R[0] = one - s * (y * y + z * z);
      R[1] = s * (x * y - w * z);
      R[2] = s * (x * z + w * y);
      R[3] = s * (x * y + w * z);
      R[4] = one - s * (x * x + z * z);
      R[5] = s * (y * z - w * x);
      R[6] = s * (x * z - w * y);
      R[7] = s * (y * z + w * x);
      R[8] = one - s * (x * x + y * y);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          F[3 * i + j] = A[3 * i] * R[j] + A[3 * i + 1] * R[3 + j] + A[3 * i + 2] * R[6 + j];
        }
        F[9 + i] = A[9 + i];
      }
      break;
    }
  }
}

// Every body frame and sphere centre (no test), for the FK benchmarks.
template <class V>
inline void sphere_kinematics(const KernelInput& in, Workspace<V>& ws) {
  for (int b = 0; b < in.num_bodies; ++b) body_frame(in, ws, b);
  for (int li = 0; li < in.num_links; ++li) {
    const LinkProgram& lp = in.links[li];
    const V* F = &ws.frames[static_cast<std::size_t>(12 * lp.body)];
    for (int s = lp.s0; s < lp.s1; ++s) {
      const float cx = in.sx[s], cy = in.sy[s], cz = in.sz[s];
      ws.wx[s] = F[0] * cx + F[1] * cy + F[2] * cz + F[9];
      ws.wy[s] = F[3] * cx + F[4] * cy + F[5] * cz + F[10];
      ws.wz[s] = F[6] * cx + F[7] * cy + F[8] * cz + F[11];
    }
  }
}

// ------------------------------------------------------------------ the kernel
// Returns the lanes in collision among `active`. kAnyExit: return as soon as one active lane
// collides (edge checks); otherwise as soon as every active lane does (per-lane answers).
template <class V, bool kAnyExit>
typename Lanes<V>::Mask run_kernel(const KernelInput& in, Workspace<V>& ws,
                                   typename Lanes<V>::Mask active, KernelCounts& counts) {
  using L = Lanes<V>;
  using M = typename L::Mask;
  M hit = L::none_mask();
  auto done = [&]() {
    if constexpr (kAnyExit) {
      return any(mask_and(hit, active));
    } else {
      return !any(mask_andnot(active, hit));
    }
  };
  // Sphere centres are computed only for links whose bounding sphere passed a broad-phase test
  // (most links of a free configuration never need them).
  std::fill(ws.ready.begin(), ws.ready.end(), 0);
  auto spheres_of = [&](int li) {
    if (ws.ready[static_cast<std::size_t>(li)]) return;
    ws.ready[static_cast<std::size_t>(li)] = 1;
    const LinkProgram& lp = in.links[li];
    const V* F = &ws.frames[static_cast<std::size_t>(12 * lp.body)];
    for (int s = lp.s0; s < lp.s1; ++s) {
      const float cx = in.sx[s], cy = in.sy[s], cz = in.sz[s];
      ws.wx[s] = F[0] * cx + F[1] * cy + F[2] * cz + F[9];
      ws.wy[s] = F[3] * cx + F[4] * cy + F[5] * cz + F[10];
      ws.wz[s] = F[6] * cx + F[7] * cy + F[8] * cz + F[11];
    }
  };
  int next_body = 0;
  for (int li = 0; li < in.num_links; ++li) {
    const LinkProgram& lp = in.links[li];
    for (; next_body <= lp.body; ++next_body) body_frame(in, ws, next_body);
    const V* F = &ws.frames[static_cast<std::size_t>(12 * lp.body)];
    const V bx = F[0] * lp.bs[0] + F[1] * lp.bs[1] + F[2] * lp.bs[2] + F[9];
    const V by = F[3] * lp.bs[0] + F[4] * lp.bs[1] + F[5] * lp.bs[2] + F[10];
    const V bz = F[6] * lp.bs[0] + F[7] * lp.bs[1] + F[8] * lp.bs[2] + F[11];
    ws.bx[li] = bx;
    ws.by[li] = by;
    ws.bz[li] = bz;
    const float br = lp.bs[3];
    const bool single = lp.s1 - lp.s0 == 1;  // the bounding sphere is the sphere itself
    const ObstacleSet& set = in.sets[li];

    // One obstacle: broad phase on the bounding sphere (for a small obstacle, against its
    // bounding sphere first), then the link's spheres on the lanes still undecided.
    auto narrow = [&](auto&& test, bool precheck, const float* c, float bound) {
      M m = mask_andnot(active, hit);
      if (precheck) {
        ++counts.link_tests;
        m = mask_and(m, sphere_sphere(bx, by, bz, br, c[0], c[1], c[2], bound));
        if (!any(m)) return false;
      }
      ++counts.link_tests;
      m = mask_and(m, test(bx, by, bz, br));
      if (!any(m)) return false;
      if (single) {
        hit = mask_or(hit, m);
      } else {
        spheres_of(li);
        M h = L::none_mask();
        for (int s = lp.s0; s < lp.s1; ++s) {
          ++counts.sphere_tests;
          h = mask_or(h, test(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s]));
        }
        hit = mask_or(hit, mask_and(h, m));
      }
      return done();
    };
    for (const SphereObstacle& o : set.spheres) {
      if (narrow([&](const V& x, const V& y, const V& z, float r) { return sphere_sphere(x, y, z, r, o.x, o.y, o.z, o.r); },
                 false, nullptr, 0.0f))
        return hit;
    }
    for (int i = 0; i < set.num_boxes(); ++i) {
      const BoxObstacle& o = set.boxes[static_cast<std::size_t>(i)];
      if (narrow([&](const V& x, const V& y, const V& z, float r) { return sphere_box(x, y, z, r, o); },
                 i < set.small_boxes, o.c, o.bound))
        return hit;
    }
    for (int i = 0; i < set.num_cylinders(); ++i) {
      const AxisObstacle& o = set.cylinders[static_cast<std::size_t>(i)];
      if (narrow([&](const V& x, const V& y, const V& z, float r) { return sphere_cylinder(x, y, z, r, o); },
                 i < set.small_cylinders, o.c, o.bound))
        return hit;
    }
    for (int i = 0; i < set.num_capsules(); ++i) {
      const AxisObstacle& o = set.capsules[static_cast<std::size_t>(i)];
      if (narrow([&](const V& x, const V& y, const V& z, float r) { return sphere_capsule(x, y, z, r, o); },
                 i < set.small_capsules, o.c, o.bound))
        return hit;
    }

    // Self-collision against earlier links.
    for (int p = in.pair_begin[li]; p < in.pair_begin[li + 1]; ++p) {
      const int lo = in.pair_other[p];
      const LinkProgram& other = in.links[lo];
      ++counts.link_tests;
      M m = mask_andnot(
          mask_and(sphere_sphere_v(bx, by, bz, br, ws.bx[lo], ws.by[lo], ws.bz[lo], other.bs[3]), active),
          hit);
      if (!any(m)) continue;
      spheres_of(li);
      spheres_of(lo);
      // Each sphere against the other link's bounding sphere first, then its spheres.
      M h = L::none_mask();
      for (int s = lp.s0; s < lp.s1; ++s) {
        ++counts.link_tests;
        const M ms = mask_and(
            sphere_sphere_v(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s], ws.bx[lo], ws.by[lo], ws.bz[lo], other.bs[3]), m);
        if (!any(ms)) continue;
        M hs = L::none_mask();
        for (int t = other.s0; t < other.s1; ++t) {
          ++counts.sphere_tests;
          hs = mask_or(hs, sphere_sphere_v(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s], ws.wx[t], ws.wy[t], ws.wz[t], in.sr[t]));
        }
        h = mask_or(h, mask_and(hs, ms));
      }
      hit = mask_or(hit, mask_and(h, m));
      if (done()) return hit;
    }
  }
  return hit;
}

}  // namespace agp::collision_detail
