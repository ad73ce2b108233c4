#include "agp/model/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {

void IkSettings::validate() const {
  AGP_DEMAND(max_iterations > 0, "ik: max_iterations must be > 0, got " << max_iterations);
  AGP_DEMAND(max_restarts >= 0, "ik: max_restarts must be >= 0, got " << max_restarts);
  AGP_DEMAND(std::isfinite(damping) && damping > 0.0,
             "ik: damping must be finite and > 0, got " << damping);
  AGP_DEMAND(std::isfinite(position_tolerance) && position_tolerance > 0.0,
             "ik: position_tolerance must be finite and > 0, got " << position_tolerance);
  AGP_DEMAND(std::isfinite(rotation_tolerance) && rotation_tolerance > 0.0,
             "ik: rotation_tolerance must be finite and > 0, got " << rotation_tolerance);
  AGP_DEMAND(std::isfinite(rotation_weight) && rotation_weight >= 0.0,
             "ik: rotation_weight must be finite and >= 0, got " << rotation_weight);
  AGP_DEMAND(std::isfinite(max_step) && max_step > 0.0,
             "ik: max_step must be finite and > 0, got " << max_step);
}

namespace {

struct PoseError {
  Vec3 position;  // p_target - p, world
  Vec3 rotation;  // log(R_target R^T), world
};

PoseError pose_error(const Iso3& X_WT_target, const Iso3& X_WT) {
  PoseError e;
  e.position = X_WT_target.translation() - X_WT.translation();
  const Eigen::AngleAxisd aa(Mat3(X_WT_target.linear() * X_WT.linear().transpose()));
  e.rotation = aa.angle() * aa.axis();
  return e;
}

double weighted_norm(const PoseError& e, double w) {
  return std::sqrt(e.position.squaredNorm() + w * w * e.rotation.squaredNorm());
}

}  // namespace

IkResult solve_ik(const Model& model, const Group& group, const ConfigSpace& space,
                  const Iso3& X_WT_target, const IkSettings& settings, Rng& rng, ConfigSpan q_inout,
                  Data& data) {
  settings.validate();
  AGP_DEMAND(static_cast<int>(q_inout.size()) == group.nq && space.nq() == group.nq,
             "ik: configuration has " << q_inout.size() << " values, group '" << group.name
                                      << "' needs " << group.nq);
  AGP_DEMAND(X_WT_target.matrix().allFinite(), "ik: target pose is not finite");
  const bool position_only = settings.rotation_weight == 0.0;
  const int rows = position_only ? 3 : 6;
  const double w = settings.rotation_weight;

  // Workspace, allocated once per call.
  VecX q(group.nq), best(group.nq), trial(group.nq);
  Jacobian6X J(6, group.nv);
  Eigen::MatrixXd A(rows, group.nv);
  // The normal equations are at most 6 x 6: fixed-capacity types keep the LDLT and its solve
  // off the heap (it allocated on every step).
  using Mat6 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using Vec6 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  Mat6 JJt(rows, rows);
  Eigen::LDLT<Mat6> ldlt(rows);
  Vec6 e(rows), y(rows);
  VecX dq(group.nv);
  // Real joints as (tangent index, coordinate offset, lower, upper), for locking joints at a limit.
  struct Bounded {
    int v, offset;
    double lower, upper;
  };
  std::vector<Bounded> bounded;
  {
    int v = 0;
    for (const auto& c : space.coordinates()) {
      if (c.type == JointType::kRevolute || c.type == JointType::kPrismatic)
        bounded.push_back({v, c.offset, c.lower, c.upper});
      v += c.type == JointType::kBall ? 3 : 1;
    }
  }
  const auto span = [](VecX& v) {
    return ConfigSpan(v.data(), static_cast<std::size_t>(v.size()));
  };

  IkResult result;
  double best_cost = std::numeric_limits<double>::infinity();
  const auto converged = [&](const PoseError& pe) {
    return pe.position.norm() <= settings.position_tolerance &&
           (position_only || pe.rotation.norm() <= settings.rotation_tolerance);
  };
  const auto keep_if_best = [&](const PoseError& pe, double cost) {
    if (cost < best_cost) {
      best_cost = cost;
      best = q;
      result.position_error = pe.position.norm();
      result.rotation_error = pe.rotation.norm();
    }
  };

  for (int attempt = 0; attempt <= settings.max_restarts && !result.converged; ++attempt) {
    ++result.attempts;
    if (attempt == 0) {
      for (int i = 0; i < group.nq; ++i) q[i] = q_inout[static_cast<std::size_t>(i)];
      if (!space.is_finite(span(q))) space.sample_uniform(rng, span(q));
    } else {
      space.sample_uniform(rng, span(q));
    }
    space.enforce_limits(span(q));
    PoseError pe = pose_error(X_WT_target, end_effector_pose(model, group, span(q), data));
    double cost = weighted_norm(pe, w);
    double lambda = settings.damping;
    double checkpoint = cost;
    for (int it = 0; it < settings.max_iterations; ++it) {
      keep_if_best(pe, cost);
      if (converged(pe)) {
        result.converged = true;
        break;
      }
      ++result.iterations;
      // data holds the FK of q (the last end_effector_pose call was for q).
      end_effector_jacobian(model, group, data, J);
      A.topRows(3) = J.topRows(3);
      e.head(3) = pe.position;
      if (!position_only) {
        A.bottomRows(3) = w * J.bottomRows(3);
        e.tail(3) = w * pe.rotation;
      }
      bool improved = false;
      for (int retry = 0; retry < 6 && !improved; ++retry) {
        // Levenberg-Marquardt damping; a joint at a limit that the step would push further is
        // locked (its column removed) and the step recomputed, so that the projection does not
        // undo the coupled motion of the others.
        for (int pass = 0; pass <= static_cast<int>(bounded.size()); ++pass) {
          JJt.noalias() = A * A.transpose();
          JJt.diagonal().array() += lambda * lambda;
          ldlt.compute(JJt);
          y = ldlt.solve(e);
          dq.noalias() = A.transpose() * y;
          bool locked = false;
          for (const Bounded& b : bounded) {
            const double x = q[b.offset];
            if ((x <= b.lower + 1e-12 && dq[b.v] < 0.0) ||
                (x >= b.upper - 1e-12 && dq[b.v] > 0.0)) {
              if (A.col(b.v).squaredNorm() > 0.0) {
                A.col(b.v).setZero();
                locked = true;
              }
            }
          }
          if (!locked) break;
        }
        const double n = dq.norm();
        if (n > settings.max_step) dq *= settings.max_step / n;
        trial = q;
        space.integrate(span(trial),
                        std::span<const double>(dq.data(), static_cast<std::size_t>(dq.size())));
        space.enforce_limits(span(trial));
        const PoseError te =
            pose_error(X_WT_target, end_effector_pose(model, group, span(trial), data));
        const double tc = weighted_norm(te, w);
        if (tc < cost) {
          lambda = std::max(lambda * 0.1, 1e-6);
          improved = true;
          q = trial;
          pe = te;
          cost = tc;
        } else {
          lambda *= 10.0;
        }
      }
      // No step reduces the error: a constrained local minimum or a singularity; restart.
      // (When a step is accepted, data holds the FK of the new q: it was the last trial.)
      if (!improved) break;
      // Crawling (less than 5% progress in 25 iterations, typically along limits or near the
      // rotation error's cut at pi): a restart is cheaper than waiting.
      if (it % 25 == 24) {
        if (cost > 0.95 * checkpoint) break;
        checkpoint = cost;
      }
    }
    keep_if_best(pe, cost);
    if (converged(pe)) result.converged = true;
  }
  for (int i = 0; i < group.nq; ++i) q_inout[static_cast<std::size_t>(i)] = best[i];
  return result;
}

}  // namespace agp
