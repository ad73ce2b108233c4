#include "agp/mocap/constraints.hpp"

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

std::string_view to_string(PatternReference r) {
  switch (r) {
    case PatternReference::kSegmentStart:
      return "segment_start";
    case PatternReference::kPreviousFrame:
      return "previous_frame";
  }
  return "unknown";
}

std::string_view to_string(MotionType t) {
  switch (t) {
    case MotionType::kStationary:
      return "stationary";
    case MotionType::kTranslation:
      return "translation";
    case MotionType::kRotation:
      return "rotation";
    case MotionType::kFree:
      return "free";
  }
  return "unknown";
}

std::optional<MotionType> motion_type_from_string(std::string_view s) {
  for (MotionType t : {MotionType::kStationary, MotionType::kTranslation, MotionType::kRotation,
                       MotionType::kFree}) {
    if (s == to_string(t)) return t;
  }
  return std::nullopt;
}

void MocapParams::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  AGP_DEMAND(
      positive(stationary_threshold),
      "mocap params: stationary_threshold (S_th) must be positive, got " << stationary_threshold);
  AGP_DEMAND(
      positive(rotational_threshold),
      "mocap params: rotational_threshold (R_th) must be positive, got " << rotational_threshold);
  AGP_DEMAND(positive(translational_threshold),
             "mocap params: translational_threshold (T_th) must be positive, got "
                 << translational_threshold);
  AGP_DEMAND(positive(rotation_line_fit),
             "mocap params: rotation_line_fit (R_lf) must be positive, got " << rotation_line_fit);
  AGP_DEMAND(
      positive(translation_line_fit),
      "mocap params: translation_line_fit (T_lf) must be positive, got " << translation_line_fit);
  AGP_DEMAND(rotation_buffer >= 0 && rotation_buffer <= 1000,
             "mocap params: rotation_buffer (R_bu) must be in 0..1000, got " << rotation_buffer);
  AGP_DEMAND(
      translation_buffer >= 0 && translation_buffer <= 1000,
      "mocap params: translation_buffer (T_bu) must be in 0..1000, got " << translation_buffer);
  AGP_DEMAND(stationary_buffer >= 0 && stationary_buffer <= 1000,
             "mocap params: stationary_buffer must be in 0..1000, got " << stationary_buffer);
  AGP_DEMAND(positive(length_scale),
             "mocap params: length_scale must be positive, got " << length_scale);
  AGP_DEMAND(std::isfinite(interval_s) && interval_s >= 0.0 && interval_s <= 10.0,
             "mocap params: interval_s must be in [0, 10] seconds, got " << interval_s);
  AGP_DEMAND(
      std::isfinite(pattern_window_s) && pattern_window_s >= 0.0 && pattern_window_s <= 3600.0,
      "mocap params: pattern_window_s must be in [0, 3600] seconds, got " << pattern_window_s);
  AGP_DEMAND(std::isfinite(min_pattern_extent) && min_pattern_extent >= 0.0,
             "mocap params: min_pattern_extent must be non-negative, got " << min_pattern_extent);
  AGP_DEMAND(std::isfinite(min_line_length_m) && min_line_length_m >= 0.0,
             "mocap params: min_line_length_m must be non-negative, got " << min_line_length_m);
  AGP_DEMAND(
      std::isfinite(min_axis_angle_rad) && min_axis_angle_rad >= 0.0 && min_axis_angle_rad <= 3.2,
      "mocap params: min_axis_angle_rad must be in [0, pi], got " << min_axis_angle_rad);
  AGP_DEMAND(std::isfinite(min_pattern_s) && min_pattern_s >= 0.0,
             "mocap params: min_pattern_s must be non-negative, got " << min_pattern_s);
  AGP_DEMAND(std::isfinite(min_segment_s) && min_segment_s >= 0.0,
             "mocap params: min_segment_s must be non-negative, got " << min_segment_s);
}

int MocapParams::stride(double fps) const {
  // Odd, so that the interval is centred on its frame pair: s = 2h + 1 spans h frames before the
  // pair and h after it.
  const double h = std::round((interval_s * fps - 1.0) / 2.0);
  return h < 1.0 ? 1 : (h > 1e6 ? 2000001 : 2 * static_cast<int>(h) + 1);
}

void compute_constraints(const Clip& clip, const MocapParams& params,
                         InstantaneousConstraints& out) {
  params.validate();
  AGP_DEMAND(clip.size() >= 2, (clip.source.empty() ? "clip" : clip.source)
                                   << ": " << clip.size() << " frames, need at least 2");
  const int n = static_cast<int>(clip.size());
  const int m = n - 1;
  const int s = std::min(params.stride(clip.fps), n - 1);
  const int back = (s - 1) / 2;
  out.stride = s;
  out.first.resize(static_cast<std::size_t>(m));
  out.stationary.resize(static_cast<std::size_t>(m));
  out.rotational.resize(static_cast<std::size_t>(m));
  out.translational.resize(static_cast<std::size_t>(m));
  out.axis.resize(static_cast<std::size_t>(m));
  out.translation.resize(static_cast<std::size_t>(m));
  out.type.resize(static_cast<std::size_t>(m));
  const double inv_l = 1.0 / params.length_scale;
  const Vec3* p = clip.p_WE.data();
  const Quat* q = clip.q_WE.data();
  for (int k = 0; k < m; ++k) {
    const int a = std::clamp(k - back, 0, n - 1 - s);
    const std::size_t i = static_cast<std::size_t>(k);
    const Displacement d = displacement(p[a], q[a], p[a + s], q[a + s], inv_l);
    out.first[i] = a;
    out.stationary[i] = d.stationary;
    out.rotational[i] = d.rotational;
    out.translational[i] = d.translational;
    out.axis[i] = d.axis;
    out.translation[i] = d.translation;
    out.type[i] = classify(d.stationary, d.rotational, d.translational, params);
  }
}

InstantaneousConstraints compute_constraints(const Clip& clip, const MocapParams& params) {
  InstantaneousConstraints out;
  compute_constraints(clip, params, out);
  return out;
}

}  // namespace agp
