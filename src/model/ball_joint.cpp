#include "agp/model/ball_joint.hpp"

#include <cmath>
#include <numbers>

#include "agp/core/error.hpp"

namespace agp {

namespace {

constexpr double kPi = std::numbers::pi;

double wrap_pi(double x) {
  x = std::remainder(x, 2.0 * kPi);  // in [-pi, pi]
  return x;
}

// Moves x by multiples of 2 pi into [lo, hi] when possible.
double wrap_into(double x, double lo, double hi) {
  x = wrap_pi(x);
  if (x < lo && x + 2.0 * kPi <= hi) return x + 2.0 * kPi;
  if (x > hi && x - 2.0 * kPi >= lo) return x - 2.0 * kPi;
  return x;
}

double violation(const Vec3& a, const Vec3& lo, const Vec3& hi) {
  double v = 0.0;
  for (int i = 0; i < 3; ++i) v += std::max({0.0, lo[i] - a[i], a[i] - hi[i]});
  return v;
}

void check_merged(const Joint& ball) {
  AGP_DEMAND(ball.type == JointType::kBall && ball.merged_axes.size() == 3,
             "joint '" << ball.name << "' is not a ball joint merged from three revolute joints");
}

}  // namespace

void merged_revolute_limits(const Joint& ball, Vec3& lower, Vec3& upper) {
  check_merged(ball);
  const BallLimits& b = ball.ball;
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = ball.merged_axes[static_cast<std::size_t>(i)];
    lower[i] = -kPi;
    upper[i] = kPi;
    if (std::abs(e.dot(b.twist_axis) - 1.0) < 1e-9) {
      lower[i] = b.twist_lower;
      upper[i] = b.twist_upper;
    } else if (std::abs(e.dot(b.swing_axis1) - 1.0) < 1e-9) {
      lower[i] = b.swing1_lower;
      upper[i] = b.swing1_upper;
    } else if (std::abs(e.dot(b.swing_axis2) - 1.0) < 1e-9) {
      lower[i] = b.swing2_lower;
      upper[i] = b.swing2_upper;
    }
  }
}

Quat euler_to_ball(const Joint& ball, const Vec3& angles) {
  check_merged(ball);
  Quat q = Quat::Identity();
  for (int i = 0; i < 3; ++i)
    q = q * Quat(Eigen::AngleAxisd(angles[i], ball.merged_axes[static_cast<std::size_t>(i)]));
  return q.normalized();
}

Vec3 ball_to_euler(const Joint& ball, const Quat& q) {
  check_merged(ball);
  Mat3 B;
  for (int i = 0; i < 3; ++i) B.col(i) = ball.merged_axes[static_cast<std::size_t>(i)];
  // Rot(B u, s t) = B Rot(u, t) B^T with s = det B, so M = B^T R B = Rx(s a1) Ry(s a2) Rz(s a3).
  const double s = B.determinant() > 0.0 ? 1.0 : -1.0;
  const Mat3 M = B.transpose() * q.normalized().toRotationMatrix() * B;
  Vec3 e1;
  const double sb = std::clamp(M(0, 2), -1.0, 1.0);
  e1[1] = std::asin(sb);
  if (std::sqrt(M(0, 0) * M(0, 0) + M(0, 1) * M(0, 1)) > 1e-9) {
    e1[0] = std::atan2(-M(1, 2), M(2, 2));
    e1[2] = std::atan2(-M(0, 1), M(0, 0));
  } else {
    // Gimbal lock (a2 = +-pi/2): only a1 +- a3 is determined; put it all in a1.
    e1[2] = 0.0;
    e1[0] = std::atan2(M(2, 1), M(1, 1));
  }
  Vec3 e2(e1[0] + kPi, kPi - e1[1], e1[2] + kPi);
  e1 *= s;
  e2 *= s;
  Vec3 lo, hi;
  merged_revolute_limits(ball, lo, hi);
  for (int i = 0; i < 3; ++i) {
    e1[i] = wrap_into(e1[i], lo[i], hi[i]);
    e2[i] = wrap_into(e2[i], lo[i], hi[i]);
  }
  return violation(e2, lo, hi) < violation(e1, lo, hi) - 1e-12 ? e2 : e1;
}

void revolute_to_ball(const Model& revolute_model, ConfigView q_revolute, const Model& ball_model,
                      ConfigSpan q_ball) {
  AGP_DEMAND(static_cast<int>(q_revolute.size()) == revolute_model.nq() &&
                 static_cast<int>(q_ball.size()) == ball_model.nq(),
             "revolute_to_ball: sizes " << q_revolute.size() << " and " << q_ball.size()
                                        << ", models need " << revolute_model.nq() << " and "
                                        << ball_model.nq());
  for (const Joint& j : ball_model.joints()) {
    if (j.nq == 0) continue;
    const auto out = static_cast<std::size_t>(j.q_index);
    if (j.type == JointType::kBall && j.merged_from.size() == 3) {
      Vec3 a;
      for (int i = 0; i < 3; ++i) {
        const std::string& name = j.merged_from[static_cast<std::size_t>(i)];
        const auto k = revolute_model.find_joint(name);
        AGP_DEMAND(k && revolute_model.joint(*k).nq == 1,
                   "revolute_to_ball: model '" << revolute_model.name() << "' has no 1-DoF joint '"
                                               << name << "'");
        a[i] = q_revolute[static_cast<std::size_t>(revolute_model.joint(*k).q_index)];
      }
      const Quat q = euler_to_ball(j, a);
      q_ball[out] = q.w();
      q_ball[out + 1] = q.x();
      q_ball[out + 2] = q.y();
      q_ball[out + 3] = q.z();
      continue;
    }
    const auto k = revolute_model.find_joint(j.name);
    AGP_DEMAND(k && revolute_model.joint(*k).nq == j.nq,
               "revolute_to_ball: model '" << revolute_model.name() << "' has no joint '" << j.name
                                           << "' of the same type");
    const auto in = static_cast<std::size_t>(revolute_model.joint(*k).q_index);
    for (int c = 0; c < j.nq; ++c)
      q_ball[out + static_cast<std::size_t>(c)] = q_revolute[in + static_cast<std::size_t>(c)];
  }
}

void ball_to_revolute(const Model& ball_model, ConfigView q_ball, const Model& revolute_model,
                      ConfigSpan q_revolute) {
  AGP_DEMAND(static_cast<int>(q_revolute.size()) == revolute_model.nq() &&
                 static_cast<int>(q_ball.size()) == ball_model.nq(),
             "ball_to_revolute: sizes " << q_ball.size() << " and " << q_revolute.size()
                                        << ", models need " << ball_model.nq() << " and "
                                        << revolute_model.nq());
  for (const Joint& j : ball_model.joints()) {
    if (j.nq == 0) continue;
    const auto in = static_cast<std::size_t>(j.q_index);
    if (j.type == JointType::kBall && j.merged_from.size() == 3) {
      const Quat q(q_ball[in], q_ball[in + 1], q_ball[in + 2], q_ball[in + 3]);
      const Vec3 a = ball_to_euler(j, q);
      for (int i = 0; i < 3; ++i) {
        const std::string& name = j.merged_from[static_cast<std::size_t>(i)];
        const auto k = revolute_model.find_joint(name);
        AGP_DEMAND(k && revolute_model.joint(*k).nq == 1,
                   "ball_to_revolute: model '" << revolute_model.name() << "' has no 1-DoF joint '"
                                               << name << "'");
        q_revolute[static_cast<std::size_t>(revolute_model.joint(*k).q_index)] = a[i];
      }
      continue;
    }
    const auto k = revolute_model.find_joint(j.name);
    AGP_DEMAND(k && revolute_model.joint(*k).nq == j.nq,
               "ball_to_revolute: model '" << revolute_model.name() << "' has no joint '" << j.name
                                           << "' of the same type");
    const auto out = static_cast<std::size_t>(revolute_model.joint(*k).q_index);
    for (int c = 0; c < j.nq; ++c)
      q_revolute[out + static_cast<std::size_t>(c)] = q_ball[in + static_cast<std::size_t>(c)];
  }
}

}  // namespace agp
