#pragma once
// Inverse kinematics of a group's tool frame: damped least squares (Wampler 1986; Buss 2004)
// with joint limits enforced by projection after every step and seeded random restarts. Used by
// scenarios to turn end-effector targets into goal configurations.
//
// Error: e = (p_target - p, w * log(R_target R^T)) in the world frame, w = rotation_weight
// (metres per radian; 0 solves for position only). Step: dq = J^T (J J^T + lambda^2 I)^-1 e,
// capped at max_step, applied with ConfigSpace::integrate (ball joints on the manifold), then
// projected into the limits. lambda adapts (Levenberg-Marquardt: /10 after an accepted step, x10
// after a rejected one, six tries per iteration). A real joint at a limit that the step would
// push further is locked for that step (its column removed), so the projection does not undo
// the others' coupled motion. An attempt ends when no step reduces the error, when it makes less
// than 5% progress in 25 iterations, or after max_iterations; the next starts from a uniform
// random configuration.

#include <limits>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct IkSettings {
  int max_iterations = 200;          // per attempt
  int max_restarts = 30;             // further attempts from uniform random configurations
  double damping = 1e-2;             // lambda
  double position_tolerance = 1e-4;  // metres
  double rotation_tolerance = 1e-3;  // radians (ignored when rotation_weight == 0)
  double rotation_weight = 1.0;      // metres per radian in the error; 0: position only
  double max_step = 0.3;             // largest step norm per iteration (tangent units)
  void validate() const;             // throws agp::Error naming the offending field
};

struct IkResult {
  bool converged = false;
  int iterations = 0;  // over all attempts
  int attempts = 0;
  double position_error = std::numeric_limits<double>::infinity();  // metres
  double rotation_error = std::numeric_limits<double>::infinity();  // radians
};

// Solves from q_inout first (projected into the limits), then from random restarts drawn with
// `rng`. On return q_inout holds the converged configuration, or the best one found. Never
// throws on an unreachable target (converged = false); throws on wrong sizes or settings.
IkResult solve_ik(const Model& model, const Group& group, const ConfigSpace& space,
                  const Iso3& X_WT_target, const IkSettings& settings, Rng& rng, ConfigSpan q_inout,
                  Data& data);

}  // namespace agp
