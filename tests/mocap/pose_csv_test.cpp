// CSV pose streams: round trip through the writer, and every malformed-file message with its line.

#include "agp/io/pose_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/mocap/synthetic.hpp"

namespace agp {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_pose_csv(text, "p.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PoseCsv, RoundTrip) {
  Rng rng(4);
  SyntheticMotion m(60.0);
  m.hold(0.2).translate(Vec3(0.1, 0.2, -0.1), 0.5).rotate(Vec3(0, 1, 0), 1.0, 0.5);
  const Clip clip = m.observed(TrackerNoise{}, rng);
  const Clip back = parse_pose_csv(format_pose_csv(clip), "p.csv");
  ASSERT_EQ(back.size(), clip.size());
  EXPECT_NEAR(back.fps, 60.0, 1e-6);
  for (std::size_t k = 0; k < clip.size(); ++k) {
    EXPECT_NEAR(back.time[k], clip.time[k], 1e-8);
    EXPECT_LT((back.p_WE[k] - clip.p_WE[k]).norm(), 1e-8);
    EXPECT_LT(back.q_WE[k].angularDistance(clip.q_WE[k]), 1e-7);
  }
  // Through a file too.
  const std::string path = std::string(AGP_BINARY_DIR) + "/pose_csv_roundtrip.csv";
  save_pose_csv(path, clip);
  EXPECT_EQ(load_pose_csv(path).size(), clip.size());
  std::remove(path.c_str());
}

TEST(PoseCsv, CommentsBlankLinesCrlfAndRenormalisation) {
  const std::string text =
      "# FASTRAK export\r\n"
      "t,x,y,z,qw,qx,qy,qz\r\n"
      "\r\n"
      "0.0, 0.1, 0.2, 0.3, 1.0005, 0, 0, 0\r\n"
      "0.0166667,0.1,0.2,0.3,0,1,0,0\r\n"
      "0.0333333,0.1,0.2,0.3,0,0,0.7071068,0.7071068\r\n";
  const Clip c = parse_pose_csv(text, "p.csv");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c.q_WE[0].norm(), 1.0, 1e-15);
  EXPECT_NEAR(c.fps, 60.0, 1e-3);
  c.validate();
}

TEST(PoseCsv, MalformedFilesNameTheLine) {
  const std::string header = "t,x,y,z,qw,qx,qy,qz\n";
  const std::string ok = "0,0,0,0,1,0,0,0\n0.01,0,0,0,1,0,0,0\n";
  const struct {
    const char* name;
    std::string text;
    const char* message;
  } cases[] = {
      {"empty", "", "p.csv: empty file, expected the header 't,x,y,z,qw,qx,qy,qz'"},
      {"bad header", "time,x,y,z,qw,qx,qy,qz\n" + ok, "p.csv:1: expected the header"},
      {"one frame", header + "0,0,0,0,1,0,0,0\n", "p.csv: 1 frames, need at least 2"},
      {"seven fields", header + ok + "0.02,0,0,0,1,0,0\n", "p.csv:4: 7 fields, expected 8"},
      {"nine fields", header + ok + "0.02,0,0,0,1,0,0,0,5\n", "p.csv:4: more than 8 fields"},
      {"not a number", header + "0,abc,0,0,1,0,0,0\n0.01,0,0,0,1,0,0,0\n",
       "p.csv:2: field 'x' is not a finite number: 'abc'"},
      {"empty field", header + "0,0,,0,1,0,0,0\n0.01,0,0,0,1,0,0,0\n",
       "p.csv:2: field 'y' is not a finite number: ''"},
      {"nan", header + "0,0,0,nan,1,0,0,0\n0.01,0,0,0,1,0,0,0\n",
       "p.csv:2: field 'z' is not a finite number: 'nan'"},
      {"not unit", header + ok + "0.02,0,0,0,2,0,0,0\n",
       "p.csv:4: quaternion (qw,qx,qy,qz) has norm 2"},
      {"zero quaternion", header + ok + "0.02,0,0,0,0,0,0,0\n",
       "p.csv:4: quaternion (qw,qx,qy,qz) has norm 0"},
      {"time back", header + ok + "0.005,0,0,0,1,0,0,0\n",
       "p.csv:4: time 0.005 does not increase (previous 0.01)"},
      {"time repeat", header + ok + "0.01,0,0,0,1,0,0,0\n", "p.csv:4: time 0.01 does not increase"},
      {"gap", header + ok + "0.02,0,0,0,1,0,0,0\n0.05,0,0,0,1,0,0,0\n0.06,0,0,0,1,0,0,0\n",
       "p.csv:5: sampling interval 0.03 s is outside 50% of the median 0.01 s"},
  };
  for (const auto& c : cases) {
    EXPECT_THAT(error_of(c.text), ::testing::HasSubstr(c.message)) << c.name;
  }
  EXPECT_THAT([] { load_pose_csv("/nonexistent/p.csv"); },
              ::testing::ThrowsMessage<Error>(
                  ::testing::HasSubstr("cannot open pose CSV file '/nonexistent/p.csv'")));
}

TEST(PoseCsv, RandomCorruptionsNeverCrash) {
  Rng rng(5);
  SyntheticMotion m(60.0);
  m.hold(0.1).translate(Vec3(0.1, 0, 0), 0.1);
  const std::string text = format_pose_csv(m.clean());
  const char alphabet[] = "0123456789.,-+eEn\n ";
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
      parse_pose_csv(t, "p.csv").validate();
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
}

}  // namespace
}  // namespace agp
