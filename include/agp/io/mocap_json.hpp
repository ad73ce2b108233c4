#pragma once
// JSON files of the motion capture pipeline (docs/mocap.md gives the formats):
//  - parameter files (`agp mocap calibrate --out params.json`, `agp mocap segment --params`):
//    the seven thesis parameters under their thesis names (S_th, R_th, T_th, R_lf, T_lf, R_bu,
//    T_bu) and the other settings of MocapParams; keys left out keep their defaults, unknown keys
//    are errors (a typo must not pass silently);
//  - segmentations (`agp mocap segment --out segments.json`): frames, fps, segments and attractors,
//    what the constraint-guided planner reads back with parse_segmentation_json.
// Errors name the file and the key.

#include <string>
#include <string_view>

#include "agp/mocap/calibration.hpp"
#include "agp/mocap/clip.hpp"
#include "agp/mocap/params.hpp"
#include "agp/mocap/segmentation.hpp"

namespace agp {

// `calibration` (optional) adds the per-template report under "calibration".
std::string mocap_params_to_json(const MocapParams& params,
                                 const Calibration* calibration = nullptr);
MocapParams parse_mocap_params_json(std::string_view text, const std::string& source);
MocapParams load_mocap_params(const std::string& path);

// `clip` names the source, joint and reference frame in the file; `params` are recorded with it.
std::string segmentation_to_json(const Segmentation& segmentation, const Clip& clip,
                                 const MocapParams& params);
Segmentation parse_segmentation_json(std::string_view text, const std::string& source);
Segmentation load_segmentation(const std::string& path);

// Writes `text` to `path` (throws agp::Error naming the path on failure).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace agp
