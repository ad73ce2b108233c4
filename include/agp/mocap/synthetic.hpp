#pragma once
// Synthetic demonstrations with known ground truth, for tests, benchmarks and for checking a
// calibration: phases of holding still, translating along a line, rotating about the hand's own
// origin, turning about a pivot (free motion about an axis) and wandering at random, sampled at a
// chosen rate and observed through a tracker noise model.
//
// Phases start and stop with short constant-acceleration ramps (a trapezoidal speed profile), so
// each ground-truth boundary is a frame: the last frame of one phase is the first of the next.
//
// Noise model: white Gaussian, independent per frame and per axis, on the position (metres) and
// on the orientation (a rotation vector applied in the world, radians). The default is the
// static accuracy Polhemus states for the FASTRAK of thesis 3.5.1: 0.08 cm RMS per position
// axis and 0.15 degrees RMS per orientation angle.

#include <cstdint>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/mocap/clip.hpp"
#include "agp/mocap/constraints.hpp"

namespace agp {

struct TrackerNoise {
  double position_sigma_m = 0.0008;                                      // per axis
  double orientation_sigma_rad = 0.15 * 3.14159265358979323846 / 180.0;  // per axis
};

struct TruthSegment {
  int start = 0;  // frame
  int end = 0;    // frame
  MotionType type = MotionType::kStationary;
  bool along_line = false;
  bool about_axis = false;
};

class SyntheticMotion {
 public:
  // Starts at pose (p0, q0); `ramp_s` is the acceleration time at both ends of every moving phase.
  SyntheticMotion(double fps, const Vec3& p0 = Vec3(0.4, 0.0, 1.0),
                  const Quat& q0 = Quat::Identity(), double ramp_s = 0.05);

  SyntheticMotion& hold(double seconds);
  // Travel by `displacement` (metres) along a straight line, orientation fixed.
  SyntheticMotion& translate(const Vec3& displacement, double seconds);
  // Rotate by `angle` (radians) about `axis` (world) through the hand's own origin.
  SyntheticMotion& rotate(const Vec3& axis, double angle, double seconds);
  // Rotate by `angle` about the world line through `pivot` along `axis`: the hand moves on a circle
  // and turns with it (a wrench on a bolt, a door handle): free motion about an axis.
  SyntheticMotion& turn(const Vec3& pivot, const Vec3& axis, double angle, double seconds);
  // Wander: a random curve travelled at `speed_mps` (turning at 3 rad/s, so nowhere straight)
  // while the hand rotates at `angular_speed` rad/s about an axis that keeps swinging (2.5 rad/s):
  // free motion without a pattern.
  SyntheticMotion& wander(double seconds, double speed_mps, double angular_speed, Rng& rng);

  int frames() const { return static_cast<int>(p_.size()); }
  double fps() const { return fps_; }
  const std::vector<TruthSegment>& truth() const { return truth_; }
  // The noise-free clip.
  Clip clean() const;
  // The clip as a tracker with `noise` would report it.
  Clip observed(const TrackerNoise& noise, Rng& rng) const;

 private:
  int phase_frames(double seconds) const;
  // Trapezoidal progress in [0, 1] at frame i of n.
  double progress(int i, int n) const;
  void add_truth(int n, MotionType type, bool line, bool axis);

  double fps_;
  double ramp_s_;
  std::vector<Vec3> p_;
  std::vector<Quat> q_;
  std::vector<TruthSegment> truth_;
};

}  // namespace agp
