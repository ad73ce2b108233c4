#include "agp/model/config_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agp/core/error.hpp"

namespace agp {

namespace {

constexpr double kPi = std::numbers::pi;

inline Quat read_quat(ConfigView q, int offset) {
  const auto o = static_cast<std::size_t>(offset);
  return Quat(q[o], q[o + 1], q[o + 2], q[o + 3]);
}

inline void write_quat(const Quat& r, ConfigSpan q, int offset) {
  const auto o = static_cast<std::size_t>(offset);
  q[o] = r.w();
  q[o + 1] = r.x();
  q[o + 2] = r.y();
  q[o + 3] = r.z();
}

inline double wrap_pi(double x) {
  return std::remainder(x, 2.0 * kPi);
}

bool full_range(const BallLimits& b) {
  return b.swing1_lower <= -kPi && b.swing1_upper >= kPi && b.swing2_lower <= -kPi &&
         b.swing2_upper >= kPi && b.twist_lower <= -kPi && b.twist_upper >= kPi;
}

// Shoemake (1992): Haar-uniform unit quaternion from three uniforms.
Quat haar_quaternion(Rng& rng) {
  const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t2 = 2.0 * kPi * u2, t3 = 2.0 * kPi * u3;
  return Quat(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3));
}

// Clamps swing-twist coordinates into the box and the swing into the disk |s| <= pi.
Vec3 clamp_swing_twist(const BallLimits& b, Vec3 st) {
  st[0] = std::clamp(st[0], b.swing1_lower, b.swing1_upper);
  st[1] = std::clamp(st[1], b.swing2_lower, b.swing2_upper);
  st[2] = std::clamp(st[2], b.twist_lower, b.twist_upper);
  const double n = std::hypot(st[0], st[1]);
  if (n > kPi) {
    st[0] *= kPi / n;
    st[1] *= kPi / n;
  }
  return st;
}

// Uniform (Haar-restricted) sample of a ball joint within its limits; see the header.
Quat sample_ball(const BallLimits& b, Rng& rng) {
  if (full_range(b)) return haar_quaternion(rng);
  Vec3 st;
  for (int round = 0; round < ConfigSpace::kBallRejectionRounds; ++round) {
    st = Vec3(rng.uniform(b.swing1_lower, b.swing1_upper),
              rng.uniform(b.swing2_lower, b.swing2_upper),
              rng.uniform(b.twist_lower, b.twist_upper));
    const double r = std::hypot(st[0], st[1]);
    if (r > kPi) continue;
    const double density = r < 1e-8 ? 1.0 : std::sin(r) / r;
    if (rng.uniform01() < density) return from_swing_twist(b, st);
  }
  return from_swing_twist(b, clamp_swing_twist(b, st));
}

}  // namespace

Quat quat_exp(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  const double s = std::sin(0.5 * angle) / angle;
  return Quat(std::cos(0.5 * angle), s * v.x(), s * v.y(), s * v.z());
}

double quat_angle(const Quat& a, const Quat& b) {
  // atan2 form: accurate for small angles, where 2 acos(|<a, b>|) loses half the digits.
  const Quat r = a.conjugate() * b;
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
}

Vec3 swing_twist(const BallLimits& limits, const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3& a = limits.twist_axis;
  const double p = q.vec().dot(a);
  const double n = std::hypot(q.w(), p);
  double twist = 0.0;
  Quat swing = q;
  if (n > 1e-12) {
    const Quat qt(q.w() / n, p / n * a.x(), p / n * a.y(), p / n * a.z());
    twist = 2.0 * std::atan2(p, q.w());
    swing = q * qt.conjugate();
  }
  const double vn = swing.vec().norm();
  const double angle = 2.0 * std::atan2(vn, std::abs(swing.w()));
  Vec3 s = Vec3::Zero();
  if (vn > 1e-15) s = (swing.w() < 0.0 ? -angle : angle) / vn * swing.vec();
  return Vec3(s.dot(limits.swing_axis1), s.dot(limits.swing_axis2), twist);
}

Quat from_swing_twist(const BallLimits& limits, const Vec3& st) {
  const Vec3 s = st[0] * limits.swing_axis1 + st[1] * limits.swing_axis2;
  return (quat_exp(s) * quat_exp(st[2] * limits.twist_axis)).normalized();
}

bool ball_within_limits(const BallLimits& b, const Quat& q, double tolerance) {
  const Vec3 st = swing_twist(b, q);
  return st[0] >= b.swing1_lower - tolerance && st[0] <= b.swing1_upper + tolerance &&
         st[1] >= b.swing2_lower - tolerance && st[1] <= b.swing2_upper + tolerance &&
         st[2] >= b.twist_lower - tolerance && st[2] <= b.twist_upper + tolerance;
}

ConfigSpace::ConfigSpace(const Model& model, const Group& group) {
  AGP_DEMAND(group.joints.size() == group.q_offsets.size(),
             "group '" << group.name << "': " << group.joints.size() << " joints but "
                       << group.q_offsets.size() << " offsets");
  for (std::size_t i = 0; i < group.joints.size(); ++i) {
    const int k = group.joints[i];
    AGP_DEMAND(k > 0 && k < model.num_links() && model.joint(k).nq > 0,
               "group '" << group.name << "': link index " << k
                         << " is not a moving joint of model '" << model.name() << "'");
    const Joint& j = model.joint(k);
    Coordinate c{j.type, group.q_offsets[i], j.lower, j.upper, j.ball, 1.0};
    coords_.push_back(c);
    nq_ += j.nq;
    nv_ += j.nv;
  }
  AGP_DEMAND(nq_ == group.nq && nv_ == group.nv,
             "group '" << group.name << "': sizes nq " << group.nq << ", nv " << group.nv
                       << " disagree with its joints (" << nq_ << ", " << nv_ << ")");
}

void ConfigSpace::set_weights(const std::vector<double>& weights) {
  AGP_DEMAND(weights.size() == coords_.size(), "distance weights: " << weights.size()
                                                                    << " given, the group has "
                                                                    << coords_.size() << " joints");
  for (std::size_t i = 0; i < weights.size(); ++i) {
    AGP_DEMAND(std::isfinite(weights[i]) && weights[i] > 0.0,
               "distance weight " << i << " must be positive and finite, got " << weights[i]);
    coords_[i].weight = weights[i];
  }
}

double ConfigSpace::distance(ConfigView a, ConfigView b) const {
  AGP_DEBUG_ASSERT(static_cast<int>(a.size()) == nq_ && static_cast<int>(b.size()) == nq_, "size");
  double sum = 0.0;
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    double d;
    switch (c.type) {
      case JointType::kBall:
        d = quat_angle(read_quat(a, c.offset), read_quat(b, c.offset));
        break;
      case JointType::kContinuous:
        d = std::abs(wrap_pi(a[o] - b[o]));
        break;
      default:
        d = a[o] - b[o];
        break;
    }
    sum += c.weight * d * d;
  }
  return std::sqrt(sum);
}

void ConfigSpace::interpolate(ConfigView a, ConfigView b, double t, ConfigSpan out) const {
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    switch (c.type) {
      case JointType::kBall: {
        Quat qa = read_quat(a, c.offset).normalized();
        Quat qb = read_quat(b, c.offset).normalized();
        if (qa.dot(qb) < 0.0) qb.coeffs() = -qb.coeffs();  // shortest arc
        const Quat r = qa.conjugate() * qb;
        const double angle = 2.0 * std::atan2(r.vec().norm(), r.w());
        const double vn = r.vec().norm();
        const Vec3 axis = vn > 1e-15 ? Vec3(r.vec() / vn) : Vec3::UnitX();
        write_quat((qa * quat_exp(t * angle * axis)).normalized(), out, c.offset);
        break;
      }
      case JointType::kContinuous:
        out[o] = a[o] + t * wrap_pi(b[o] - a[o]);
        break;
      default:
        out[o] = a[o] + t * (b[o] - a[o]);
        break;
    }
  }
}

void ConfigSpace::sample_uniform(Rng& rng, ConfigSpan out) const {
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    switch (c.type) {
      case JointType::kBall:
        write_quat(sample_ball(c.ball, rng), out, c.offset);
        break;
      case JointType::kContinuous:
        out[o] = rng.uniform(-kPi, kPi);
        break;
      default:
        out[o] = rng.uniform(c.lower, c.upper);
        break;
    }
  }
}

void ConfigSpace::sample_gaussian(Rng& rng, ConfigView center, double sigma, ConfigSpan out) const {
  AGP_ASSERT(sigma >= 0.0, "Gaussian sampling scale must be >= 0, got " << sigma);
  if (std::isinf(sigma)) {
    sample_uniform(rng, out);
    return;
  }
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    switch (c.type) {
      case JointType::kBall: {
        const Quat q0 = read_quat(center, c.offset).normalized();
        Quat q = q0;
        bool inside = false;
        for (int round = 0; round < kGaussianRedraws && !inside; ++round) {
          const Vec3 n(rng.normal(), rng.normal(), rng.normal());
          q = (q0 * quat_exp(sigma * n)).normalized();
          inside = ball_within_limits(c.ball, q);
        }
        if (!inside)
          q = from_swing_twist(c.ball, clamp_swing_twist(c.ball, swing_twist(c.ball, q)));
        write_quat(q, out, c.offset);
        break;
      }
      case JointType::kContinuous:
        out[o] = center[o] + sigma * rng.normal();
        break;
      default: {
        double x = center[o];
        for (int round = 0; round < kGaussianRedraws; ++round) {
          x = center[o] + sigma * rng.normal();
          if (x >= c.lower && x <= c.upper) break;
        }
        out[o] = std::clamp(x, c.lower, c.upper);
        break;
      }
    }
  }
}

bool ConfigSpace::within_limits(ConfigView q, double tolerance) const {
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    switch (c.type) {
      case JointType::kBall: {
        const Quat r = read_quat(q, c.offset);
        if (!(std::abs(r.squaredNorm() - 1.0) <= 1e-6)) return false;  // must be a unit quaternion
        if (!ball_within_limits(c.ball, r, tolerance)) return false;
        break;
      }
      case JointType::kContinuous:
        if (!std::isfinite(q[o])) return false;
        break;
      default:
        if (!(q[o] >= c.lower - tolerance && q[o] <= c.upper + tolerance)) return false;
        break;
    }
  }
  return true;
}

bool ConfigSpace::is_finite(ConfigView q) const {
  if (static_cast<int>(q.size()) != nq_) return false;
  for (const double x : q)
    if (!std::isfinite(x)) return false;
  return true;
}

void ConfigSpace::enforce_limits(ConfigSpan q) const {
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    switch (c.type) {
      case JointType::kBall: {
        Quat r = read_quat(q, c.offset);
        const double n = r.norm();
        if (!(n > 1e-12) || !std::isfinite(n)) {
          r = Quat::Identity();
        } else {
          r.coeffs() /= n;
        }
        if (!ball_within_limits(c.ball, r, 0.0))
          r = from_swing_twist(c.ball, clamp_swing_twist(c.ball, swing_twist(c.ball, r)));
        write_quat(r, q, c.offset);
        break;
      }
      case JointType::kContinuous:
        break;
      default:
        q[o] = std::clamp(q[o], c.lower, c.upper);
        break;
    }
  }
}

void ConfigSpace::integrate(ConfigSpan q, std::span<const double> delta) const {
  AGP_DEBUG_ASSERT(static_cast<int>(delta.size()) == nv_, "tangent size");
  std::size_t v = 0;
  for (const Coordinate& c : coords_) {
    const auto o = static_cast<std::size_t>(c.offset);
    if (c.type == JointType::kBall) {
      const Vec3 d(delta[v], delta[v + 1], delta[v + 2]);
      write_quat((read_quat(q, c.offset) * quat_exp(d)).normalized(), q, c.offset);
      v += 3;
    } else {
      q[o] += delta[v];
      v += 1;
    }
  }
}

}  // namespace agp
