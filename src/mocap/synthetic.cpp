#include "agp/mocap/synthetic.hpp"

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

Quat exp_rotation(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace

SyntheticMotion::SyntheticMotion(double fps, const Vec3& p0, const Quat& q0, double ramp_s)
    : fps_(fps), ramp_s_(ramp_s) {
  AGP_DEMAND(std::isfinite(fps) && fps > 0.0,
             "synthetic motion: fps must be positive, got " << fps);
  AGP_DEMAND(std::isfinite(ramp_s) && ramp_s >= 0.0,
             "synthetic motion: ramp must be >= 0, got " << ramp_s);
  p_.push_back(p0);
  q_.push_back(q0.normalized());
}

int SyntheticMotion::phase_frames(double seconds) const {
  AGP_DEMAND(std::isfinite(seconds) && seconds > 0.0,
             "synthetic motion: a phase must last > 0 s, got " << seconds);
  return std::max(1, static_cast<int>(std::lround(seconds * fps_)));
}

double SyntheticMotion::progress(int i, int n) const {
  const double T = static_cast<double>(n);
  const double t = static_cast<double>(i);
  const double r = std::min(ramp_s_ * fps_, 0.5 * T);  // ramp in frames
  if (r <= 0.0) return t / T;
  const double v = 1.0 / (T - r);  // cruise speed so that the profile ends at 1
  if (t < r) return 0.5 * v * t * t / r;
  if (t > T - r) return 1.0 - 0.5 * v * (T - t) * (T - t) / r;
  return v * (t - 0.5 * r);
}

void SyntheticMotion::add_truth(int n, MotionType type, bool line, bool axis) {
  const int end = frames() - 1;
  truth_.push_back({end - n, end, type, line, axis});
}

SyntheticMotion& SyntheticMotion::hold(double seconds) {
  const int n = phase_frames(seconds);
  const Vec3 p = p_.back();
  const Quat q = q_.back();
  for (int i = 1; i <= n; ++i) {
    p_.push_back(p);
    q_.push_back(q);
  }
  add_truth(n, MotionType::kStationary, false, false);
  return *this;
}

SyntheticMotion& SyntheticMotion::translate(const Vec3& displacement, double seconds) {
  const int n = phase_frames(seconds);
  const Vec3 p = p_.back();
  const Quat q = q_.back();
  for (int i = 1; i <= n; ++i) {
    p_.push_back(p + progress(i, n) * displacement);
    q_.push_back(q);
  }
  add_truth(n, MotionType::kTranslation, true, false);
  return *this;
}

SyntheticMotion& SyntheticMotion::rotate(const Vec3& axis, double angle, double seconds) {
  AGP_DEMAND(axis.norm() > 0.0, "synthetic motion: rotation axis must be nonzero");
  const int n = phase_frames(seconds);
  const Vec3 a = axis.normalized();
  const Vec3 p = p_.back();
  const Quat q = q_.back();
  for (int i = 1; i <= n; ++i) {
    p_.push_back(p);
    q_.push_back((Quat(Eigen::AngleAxisd(angle * progress(i, n), a)) * q).normalized());
  }
  add_truth(n, MotionType::kRotation, false, true);
  return *this;
}

SyntheticMotion& SyntheticMotion::turn(const Vec3& pivot, const Vec3& axis, double angle,
                                       double seconds) {
  AGP_DEMAND(axis.norm() > 0.0, "synthetic motion: turn axis must be nonzero");
  const int n = phase_frames(seconds);
  const Vec3 a = axis.normalized();
  const Vec3 p = p_.back();
  const Quat q = q_.back();
  for (int i = 1; i <= n; ++i) {
    const Quat R(Eigen::AngleAxisd(angle * progress(i, n), a));
    p_.push_back(pivot + R * (p - pivot));
    q_.push_back((R * q).normalized());
  }
  add_truth(n, MotionType::kFree, false, true);
  return *this;
}

SyntheticMotion& SyntheticMotion::wander(double seconds, double speed_mps, double angular_speed,
                                         Rng& rng) {
  const int n = phase_frames(seconds);
  const double dt = 1.0 / fps_;
  const double duration = static_cast<double>(n) * dt;
  const auto random_unit = [&rng] {
    Vec3 v(rng.normal(), rng.normal(), rng.normal());
    return Vec3(v / std::max(1e-12, v.norm()));
  };
  const auto perpendicular = [](const Vec3& a, const Vec3& b) {
    const Vec3 v = b - b.dot(a) * a;
    return v.norm() > 1e-9 ? Vec3(v.normalized()) : a.unitOrthogonal();
  };
  // The path direction u turns about an axis k (perpendicular to u) at kTurnRate: the path is a
  // curve of radius speed / kTurnRate everywhere, never a straight stretch. k itself turns about u
  // at a random smooth rate, so the curve leaves its plane. The rotation of the hand is about an
  // axis m that swings (about a random perpendicular) at kSwingRate: never one fixed axis.
  constexpr double kTurnRate = 3.0;   // rad/s
  constexpr double kSwingRate = 2.5;  // rad/s
  Vec3 u = random_unit();
  Vec3 k = perpendicular(u, random_unit());
  Vec3 m = random_unit();
  Vec3 swing = perpendicular(m, random_unit());
  const double roll_freq = rng.uniform(0.3, 0.8), roll_phase = rng.uniform(0.0, kTwoPi);
  Vec3 p = p_.back();
  Quat q = q_.back();
  double previous = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double s = progress(i, n);
    const double ds = s - previous;  // share of the path in this frame (ramped at both ends)
    previous = s;
    p += (speed_mps * duration * ds) * u;
    q = (Quat(Eigen::AngleAxisd(angular_speed * duration * ds, m)) * q).normalized();
    // Steer: the turning and swinging follow the path's own progress, so a ramp slows them too.
    const double step = duration * ds;
    const double roll = 2.0 * std::sin(kTwoPi * roll_freq * i * dt + roll_phase);  // rad/s
    u = Eigen::AngleAxisd(kTurnRate * step, k) * u;
    k = perpendicular(u, Eigen::AngleAxisd(roll * step, u) * k);
    m = Eigen::AngleAxisd(kSwingRate * step, swing) * m;
    swing = perpendicular(m, swing);
    p_.push_back(p);
    q_.push_back(q);
  }
  add_truth(n, MotionType::kFree, false, false);
  return *this;
}

Clip SyntheticMotion::clean() const {
  Clip clip;
  clip.fps = fps_;
  clip.source = "synthetic";
  clip.joint = "hand";
  for (std::size_t k = 0; k < p_.size(); ++k) {
    clip.push_back(static_cast<double>(k) / fps_, p_[k], q_[k]);
  }
  return clip;
}

Clip SyntheticMotion::observed(const TrackerNoise& noise, Rng& rng) const {
  AGP_DEMAND(noise.position_sigma_m >= 0.0 && noise.orientation_sigma_rad >= 0.0,
             "tracker noise must be non-negative");
  Clip clip = clean();
  for (std::size_t k = 0; k < clip.size(); ++k) {
    clip.p_WE[k] += Vec3(rng.normal(), rng.normal(), rng.normal()) * noise.position_sigma_m;
    const Vec3 r = Vec3(rng.normal(), rng.normal(), rng.normal()) * noise.orientation_sigma_rad;
    clip.q_WE[k] = (exp_rotation(r) * clip.q_WE[k]).normalized();
  }
  return clip;
}

}  // namespace agp
