#pragma once
// The kinematic model: an immutable tree of links and joints (Pinocchio's Model), built once by
// a loader (agp/io/urdf.hpp) and never changed while planning. Per-query scratch lives in Data.
//
// Layout: links are numbered in topological order, link 0 is the root. Every link k >= 1 has
// exactly one parent joint, joints_[k] (joints_[0] is a dummy fixed joint carrying the root's
// base pose), and parent_link(k) < k. Forward kinematics is one forward sweep:
//   X_WL[k] = X_WL[parent(k)] * X_PJ[k] * X_J(q)
// A full configuration q has nq() doubles: one per revolute/continuous/prismatic joint and four
// (w, x, y, z unit quaternion) per ball joint, at joint.q_index. (Thesis 2.3.1: c = (p, q1..qn)
// with quaternion joints; the root position p is the base pose, fixed per scenario.)

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agp/core/types.hpp"

namespace agp {

enum class JointType : std::uint8_t { kFixed, kRevolute, kContinuous, kPrismatic, kBall };
// "fixed", "revolute", "continuous", "prismatic", "ball" (URDF's names; messages, JSON).
const char* to_string(JointType type);

// Swing-twist limits of a ball joint. A rotation R is split as R = R_swing * R_twist, R_twist a
// rotation by angle `twist` about twist_axis, R_swing a rotation about an axis orthogonal to it,
// written as the vector s = angle * axis with components s1 = s.swing_axis1, s2 = s.swing_axis2.
// The joint is within limits when swing1 in [swing1_lower, swing1_upper], swing2 likewise and
// twist in [twist_lower, twist_upper] (all radians, axes unit and mutually orthogonal, in the
// joint frame). A ball joint made from three revolute joints takes the box of their limits.
struct BallLimits {
  Vec3 twist_axis = Vec3::UnitZ();
  Vec3 swing_axis1 = Vec3::UnitX();
  Vec3 swing_axis2 = Vec3::UnitY();
  double swing1_lower = -std::numbers::pi, swing1_upper = std::numbers::pi;
  double swing2_lower = -std::numbers::pi, swing2_upper = std::numbers::pi;
  double twist_lower = -std::numbers::pi, twist_upper = std::numbers::pi;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  // -1 only for the dummy root joint
  int child_link = 0;
  Iso3 X_PJ = Iso3::Identity();  // joint frame in the parent link's frame (URDF <origin>)
  Vec3 axis = Vec3::UnitZ();     // unit axis in the joint frame (revolute, continuous, prismatic)
  double lower = 0.0;            // limits of a 1-DoF joint (continuous: -inf, +inf)
  double upper = 0.0;
  double velocity_limit = 0.0;  // URDF <limit velocity>, 0 if absent
  BallLimits ball;              // limits of a ball joint
  int q_index = -1;             // first coordinate in the full configuration, -1 if fixed
  int nq = 0;                   // 0 fixed, 1 for 1-DoF, 4 for ball (quaternion w, x, y, z)
  int nv = 0;                   // tangent dimension: 0, 1 or 3
  // For a ball joint merged from three revolute joints: their names, in chain order, and the
  // axis of each in this joint's frame, so a configuration can be converted between the forms.
  std::vector<std::string> merged_from;
  std::vector<Vec3> merged_axes;
  // Filled by Builder::finalize for the forward-kinematics fast path: the axis as +-1..3 when it
  // is exactly +-x, +-y or +-z (0 otherwise), and whether the origin has no rotation.
  std::int8_t axis_code = 0;
  bool origin_rotation_identity = false;
};

enum class GeometryType : std::uint8_t { kBox, kSphere, kCylinder, kCapsule };

// A collision primitive. Box: size = full extents (x, y, z). Sphere: radius. Cylinder and
// capsule: radius and length along the local z axis (capsule length excludes the end caps).
struct Geometry {
  GeometryType type = GeometryType::kSphere;
  Vec3 size = Vec3::Zero();  // box extents; unused otherwise
  double radius = 0.0;
  double length = 0.0;
  Iso3 X_LG = Iso3::Identity();  // pose of the geometry in its link's (or owner's) frame
};

struct Link {
  std::string name;
  int parent_joint = 0;  // == own index for k >= 1; 0 for the root (the dummy joint)
  std::vector<Geometry> collision;
  std::vector<int> children;  // child link indices
};

class Model {
 public:
  Model() = default;

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  // file it was loaded from, if any
  int num_links() const { return static_cast<int>(links_.size()); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }  // joints()[k] moves link k
  const Link& link(int k) const { return links_[static_cast<std::size_t>(k)]; }
  const Joint& joint(int k) const { return joints_[static_cast<std::size_t>(k)]; }
  int parent_link(int k) const { return joints_[static_cast<std::size_t>(k)].parent_link; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }

  // Index by name, std::nullopt if absent. Joint names include the original revolute names of
  // merged ball joints (they map to the ball joint's link index).
  std::optional<int> find_link(const std::string& name) const;
  std::optional<int> find_joint(const std::string& name) const;

  // Neutral configuration: 1-DoF joints at 0 clamped into limits, ball joints at identity.
  VecX neutral() const;

  // Number of joints with coordinates (not fixed, not the dummy root joint).
  int num_moving_joints() const;

  // The same model with another pose of the root link in the world (a scenario's base pose).
  Model with_base_pose(const Iso3& X_WRoot) const;

  // Builder interface used by loaders; validates and computes q indices in finalize().
  class Builder;

 private:
  friend class Builder;
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  // (name, link index) sorted by name, for find_link / find_joint.
  std::vector<std::pair<std::string, int>> link_index_;
  std::vector<std::pair<std::string, int>> joint_index_;
  int nq_ = 0;
  int nv_ = 0;
};

// Assembles a Model link by link (parents before children) and checks it: names unique, limits
// ordered and finite, axes non-zero (normalised here), sizes positive, poses finite and rigid.
// Errors name the element. Continuous joints get limits (-inf, +inf) whatever was given.
class Model::Builder {
 public:
  explicit Builder(std::string name, std::string source = {});
  // Adds the root link; must be called first.
  int add_root(const std::string& link_name, const Iso3& X_WRoot = Iso3::Identity());
  // Adds a link under `parent_link` connected by `joint` (its child_link/parent_link, q_index,
  // nq, nv are filled in here). Returns the new link's index.
  int add_link(const std::string& link_name, int parent_link, Joint joint);
  void add_geometry(int link, const Geometry& g);
  Model finalize() &&;

 private:
  Model m_;
};

// The pose of the root link in the world (the scenario's base pose).
const Iso3& base_pose(const Model& model);

}  // namespace agp
