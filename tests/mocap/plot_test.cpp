// The speed plot: an SVG with both curves, one band per segment in each panel, the attractors,
// escaped text, and nothing non-finite even for clips with wild glitches.

#include "agp/mocap/plot.hpp"

#include <gtest/gtest.h>

#include <string>

#include "agp/core/error.hpp"
#include "agp/mocap/synthetic.hpp"

namespace agp {
namespace {

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

TEST(SpeedPlot, DrawsCurvesSegmentsAndAttractors) {
  Rng rng(1);
  SyntheticMotion m(120.0);
  m.hold(0.5).translate(Vec3(0.3, 0, 0), 1.0).hold(0.3).rotate(Vec3(0, 0, 1), 1.5, 1.0).hold(0.5);
  Clip clip = m.observed(TrackerNoise{}, rng);
  clip.source = "a<b>&c.csv";
  const MocapParams params;
  const Segmentation s = segment_clip(clip, params);
  const std::string svg = speed_plot_svg(clip, &s, params);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 2);
  EXPECT_EQ(count(svg, "fill-opacity=\"0.55\""), 2 * static_cast<int>(s.segments.size()));
  EXPECT_EQ(count(svg, "stroke=\"#000\""), 2 * static_cast<int>(s.attractors.size()));
  EXPECT_NE(svg.find("a&lt;b&gt;&amp;c.csv"), std::string::npos);
  EXPECT_EQ(svg.find("a<b>"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  // Without a segmentation: curves only.
  const std::string bare = speed_plot_svg(clip, nullptr, params);
  EXPECT_EQ(count(bare, "fill-opacity=\"0.55\""), 0);
  EXPECT_EQ(count(bare, "<polyline"), 2);
}

TEST(SpeedPlot, GlitchesAndLongClips) {
  Rng rng(2);
  SyntheticMotion m(120.0);
  m.hold(30.0);
  Clip clip = m.observed(TrackerNoise{}, rng);
  clip.p_WE[100] += Vec3(10.0, 0, 0);  // a 10 m glitch must not flatten or break the plot
  const std::string svg = speed_plot_svg(clip, nullptr, MocapParams{});
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_LT(svg.size(), 400000u);  // 3600 frames are reduced to pixel columns
  PlotSettings bad;
  bad.width = 10;
  EXPECT_THROW(speed_plot_svg(clip, nullptr, MocapParams{}, bad), Error);
}

}  // namespace
}  // namespace agp
