// Parameter and segmentation JSON: round trips and the errors that name the key.

#include "agp/io/mocap_json.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "agp/core/error.hpp"
#include "agp/mocap/synthetic.hpp"

namespace agp {
namespace {

using ::testing::HasSubstr;

TEST(MocapJson, ParamsRoundTrip) {
  MocapParams p;
  p.stationary_threshold = 1.5e-4;
  p.rotation_buffer = 9;
  p.pattern_reference = PatternReference::kPreviousFrame;
  p.length_scale = 0.1;
  const MocapParams q = parse_mocap_params_json(mocap_params_to_json(p), "p.json");
  EXPECT_EQ(mocap_params_to_json(q), mocap_params_to_json(p));
  EXPECT_EQ(q.pattern_reference, PatternReference::kPreviousFrame);
  EXPECT_DOUBLE_EQ(q.stationary_threshold, 1.5e-4);
  EXPECT_EQ(q.rotation_buffer, 9);
  // Partial files keep the defaults.
  const MocapParams partial = parse_mocap_params_json(R"({"S_th": 0.002})", "p.json");
  EXPECT_DOUBLE_EQ(partial.stationary_threshold, 0.002);
  EXPECT_DOUBLE_EQ(partial.rotational_threshold, MocapParams{}.rotational_threshold);
}

TEST(MocapJson, ParamErrorsNameTheKey) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_mocap_params_json(text, "p.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error_of(R"({"S_thr": 1})"), HasSubstr("p.json: unknown key 'S_thr'"));
  EXPECT_THAT(error_of(R"({"R_bu": 2.5})"), HasSubstr("p.json: 'R_bu' must be an integer"));
  EXPECT_THAT(error_of(R"({"T_th": "big"})"), HasSubstr("p.json: 'T_th' must be a number"));
  EXPECT_THAT(error_of(R"({"T_th": -1})"),
              HasSubstr("p.json: mocap params: translational_threshold (T_th) must be positive"));
  EXPECT_THAT(error_of(R"({"pattern_reference": "yesterday"})"),
              HasSubstr("'pattern_reference' is 'yesterday'"));
  EXPECT_THAT(error_of(R"({"format": "other/1"})"), HasSubstr("'format' is \"other/1\""));
  EXPECT_THAT(error_of("{\n\"S_th\": 1,\n oops\n}"), HasSubstr("p.json:3: invalid JSON"));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("must be a JSON object"));
  EXPECT_THAT([] { load_mocap_params("/nonexistent/p.json"); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("cannot open mocap parameter file '/nonexistent/p.json'")));
}

TEST(MocapJson, SegmentationRoundTripAndSchema) {
  SyntheticMotion m(60.0);
  m.hold(0.5).translate(Vec3(0.3, 0, 0), 1.0).hold(0.3).rotate(Vec3(0, 0, 1), 1.5, 1.0).hold(0.5);
  const Clip clip = m.clean();
  const MocapParams params;
  const Segmentation s = segment_clip(clip, params);
  ASSERT_GE(s.segments.size(), 4u);
  const std::string text = segmentation_to_json(s, clip, params);
  // The schema of issue 4.
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["frames"], static_cast<int>(clip.size()));
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 60.0);
  for (const auto& g : j["segments"]) {
    for (const char* key : {"start", "end", "type", "along_line", "about_axis", "axis", "point"}) {
      EXPECT_TRUE(g.contains(key)) << key;
    }
  }
  for (const auto& a : j["attractors"]) {
    for (const char* key : {"frame", "position", "orientation_wxyz", "constraint"})
      EXPECT_TRUE(a.contains(key)) << key;
  }
  EXPECT_TRUE(j["segments"][0]["axis"].is_null());  // a hold has no axis
  EXPECT_EQ(j["segments"][1]["type"], "translation");
  EXPECT_EQ(j["segments"][1]["axis"].size(), 3u);
  // And back.
  const Segmentation r = parse_segmentation_json(text, "s.json");
  ASSERT_EQ(r.segments.size(), s.segments.size());
  ASSERT_EQ(r.attractors.size(), s.attractors.size());
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    EXPECT_EQ(r.segments[i].start, s.segments[i].start);
    EXPECT_EQ(r.segments[i].end, s.segments[i].end);
    EXPECT_EQ(r.segments[i].constraint.type, s.segments[i].constraint.type);
    EXPECT_EQ(r.segments[i].constraint.along_line, s.segments[i].constraint.along_line);
    EXPECT_EQ(r.segments[i].constraint.about_axis, s.segments[i].constraint.about_axis);
    if (s.segments[i].constraint.along_line) {
      EXPECT_LT((r.segments[i].constraint.line.direction - s.segments[i].constraint.line.direction)
                    .norm(),
                1e-12);
    }
  }
  for (std::size_t i = 0; i < s.attractors.size(); ++i) {
    EXPECT_EQ(r.attractors[i].frame, s.attractors[i].frame);
    EXPECT_LT((r.attractors[i].p_WE - s.attractors[i].p_WE).norm(), 1e-12);
    EXPECT_LT(r.attractors[i].q_WE.angularDistance(s.attractors[i].q_WE), 1e-9);
  }
}

TEST(MocapJson, SegmentationErrors) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_segmentation_json(text, "s.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string seg0 =
      R"({"start":0,"end":10,"type":"stationary","along_line":false,"about_axis":false})";
  EXPECT_THAT(error_of(R"({"fps": 60, "segments": [], "attractors": []})"),
              HasSubstr("s.json: missing 'frames'"));
  EXPECT_THAT(error_of(R"({"frames": 20, "fps": 60, "segments": [], "attractors": []})"),
              HasSubstr("'segments' must be a non-empty array"));
  EXPECT_THAT(
      error_of(
          R"({"frames": 20, "fps": 60, "segments": [)" + seg0 +
          R"(, {"start":11,"end":19,"type":"free","along_line":false,"about_axis":false}], "attractors": []})"),
      HasSubstr("segments[1]: starts at 11 but the previous segment ends at 10"));
  EXPECT_THAT(
      error_of(
          R"({"frames": 20, "fps": 60, "segments": [{"start":0,"end":19,"type":"spin","along_line":false,"about_axis":false}], "attractors": []})"),
      HasSubstr("segments[0]: 'type' is 'spin'"));
  EXPECT_THAT(
      error_of(
          R"({"frames": 20, "fps": 60, "segments": [{"start":0,"end":19,"type":"translation","along_line":true,"about_axis":false}], "attractors": []})"),
      HasSubstr("segments[0]: missing 'line'"));
  EXPECT_THAT(
      error_of(
          R"({"frames": 20, "fps": 60, "segments": [)" + seg0 +
          R"(], "attractors": [{"frame": 5, "position": [0,0], "orientation_wxyz": [1,0,0,0], "constraint": {}}]})"),
      HasSubstr("attractors[0]: 'position' must be [x, y, z]"));
}

}  // namespace
}  // namespace agp
