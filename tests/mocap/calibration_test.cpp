// Parameter computation (thesis 3.3.3): the outlier rules, thresholds that separate the template
// motions, rejection of outlier frames, and the shipped CMU parameters.

#include "agp/mocap/calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "agp/core/error.hpp"
#include "agp/io/mocap_json.hpp"
#include "agp/io/pose_csv.hpp"
#include "agp/mocap/constraints.hpp"
#include "mocap/synthetic_motions.hpp"

namespace agp {
namespace {

TEST(RejectOutliers, MadRuleKeepsTheBulkAndDropsSpikes) {
  Rng rng(3);
  std::vector<double> v;
  for (int i = 0; i < 500; ++i) v.push_back(1.0 + 0.1 * rng.normal());
  v[100] = 5.0;
  v[101] = 6.0;
  v[300] = 9.0;
  const OutlierResult r = reject_outliers(v, OutlierRule::kMedianAbsoluteDeviation, 5.0);
  EXPECT_NEAR(r.median, 1.0, 0.02);
  EXPECT_EQ(r.outlier[100], 1);
  EXPECT_EQ(r.outlier[101], 1);
  EXPECT_EQ(r.outlier[300], 1);
  EXPECT_EQ(r.outliers, 3);
  EXPECT_EQ(r.longest_run, 2);
  EXPECT_DOUBLE_EQ(r.max_value, 9.0);
  EXPECT_LT(r.max_inlier, 1.6);
  EXPECT_GT(r.max_inlier, 1.2);
  // Low values are never outliers: a threshold only needs the large ones gone.
  v[7] = -50.0;
  EXPECT_EQ(reject_outliers(v, OutlierRule::kMedianAbsoluteDeviation, 5.0).outlier[7], 0);
}

TEST(RejectOutliers, ThesisRuleIsLiteralAndCollapsesOnLongTemplates) {
  // dist_k = (v_k - median)^2 > h * dist_min: on a few values it behaves...
  const std::vector<double> few = {1.0, 1.1, 0.9, 1.05, 0.95, 4.0};
  const OutlierResult r = reject_outliers(few, OutlierRule::kThesis, 100.0);
  EXPECT_EQ(r.outliers, 1);
  EXPECT_EQ(r.outlier[5], 1);
  // ... but dist_min shrinks like 1/n^2, so on a long template almost everything is an outlier
  // and the threshold collapses to about the median (docs/mocap.md).
  Rng rng(1);
  std::vector<double> many;
  for (int i = 0; i < 1000; ++i) many.push_back(1.0 + 0.1 * rng.normal());
  const OutlierResult m = reject_outliers(many, OutlierRule::kThesis, 100.0);
  EXPECT_GT(m.outliers, 900);
  EXPECT_LT(m.max_inlier, 1.02);
}

TEST(RejectOutliers, BadInput) {
  EXPECT_THROW(reject_outliers({}, OutlierRule::kMedianAbsoluteDeviation, 5.0), Error);
  const std::vector<double> v = {1.0, 2.0};
  EXPECT_THROW(reject_outliers(v, OutlierRule::kMedianAbsoluteDeviation, 1.0), Error);
  const std::vector<double> nan = {1.0, std::nan("")};
  EXPECT_THROW(reject_outliers(nan, OutlierRule::kMedianAbsoluteDeviation, 5.0), Error);
  // All equal: no outlier, the threshold is the value.
  const std::vector<double> same(10, 0.5);
  const OutlierResult r = reject_outliers(same, OutlierRule::kMedianAbsoluteDeviation, 5.0);
  EXPECT_EQ(r.outliers, 0);
  EXPECT_DOUBLE_EQ(r.max_inlier, 0.5);
}

double fraction(const std::vector<double>& v, std::size_t from, std::size_t to, auto pred) {
  int n = 0, yes = 0;
  for (std::size_t k = from; k < to; ++k, ++n) yes += pred(v[k]) ? 1 : 0;
  return n > 0 ? static_cast<double>(yes) / n : 0.0;
}

class CalibrationAtRate : public ::testing::TestWithParam<double> {};

TEST_P(CalibrationAtRate, ThresholdsSeparateTheTemplates) {
  const double fps = GetParam();
  Rng rng(11);
  const test::Templates t = test::thesis_templates(fps, TrackerNoise{}, rng);
  const Calibration cal = calibrate(t.stationary, t.rotation, t.translation);
  const MocapParams& p = cal.params;
  ASSERT_EQ(cal.reports.size(), 5u);
  const InstantaneousConstraints c1 = compute_constraints(t.stationary, p);
  const InstantaneousConstraints c2 = compute_constraints(t.rotation, p);
  const InstantaneousConstraints c3 = compute_constraints(t.translation, p);
  // The moving templates away from their ramps and turnarounds (the middle of each half).
  const std::size_t n2 = c2.size(), n3 = c3.size();
  const auto lt = [](double th) { return [th](double v) { return v < th; }; };
  const auto ge = [](double th) { return [th](double v) { return v >= th; }; };
  // m1 is stationary by S_th; m2 and m3 are not.
  EXPECT_GE(fraction(c1.stationary, 0, c1.size(), lt(p.stationary_threshold)), 0.97);
  EXPECT_EQ(fraction(c2.stationary, n2 / 8, 3 * n2 / 8, ge(p.stationary_threshold)), 1.0);
  EXPECT_EQ(fraction(c3.stationary, n3 / 8, 3 * n3 / 8, ge(p.stationary_threshold)), 1.0);
  // m2 rotates (R >= R_th) without translating (T < T_th); m3 the reverse.
  EXPECT_EQ(fraction(c2.rotational, n2 / 8, 3 * n2 / 8, ge(p.rotational_threshold)), 1.0);
  EXPECT_GE(fraction(c2.translational, 0, n2, lt(p.translational_threshold)), 0.97);
  EXPECT_EQ(fraction(c3.translational, n3 / 8, 3 * n3 / 8, ge(p.translational_threshold)), 1.0);
  EXPECT_GE(fraction(c3.rotational, 0, n3, lt(p.rotational_threshold)), 0.97);
  // The thresholds sit between noise and motion by a wide margin.
  EXPECT_LT(p.rotational_threshold * 20.0, c2.rotational[n2 / 4]);
  EXPECT_LT(p.translational_threshold * 20.0, c3.translational[n3 / 4]);
  // Line fits: tracker noise (0.08 cm at L = 0.2 m is 0.004) is far below the motions' extent.
  EXPECT_LT(p.translation_line_fit, 0.05);
  EXPECT_LT(p.rotation_line_fit, 0.05);
  EXPECT_GE(p.translation_buffer, static_cast<int>(std::lround(0.05 * fps)));
}

TEST_P(CalibrationAtRate, OutlierFramesAreRejected) {
  const double fps = GetParam();
  Rng rng(17);
  test::Templates t = test::thesis_templates(fps, TrackerNoise{}, rng);
  const MocapParams clean = calibrate(t.stationary, t.rotation, t.translation).params;
  // A shake of the hand: two frames 2 cm and 3 degrees off, in the stationary template, and a
  // tracker glitch in the translation template.
  for (std::size_t k : {100u, 101u}) {
    t.stationary.p_WE[k] += Vec3(0.02, -0.01, 0.0);
    t.stationary.q_WE[k] =
        (Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX())) * t.stationary.q_WE[k]).normalized();
  }
  t.translation.q_WE[60] =
      (Quat(Eigen::AngleAxisd(0.1, Vec3::UnitY())) * t.translation.q_WE[60]).normalized();
  const Calibration shaken = calibrate(t.stationary, t.rotation, t.translation);
  EXPECT_LT(shaken.params.stationary_threshold, 1.3 * clean.stationary_threshold);
  EXPECT_LT(shaken.params.rotational_threshold, 1.3 * clean.rotational_threshold);
  // The shake's constraints are the outliers, and they were far above the threshold.
  const TemplateReport& s = shaken.reports[0];
  EXPECT_GE(s.result.outliers, 2);
  EXPECT_GT(s.result.max_value, 10.0 * shaken.params.stationary_threshold);
  const TemplateReport& r = shaken.reports[2];
  EXPECT_GT(r.result.max_value, 10.0 * shaken.params.rotational_threshold);
}

std::string rate_name(const ::testing::TestParamInfo<double>& p) {
  return std::to_string(static_cast<int>(p.param)) + "Hz";
}

INSTANTIATE_TEST_SUITE_P(Rates, CalibrationAtRate, ::testing::Values(60.0, 120.0), rate_name);

TEST(Calibration, ShippedCmuParametersAreReproducedAndAreTheDefaults) {
  const std::string dir = std::string(AGP_SOURCE_DIR) + "/data/mocap/";
  const Calibration cal = calibrate(load_pose_csv(dir + "cmu62_04_stationary.csv"),
                                    load_pose_csv(dir + "cmu62_04_rotation.csv"),
                                    load_pose_csv(dir + "cmu62_03_translation.csv"));
  const MocapParams shipped = load_mocap_params(dir + "cmu62_params.json");
  const MocapParams defaults;
  for (const MocapParams* p : {&shipped, &defaults}) {
    EXPECT_DOUBLE_EQ(cal.params.stationary_threshold, p->stationary_threshold);
    EXPECT_DOUBLE_EQ(cal.params.rotational_threshold, p->rotational_threshold);
    EXPECT_DOUBLE_EQ(cal.params.translational_threshold, p->translational_threshold);
    EXPECT_DOUBLE_EQ(cal.params.rotation_line_fit, p->rotation_line_fit);
    EXPECT_DOUBLE_EQ(cal.params.translation_line_fit, p->translation_line_fit);
    EXPECT_EQ(cal.params.rotation_buffer, p->rotation_buffer);
    EXPECT_EQ(cal.params.translation_buffer, p->translation_buffer);
    EXPECT_EQ(cal.params.stationary_buffer, p->stationary_buffer);
    EXPECT_DOUBLE_EQ(cal.params.length_scale, p->length_scale);
    EXPECT_DOUBLE_EQ(cal.params.interval_s, p->interval_s);
  }
}

TEST(Calibration, BadTemplatesAndSettings) {
  Rng rng(2);
  const test::Templates t = test::thesis_templates(120.0, TrackerNoise{}, rng);
  const Clip tiny = t.stationary.slice(0, 4);
  EXPECT_THAT([&] { calibrate(tiny, t.rotation, t.translation); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "the stationary template (synthetic) has 5 frames; at least 9")));
  CalibrationSettings s;
  s.heuristic_weight = 0.5;
  EXPECT_THROW(calibrate(t.stationary, t.rotation, t.translation, s), Error);
  s = CalibrationSettings{};
  s.margin = 0.5;
  EXPECT_THROW(calibrate(t.stationary, t.rotation, t.translation, s), Error);
}

}  // namespace
}  // namespace agp
