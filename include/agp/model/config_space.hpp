#pragma once
// The configuration space of a planning group (thesis 2.3.1): real joints with limits and ball
// joints (unit quaternions with swing-twist limits). All operations work on flat arrays of the
// group's nq doubles and never allocate.
//
// Distance (thesis: "distance in joint space"): sqrt(sum_j w_j * d_j^2), d_j = |a_j - b_j| for a
// real joint and the geodesic angle 2*acos(|<qa, qb>|) for a ball joint; weights w_j default 1.
// Continuous joints are angles on the circle: d_j is the wrapped difference in [0, pi],
// interpolation takes the short way round and uniform sampling draws from [-pi, pi).
//
// Sampling a ball joint uniformly within its limits: the Haar measure in swing-twist coordinates
// (s1, s2, twist) has density proportional to sin|s| / |s| on |s| <= pi (the swing carries the
// twist axis to a point at polar angle |s| on the sphere, whose area element is sin|s|; the twist
// is uniform on its circle). We draw (s1, s2, twist) uniformly in the limit box and accept with
// probability sin|s| / |s|, which is exact and, unlike rejecting Haar-uniform quaternions against
// a small box, efficient for tight limits. After 1000 rejected draws (only possible for a box
// lying almost entirely outside |s| <= pi) the last draw is clamped into the limits. A box
// spanning the full range uses Shoemake's Haar-uniform quaternion directly.

#include <vector>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

class ConfigSpace {
 public:
  struct Coordinate {  // one group joint
    JointType type;
    int offset;           // in the group configuration
    double lower, upper;  // 1-DoF limits
    BallLimits ball;
    double weight = 1.0;
  };

  ConfigSpace(const Model& model, const Group& group);

  int nq() const { return nq_; }
  int nv() const { return nv_; }
  const std::vector<Coordinate>& coordinates() const { return coords_; }
  void set_weights(const std::vector<double>& weights);  // one per group joint, > 0

  double distance(ConfigView a, ConfigView b) const;
  // out = a + t (b - a) per real joint, slerp per ball joint; t in [0, 1].
  void interpolate(ConfigView a, ConfigView b, double t, ConfigSpan out) const;
  // Uniform within limits (ball joints uniform w.r.t. the Haar measure, restricted by rejection).
  void sample_uniform(Rng& rng, ConfigSpan out) const;
  // Gaussian around `center` with standard deviation `sigma` (radians or metres per joint; ball
  // joints through the exponential map q * exp(sigma * n), n ~ N(0, I3)); results outside the
  // limits are redrawn a few times, then clamped into them (thesis 2.3.4 dynamic Gaussians).
  // An infinite sigma means uniform sampling (thesis Algorithm 2 line 18 sets the radius to
  // infinity to switch the attractor off).
  void sample_gaussian(Rng& rng, ConfigView center, double sigma, ConfigSpan out) const;
  bool within_limits(ConfigView q, double tolerance = 1e-9) const;
  bool is_finite(ConfigView q) const;
  // Projects into the limits (clamps real joints, normalises and clamps ball joints).
  void enforce_limits(ConfigSpan q) const;

  // Steps a configuration along a tangent vector (group.nv values): real joints add, ball joints
  // q <- q * exp(delta) with delta in the child frame (the Jacobian's convention). In place.
  void integrate(ConfigSpan q, std::span<const double> delta) const;

  // Redraws of an out-of-limits Gaussian sample before clamping; rejection rounds of a ball
  // joint uniform sample before clamping.
  static constexpr int kGaussianRedraws = 10;
  static constexpr int kBallRejectionRounds = 1000;

 private:
  std::vector<Coordinate> coords_;
  int nq_ = 0;
  int nv_ = 0;
};

// Swing-twist decomposition (see BallLimits) of a unit quaternion: returns (swing1, swing2,
// twist).
Vec3 swing_twist(const BallLimits& limits, const Quat& q);
// The inverse: R_swing(s1 * swing_axis1 + s2 * swing_axis2) * R_twist(twist).
Quat from_swing_twist(const BallLimits& limits, const Vec3& swing1_swing2_twist);
bool ball_within_limits(const BallLimits& limits, const Quat& q, double tolerance = 1e-9);
// Rotation of angle |v| about v / |v| (the exponential map of so(3)), as a unit quaternion.
Quat quat_exp(const Vec3& v);
// Geodesic angle between two rotations, in [0, pi].
double quat_angle(const Quat& a, const Quat& b);

}  // namespace agp
