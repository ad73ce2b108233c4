#pragma once
// The lane-independent data of the collision kernel (private to src/collision): the kinematic
// program, the sphere model and the obstacle sets, as the kernel reads them (kernel.hpp).
// Kept apart from the lane-dependent templates so that a translation unit compiling the batch
// kernel for another instruction set (kernel_batch_avx.cpp) includes it with the default target.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agp/collision/geometry.hpp"
#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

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
  int c0 = 0, c1 = 0;  // chunks [c0, c1): the spheres in runs of at most kChunk, chunk by chunk
  float bs[4] = {0, 0, 0, 0};  // bounding sphere in the body frame: x, y, z, r
};

// A run of at most kChunk spheres of one link, close together, with its bounding sphere: the
// middle level between a link's bounding sphere and its spheres (the human hand has 70).
struct ChunkProgram {
  int s0 = 0, s1 = 0;
  float bs[4] = {0, 0, 0, 0};  // body frame; the link's own bounding sphere if it has one chunk
};
constexpr int kChunk = 8;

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
  float c[3];   // centre
  float a[9];   // rows: the box axes in K (R^T), so a * (p - c) is p in box coordinates
  float h[3];   // half extents
  float bound;  // bounding radius
  // 1 when the box is turned only about z: a[2] = a[5] = a[6] = a[7] = 0 and a[8] = +-1 exactly,
  // so the kernel's test skips the z coupling (the same numbers: the skipped products are zeros).
  std::int32_t about_z = 0;
};

// Sets b.a from R (columns: the box axes in K). A rotation that couples z with x and y by less
// than 1e-12 is stored as turned only about z, with the couplings exactly 0 (the box moves by
// less than 1e-11 m within 10 m of K's origin, far inside the numeric margin; a bounding box is
// grown by more anyway).
inline void set_axes(BoxObstacle& b, const Mat3& R) {
  constexpr double kTiny = 1e-12;
  const bool about_z = std::abs(R(2, 0)) < kTiny && std::abs(R(2, 1)) < kTiny &&
                       std::abs(R(0, 2)) < kTiny && std::abs(R(1, 2)) < kTiny;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b.a[3 * i + j] = static_cast<float>(R(j, i));
  b.about_z = 0;
  if (about_z) {
    b.a[2] = b.a[5] = b.a[6] = b.a[7] = 0.0f;
    b.a[8] = R(2, 2) < 0.0 ? -1.0f : 1.0f;
    b.about_z = 1;
  }
}
struct AxisObstacle {  // cylinder or capsule
  float c[3];          // centre
  float u[3];          // unit axis
  float h;             // half length (capsule: of the segment)
  float r;             // radius
  float bound;         // bounding radius
  float pad[3];
};

enum class NodeKind : std::uint8_t { kInner, kSphere, kBox, kCylinder, kCapsule };

// A node of an obstacle set's bounding volume hierarchy, stored in depth-first order: an inner
// node is an oriented box containing every primitive below it (grown to absorb float rounding);
// when a link's bounding sphere misses it the kernel jumps to `skip`, past its subtree. A leaf
// is one record of the typed arrays.
struct BvhNode {
  BoxObstacle box{};       // kInner: the bounding box
  std::int32_t skip = 0;   // kInner: first node after the subtree
  std::int32_t index = 0;  // leaf: record index in its type's array
  NodeKind kind = NodeKind::kInner;
  bool precheck = false;  // leaf: small record, test its bounding sphere first
};

struct ObstacleSet {
  std::vector<SphereObstacle> spheres;
  std::vector<BoxObstacle> boxes;
  std::vector<AxisObstacle> cylinders, capsules;
  // The hierarchy over all records (built by finish()). Small leaves (bounding radius <=
  // kSmallObstacle) are tested against their bounding sphere first, which is cheaper than the
  // exact test and rejects most of them (books, cans); large ones (shelf boards, walls) would
  // pass it anyway.
  std::vector<BvhNode> nodes;
  static constexpr double kSmallObstacle = 0.25;

  // Double-precision oriented bounding box of every record, for the hierarchy.
  struct Item {
    Vec3 c;
    Mat3 R;  // columns: the box axes in K
    Vec3 h;
    NodeKind kind;
    int index;
    bool small;
  };
  std::vector<Item> items;

  int num_spheres() const { return static_cast<int>(spheres.size()); }
  int num_boxes() const { return static_cast<int>(boxes.size()); }
  int num_cylinders() const { return static_cast<int>(cylinders.size()); }
  int num_capsules() const { return static_cast<int>(capsules.size()); }
  int size() const { return num_spheres() + num_boxes() + num_cylinders() + num_capsules(); }
  int num_nodes() const { return static_cast<int>(nodes.size()); }

  void clear();
  // Adds primitive g whose own frame is posed at X_KG in K.
  void add(const Geometry& g, const Iso3& X_KG);
  // Builds the hierarchy; call once after the adds.
  void finish();
};

// Everything the kernel reads, as flat views.
struct KernelInput {
  const BodyProgram* bodies = nullptr;
  int num_bodies = 0;
  const LinkProgram* links = nullptr;
  int num_links = 0;
  const ChunkProgram* chunks = nullptr;
  int num_chunks = 0;
  const float *sx = nullptr, *sy = nullptr, *sz = nullptr, *sr = nullptr;
  const ObstacleSet* sets = nullptr;  // one per link
  // Self-collision pairs, CSR over links: link i is tested against links
  // pair_other[pair_begin[i] .. pair_begin[i + 1]), all earlier than i.
  const int* pair_begin = nullptr;
  const int* pair_other = nullptr;
  int num_spheres = 0;
  int nq = 0;
};

struct KernelCounts {
  std::uint64_t link_tests = 0;    // vector tests (multiply by active lanes)
  std::uint64_t sphere_tests = 0;  // vector tests
};

}  // namespace agp::collision_detail
