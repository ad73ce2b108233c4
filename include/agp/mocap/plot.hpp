#pragma once
// `agp mocap plot`: an SVG of the end effector's linear speed (cm/s) and angular speed (deg/s)
// over time, with the segments of a segmentation shaded by constraint type and the attractors
// drawn as vertical lines, so that a segmentation can be checked by eye before it is trusted.
// Speeds are those the detector sees: the displacement over one constraint interval
// (params.interval_s) divided by its duration. The speeds equivalent to T_th and R_th are drawn
// as dashed lines.

#include <string>

#include "agp/mocap/clip.hpp"
#include "agp/mocap/params.hpp"
#include "agp/mocap/segmentation.hpp"

namespace agp {

struct PlotSettings {
  int width = 1400;   // pixels
  int height = 700;   // pixels
  std::string title;  // default: the clip's source and joint
  void validate() const;
};

// `segmentation` may be null (speeds only).
std::string speed_plot_svg(const Clip& clip, const Segmentation* segmentation,
                           const MocapParams& params, const PlotSettings& settings = {});

}  // namespace agp
