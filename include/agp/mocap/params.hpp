#pragma once
// The parameters of constraint detection and segmentation (thesis 3.3.2-3.3.4):
// [S_th, R_th, T_th, R_lf, T_lf, R_bu, T_bu] as computed by calibrate() (3.3.3) from three
// template motions, plus the settings the thesis leaves implicit. docs/mocap.md explains every
// default. All values here are unitless or in SI units (metres, seconds).

#include <cstdint>
#include <string_view>

namespace agp {

// Which displacement a patterned-motion point (rotation axis d, translation vector t) measures.
enum class PatternReference : std::uint8_t {
  // From the first frame of the current motion to frame k (default): the points of a rotation
  // about one axis, or of travel along one line, then move along a line through the origin as the
  // motion proceeds, so the signal grows with the motion while tracker noise does not.
  kSegmentStart,
  // From one constraint interval to the next (the letter of thesis 3.3.2: the instantaneous d_k
  // and t_k). Their size is one interval's motion, comparable to tracker noise at 60-120 Hz.
  kPreviousFrame,
};

std::string_view to_string(PatternReference r);

struct MocapParams {
  // --- thesis 3.3.3: the seven parameters (values are for `length_scale` and `interval_s`) ---
  // The defaults are the calibration from CMU subject 62's own motions shipped in data/mocap
  // (templates cut from trials 62_04 and 62_03, docs/mocap.md): right for 120 fps optical capture
  // of a person. Calibrate for another tracker or performer (`agp mocap calibrate`).
  //
  // S_th: largest stationary value (squared sum of D_k - I4, translation divided by length_scale)
  // of a stationary instantaneous constraint.
  double stationary_threshold = 0.0013211493477573598;
  // R_th: largest rotational value (squared sum of R_k - I3) of a non-rotating constraint.
  double rotational_threshold = 0.030276609481091187;
  // T_th: largest translational value (squared norm of t_k / length_scale) of a non-translating
  // constraint.
  double translational_threshold = 0.026223845859098347;
  // R_lf: largest distance of a rotation axis point d = (r21-r12, r02-r20, r10-r01) from the line
  // fitted to the motion's points (d is 2 sin(angle) times the unit axis, so this is unitless).
  double rotation_line_fit = 0.5021665765590886;
  // T_lf: largest distance of a translation point (metres / length_scale) from the fitted line.
  double translation_line_fit = 0.17177182514673556;
  // R_bu, T_bu: longest run of inconsistent frames a patterned rotation (translation) absorbs.
  int rotation_buffer = 6;
  int translation_buffer = 6;

  // --- settings the thesis leaves implicit ---
  // Longest run of constraints of another type that a stationary motion absorbs (the thesis's
  // buffers extended to the basic types; calibrated from the stationary template like R_bu).
  int stationary_buffer = 8;
  // Metres that count as much as one unit of rotation (D_k - I4 mixes both, 3.3.2). 0.2 m makes
  // tracker noise and human hold drift weigh alike in the stationary value (docs/mocap.md).
  double length_scale = 0.2;
  // Time spanned by one instantaneous constraint: D_k = W_{a+s} W_a^-1 over s frames centred on
  // the pair (k, k+1), s the odd number of frames nearest interval_s * fps (at least 1): 7 at 120
  // fps, 3 at 60 fps. s = 1 is the thesis's letter; a longer interval lifts hand motion above
  // tracker noise (docs/mocap.md), and fixing it in seconds keeps thresholds valid across rates.
  double interval_s = 0.05;
  PatternReference pattern_reference = PatternReference::kSegmentStart;
  // The line of a patterned motion is fitted to its last pattern_window_s seconds of points, the
  // sliding window of LineTracking (2.3.2 limits it to ten points; mocap at 120 Hz needs more):
  // a human's stroke line drifts by a few centimetres over seconds. 0: the whole motion.
  double pattern_window_s = 1.0;
  // A motion counts as "along a line" ("about an axis") once it gets this many times T_lf (R_lf)
  // away from its first frame: a line must be longer than it is wide ...
  double min_pattern_extent = 3.0;
  // ... and at least this far: every smooth path is straight over a short enough stretch (an arc
  // of radius r stays within w of its chord for sqrt(8 r w) of travel), so the scale of a
  // pattern has to be stated. 8 cm and 15 degrees are small for deliberate hand motions.
  double min_line_length_m = 0.08;
  double min_axis_angle_rad = 0.2617993877991494;  // 15 degrees
  // ... and last at least this long: any smooth motion is straight over a short enough stretch,
  // so a pattern is only a pattern when it is sustained.
  double min_pattern_s = 0.3;
  // Segments shorter than this are absorbed into a neighbour (the thesis's final merge of
  // constraints "close enough to each other").
  double min_segment_s = 0.1;

  void validate() const;
  // Frames spanned by one instantaneous constraint at `fps`.
  int stride(double fps) const;
};

}  // namespace agp
