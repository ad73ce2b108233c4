#pragma once
// The fused forward-kinematics + collision kernel (private to src/collision), templated on the
// lane type: V = float checks one configuration (the scalar reference path), V = F8 checks
// kLanes (8, or 16 in the AVX-512 build), one per SIMD lane. Both instantiations run the same
// arithmetic.
//
// Data layout (all in the checker frame K, single precision, structure of arrays):
//  - bodies: one per moving group joint, in topological order; a body's frame F is
//    F_parent * C * M(q) with C constant and M a rotation about z (revolute: the joint axis is
//    turned onto z once, at construction), a translation along z (prismatic) or a quaternion
//    rotation (ball). Links rigidly attached below a joint belong to its body.
//  - links: each moving link with geometry (and the attached object) is a run of spheres in its
//    body's frame plus a bounding sphere;
//  - spheres: x[], y[], z[], r[] (radii grown by the numeric margin);
//  - chunks: a link's spheres in runs of at most kChunk, each with a bounding sphere;
//  - obstacles: one ObstacleSet per link, records by primitive type: the world obstacles that
//    link may touch (within its reach) and the exact primitives of the static links it is
//    checked against, under a bounding volume hierarchy of oriented boxes (BvhNode).
// The lane-independent data is in kernel_data.hpp; the eight-lane entry points in
// kernel_batch.hpp.

#include "kernel_data.hpp"
#include "simd.hpp"

namespace agp::collision_detail {
inline namespace AGP_SIMD_NS {

template <class V>
struct Workspace {
  std::vector<V> frames;          // 12 per body
  std::vector<V> wx, wy, wz;      // world (K) sphere centres
  std::vector<V> bx, by, bz;      // world (K) link bounding sphere centres
  std::vector<V> cx, cy, cz;      // world (K) chunk bounding sphere centres
  std::vector<V> q;               // configuration coordinates
  std::vector<char> ready;        // per link: chunk centres computed in this run
  std::vector<char> chunk_ready;  // per chunk: sphere centres computed in this run
  void resize(int bodies, int spheres, int links, int chunks, int nq) {
    ready.resize(static_cast<std::size_t>(links));
    chunk_ready.resize(static_cast<std::size_t>(chunks));
    frames.resize(static_cast<std::size_t>(12 * bodies));
    wx.resize(static_cast<std::size_t>(spheres));
    wy.resize(static_cast<std::size_t>(spheres));
    wz.resize(static_cast<std::size_t>(spheres));
    bx.resize(static_cast<std::size_t>(links));
    by.resize(static_cast<std::size_t>(links));
    bz.resize(static_cast<std::size_t>(links));
    cx.resize(static_cast<std::size_t>(chunks));
    cy.resize(static_cast<std::size_t>(chunks));
    cz.resize(static_cast<std::size_t>(chunks));
    q.resize(static_cast<std::size_t>(nq));
  }
};

// ------------------------------------------------------------------ primitive tests
// Each returns the lanes where the sphere (p, r) meets the primitive (closed sets: touching
// counts as contact).

template <class V>
inline auto sphere_sphere(const V& px, const V& py, const V& pz, float r, float ox, float oy,
                          float oz, float orad) {
  const V dx = px - ox, dy = py - oy, dz = pz - oz;
  const float rr = r + orad;
  return dx * dx + dy * dy + dz * dz <= Lanes<V>::splat(rr * rr);
}

template <class V>
inline auto sphere_sphere_v(const V& px, const V& py, const V& pz, float r, const V& ox,
                            const V& oy, const V& oz, float orad) {
  const V dx = px - ox, dy = py - oy, dz = pz - oz;
  const float rr = r + orad;
  return dx * dx + dy * dy + dz * dz <= Lanes<V>::splat(rr * rr);
}

template <class V>
inline auto sphere_box(const V& px, const V& py, const V& pz, float r, const BoxObstacle& b) {
  const V dx = px - b.c[0], dy = py - b.c[1], dz = pz - b.c[2];
  if (b.about_z) {
    // Turned only about z (shelf boards, tables, walls): 4 products instead of 9.
    const V lx = dx * b.a[0] + dy * b.a[1];
    const V ly = dx * b.a[3] + dy * b.a[4];
    const V zero = Lanes<V>::splat(0.0f);
    const V ex = vmax(vabs(lx) - b.h[0], zero);
    const V ey = vmax(vabs(ly) - b.h[1], zero);
    const V ez = vmax(vabs(dz) - b.h[2], zero);
    return ex * ex + ey * ey + ez * ez <= Lanes<V>::splat(r * r);
  }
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
  const V t = vmin(vmax(dx * o.u[0] + dy * o.u[1] + dz * o.u[2], Lanes<V>::splat(-o.h)),
                   Lanes<V>::splat(o.h));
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

// A copy of body b's frame in locals: with V = float the stores of sphere centres (floats) could
// alias the frame in ws.frames, and the compiler would reload all twelve after each one.
template <class V>
inline void load_frame(const Workspace<V>& ws, int b, V* F) {
  const V* P = &ws.frames[static_cast<std::size_t>(12 * b)];
  for (int k = 0; k < 12; ++k) F[k] = P[k];
}

// Every body frame and sphere centre (no test), for the FK benchmarks.
template <class V>
inline void sphere_kinematics(const KernelInput& in, Workspace<V>& ws) {
  for (int b = 0; b < in.num_bodies; ++b) body_frame(in, ws, b);
  for (int li = 0; li < in.num_links; ++li) {
    const LinkProgram& lp = in.links[li];
    V F[12];
    load_frame(ws, lp.body, F);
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
//
// Per link, in order: its bodies' frames, its bounding sphere; the obstacle hierarchy (an inner
// node missed by the bounding sphere skips its subtree; a leaf passed by it goes down to the
// link's chunks and their spheres); then its checked pairs with earlier links (bounding spheres,
// chunks, spheres). Sphere and chunk centres are computed only when a test asks for them.
template <class V, bool kAnyExit>
[[gnu::flatten]] typename Lanes<V>::Mask run_kernel(const KernelInput& in, Workspace<V>& ws,
                                                    typename Lanes<V>::Mask active,
                                                    KernelCounts& counts) {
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
  std::fill(ws.ready.begin(), ws.ready.end(), 0);
  std::fill(ws.chunk_ready.begin(), ws.chunk_ready.end(), 0);
  // Chunk centres of link li (a single chunk is the link's bounding sphere).
  auto centres_of = [&](int li) {
    if (ws.ready[static_cast<std::size_t>(li)]) return;
    ws.ready[static_cast<std::size_t>(li)] = 1;
    const LinkProgram& lp = in.links[li];
    if (lp.c1 - lp.c0 == 1) {
      ws.cx[lp.c0] = ws.bx[li];
      ws.cy[lp.c0] = ws.by[li];
      ws.cz[lp.c0] = ws.bz[li];
      return;
    }
    V F[12];
    load_frame(ws, lp.body, F);
    for (int c = lp.c0; c < lp.c1; ++c) {
      const float* b = in.chunks[c].bs;
      ws.cx[c] = F[0] * b[0] + F[1] * b[1] + F[2] * b[2] + F[9];
      ws.cy[c] = F[3] * b[0] + F[4] * b[1] + F[5] * b[2] + F[10];
      ws.cz[c] = F[6] * b[0] + F[7] * b[1] + F[8] * b[2] + F[11];
    }
  };
  // Sphere centres of chunk c of link li.
  auto spheres_of = [&](int li, int c) {
    if (ws.chunk_ready[static_cast<std::size_t>(c)]) return;
    ws.chunk_ready[static_cast<std::size_t>(c)] = 1;
    V F[12];
    load_frame(ws, in.links[li].body, F);
    for (int s = in.chunks[c].s0; s < in.chunks[c].s1; ++s) {
      const float sx = in.sx[s], sy = in.sy[s], sz = in.sz[s];
      ws.wx[s] = F[0] * sx + F[1] * sy + F[2] * sz + F[9];
      ws.wy[s] = F[3] * sx + F[4] * sy + F[5] * sz + F[10];
      ws.wz[s] = F[6] * sx + F[7] * sy + F[8] * sz + F[11];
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
    const bool one_chunk = lp.c1 - lp.c0 == 1;
    const ObstacleSet& set = in.sets[li];

    // The link's spheres against one primitive on the lanes m whose bounding sphere meets it:
    // chunk bounding spheres first when there are several chunks.
    auto narrow = [&](auto&& test, M m) {
      if (single) {
        hit = mask_or(hit, m);
        return;
      }
      if (!one_chunk) centres_of(li);
      M h = L::none_mask();
      for (int c = lp.c0; c < lp.c1; ++c) {
        M mc = m;
        if (!one_chunk) {
          ++counts.link_tests;
          mc = mask_and(mc, test(ws.cx[c], ws.cy[c], ws.cz[c], in.chunks[c].bs[3]));
          if (!any(mc)) continue;
        }
        spheres_of(li, c);
        M hc = L::none_mask();
        for (int s = in.chunks[c].s0; s < in.chunks[c].s1; ++s) {
          ++counts.sphere_tests;
          hc = mask_or(hc, test(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s]));
        }
        h = mask_or(h, mask_and(hc, mc));
      }
      hit = mask_or(hit, h);
    };
    // One leaf: for a small record, the bounding spheres first; then the exact primitive
    // against the link's bounding sphere, then narrow.
    auto leaf = [&](auto&& test, bool precheck, const float* c, float bound) {
      M m = mask_andnot(active, hit);
      if (precheck) {
        ++counts.link_tests;
        m = mask_and(m, sphere_sphere(bx, by, bz, br, c[0], c[1], c[2], bound));
        if (!any(m)) return false;
      }
      ++counts.link_tests;
      m = mask_and(m, test(bx, by, bz, br));
      if (!any(m)) return false;
      narrow(test, m);
      return done();
    };
    const BvhNode* nodes = set.nodes.data();
    const int num_nodes = set.num_nodes();
    for (int i = 0; i < num_nodes;) {
      const BvhNode& nd = nodes[i];
      switch (nd.kind) {
        case NodeKind::kInner: {
          ++counts.link_tests;
          if (!any(mask_and(mask_andnot(active, hit), sphere_box(bx, by, bz, br, nd.box)))) {
            i = nd.skip;
            continue;
          }
          break;
        }
        case NodeKind::kSphere: {
          const SphereObstacle& o = set.spheres[static_cast<std::size_t>(nd.index)];
          const float c[3] = {o.x, o.y, o.z};
          if (leaf([&](const V& x, const V& y, const V& z,
                       float r) { return sphere_sphere(x, y, z, r, o.x, o.y, o.z, o.r); },
                   false, c, o.r))
            return hit;
          break;
        }
        case NodeKind::kBox: {
          const BoxObstacle& o = set.boxes[static_cast<std::size_t>(nd.index)];
          if (leaf([&](const V& x, const V& y, const V& z,
                       float r) { return sphere_box(x, y, z, r, o); },
                   nd.precheck, o.c, o.bound))
            return hit;
          break;
        }
        case NodeKind::kCylinder: {
          const AxisObstacle& o = set.cylinders[static_cast<std::size_t>(nd.index)];
          if (leaf([&](const V& x, const V& y, const V& z,
                       float r) { return sphere_cylinder(x, y, z, r, o); },
                   nd.precheck, o.c, o.bound))
            return hit;
          break;
        }
        case NodeKind::kCapsule: {
          const AxisObstacle& o = set.capsules[static_cast<std::size_t>(nd.index)];
          if (leaf([&](const V& x, const V& y, const V& z,
                       float r) { return sphere_capsule(x, y, z, r, o); },
                   nd.precheck, o.c, o.bound))
            return hit;
          break;
        }
      }
      ++i;
    }

    // Self-collision against earlier links: bounding spheres, then chunk against the other
    // link's bounding sphere, chunk against chunk, sphere against chunk, sphere against sphere.
    for (int p = in.pair_begin[li]; p < in.pair_begin[li + 1]; ++p) {
      const int lo = in.pair_other[p];
      const LinkProgram& other = in.links[lo];
      ++counts.link_tests;
      const M m = mask_andnot(
          mask_and(sphere_sphere_v(bx, by, bz, br, ws.bx[lo], ws.by[lo], ws.bz[lo], other.bs[3]),
                   active),
          hit);
      if (!any(m)) continue;
      centres_of(li);
      centres_of(lo);
      const bool other_one_chunk = other.c1 - other.c0 == 1;
      M h = L::none_mask();
      for (int ca = lp.c0; ca < lp.c1; ++ca) {
        const float ra = in.chunks[ca].bs[3];
        M ma = m;
        if (!one_chunk) {
          ++counts.link_tests;
          ma = mask_and(ma, sphere_sphere_v(ws.cx[ca], ws.cy[ca], ws.cz[ca], ra, ws.bx[lo],
                                            ws.by[lo], ws.bz[lo], other.bs[3]));
          if (!any(ma)) continue;
        }
        for (int cb = other.c0; cb < other.c1; ++cb) {
          const float rb = in.chunks[cb].bs[3];
          M mb = ma;
          if (!other_one_chunk) {
            ++counts.link_tests;
            mb = mask_and(mb, sphere_sphere_v(ws.cx[ca], ws.cy[ca], ws.cz[ca], ra, ws.cx[cb],
                                              ws.cy[cb], ws.cz[cb], rb));
            if (!any(mb)) continue;
          }
          spheres_of(li, ca);
          spheres_of(lo, cb);
          const bool cb_single = in.chunks[cb].s1 - in.chunks[cb].s0 == 1;
          for (int s = in.chunks[ca].s0; s < in.chunks[ca].s1; ++s) {
            M ms = mb;
            if (!cb_single) {
              ++counts.link_tests;
              ms = mask_and(ms, sphere_sphere_v(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s], ws.cx[cb],
                                                ws.cy[cb], ws.cz[cb], rb));
              if (!any(ms)) continue;
            }
            M hs = L::none_mask();
            for (int t = in.chunks[cb].s0; t < in.chunks[cb].s1; ++t) {
              ++counts.sphere_tests;
              hs = mask_or(hs, sphere_sphere_v(ws.wx[s], ws.wy[s], ws.wz[s], in.sr[s], ws.wx[t],
                                               ws.wy[t], ws.wz[t], in.sr[t]));
            }
            h = mask_or(h, mask_and(hs, ms));
          }
        }
      }
      hit = mask_or(hit, h);
      if (done()) return hit;
    }
  }
  return hit;
}

}  // namespace AGP_SIMD_NS
}  // namespace agp::collision_detail
