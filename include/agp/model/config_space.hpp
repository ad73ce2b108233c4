#pragma once
// The configuration space of a planning group (thesis 2.3.1): real joints with limits and ball
// joints (unit quaternions with swing-twist limits). All operations work on flat arrays of the
// group's nq doubles and never allocate.
//
// Distance (thesis: "distance in joint space"): sqrt(sum_j w_j * d_j^2), d_j = |a_j - b_j| for a
// real joint and the geodesic angle 2*acos(|<qa, qb>|) for a ball joint; weights w_j default 1.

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
    int offset;  // in the group configuration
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
  void sample_gaussian(Rng& rng, ConfigView center, double sigma, ConfigSpan out) const;
  bool within_limits(ConfigView q, double tolerance = 1e-9) const;
  bool is_finite(ConfigView q) const;
  // Projects into the limits (clamps real joints, normalises and clamps ball joints).
  void enforce_limits(ConfigSpan q) const;

 private:
  std::vector<Coordinate> coords_;
  int nq_ = 0;
  int nv_ = 0;
};

// Swing-twist decomposition (see BallLimits) of a unit quaternion: returns (swing1, swing2,
// twist).
Vec3 swing_twist(const BallLimits& limits, const Quat& q);
bool ball_within_limits(const BallLimits& limits, const Quat& q, double tolerance = 1e-9);

}  // namespace agp
