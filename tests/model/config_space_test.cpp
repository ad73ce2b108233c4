// Configuration space: metric properties, interpolation, limits, and the sampling distributions
// (chi-square tests with fixed seeds against analytic distributions or an independent sampler).

#include "agp/model/config_space.hpp"
#include "agp/core/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/ball_joint.hpp"
#include "agp/model/humanoid.hpp"

namespace agp {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

ConfigSpan span(VecX& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

const Model& human_ball() {
  static const Model m = [] {
    UrdfOptions o;
    o.merge_ball_joints = true;
    return load_urdf(kHuman, o);
  }();
  return m;
}

Quat quat_at(const VecX& q, int offset) {
  return Quat(q[offset], q[offset + 1], q[offset + 2], q[offset + 3]);
}

// Upper quantile of chi-square with k degrees of freedom at p = 0.001 (Wilson-Hilferty).
double chi2_critical(int k) {
  const double z = 3.090;
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

// Single-joint group of the named ball joint.
Group ball_group(const Model& m, const std::string& name) {
  return make_group(m, name, {name});
}

// Shoemake's Haar-uniform quaternion, written independently of the library.
Quat reference_haar(Rng& rng) {
  const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
  return Quat(std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
              std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
}

// ---------------------------------------------------------------- swing-twist

TEST(SwingTwist, KnownRotations) {
  BallLimits b;
  b.twist_axis = Vec3::UnitY();
  b.swing_axis1 = Vec3::UnitX();
  b.swing_axis2 = Vec3::UnitZ();
  const Vec3 t = swing_twist(b, Quat(Eigen::AngleAxisd(0.7, Vec3::UnitY())));
  EXPECT_NEAR(t[0], 0, 1e-12);
  EXPECT_NEAR(t[1], 0, 1e-12);
  EXPECT_NEAR(t[2], 0.7, 1e-12);
  const Vec3 s = swing_twist(b, Quat(Eigen::AngleAxisd(-0.4, Vec3::UnitZ())));
  EXPECT_NEAR(s[0], 0, 1e-12);
  EXPECT_NEAR(s[1], -0.4, 1e-12);
  EXPECT_NEAR(s[2], 0, 1e-12);
  // R = R_swing * R_twist.
  const Quat q = Quat(Eigen::AngleAxisd(0.5, Vec3(1, 0, 1).normalized())) *
                 Quat(Eigen::AngleAxisd(-1.2, Vec3::UnitY()));
  const Vec3 st = swing_twist(b, q);
  EXPECT_NEAR(st[0], 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(st[1], 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(st[2], -1.2, 1e-12);
  // -q is the same rotation.
  EXPECT_TRUE(swing_twist(b, Quat(-q.coeffs())).isApprox(st, 1e-12));
}

TEST(SwingTwist, RoundTrip) {
  BallLimits b;
  b.twist_axis = Vec3(0, 0, -1);
  b.swing_axis1 = Vec3::UnitY();
  b.swing_axis2 = Vec3::UnitX();
  Rng rng(1);
  for (int i = 0; i < 10000; ++i) {
    const Quat q = reference_haar(rng);
    const Quat r = from_swing_twist(b, swing_twist(b, q));
    EXPECT_LT(quat_angle(q, r), 1e-9);
  }
}

// ---------------------------------------------------------------- metric and interpolation

void check_metric(const Model& m, const Group& g, std::uint64_t seed) {
  const ConfigSpace cs(m, g);
  Rng rng(seed);
  VecX a(cs.nq()), b(cs.nq()), c(cs.nq()), mid(cs.nq());
  for (int i = 0; i < 2000; ++i) {
    cs.sample_uniform(rng, span(a));
    cs.sample_uniform(rng, span(b));
    cs.sample_uniform(rng, span(c));
    const double dab = cs.distance(as_config(a), as_config(b));
    EXPECT_NEAR(cs.distance(as_config(a), as_config(a)), 0.0, 1e-7);
    EXPECT_DOUBLE_EQ(dab, cs.distance(as_config(b), as_config(a)));
    EXPECT_LE(dab, cs.distance(as_config(a), as_config(c)) +
                       cs.distance(as_config(c), as_config(b)) + 1e-12);
    const double t = rng.uniform01();
    cs.interpolate(as_config(a), as_config(b), t, span(mid));
    EXPECT_NEAR(cs.distance(as_config(a), as_config(mid)), t * dab, 1e-9);
    EXPECT_NEAR(cs.distance(as_config(mid), as_config(b)), (1 - t) * dab, 1e-9);
    cs.interpolate(as_config(a), as_config(b), 0.0, span(mid));
    EXPECT_NEAR(cs.distance(as_config(a), as_config(mid)), 0.0, 1e-7);
    cs.interpolate(as_config(a), as_config(b), 1.0, span(mid));
    EXPECT_NEAR(cs.distance(as_config(b), as_config(mid)), 0.0, 1e-7);
  }
}

TEST(ConfigSpace, MetricPropertiesHumanBall) {
  check_metric(human_ball(), make_humanoid_group(human_ball(), "right_arm_torso"), 2);
}

TEST(ConfigSpace, MetricPropertiesPanda) {
  const Model m = load_urdf(kPanda);
  check_metric(m, make_chain_group(m, "arm", "panda_joint1", "panda_joint7"), 3);
}

TEST(ConfigSpace, DistanceValuesAndWeights) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");  // rev, ball, rev x4
  ConfigSpace cs(m, g);
  VecX a = VecX::Zero(g.nq), b = VecX::Zero(g.nq);
  a[1] = b[1] = 1.0;
  b[0] = 0.3;
  const Quat r(Eigen::AngleAxisd(0.4, Vec3::UnitX()));
  b[1] = r.w();
  b[2] = r.x();
  EXPECT_NEAR(cs.distance(as_config(a), as_config(b)), std::hypot(0.3, 0.4), 1e-12);
  // The quaternion's sign does not matter.
  VecX bn = b;
  for (int i = 1; i < 5; ++i) bn[i] = -b[i];
  EXPECT_NEAR(cs.distance(as_config(a), as_config(bn)), std::hypot(0.3, 0.4), 1e-12);
  cs.set_weights({4.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  EXPECT_NEAR(cs.distance(as_config(a), as_config(b)), std::hypot(0.6, 0.4), 1e-12);
  EXPECT_THROW(cs.set_weights({1.0}), Error);
  EXPECT_THROW(cs.set_weights({1.0, 0.0, 1.0, 1.0, 1.0, 1.0}), Error);
}

TEST(ConfigSpace, ContinuousJointWraps) {
  Model::Builder b("c");
  b.add_root("base");
  Joint j;
  j.name = "spin";
  j.type = JointType::kContinuous;
  b.add_link("wheel", 0, j);
  const Model m = std::move(b).finalize();
  const Group g = make_group(m, "g", {"spin"});
  const ConfigSpace cs(m, g);
  VecX a(1), c(1), out(1);
  a[0] = 3.0;
  c[0] = -3.0;
  EXPECT_NEAR(cs.distance(as_config(a), as_config(c)), 2 * kPi - 6.0, 1e-12);
  cs.interpolate(as_config(a), as_config(c), 0.5, span(out));
  EXPECT_NEAR(std::remainder(out[0] - kPi, 2 * kPi), 0.0, 1e-12);  // through pi, not 0
  Rng rng(4);
  for (int i = 0; i < 100; ++i) {
    cs.sample_uniform(rng, span(out));
    EXPECT_TRUE(out[0] >= -kPi && out[0] < kPi);
  }
}

// ---------------------------------------------------------------- limits

TEST(ConfigSpace, UniformSamplesWithinLimits) {
  const Model& m = human_ball();
  std::vector<std::string> all;
  for (const Joint& j : m.joints())
    if (j.nq > 0) all.push_back(j.name);
  const Group g = make_group(m, "all", all);
  const ConfigSpace cs(m, g);
  Rng rng(5);
  VecX q(cs.nq());
  for (int i = 0; i < 5000; ++i) {
    cs.sample_uniform(rng, span(q));
    ASSERT_TRUE(cs.within_limits(as_config(q), 1e-9));
    ASSERT_TRUE(cs.is_finite(as_config(q)));
  }
}

TEST(ConfigSpace, EnforceLimitsProjects) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");
  const ConfigSpace cs(m, g);
  Rng rng(6);
  VecX q(cs.nq()), p(cs.nq());
  for (int i = 0; i < 2000; ++i) {
    for (int c = 0; c < q.size(); ++c) q[c] = rng.uniform(-4, 4);
    cs.enforce_limits(span(q));
    EXPECT_TRUE(cs.within_limits(as_config(q), 1e-9));
    p = q;
    cs.enforce_limits(span(p));  // idempotent
    EXPECT_LT(cs.distance(as_config(p), as_config(q)), 1e-9);
  }
  q.setZero();  // zero quaternion: identity
  cs.enforce_limits(span(q));
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  VecX bad = VecX::Zero(cs.nq());
  bad[1] = 2.0;  // not unit
  EXPECT_FALSE(cs.within_limits(as_config(bad)));
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cs.is_finite(as_config(bad)));
}

// ---------------------------------------------------------------- ball uniform sampling

// Full range: the rotation angle of a Haar-uniform rotation has density (1 - cos t) / pi.
TEST(BallSampling, FullRangeAngleDensity) {
  Model::Builder b("ball");
  b.add_root("base");
  Joint j;
  j.name = "ball";
  j.type = JointType::kBall;
  b.add_link("l", 0, j);
  const Model m = std::move(b).finalize();
  const ConfigSpace cs(m, make_group(m, "g", {"ball"}));
  Rng rng(7);
  const int n = 40000, bins = 20;
  std::vector<int> count(bins, 0);
  VecX q(4);
  for (int i = 0; i < n; ++i) {
    cs.sample_uniform(rng, span(q));
    const double angle = quat_angle(Quat::Identity(), quat_at(q, 0));
    const double F = (angle - std::sin(angle)) / kPi;  // CDF: equal-probability bins in F
    ++count[std::min(bins - 1, static_cast<int>(F * bins))];
  }
  double chi2 = 0.0;
  for (const int c : count)
    chi2 += (c - n / double(bins)) * (c - n / double(bins)) / (n / double(bins));
  EXPECT_LT(chi2, chi2_critical(bins - 1)) << "chi2 = " << chi2;
}

// Limited boxes: two-sample chi-square of 4x4x4 swing-twist histograms, ours against
// reference Haar sampling + rejection.
void check_limited_ball(const std::string& joint_name, std::uint64_t seed) {
  const Model& m = human_ball();
  const Group g = ball_group(m, joint_name);
  const ConfigSpace cs(m, g);
  const BallLimits& b = cs.coordinates()[0].ball;
  const int n = 20000, per = 4, bins = per * per * per;
  const auto bin_of = [&](const Quat& q) {
    const Vec3 st = swing_twist(b, q);
    const double lo[3] = {b.swing1_lower, b.swing2_lower, b.twist_lower};
    const double hi[3] = {b.swing1_upper, b.swing2_upper, b.twist_upper};
    int idx = 0;
    for (int a = 0; a < 3; ++a) {
      const int i =
          std::clamp(static_cast<int>((st[a] - lo[a]) / (hi[a] - lo[a]) * per), 0, per - 1);
      idx = idx * per + i;
    }
    return idx;
  };
  std::vector<double> ours(bins, 0), ref(bins, 0);
  Rng rng(seed), rng_ref(seed + 1000);
  VecX q(4);
  for (int i = 0; i < n; ++i) {
    cs.sample_uniform(rng, span(q));
    ASSERT_TRUE(ball_within_limits(b, quat_at(q, 0)));
    ours[static_cast<std::size_t>(bin_of(quat_at(q, 0)))] += 1;
  }
  long long draws = 0;
  for (int i = 0; i < n;) {
    const Quat r = reference_haar(rng_ref);
    ++draws;
    if (!ball_within_limits(b, r)) continue;
    ref[static_cast<std::size_t>(bin_of(r))] += 1;
    ++i;
  }
  double chi2 = 0.0;
  int used = 0;
  for (int i = 0; i < bins; ++i) {
    const double s = ours[static_cast<std::size_t>(i)] + ref[static_cast<std::size_t>(i)];
    if (s == 0) continue;
    const double d = ours[static_cast<std::size_t>(i)] - ref[static_cast<std::size_t>(i)];
    chi2 += d * d / s;
    ++used;
  }
  std::printf("  %s: Haar acceptance %.4f, chi2 = %.1f over %d bins (critical %.1f)\n",
              joint_name.c_str(), double(n) / double(draws), chi2, used, chi2_critical(used - 1));
  EXPECT_LT(chi2, chi2_critical(used - 1)) << joint_name;
}

TEST(BallSampling, ShoulderUniformWithinLimits) {
  check_limited_ball("jRightShoulder", 8);
}
TEST(BallSampling, SpineUniformWithinLimits) {
  check_limited_ball("jT9T8", 9);
}
TEST(BallSampling, AnkleUniformWithinLimits) {
  check_limited_ball("jLeftAnkle", 10);
}

// The Euler box (revolute limits) and the swing-twist box are different sets of rotations.
// Measure, by Haar-uniform sampling of each, the fraction lying in the other (docs/model.md).
TEST(BallSampling, EulerBoxVersusSwingTwistBox) {
  const Model& m = human_ball();
  Rng rng(12);
  std::printf(
      "  joint            P(swing-twist sample in Euler box)  P(Euler sample in swing-twist "
      "box)\n");
  for (const Joint& j : m.joints()) {
    if (j.type != JointType::kBall) continue;
    const ConfigSpace cs(m, ball_group(m, j.name));
    Vec3 lo, hi;
    merged_revolute_limits(j, lo, hi);
    const int n = 20000;
    int st_in_euler = 0, euler_in_st = 0;
    VecX q(4);
    for (int i = 0; i < n; ++i) {
      cs.sample_uniform(rng, span(q));
      const Vec3 a = ball_to_euler(j, quat_at(q, 0));
      if ((a.array() >= lo.array() - 1e-9).all() && (a.array() <= hi.array() + 1e-9).all())
        ++st_in_euler;
    }
    // Haar-uniform in the Euler box: for orthogonal axes the Haar density in Euler angles is
    // |cos(a2)| (a2 the middle angle), so accept uniform angles with that probability.
    for (int i = 0; i < n;) {
      const Vec3 a(rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]), rng.uniform(lo[2], hi[2]));
      if (rng.uniform01() >= std::abs(std::cos(a[1]))) continue;
      ++i;
      if (ball_within_limits(j.ball, euler_to_ball(j, a))) ++euler_in_st;
    }
    const double f1 = double(st_in_euler) / n, f2 = double(euler_in_st) / n;
    std::printf("  %-16s %.3f                               %.3f\n", j.name.c_str(), f1, f2);
    RecordProperty(j.name + "_st_in_euler", std::to_string(f1));
    RecordProperty(j.name + "_euler_in_st", std::to_string(f2));
    EXPECT_GT(f1, 0.0);
    EXPECT_GT(f2, 0.0);
    EXPECT_LE(f1, 1.0);
  }
}

// ---------------------------------------------------------------- Gaussian sampling

TEST(GaussianSampling, RealJointScale) {
  const Model m = load_urdf(kPanda);
  const Group g = make_chain_group(m, "arm", "panda_joint1", "panda_joint7");
  const ConfigSpace cs(m, g);
  VecX center(7);
  for (int i = 0; i < 7; ++i)
    center[i] = 0.5 * (cs.coordinates()[i].lower + cs.coordinates()[i].upper);
  const double sigma = 0.05;
  Rng rng(13);
  const int n = 20000;
  VecX sum = VecX::Zero(7), sum2 = VecX::Zero(7), q(7);
  for (int s = 0; s < n; ++s) {
    cs.sample_gaussian(rng, as_config(center), sigma, span(q));
    sum += q - center;
    sum2 += (q - center).cwiseAbs2();
  }
  for (int i = 0; i < 7; ++i) {
    const double mean = sum[i] / n;
    const double sd = std::sqrt(sum2[i] / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4 * sigma / std::sqrt(n));
    EXPECT_NEAR(sd / sigma, 1.0, 0.03) << "joint " << i;
  }
}

// Ball joints: the geodesic angle of q0^-1 q is |sigma n|, n ~ N(0, I3): Maxwell distributed.
TEST(GaussianSampling, BallAngleDistribution) {
  const Model& m = human_ball();
  const ConfigSpace cs(m, ball_group(m, "jRightShoulder"));
  const double sigma = 0.1;
  VecX center(4);
  center << 1, 0, 0, 0;
  Rng rng(14);
  const int n = 20000, bins = 20;
  std::vector<int> count(bins, 0);
  VecX q(4);
  double sum2 = 0.0;
  for (int s = 0; s < n; ++s) {
    cs.sample_gaussian(rng, as_config(center), sigma, span(q));
    const double x = quat_angle(Quat::Identity(), quat_at(q, 0)) / sigma;
    sum2 += x * x;
    const double F = std::erf(x / std::sqrt(2.0)) - std::sqrt(2.0 / kPi) * x * std::exp(-x * x / 2);
    ++count[std::min(bins - 1, static_cast<int>(F * bins))];
  }
  double chi2 = 0.0;
  for (const int c : count)
    chi2 += (c - n / double(bins)) * (c - n / double(bins)) / (n / double(bins));
  EXPECT_LT(chi2, chi2_critical(bins - 1)) << "chi2 = " << chi2;
  EXPECT_NEAR(sum2 / n, 3.0, 0.1);  // E|n|^2 = 3
}

TEST(GaussianSampling, InfiniteSigmaIsUniform) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");
  const ConfigSpace cs(m, g);
  Rng a(15), b(15);
  VecX center(g.nq), qa(g.nq), qb(g.nq);
  cs.sample_uniform(a, span(center));
  cs.sample_uniform(b, span(center));
  for (int i = 0; i < 100; ++i) {
    cs.sample_gaussian(a, as_config(center), std::numeric_limits<double>::infinity(), span(qa));
    cs.sample_uniform(b, span(qb));
    EXPECT_EQ(qa, qb);
  }
}

TEST(GaussianSampling, StaysWithinLimitsNearABoundary) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");
  const ConfigSpace cs(m, g);
  VecX center(g.nq), q(g.nq);
  Rng rng(16);
  for (int i = 0; i < 2000; ++i) {
    cs.sample_uniform(rng, span(center));
    center[0] = cs.coordinates()[0].upper;  // on a limit
    cs.sample_gaussian(rng, as_config(center), 0.5, span(q));
    ASSERT_TRUE(cs.within_limits(as_config(q), 1e-9));
  }
}

TEST(GaussianSampling, ZeroSigmaReturnsCenter) {
  const Model& m = human_ball();
  const Group g = make_humanoid_group(m, "right_arm");
  const ConfigSpace cs(m, g);
  VecX center(g.nq), q(g.nq);
  Rng rng(17);
  cs.sample_uniform(rng, span(center));
  cs.sample_gaussian(rng, as_config(center), 0.0, span(q));
  EXPECT_LT(cs.distance(as_config(center), as_config(q)), 1e-12);
}

}  // namespace
}  // namespace agp
