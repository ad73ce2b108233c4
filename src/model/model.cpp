#include "agp/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agp/core/error.hpp"

namespace agp {

namespace {

bool finite_pose(const Iso3& X) {
  return X.matrix().allFinite();
}

// A pose is usable when its rotation is orthonormal and right-handed (a loader's RPY always is;
// a hand-built one might not be).
bool rigid_pose(const Iso3& X) {
  const Mat3 R = X.linear();
  return ((R.transpose() * R) - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

std::optional<int> lookup(const std::vector<std::pair<std::string, int>>& index,
                          const std::string& name) {
  const auto it = std::lower_bound(
      index.begin(), index.end(), name,
      [](const std::pair<std::string, int>& a, const std::string& b) { return a.first < b; });
  if (it == index.end() || it->first != name) return std::nullopt;
  return it->second;
}

void check_ball_limits(const BallLimits& b, const std::string& joint_name) {
  const double pi = std::numbers::pi;
  const Vec3 axes[3] = {b.twist_axis, b.swing_axis1, b.swing_axis2};
  for (const Vec3& a : axes) {
    AGP_DEMAND(a.allFinite() && std::abs(a.norm() - 1.0) < 1e-6,
               "ball joint '" << joint_name << "': limit axes must be unit vectors, got ("
                              << a.transpose() << ")");
  }
  AGP_DEMAND(std::abs(b.twist_axis.dot(b.swing_axis1)) < 1e-6 &&
                 std::abs(b.twist_axis.dot(b.swing_axis2)) < 1e-6 &&
                 std::abs(b.swing_axis1.dot(b.swing_axis2)) < 1e-6,
             "ball joint '" << joint_name << "': twist and swing axes must be orthogonal");
  const struct {
    const char* what;
    double lo, hi;
  } ranges[3] = {{"swing1", b.swing1_lower, b.swing1_upper},
                 {"swing2", b.swing2_lower, b.swing2_upper},
                 {"twist", b.twist_lower, b.twist_upper}};
  for (const auto& r : ranges) {
    AGP_DEMAND(std::isfinite(r.lo) && std::isfinite(r.hi),
               "ball joint '" << joint_name << "': " << r.what << " limits must be finite, got ["
                              << r.lo << ", " << r.hi << "]");
    AGP_DEMAND(r.lo <= r.hi, "ball joint '" << joint_name << "': " << r.what << " lower limit "
                                            << r.lo << " > upper limit " << r.hi);
    AGP_DEMAND(r.lo >= -pi - 1e-9 && r.hi <= pi + 1e-9,
               "ball joint '" << joint_name << "': " << r.what << " limits [" << r.lo << ", "
                              << r.hi << "] exceed [-pi, pi]");
  }
}

}  // namespace

const char* to_string(JointType t) {
  switch (t) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kBall:
      return "ball";
  }
  return "?";
}

std::optional<int> Model::find_link(const std::string& name) const {
  return lookup(link_index_, name);
}

std::optional<int> Model::find_joint(const std::string& name) const {
  return lookup(joint_index_, name);
}

VecX Model::neutral() const {
  VecX q = VecX::Zero(nq_);
  for (const Joint& j : joints_) {
    if (j.nq == 1) {
      q[j.q_index] = std::clamp(0.0, j.lower, j.upper);
    } else if (j.nq == 4) {
      q[j.q_index] = 1.0;  // identity quaternion (w, x, y, z)
    }
  }
  return q;
}

int Model::num_moving_joints() const {
  int n = 0;
  for (const Joint& j : joints_) n += j.nq > 0 ? 1 : 0;
  return n;
}

Model Model::with_base_pose(const Iso3& X_WRoot) const {
  AGP_DEMAND(finite_pose(X_WRoot) && rigid_pose(X_WRoot),
             "model '" << name_ << "': base pose must be a finite rigid transform");
  Model m = *this;
  if (!m.joints_.empty()) m.joints_[0].X_PJ = X_WRoot;
  return m;
}

const Iso3& base_pose(const Model& model) {
  AGP_ASSERT(model.num_links() > 0, "base_pose of an empty model");
  return model.joint(0).X_PJ;
}

Model::Builder::Builder(std::string name, std::string source) {
  m_.name_ = std::move(name);
  m_.source_ = std::move(source);
}

int Model::Builder::add_root(const std::string& link_name, const Iso3& X_WRoot) {
  AGP_DEMAND(m_.links_.empty(), "model '" << m_.name_ << "': root link '" << link_name
                                          << "' added twice or after other links");
  AGP_DEMAND(!link_name.empty(), "model '" << m_.name_ << "': empty root link name");
  AGP_DEMAND(finite_pose(X_WRoot) && rigid_pose(X_WRoot),
             "model '" << m_.name_ << "': base pose of root '" << link_name
                       << "' must be a finite rigid transform");
  Link root;
  root.name = link_name;
  root.parent_joint = 0;
  m_.links_.push_back(std::move(root));
  Joint dummy;
  dummy.name = "";
  dummy.type = JointType::kFixed;
  dummy.parent_link = -1;
  dummy.child_link = 0;
  dummy.X_PJ = X_WRoot;
  m_.joints_.push_back(std::move(dummy));
  return 0;
}

int Model::Builder::add_link(const std::string& link_name, int parent_link, Joint joint) {
  const int k = static_cast<int>(m_.links_.size());
  AGP_DEMAND(k > 0,
             "model '" << m_.name_ << "': add the root link before link '" << link_name << "'");
  AGP_DEMAND(!link_name.empty(),
             "model '" << m_.name_ << "': empty link name (joint '" << joint.name << "')");
  AGP_DEMAND(!joint.name.empty(),
             "model '" << m_.name_ << "': link '" << link_name << "' has a joint without a name");
  AGP_DEMAND(parent_link >= 0 && parent_link < k,
             "model '" << m_.name_ << "': joint '" << joint.name << "': parent link index "
                       << parent_link << " is not an existing link (0.." << k - 1 << ")");
  const std::string& jn = joint.name;
  AGP_DEMAND(finite_pose(joint.X_PJ) && rigid_pose(joint.X_PJ),
             "joint '" << jn << "': origin must be a finite rigid transform");
  joint.parent_link = parent_link;
  joint.child_link = k;
  joint.q_index = -1;
  switch (joint.type) {
    case JointType::kFixed:
      joint.nq = joint.nv = 0;
      break;
    case JointType::kRevolute:
    case JointType::kPrismatic:
    case JointType::kContinuous: {
      joint.nq = joint.nv = 1;
      AGP_DEMAND(joint.axis.allFinite(),
                 "joint '" << jn << "': axis is not finite: (" << joint.axis.transpose() << ")");
      const double n = joint.axis.norm();
      AGP_DEMAND(n > 1e-9, "joint '" << jn << "': axis is zero");
      joint.axis /= n;
      if (joint.type == JointType::kContinuous) {
        joint.lower = -std::numeric_limits<double>::infinity();
        joint.upper = std::numeric_limits<double>::infinity();
      } else {
        AGP_DEMAND(std::isfinite(joint.lower) && std::isfinite(joint.upper),
                   "joint '" << jn << "': " << to_string(joint.type)
                             << " joint limits must be finite, got [" << joint.lower << ", "
                             << joint.upper << "]");
        AGP_DEMAND(joint.lower <= joint.upper, "joint '" << jn << "': lower limit " << joint.lower
                                                         << " > upper limit " << joint.upper);
      }
      break;
    }
    case JointType::kBall:
      joint.nq = 4;
      joint.nv = 3;
      check_ball_limits(joint.ball, jn);
      AGP_DEMAND(joint.merged_axes.size() == joint.merged_from.size(),
                 "ball joint '" << jn << "': " << joint.merged_from.size() << " merged names but "
                                << joint.merged_axes.size() << " merged axes");
      break;
  }
  AGP_DEMAND(
      std::isfinite(joint.velocity_limit) && joint.velocity_limit >= 0.0,
      "joint '" << jn << "': velocity limit must be finite and >= 0, got " << joint.velocity_limit);
  Link link;
  link.name = link_name;
  link.parent_joint = k;
  m_.links_.push_back(std::move(link));
  m_.links_[static_cast<std::size_t>(parent_link)].children.push_back(k);
  m_.joints_.push_back(std::move(joint));
  return k;
}

void Model::Builder::add_geometry(int link, const Geometry& g) {
  AGP_DEMAND(
      link >= 0 && link < static_cast<int>(m_.links_.size()),
      "model '" << m_.name_ << "': geometry for link index " << link << " which does not exist");
  const std::string& ln = m_.links_[static_cast<std::size_t>(link)].name;
  AGP_DEMAND(finite_pose(g.X_LG) && rigid_pose(g.X_LG),
             "link '" << ln << "': collision origin must be a finite rigid transform");
  switch (g.type) {
    case GeometryType::kBox:
      AGP_DEMAND(g.size.allFinite() && (g.size.array() > 0.0).all(),
                 "link '" << ln << "': box size must be positive and finite, got ("
                          << g.size.transpose() << ")");
      break;
    case GeometryType::kSphere:
      AGP_DEMAND(
          std::isfinite(g.radius) && g.radius > 0.0,
          "link '" << ln << "': sphere radius must be positive and finite, got " << g.radius);
      break;
    case GeometryType::kCylinder:
    case GeometryType::kCapsule:
      AGP_DEMAND(std::isfinite(g.radius) && g.radius > 0.0,
                 "link '" << ln
                          << "': " << (g.type == GeometryType::kCylinder ? "cylinder" : "capsule")
                          << " radius must be positive and finite, got " << g.radius);
      // A capsule of length 0 is a sphere and still well defined; a cylinder is not.
      AGP_DEMAND(std::isfinite(g.length) &&
                     (g.length > 0.0 || (g.type == GeometryType::kCapsule && g.length == 0.0)),
                 "link '" << ln
                          << "': " << (g.type == GeometryType::kCylinder ? "cylinder" : "capsule")
                          << " length must be positive and finite, got " << g.length);
      break;
  }
  m_.links_[static_cast<std::size_t>(link)].collision.push_back(g);
}

Model Model::Builder::finalize() && {
  AGP_DEMAND(!m_.links_.empty(), "model '" << m_.name_ << "' has no links");
  // Coordinates in link order, so that a chain's coordinates are contiguous when the loader
  // numbers links depth first.
  int nq = 0, nv = 0;
  for (Joint& j : m_.joints_) {
    j.axis_code = 0;
    for (int a = 0; a < 3; ++a) {
      if (j.axis == Vec3::Unit(a)) j.axis_code = static_cast<std::int8_t>(a + 1);
      if (j.axis == -Vec3::Unit(a)) j.axis_code = static_cast<std::int8_t>(-(a + 1));
    }
    j.origin_rotation_identity = j.X_PJ.linear() == Mat3::Identity();
    if (j.nq > 0) {
      j.q_index = nq;
      nq += j.nq;
      nv += j.nv;
    } else {
      j.q_index = -1;
    }
  }
  m_.nq_ = nq;
  m_.nv_ = nv;

  m_.link_index_.clear();
  m_.joint_index_.clear();
  for (int k = 0; k < static_cast<int>(m_.links_.size()); ++k) {
    m_.link_index_.emplace_back(m_.links_[static_cast<std::size_t>(k)].name, k);
    if (k == 0) continue;
    const Joint& j = m_.joints_[static_cast<std::size_t>(k)];
    m_.joint_index_.emplace_back(j.name, k);
    for (const std::string& merged : j.merged_from)
      if (merged != j.name) m_.joint_index_.emplace_back(merged, k);
  }
  auto check_unique = [this](std::vector<std::pair<std::string, int>>& index, const char* what) {
    std::sort(index.begin(), index.end());
    for (std::size_t i = 1; i < index.size(); ++i) {
      AGP_DEMAND(index[i].first != index[i - 1].first, "model '" << m_.name_ << "': " << what
                                                                 << " name '" << index[i].first
                                                                 << "' used twice");
    }
  };
  check_unique(m_.link_index_, "link");
  check_unique(m_.joint_index_, "joint");
  return std::move(m_);
}

}  // namespace agp
