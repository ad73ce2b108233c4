// Instantaneous constraints (thesis 3.3.2) against the literal 4x4 matrix computation, the
// decision flow of figure 3.1, and the trap of the translation column of D_k.

#include "agp/mocap/constraints.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/mocap/synthetic.hpp"

namespace agp {
namespace {

Quat random_quat(Rng& rng) {
  Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

TEST(Displacement, MatchesTheMatrixFormulas) {
  Rng rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p_a(rng.normal(), rng.normal(), rng.normal());
    const Vec3 p_b(rng.normal(), rng.normal(), rng.normal());
    const Quat q_a = random_quat(rng), q_b = random_quat(rng);
    const double L = rng.uniform(0.01, 1.0);
    const Displacement d = displacement(p_a, q_a, p_b, q_b, 1.0 / L);
    // Oracle: D = W_b W_a^-1 with 4x4 matrices; R its rotation block.
    Mat4 W_a = Mat4::Identity(), W_b = Mat4::Identity();
    W_a.block<3, 3>(0, 0) = q_a.toRotationMatrix();
    W_a.block<3, 1>(0, 3) = p_a;
    W_b.block<3, 3>(0, 0) = q_b.toRotationMatrix();
    W_b.block<3, 1>(0, 3) = p_b;
    const Mat4 D = W_b * W_a.inverse();
    const Mat3 R = D.block<3, 3>(0, 0);
    EXPECT_NEAR(d.rotational, (R - Mat3::Identity()).squaredNorm(), 1e-12);
    const Vec3 axis(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    EXPECT_LT((d.axis - axis).norm(), 1e-12);
    EXPECT_LT((d.translation - (p_b - p_a) / L).norm(), 1e-12);
    EXPECT_NEAR(d.translational, ((p_b - p_a) / L).squaredNorm(), 1e-9);
    EXPECT_NEAR(d.stationary, d.rotational + d.translational, 1e-12);
    // Sign of the quaternions does not matter.
    const Quat neg(-q_b.w(), -q_b.x(), -q_b.y(), -q_b.z());
    const Displacement e = displacement(p_a, q_a, p_b, neg, 1.0 / L);
    EXPECT_NEAR(e.rotational, d.rotational, 1e-12);
    EXPECT_LT((e.axis - d.axis).norm(), 1e-12);
  }
}

TEST(Displacement, RotationAboutTheHandIsRotationOnly) {
  // The trap of 3.3.2's letter: a hand at p rotating about its own origin has D's translation
  // column p - R p, which is not zero; the displacement of the hand's origin is.
  const Vec3 p(0.5, 0.2, 1.1);
  const Quat q_a = Quat::Identity();
  const Quat q_b(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  const Displacement d = displacement(p, q_a, p, q_b, 1.0 / 0.2);
  EXPECT_EQ(d.translational, 0.0);
  const Mat3 R = q_b.toRotationMatrix();
  EXPECT_GT((p - R * p).norm(), 0.05);  // what the literal column would have reported
  MocapParams params;
  EXPECT_EQ(classify(d.stationary, d.rotational, d.translational, params), MotionType::kRotation);
  // d is 2 sin(angle) times the unit axis.
  EXPECT_LT((d.axis - 2.0 * std::sin(0.2) * Vec3::UnitZ()).norm(), 1e-12);
}

TEST(Classify, DecisionFlowOfFigure31) {
  MocapParams p;
  p.stationary_threshold = 1.0;
  p.rotational_threshold = 0.5;
  p.translational_threshold = 0.5;
  EXPECT_EQ(classify(0.9, 0.45, 0.45, p), MotionType::kStationary);  // stationary first
  EXPECT_EQ(classify(2.0, 0.1, 1.9, p), MotionType::kTranslation);
  EXPECT_EQ(classify(2.0, 1.9, 0.1, p), MotionType::kRotation);
  EXPECT_EQ(classify(2.0, 1.0, 1.0, p), MotionType::kFree);
  // Neither rotating nor translating by its own threshold, but the sum moves: translation-only
  // comes before rotation-only in the flow.
  EXPECT_EQ(classify(1.0, 0.4, 0.4, p), MotionType::kTranslation);
}

TEST(Constraints, StrideIsOddAndCentred) {
  MocapParams p;
  EXPECT_EQ(p.stride(120.0), 7);
  EXPECT_EQ(p.stride(60.0), 3);
  EXPECT_EQ(p.stride(30.0), 1);
  p.interval_s = 0.0;
  EXPECT_EQ(p.stride(120.0), 1);  // the thesis's letter
  Rng rng(2);
  SyntheticMotion m(120.0);
  m.hold(0.2).translate(Vec3(0.2, 0, 0), 0.5).hold(0.2);
  const Clip clip = m.observed(TrackerNoise{}, rng);
  const InstantaneousConstraints c = compute_constraints(clip, MocapParams{});
  ASSERT_EQ(c.size(), clip.size() - 1);
  EXPECT_EQ(c.stride, 7);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const int a = c.first[k];
    EXPECT_GE(a, 0);
    EXPECT_LE(a + 7, static_cast<int>(clip.size()) - 1);
    if (k >= 3 && k + 4 < clip.size()) {
      EXPECT_EQ(a, static_cast<int>(k) - 3);
    }
    const Displacement d =
        displacement(clip.p_WE[static_cast<std::size_t>(a)], clip.q_WE[static_cast<std::size_t>(a)],
                     clip.p_WE[static_cast<std::size_t>(a + 7)],
                     clip.q_WE[static_cast<std::size_t>(a + 7)], 1.0 / MocapParams{}.length_scale);
    EXPECT_DOUBLE_EQ(c.stationary[k], d.stationary);
  }
}

TEST(Constraints, TypesNames) {
  for (MotionType t : {MotionType::kStationary, MotionType::kTranslation, MotionType::kRotation,
                       MotionType::kFree}) {
    EXPECT_EQ(motion_type_from_string(to_string(t)), t);
  }
  EXPECT_FALSE(motion_type_from_string("spin").has_value());
}

TEST(MocapParams, ValidateNamesTheSetting) {
  MocapParams p;
  p.validate();
  p.translation_line_fit = 0.0;
  EXPECT_THROW(p.validate(), Error);
  p = MocapParams{};
  p.rotation_buffer = -1;
  EXPECT_THROW(p.validate(), Error);
  p = MocapParams{};
  p.interval_s = std::nan("");
  EXPECT_THROW(p.validate(), Error);
}

}  // namespace
}  // namespace agp
