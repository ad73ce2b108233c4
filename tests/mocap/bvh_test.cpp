// BVH import: forward kinematics against a hand-written composition of the channels in the order
// written, units, options, relative poses, the CMU clips, and every malformed-file message.

#include "agp/io/bvh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"

namespace agp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const std::string kArm = std::string(AGP_SOURCE_DIR) + "/tests/mocap/data/arm.bvh";
const std::string kCmu = std::string(AGP_TEST_DATA_DIR) + "/mocap/cmu/";

Mat3 rx(double deg) {
  return Eigen::AngleAxisd(deg * kDeg, Vec3::UnitX()).toRotationMatrix();
}
Mat3 ry(double deg) {
  return Eigen::AngleAxisd(deg * kDeg, Vec3::UnitY()).toRotationMatrix();
}
Mat3 rz(double deg) {
  return Eigen::AngleAxisd(deg * kDeg, Vec3::UnitZ()).toRotationMatrix();
}

Iso3 pose(const Mat3& R, const Vec3& p) {
  Iso3 X = Iso3::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// The hand of arm.bvh at frame `f`, composed by hand: root T(offset + position) Rz Ry Rx,
// elbow T(offset) Rz Rx Ry, hand T(offset) Rx Rz Ry (each in the order its CHANNELS line says).
Iso3 arm_hand(const double* v, double scale) {
  const Iso3 root =
      pose(rz(v[3]) * ry(v[4]) * rx(v[5]), scale * Vec3(1.0 + v[0], 2.0 + v[1], 3.0 + v[2]));
  const Iso3 elbow = pose(rz(v[6]) * rx(v[7]) * ry(v[8]), scale * Vec3(0, 10, 0));
  const Iso3 hand = pose(rx(v[9]) * rz(v[10]) * ry(v[11]), scale * Vec3(5, 0, -2));
  return root * elbow * hand;
}

const double kFrames[3][12] = {
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {10.0, -5.0, 2.5, 30.0, -20.0, 10.0, 45.0, 15.0, -60.0, 5.0, 80.0, -35.0},
    {-3.0, 4.0, 1.0, -90.0, 45.0, 170.0, -10.0, -75.0, 120.0, -150.0, 20.0, 60.0}};

TEST(Bvh, ChannelsAppliedInTheOrderWritten) {
  BvhOptions o;
  o.unit_scale = 0.01;
  const BvhMotion m = load_bvh(kArm, o);
  ASSERT_EQ(m.joints.size(), 4u);  // base, elbow, hand, hand_end
  EXPECT_EQ(m.joints[3].name, "hand_end");
  EXPECT_TRUE(m.joints[3].end_site);
  EXPECT_EQ(m.channel_count, 12);
  EXPECT_EQ(m.frame_count, 3);
  EXPECT_NEAR(m.frame_time, 0.0166667, 1e-12);
  const int hand = m.joint_index("hand");
  for (int f = 0; f < 3; ++f) {
    const Iso3 expected = arm_hand(kFrames[f], 0.01);
    const Iso3 got = m.world_pose(hand, f);
    EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-12) << "frame " << f;
    EXPECT_LT((got.linear() - expected.linear()).norm(), 1e-12) << "frame " << f;
  }
  // The End Site hangs off the hand at its offset.
  const Iso3 end = m.world_pose(m.joint_index("hand_end"), 2);
  EXPECT_LT((end.translation() - arm_hand(kFrames[2], 0.01) * Vec3(0, 0, 0.04)).norm(), 1e-12);
}

TEST(Bvh, UnitScaleScalesOffsetsAndPositionsOnly) {
  BvhOptions metres;
  metres.unit_scale = 1.0;
  const BvhMotion m = load_bvh(kArm, metres);
  const Iso3 got = m.world_pose(m.joint_index("hand"), 1);
  const Iso3 expected = arm_hand(kFrames[1], 1.0);
  EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-10);
  EXPECT_LT((got.linear() - expected.linear()).norm(), 1e-12);
}

TEST(Bvh, DropFirstFrameAndZUp) {
  BvhOptions o;
  o.drop_first_frame = true;
  o.z_up = true;
  const BvhMotion m = load_bvh(kArm, o);
  ASSERT_EQ(m.frame_count, 2);
  const Iso3 got = m.world_pose(m.joint_index("hand"), 0);  // file frame 1
  const Iso3 y_up = arm_hand(kFrames[1], 0.01);
  // Z up: (x, y, z) -> (x, -z, y).
  const Vec3 p = y_up.translation();
  EXPECT_LT((got.translation() - Vec3(p.x(), -p.z(), p.y())).norm(), 1e-12);
  const Clip clip = bvh_clip(m, "hand");
  ASSERT_EQ(clip.size(), 2u);
  EXPECT_DOUBLE_EQ(clip.time[0], 0.0);
  EXPECT_NEAR(clip.fps, 60.0, 1e-3);
  clip.validate();
}

TEST(Bvh, RelativePoseIsInverseParentTimesChild) {
  const BvhMotion m = load_bvh(kArm);
  const Clip rel = bvh_clip(m, "hand", "elbow");
  const Clip world = bvh_clip(m, "hand");
  for (int f = 0; f < 3; ++f) {
    const Iso3 X_WE = m.world_pose(m.joint_index("elbow"), f);
    const Iso3 X_EH = X_WE.inverse() * world.X_WE(static_cast<std::size_t>(f));
    EXPECT_LT((rel.X_WE(static_cast<std::size_t>(f)).matrix() - X_EH.matrix()).norm(), 1e-12);
    // The hand's offset from the elbow is the bone: 5, 0, -2 cm.
    EXPECT_NEAR(rel.p_WE[static_cast<std::size_t>(f)].norm(), 0.01 * std::sqrt(29.0), 1e-12);
  }
  EXPECT_EQ(rel.reference, "elbow");
}

TEST(Bvh, CmuClipsLoad) {
  for (const char* name : {"62_01", "62_03", "62_04", "62_12"}) {
    BvhOptions o;
    o.drop_first_frame = true;
    const BvhMotion m = load_bvh(kCmu + name + ".bvh", o);
    EXPECT_EQ(m.channel_count, 6 + 20 * 3) << name;
    EXPECT_EQ(m.joints.size(), 21u + 5u) << name;  // 21 joints and 5 End Sites
    EXPECT_NEAR(1.0 / m.frame_time, 120.0, 0.01) << name;
    // rHand relative to rForeArm stays at the forearm bone length (22.59, 0.77, 7.07 cm).
    const Clip rel = bvh_clip(m, "rHand", "rForeArm");
    const double bone = 0.01 * Vec3(-22.5879, 0.773209, 7.07136).norm();
    for (std::size_t k = 0; k < rel.size(); k += 97)
      EXPECT_NEAR(rel.p_WE[k].norm(), bone, 1e-9) << name;
    const Clip hand = bvh_clip(m, "rHand");
    hand.validate();
    EXPECT_EQ(hand.size(), static_cast<std::size_t>(m.frame_count));
  }
}

// ---------------------------------------------------------------------------- malformed files

// A valid file, line by line (line numbers in the comments).
std::vector<std::string> valid_lines() {
  return {
      "HIERARCHY",                                     // 1
      "ROOT hip",                                      // 2
      "{",                                             // 3
      "  OFFSET 0 0 0",                                // 4
      "  CHANNELS 3 Xposition Yposition Zposition",    // 5
      "  JOINT hand",                                  // 6
      "  {",                                           // 7
      "    OFFSET 1 0 0",                              // 8
      "    CHANNELS 3 Zrotation Xrotation Yrotation",  // 9
      "    End Site",                                  // 10
      "    {",                                         // 11
      "      OFFSET 0 1 0",                            // 12
      "    }",                                         // 13
      "  }",                                           // 14
      "}",                                             // 15
      "MOTION",                                        // 16
      "Frames: 2",                                     // 17
      "Frame Time: 0.01",                              // 18
      "0 0 0 0 0 0",                                   // 19
      "1 2 3 4 5 6",                                   // 20
  };
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

std::string with_line(int line, const std::string& text) {
  auto lines = valid_lines();
  lines[static_cast<std::size_t>(line - 1)] = text;
  return join(lines);
}

std::string error_of(const std::string& text) {
  try {
    parse_bvh(text, "t.bvh");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BvhMalformed, ValidBaseParses) {
  const BvhMotion m = parse_bvh(join(valid_lines()), "t.bvh");
  EXPECT_EQ(m.frame_count, 2);
  EXPECT_EQ(m.channel_count, 6);
  // CRLF line endings and trailing spaces (as in the CMU files) are fine.
  std::string crlf;
  for (const std::string& l : valid_lines()) crlf += l + " \r\n";
  EXPECT_EQ(parse_bvh(crlf, "t.bvh").frame_count, 2);
}

struct MalformedCase {
  std::string name;
  std::string text;
  std::string message;  // substring, with the line
};

TEST(BvhMalformed, EveryCaseNamesTheLine) {
  auto drop_last = valid_lines();
  drop_last.pop_back();
  auto extra = valid_lines();
  extra.push_back("7 8 9 10 11 12");
  auto unterminated = valid_lines();
  unterminated.resize(14);
  const std::vector<MalformedCase> cases = {
      {"empty", "", "t.bvh:1: unexpected end of file, expected HIERARCHY"},
      {"no HIERARCHY", with_line(1, "HIERARCH"), "t.bvh:1: expected 'HIERARCHY', found 'HIERARCH'"},
      {"no ROOT", with_line(2, "JOINT hip"), "t.bvh:2: expected 'ROOT', found 'JOINT'"},
      {"missing brace", with_line(3, "OFFSET 0 0 0"), "t.bvh:3: expected '{', found 'OFFSET'"},
      {"bad offset", with_line(8, "    OFFSET 1 x 0"),
       "t.bvh:8: expected an OFFSET coordinate (a finite number), found 'x'"},
      {"nan offset", with_line(8, "    OFFSET 1 nan 0"), "t.bvh:8: expected an OFFSET coordinate"},
      {"unknown channel", with_line(9, "    CHANNELS 3 Zrotation Qrotation Yrotation"),
       "t.bvh:9: unknown channel 'Qrotation'"},
      {"channel count", with_line(9, "    CHANNELS 7 Zrotation"),
       "t.bvh:9: channel count must be an integer 0..6, found '7'"},
      {"unexpected token", with_line(9, "    SCALE 2"),
       "t.bvh:9: unexpected 'SCALE' in joint 'hand'"},
      {"no offset", with_line(8, ""), "t.bvh:14: joint 'hand' has no OFFSET"},
      {"duplicate joint", with_line(6, "  JOINT hip"), "t.bvh:6: duplicate joint name 'hip'"},
      {"joint in end site", with_line(12, "      JOINT x"),
       "t.bvh:12: an End Site cannot have joints"},
      {"unterminated hierarchy", join(unterminated),
       "unexpected end of file, expected 'ROOT' or 'MOTION'"},
      {"junk after MOTION", with_line(16, "MOTION 3"), "t.bvh:16: unexpected '3' after MOTION"},
      {"bad frame count", with_line(17, "Frames: -1"),
       "t.bvh:17: expected 'Frames: N' with N >= 1, found 'Frames: -1'"},
      {"no frame count", with_line(17, "Frame Time: 0.01"), "t.bvh:17: expected 'Frames: N'"},
      {"bad frame time", with_line(18, "Frame Time: 0"),
       "t.bvh:18: expected 'Frame Time: dt' with dt > 0 seconds"},
      {"short frame", with_line(20, "1 2 3 4 5"), "t.bvh:20: frame 1 has 5 values, expected 6"},
      {"long frame", with_line(20, "1 2 3 4 5 6 7"), "t.bvh:20: frame 1 has more than 6 values"},
      {"non-numeric value", with_line(19, "0 0 abc 0 0 0"),
       "t.bvh:19: value 3 of frame 0 is not a finite number: 'abc'"},
      {"infinite value", with_line(20, "1 2 3 inf 5 6"),
       "t.bvh:20: value 4 of frame 1 is not a finite number: 'inf'"},
      {"missing frames", join(drop_last), "'Frames:' declares 2 frames but the file has 1"},
      {"extra frames", join(extra), "t.bvh:21: more frame lines than the 2 declared"},
  };
  for (const MalformedCase& c : cases) {
    EXPECT_THAT(error_of(c.text), ::testing::HasSubstr(c.message)) << c.name;
  }
}

TEST(BvhMalformed, FilesAndJoints) {
  EXPECT_THAT([] { load_bvh("/nonexistent/x.bvh"); },
              ::testing::ThrowsMessage<Error>(
                  ::testing::HasSubstr("cannot open BVH file '/nonexistent/x.bvh'")));
  const BvhMotion m = parse_bvh(join(valid_lines()), "t.bvh");
  EXPECT_THAT([&] { bvh_clip(m, "rHand"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "t.bvh: no joint named 'rHand' (joints: hip, hand, hand_end)")));
  BvhOptions bad;
  bad.unit_scale = 0.0;
  EXPECT_THROW(parse_bvh(join(valid_lines()), "t.bvh", bad), Error);
}

TEST(BvhMalformed, TruncationsNeverCrash) {
  // Every prefix of a valid file either parses or throws agp::Error: no crash, no hang.
  const std::string text = join(valid_lines());
  int errors = 0;
  for (std::size_t n = 0; n < text.size(); ++n) {
    try {
      parse_bvh(std::string_view(text).substr(0, n), "t.bvh");
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, static_cast<int>(text.size()) / 2);
}

TEST(BvhMalformed, RandomCorruptionsNeverCrash) {
  // Bytes replaced, deleted or duplicated at random (fixed seed): agp::Error or a valid motion.
  const std::string text = join(valid_lines());
  const char alphabet[] = "{}0123456789.-+eE \n\tXYZrotationJOINTEnd SiteMOTIONFrames:";
  Rng rng(31);
  int errors = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = text;
    const int edits = 1 + static_cast<int>(rng.uniform_index(4));
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const std::size_t i = rng.uniform_index(t.size());
      switch (rng.uniform_index(3)) {
        case 0: t[i] = alphabet[rng.uniform_index(sizeof alphabet - 1)]; break;
        case 1: t.erase(i, 1 + rng.uniform_index(8)); break;
        default: t.insert(i, t.substr(i, 1 + rng.uniform_index(12))); break;
      }
    }
    try {
      const BvhMotion m = parse_bvh(t, "t.bvh");
      EXPECT_EQ(m.values.size(), static_cast<std::size_t>(m.frame_count * m.channel_count));
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
}

}  // namespace
}  // namespace agp
