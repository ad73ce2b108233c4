// Real motion capture (CMU subject 62, right wrist rHand, 120 fps), segmented with the default
// parameters (the subject-62 calibration of data/mocap). The phases asserted here were read off
// the speed plots of `agp mocap plot` and the wrist's height (docs/mocap.md, "The CMU phases"):
//
//  62_03, sawing: frames ~0-100 reach, ~100-400 picking up and placing the saw (fast, turning),
//  ~400-500 slow positioning, ~500-1150 saw strokes (about 16 cm back and forth along one line,
//  orientation within ~15 degrees), then putting the saw down.
//  62_12, drinking: ~400-495 the hand rises by ~30 cm and tilts the bottle (up to 350 deg/s),
//  ~500-555 holds still at the mouth, ~560-700 comes back down (tilting back) by ~29 cm.
//
// Frame numbers are after dropping the T-pose frame 0.

#include <gtest/gtest.h>

#include <string>

#include "agp/core/line_tracking.hpp"
#include "agp/io/bvh.hpp"
#include "agp/mocap/segmentation.hpp"

namespace agp {
namespace {

Clip cmu_hand(const char* trial) {
  BvhOptions o;
  o.drop_first_frame = true;
  return bvh_clip(load_bvh(std::string(AGP_TEST_DATA_DIR) + "/mocap/cmu/" + trial + ".bvh", o),
                  "rHand");
}

const Segment* covering(const Segmentation& s, int frame) {
  for (const Segment& g : s.segments) {
    if (g.start <= frame && frame < g.end) return &g;
  }
  return nullptr;
}

bool rotates(MotionType t) {
  return t == MotionType::kRotation || t == MotionType::kFree;
}

TEST(CmuSegmentation, SawingIsOneLongTravelAlongALine) {
  const Clip clip = cmu_hand("62_03");
  ASSERT_EQ(clip.size(), 1377u);
  const Segmentation s = segment_clip(clip, MocapParams{});
  // One segment carries the whole stroke phase: translation-only, along a line.
  const Segment* saw = covering(s, 800);
  ASSERT_NE(saw, nullptr);
  EXPECT_EQ(saw->constraint.type, MotionType::kTranslation);
  EXPECT_TRUE(saw->constraint.along_line);
  EXPECT_GE(saw->start, 470);
  EXPECT_LE(saw->start, 530);
  EXPECT_GE(saw->end, 1140);
  EXPECT_LE(saw->end, 1200);
  // Its line is the strokes' line: principal axis of the wrist positions over the strokes.
  const Line3 strokes = fit_line(std::span<const Vec3>(clip.p_WE.data() + 520, 1140 - 520 + 1));
  EXPECT_GT(std::abs(saw->constraint.line.direction.dot(strokes.direction)), 0.97);
  EXPECT_LT(strokes.distance(saw->constraint.line.point), 0.02);
  // The motions before the strokes are not part of it: picking up the saw turns the hand.
  bool turning_before = false;
  for (const Segment& g : s.segments)
    turning_before = turning_before || (g.end <= saw->start && rotates(g.constraint.type));
  EXPECT_TRUE(turning_before);
}

TEST(CmuSegmentation, DrinkingRisesTiltsHoldsAndComesDown) {
  const Clip clip = cmu_hand("62_12");
  ASSERT_EQ(clip.size(), 985u);
  const Segmentation s = segment_clip(clip, MocapParams{});
  // The hold at the mouth.
  const Segment* hold = covering(s, 525);
  ASSERT_NE(hold, nullptr);
  EXPECT_EQ(hold->constraint.type, MotionType::kStationary);
  EXPECT_GE(hold->start, 485);
  EXPECT_LE(hold->start, 510);
  EXPECT_GE(hold->end, 550);
  EXPECT_LE(hold->end, 570);
  const auto height = [&](int f) { return clip.p_WE[static_cast<std::size_t>(f)].y(); };  // Y up
  // Before it: the hand rose (by more than 20 cm since frame 400) and tilted (a rotating
  // segment between 400 and the hold).
  EXPECT_GT(height(hold->start) - height(400), 0.20);
  bool tilt_up = false;
  for (const Segment& g : s.segments) {
    tilt_up = tilt_up || (g.start >= 395 && g.end <= hold->start && rotates(g.constraint.type));
  }
  EXPECT_TRUE(tilt_up);
  // After it: the hand came down (by more than 20 cm by frame 700), tilting back.
  EXPECT_GT(height(hold->end) - height(700), 0.20);
  bool tilt_down = false;
  for (const Segment& g : s.segments) {
    tilt_down = tilt_down || (g.start >= hold->end && g.end <= 710 && rotates(g.constraint.type));
  }
  EXPECT_TRUE(tilt_down);
  // The rise and the descent are motions, not holds: nothing stationary between 400 and the hold
  // or between the hold and 690.
  for (const Segment& g : s.segments) {
    if (g.constraint.type != MotionType::kStationary || &g == hold) continue;
    EXPECT_FALSE(g.end > 400 && g.start < hold->start) << g.start << "-" << g.end;
    EXPECT_FALSE(g.end > hold->end && g.start < 690) << g.start << "-" << g.end;
  }
  // An attractor at each end of the hold, carrying the constraint of the segment before it.
  bool at_hold_end = false;
  for (const Attractor& a : s.attractors) {
    if (a.frame == hold->end) {
      at_hold_end = true;
      EXPECT_EQ(a.constraint.type, MotionType::kStationary);
    }
  }
  EXPECT_TRUE(at_hold_end);
}

}  // namespace
}  // namespace agp
