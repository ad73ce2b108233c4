// Segmentation of synthetic demonstrations with known ground truth (thesis 3.3.4 and 3.5.2):
// templates and test motions under FASTRAK-like noise, at 60 and 120 Hz. Targets: every segment
// boundary within 3 frames of the truth, no extra or missing segment, every type and flag right;
// and the geometry (travel lines, rotation axes) and attractors consistent with the motion.

#include "agp/mocap/segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "agp/core/error.hpp"
#include "agp/mocap/calibration.hpp"
#include "agp/mocap/synthetic.hpp"
#include "mocap/synthetic_motions.hpp"

namespace agp {
namespace {

std::string describe(const std::vector<TruthSegment>& truth) {
  std::ostringstream os;
  for (const TruthSegment& t : truth) {
    os << "[" << t.start << "," << t.end << " " << to_string(t.type) << (t.along_line ? " L" : "")
       << (t.about_axis ? " A" : "") << "] ";
  }
  return os.str();
}

std::string describe(const Segmentation& s) {
  std::ostringstream os;
  for (const Segment& g : s.segments) {
    os << "[" << g.start << "," << g.end << " " << to_string(g.constraint.type)
       << (g.constraint.along_line ? " L" : "") << (g.constraint.about_axis ? " A" : "") << "] ";
  }
  return os.str();
}

// Checks the structure every segmentation must have, whatever the motion.
void expect_well_formed(const Segmentation& s, const Clip& clip) {
  ASSERT_FALSE(s.segments.empty());
  EXPECT_EQ(s.frames, static_cast<int>(clip.size()));
  EXPECT_EQ(s.segments.front().start, 0);
  EXPECT_EQ(s.segments.back().end, static_cast<int>(clip.size()) - 1);
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    EXPECT_LT(s.segments[i].start, s.segments[i].end);
    if (i > 0) {
      EXPECT_EQ(s.segments[i - 1].end, s.segments[i].start);
    }
  }
  ASSERT_EQ(s.attractors.size(), s.segments.size() - 1);
  for (std::size_t i = 0; i < s.attractors.size(); ++i) {
    const Attractor& a = s.attractors[i];
    EXPECT_EQ(a.frame, s.segments[i].end);
    EXPECT_EQ(a.p_WE, clip.p_WE[static_cast<std::size_t>(a.frame)]);
    EXPECT_EQ(a.constraint.type, s.segments[i].constraint.type);
    EXPECT_EQ(a.constraint.along_line, s.segments[i].constraint.along_line);
    EXPECT_EQ(a.constraint.about_axis, s.segments[i].constraint.about_axis);
  }
}

struct Score {
  int motions = 0;
  int failures = 0;
  int worst_boundary_error = 0;
};

// Segments `motion` observed with noise and compares with its truth.
void check_motion(const std::string& name, const SyntheticMotion& motion, const MocapParams& params,
                  const TrackerNoise& noise, Rng& rng, Score& score) {
  const Clip clip = motion.observed(noise, rng);
  const Segmentation s = segment_clip(clip, params);
  expect_well_formed(s, clip);
  const auto& truth = motion.truth();
  ++score.motions;
  const std::string context = name + " at " + std::to_string(static_cast<int>(motion.fps())) +
                              " Hz\n  truth " + describe(truth) + "\n  found " + describe(s);
  ASSERT_EQ(s.segments.size(), truth.size()) << context;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Segment& g = s.segments[i];
    EXPECT_EQ(g.constraint.type, truth[i].type) << context;
    EXPECT_EQ(g.constraint.along_line, truth[i].along_line) << context;
    EXPECT_EQ(g.constraint.about_axis, truth[i].about_axis) << context;
    const int err = std::max(std::abs(g.start - truth[i].start), std::abs(g.end - truth[i].end));
    score.worst_boundary_error = std::max(score.worst_boundary_error, err);
    EXPECT_LE(err, 3) << context;
  }
}

class SyntheticSegmentation : public ::testing::TestWithParam<double> {};

TEST_P(SyntheticSegmentation, ThesisMotionsUnderTrackerNoise) {
  const double fps = GetParam();
  const TrackerNoise noise;
  Score score;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng = Rng::derive(seed, static_cast<std::uint64_t>(fps));
    const test::Templates t = test::thesis_templates(fps, noise, rng);
    const Calibration cal = calibrate(t.stationary, t.rotation, t.translation);
    for (const test::NamedMotion& m : test::thesis_motions(fps, seed)) {
      SCOPED_TRACE("seed " + std::to_string(seed));
      check_motion(m.name, m.motion, cal.params, noise, rng, score);
    }
  }
  EXPECT_EQ(score.motions, 12 * 7);
  RecordProperty("worst_boundary_error_frames", score.worst_boundary_error);
}

std::string rate_name(const ::testing::TestParamInfo<double>& p) {
  return std::to_string(static_cast<int>(p.param)) + "Hz";
}

INSTANTIATE_TEST_SUITE_P(Rates, SyntheticSegmentation, ::testing::Values(60.0, 120.0), rate_name);

TEST(Segmentation, NoiseFreeMotionsWithNoiseCalibratedParameters) {
  // The same parameters on the clean motions: noise is not what makes the segmentation right.
  for (double fps : {60.0, 120.0}) {
    Rng rng(99);
    const test::Templates t = test::thesis_templates(fps, TrackerNoise{}, rng);
    const Calibration cal = calibrate(t.stationary, t.rotation, t.translation);
    Score score;
    for (const test::NamedMotion& m : test::thesis_motions(fps, 3)) {
      check_motion(m.name, m.motion, cal.params, TrackerNoise{0.0, 0.0}, rng, score);
    }
  }
}

TEST(Segmentation, GeometryOfLinesAndAxes) {
  const double fps = 120.0;
  Rng rng(7);
  const TrackerNoise noise;
  const test::Templates t = test::thesis_templates(fps, noise, rng);
  const MocapParams params = calibrate(t.stationary, t.rotation, t.translation).params;

  // Travel along a known line: the fitted direction and a point on the true line.
  {
    SyntheticMotion m(fps, Vec3(0.4, 0.0, 1.0));
    const Vec3 disp(0.3, 0.05, -0.1);
    m.hold(0.5).translate(disp, 1.0).hold(0.5);
    const Clip clip = m.observed(noise, rng);
    const Segmentation s = segment_clip(clip, params);
    ASSERT_EQ(s.segments.size(), 3u) << describe(s);
    const MotionConstraint& c = s.segments[1].constraint;
    ASSERT_TRUE(c.along_line);
    EXPECT_GT(c.line.direction.dot(disp.normalized()), 0.999);
    Line3 truth;
    truth.point = Vec3(0.4, 0.0, 1.0);
    truth.direction = disp.normalized();
    EXPECT_LT(truth.distance(c.line.point), 0.002);
  }
  // Rotation about the hand's own origin: the axis, and a centre at the hand.
  {
    const Vec3 p0(0.3, -0.2, 0.9);
    SyntheticMotion m(fps, p0);
    const Vec3 axis = Vec3(1, 1, 0).normalized();
    m.hold(0.5).rotate(axis, 2.1, 1.5).hold(0.5);
    const Clip clip = m.observed(noise, rng);
    const Segmentation s = segment_clip(clip, params);
    ASSERT_EQ(s.segments.size(), 3u) << describe(s);
    const MotionConstraint& c = s.segments[1].constraint;
    ASSERT_TRUE(c.about_axis);
    EXPECT_GT(c.rotation_axis.direction.dot(axis), 0.999);  // oriented as the turn (right hand)
    EXPECT_LT(c.rotation_axis.distance(p0), 0.005);
  }
  // A turn about a pivot 10 cm away: the axis goes through the pivot, not through the hand.
  {
    const Vec3 pivot(0.4, 0.1, 1.0);
    SyntheticMotion m(fps, Vec3(0.4, 0.0, 1.0));
    m.hold(0.5).turn(pivot, Vec3::UnitZ(), -1.5, 1.5).hold(0.5);
    const Clip clip = m.observed(noise, rng);
    const Segmentation s = segment_clip(clip, params);
    ASSERT_EQ(s.segments.size(), 3u) << describe(s);
    const MotionConstraint& c = s.segments[1].constraint;
    ASSERT_TRUE(c.about_axis);
    EXPECT_FALSE(c.along_line);
    EXPECT_GT(c.rotation_axis.direction.dot(-Vec3::UnitZ()), 0.999);
    EXPECT_LT(c.rotation_axis.distance(pivot), 0.005);
  }
}

TEST(Segmentation, SegmenterReusesItsWorkspace) {
  // Two runs of one Segmenter give what two fresh segmentations give.
  Rng rng(5);
  const TrackerNoise noise;
  const auto motions = test::thesis_motions(120.0, 5);
  const Clip a = motions[2].motion.observed(noise, rng);
  const Clip b = motions[3].motion.observed(noise, rng);
  const MocapParams params;
  Segmenter seg(params);
  const std::string first = describe(seg.run(a));
  const std::string second = describe(seg.run(b));
  EXPECT_EQ(first, describe(segment_clip(a, params)));
  EXPECT_EQ(second, describe(segment_clip(b, params)));
}

TEST(Segmentation, ShortAndDegenerateClips) {
  const MocapParams params;
  Clip two;
  two.fps = 120.0;
  two.push_back(0.0, Vec3::Zero(), Quat::Identity());
  two.push_back(1.0 / 120, Vec3::Zero(), Quat::Identity());
  const Segmentation s = segment_clip(two, params);
  ASSERT_EQ(s.segments.size(), 1u);
  EXPECT_EQ(s.segments[0].constraint.type, MotionType::kStationary);
  EXPECT_TRUE(s.attractors.empty());

  Clip one = two.slice(0, 0);
  EXPECT_THROW(segment_clip(one, params), Error);

  Clip nan = two;
  nan.p_WE[1].x() = std::nan("");
  EXPECT_THROW(segment_clip(nan, params), Error);

  MocapParams bad;
  bad.stationary_threshold = -1.0;
  EXPECT_THROW(Segmenter{bad}, Error);
}

TEST(Segmentation, FlipsOfQuaternionSignChangeNothing) {
  // q and -q are one orientation; a stream that flips sign frame to frame segments the same.
  Rng rng(12);
  const auto motions = test::thesis_motions(60.0, 12);
  Clip clip = motions[1].motion.observed(TrackerNoise{}, rng);
  const MocapParams params;
  const std::string expected = describe(segment_clip(clip, params));
  for (std::size_t k = 0; k < clip.size(); k += 2) clip.q_WE[k].coeffs() = -clip.q_WE[k].coeffs();
  EXPECT_EQ(describe(segment_clip(clip, params)), expected);
}

}  // namespace
}  // namespace agp
