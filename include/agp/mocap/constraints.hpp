#pragma once
// Instantaneous constraints (thesis 3.3.2). Between frames a and b of a clip the displacement
// D = W_b W_a^-1 = [R t; 0 1] is reduced to three values: the rotational value |R - I3|^2 (sum of
// squared elements), the translational value |t / L|^2 and the stationary value, the squared sum
// of D - I4, i.e. their sum. The decision flow of figure 3.1 labels the constraint stationary
// (S < S_th), else translation-only (R < R_th), else rotation-only (T < T_th), else free.
//
// Departure from the letter of 3.3.2: t is the displacement of the end-effector origin,
// p_b - p_a, not the translation column of W_b W_a^-1, which is p_b - R p_a and so depends on where
// the world origin is: a pure rotation of the hand about its own origin p has column p - R p, not
// zero (the thesis's own rotation-only example shows such a column). With t = p_b - p_a,
// "rotation-only" means what 3.3.1 says: the end effector's position stays put. The rotational
// value is the same for W_b W_a^-1 and for the relative transform W_a^-1 W_b in the end-effector
// frame, and so is |t|; only the axis d and the vector t are expressed in the world.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/mocap/clip.hpp"
#include "agp/mocap/params.hpp"

namespace agp {

enum class MotionType : std::uint8_t {
  kStationary,   // neither position nor orientation changes
  kTranslation,  // translation-only: the orientation stays (no rotation)
  kRotation,     // rotation-only: the position stays (no translation)
  kFree,         // both change
};

std::string_view to_string(MotionType t);
std::optional<MotionType> motion_type_from_string(std::string_view s);

// The displacement from pose (p_a, q_a) to pose (p_b, q_b), both in the world.
struct Displacement {
  double stationary = 0.0;     // rotational + translational
  double rotational = 0.0;     // |R - I3|^2 = 8 sin^2(angle / 2)
  double translational = 0.0;  // |t / L|^2
  Vec3 axis = Vec3::Zero();    // d = (r21 - r12, r02 - r20, r10 - r01) = 2 sin(angle) * unit axis
  Vec3 translation = Vec3::Zero();  // t / L, with t = p_b - p_a
};

// From unit quaternions: R - R^T = 4 w [v]x gives d = 4 w v, and |R - I|^2 = 8 |v|^2.
inline Displacement displacement(const Vec3& p_a, const Quat& q_a, const Vec3& p_b, const Quat& q_b,
                                 double inv_length_scale) {
  Displacement d;
  const Quat q = q_b * q_a.conjugate();
  const Vec3 v = q.vec();
  d.rotational = 8.0 * v.squaredNorm();
  d.axis = (4.0 * q.w()) * v;
  d.translation = (p_b - p_a) * inv_length_scale;
  d.translational = d.translation.squaredNorm();
  d.stationary = d.rotational + d.translational;
  return d;
}

// Figure 3.1: stationary first; then translation-only (not rotating), then rotation-only (not
// translating), else free.
inline MotionType classify(double stationary, double rotational, double translational,
                           const MocapParams& p) {
  if (stationary < p.stationary_threshold) return MotionType::kStationary;
  if (rotational < p.rotational_threshold) return MotionType::kTranslation;
  if (translational < p.translational_threshold) return MotionType::kRotation;
  return MotionType::kFree;
}

// The instantaneous constraints C_k of a clip, one per frame pair (k, k+1), k = 0..n-2, as flat
// arrays. Constraint k spans frames [a_k, a_k + s] with s = params.stride(fps) and a_k = k -
// (s-1)/2 clamped to the clip, so that it is centred on its pair.
struct InstantaneousConstraints {
  int stride = 1;
  std::vector<int> first;  // a_k
  std::vector<double> stationary;
  std::vector<double> rotational;
  std::vector<double> translational;
  std::vector<Vec3> axis;
  std::vector<Vec3> translation;
  std::vector<MotionType> type;
  std::size_t size() const { return type.size(); }
};

// Fills `out` (its storage is reused: no allocation once it has grown to the clip's size).
void compute_constraints(const Clip& clip, const MocapParams& params,
                         InstantaneousConstraints& out);
InstantaneousConstraints compute_constraints(const Clip& clip, const MocapParams& params);

}  // namespace agp
