#pragma once
// Shared vocabulary types. Poses are frame-tagged in names: X_WB is the pose of frame B in W,
// p_WE is point E expressed in W, R_WB a rotation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

namespace agp {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;
using VecX = Eigen::VectorXd;

// A configuration is a flat array of doubles owned by somebody else (an arena, a path).
using ConfigView = std::span<const double>;
using ConfigSpan = std::span<double>;

// Views of an Eigen vector as a configuration (no copy).
inline ConfigView as_config(const VecX& q) {
  return {q.data(), static_cast<std::size_t>(q.size())};
}
inline ConfigSpan as_config_span(VecX& q) {
  return {q.data(), static_cast<std::size_t>(q.size())};
}

}  // namespace agp
