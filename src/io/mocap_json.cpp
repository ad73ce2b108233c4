#include "agp/io/mocap_json.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp {

namespace {

using nlohmann::json;

constexpr const char* kParamsFormat = "agp.mocap.params/1";
constexpr const char* kSegmentsFormat = "agp.mocap.segments/1";

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  AGP_DEMAND(in, "cannot open " << what << " '" << path << "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

json parse(std::string_view text, const std::string& source) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset; users want the line.
    const std::size_t byte = std::min<std::size_t>(e.byte, text.size());
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n');
    AGP_THROW(source << ":" << line << ": invalid JSON: " << e.what());
  }
}

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

double number(const json& j, const std::string& key, const std::string& source) {
  AGP_DEMAND(j.is_number(), source << ": '" << key << "' must be a number, got " << j.dump());
  const double v = j.get<double>();
  AGP_DEMAND(std::isfinite(v), source << ": '" << key << "' must be finite");
  return v;
}

int integer(const json& j, const std::string& key, const std::string& source) {
  AGP_DEMAND(j.is_number_integer(),
             source << ": '" << key << "' must be an integer, got " << j.dump());
  const auto v = j.get<long long>();
  AGP_DEMAND(v >= -2147483647LL && v <= 2147483647LL,
             source << ": '" << key << "' is out of range: " << v);
  return static_cast<int>(v);
}

bool boolean(const json& j, const std::string& key, const std::string& source) {
  AGP_DEMAND(j.is_boolean(), source << ": '" << key << "' must be true or false, got " << j.dump());
  return j.get<bool>();
}

Vec3 vector3(const json& j, const std::string& key, const std::string& source) {
  AGP_DEMAND(j.is_array() && j.size() == 3,
             source << ": '" << key << "' must be [x, y, z], got " << j.dump());
  return Vec3(number(j[0], key, source), number(j[1], key, source), number(j[2], key, source));
}

const json& member(const json& obj, const char* key, const std::string& where) {
  AGP_DEMAND(obj.contains(key), where << ": missing '" << key << "'");
  return obj.at(key);
}

json params_json(const MocapParams& p) {
  json j;
  j["format"] = kParamsFormat;
  j["S_th"] = p.stationary_threshold;
  j["R_th"] = p.rotational_threshold;
  j["T_th"] = p.translational_threshold;
  j["R_lf"] = p.rotation_line_fit;
  j["T_lf"] = p.translation_line_fit;
  j["R_bu"] = p.rotation_buffer;
  j["T_bu"] = p.translation_buffer;
  j["S_bu"] = p.stationary_buffer;
  j["length_scale_m"] = p.length_scale;
  j["interval_s"] = p.interval_s;
  j["pattern_reference"] = std::string(to_string(p.pattern_reference));
  j["pattern_window_s"] = p.pattern_window_s;
  j["min_pattern_extent"] = p.min_pattern_extent;
  j["min_line_length_m"] = p.min_line_length_m;
  j["min_axis_angle_rad"] = p.min_axis_angle_rad;
  j["min_pattern_s"] = p.min_pattern_s;
  j["min_segment_s"] = p.min_segment_s;
  return j;
}

MocapParams params_from(const json& j, const std::string& source) {
  AGP_DEMAND(j.is_object(), source << ": mocap parameters must be a JSON object");
  MocapParams p;
  for (const auto& [key, value] : j.items()) {
    if (key == "format") {
      AGP_DEMAND(value == kParamsFormat, source << ": 'format' is " << value.dump()
                                                << ", expected \"" << kParamsFormat << "\"");
    } else if (key == "calibration" || key == "comment") {
      // Informational.
    } else if (key == "S_th") {
      p.stationary_threshold = number(value, key, source);
    } else if (key == "R_th") {
      p.rotational_threshold = number(value, key, source);
    } else if (key == "T_th") {
      p.translational_threshold = number(value, key, source);
    } else if (key == "R_lf") {
      p.rotation_line_fit = number(value, key, source);
    } else if (key == "T_lf") {
      p.translation_line_fit = number(value, key, source);
    } else if (key == "R_bu") {
      p.rotation_buffer = integer(value, key, source);
    } else if (key == "T_bu") {
      p.translation_buffer = integer(value, key, source);
    } else if (key == "S_bu") {
      p.stationary_buffer = integer(value, key, source);
    } else if (key == "length_scale_m") {
      p.length_scale = number(value, key, source);
    } else if (key == "interval_s") {
      p.interval_s = number(value, key, source);
    } else if (key == "pattern_reference") {
      AGP_DEMAND(value.is_string(), source << ": 'pattern_reference' must be a string");
      const std::string v = value.get<std::string>();
      if (v == to_string(PatternReference::kSegmentStart)) {
        p.pattern_reference = PatternReference::kSegmentStart;
      } else if (v == to_string(PatternReference::kPreviousFrame)) {
        p.pattern_reference = PatternReference::kPreviousFrame;
      } else {
        AGP_THROW(source << ": 'pattern_reference' is '" << v
                         << "', expected 'segment_start' or 'previous_frame'");
      }
    } else if (key == "pattern_window_s") {
      p.pattern_window_s = number(value, key, source);
    } else if (key == "min_pattern_extent") {
      p.min_pattern_extent = number(value, key, source);
    } else if (key == "min_line_length_m") {
      p.min_line_length_m = number(value, key, source);
    } else if (key == "min_axis_angle_rad") {
      p.min_axis_angle_rad = number(value, key, source);
    } else if (key == "min_pattern_s") {
      p.min_pattern_s = number(value, key, source);
    } else if (key == "min_segment_s") {
      p.min_segment_s = number(value, key, source);
    } else {
      AGP_THROW(source << ": unknown key '" << key << "' in mocap parameters");
    }
  }
  try {
    p.validate();
  } catch (const Error& e) {
    AGP_THROW(source << ": " << e.what());
  }
  return p;
}

json constraint_json(const MotionConstraint& c) {
  json j;
  j["type"] = std::string(to_string(c.type));
  j["along_line"] = c.along_line;
  j["about_axis"] = c.about_axis;
  // "axis"/"point": the rotation axis when the motion is about an axis, else the travel line when
  // it is along a line, else null.
  if (c.about_axis) {
    j["axis"] = vec(c.rotation_axis.direction);
    j["point"] = vec(c.rotation_axis.point);
  } else if (c.along_line) {
    j["axis"] = vec(c.line.direction);
    j["point"] = vec(c.line.point);
  } else {
    j["axis"] = nullptr;
    j["point"] = nullptr;
  }
  if (c.along_line) {
    j["line"] = {{"direction", vec(c.line.direction)}, {"point", vec(c.line.point)}};
  }
  if (c.about_axis) {
    j["rotation_axis"] = {{"direction", vec(c.rotation_axis.direction)},
                          {"point", vec(c.rotation_axis.point)}};
  }
  return j;
}

MotionConstraint constraint_from(const json& j, const std::string& where) {
  AGP_DEMAND(j.is_object(), where << ": a constraint must be an object");
  MotionConstraint c;
  const json& t = member(j, "type", where);
  AGP_DEMAND(t.is_string(), where << ": 'type' must be a string");
  const auto type = motion_type_from_string(t.get<std::string>());
  AGP_DEMAND(type.has_value(), where << ": 'type' is '" << t.get<std::string>()
                                     << "', expected stationary, translation, rotation or free");
  c.type = *type;
  c.along_line = boolean(member(j, "along_line", where), where + ".along_line", where);
  c.about_axis = boolean(member(j, "about_axis", where), where + ".about_axis", where);
  const auto line = [&](const char* key, Line3& out) {
    const json& l = member(j, key, where);
    out.direction =
        vector3(member(l, "direction", where + "." + key), where + "." + key + ".direction", where);
    out.point = vector3(member(l, "point", where + "." + key), where + "." + key + ".point", where);
    AGP_DEMAND(out.direction.norm() > 0.0, where << "." << key << ": zero direction");
    out.direction.normalize();
  };
  if (c.along_line) line("line", c.line);
  if (c.about_axis) line("rotation_axis", c.rotation_axis);
  return c;
}

}  // namespace

std::string mocap_params_to_json(const MocapParams& params, const Calibration* calibration) {
  json j = params_json(params);
  if (calibration != nullptr) {
    json reports = json::array();
    for (const TemplateReport& r : calibration->reports) {
      reports.push_back({{"template", r.name},
                         {"quantity", r.quantity},
                         {"values", r.values},
                         {"median", r.result.median},
                         {"max", r.result.max_value},
                         {"max_inlier", r.result.max_inlier},
                         {"outliers", r.result.outliers},
                         {"longest_outlier_run", r.result.longest_run}});
    }
    j["calibration"] = reports;
  }
  return j.dump(2) + "\n";
}

MocapParams parse_mocap_params_json(std::string_view text, const std::string& source) {
  return params_from(parse(text, source), source);
}

MocapParams load_mocap_params(const std::string& path) {
  return parse_mocap_params_json(read_file(path, "mocap parameter file"), path);
}

std::string segmentation_to_json(const Segmentation& s, const Clip& clip,
                                 const MocapParams& params) {
  json j;
  j["format"] = kSegmentsFormat;
  j["source"] = clip.source;
  j["joint"] = clip.joint;
  j["relative_to"] = clip.reference;
  j["frames"] = s.frames;
  j["fps"] = s.fps;
  j["stride"] = s.stride;
  j["length_unit"] = "m";
  json segments = json::array();
  for (const Segment& g : s.segments) {
    json e = constraint_json(g.constraint);
    e["start"] = g.start;
    e["end"] = g.end;
    segments.push_back(std::move(e));
  }
  j["segments"] = std::move(segments);
  json attractors = json::array();
  for (const Attractor& a : s.attractors) {
    attractors.push_back(
        {{"frame", a.frame},
         {"position", vec(a.p_WE)},
         {"orientation_wxyz", json::array({a.q_WE.w(), a.q_WE.x(), a.q_WE.y(), a.q_WE.z()})},
         {"constraint", constraint_json(a.constraint)}});
  }
  j["attractors"] = std::move(attractors);
  j["params"] = params_json(params);
  return j.dump(2) + "\n";
}

Segmentation parse_segmentation_json(std::string_view text, const std::string& source) {
  const json j = parse(text, source);
  AGP_DEMAND(j.is_object(), source << ": a segmentation must be a JSON object");
  if (j.contains("format")) {
    AGP_DEMAND(j["format"] == kSegmentsFormat, source << ": 'format' is " << j["format"].dump()
                                                      << ", expected \"" << kSegmentsFormat
                                                      << "\"");
  }
  Segmentation s;
  s.frames = integer(member(j, "frames", source), "frames", source);
  s.fps = number(member(j, "fps", source), "fps", source);
  AGP_DEMAND(s.frames >= 2 && s.fps > 0.0, source << ": needs frames >= 2 and fps > 0");
  if (j.contains("stride")) s.stride = integer(j["stride"], "stride", source);
  const json& segs = member(j, "segments", source);
  AGP_DEMAND(segs.is_array() && !segs.empty(), source << ": 'segments' must be a non-empty array");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string where = source + ": segments[" + std::to_string(i) + "]";
    Segment g;
    g.start = integer(member(segs[i], "start", where), "start", where);
    g.end = integer(member(segs[i], "end", where), "end", where);
    AGP_DEMAND(
        0 <= g.start && g.start < g.end && g.end < s.frames,
        where << ": needs 0 <= start < end < frames, got [" << g.start << ", " << g.end << "]");
    AGP_DEMAND(s.segments.empty() || s.segments.back().end == g.start,
               where << ": starts at " << g.start << " but the previous segment ends at "
                     << s.segments.back().end);
    g.constraint = constraint_from(segs[i], where);
    s.segments.push_back(g);
  }
  const json& atts = member(j, "attractors", source);
  AGP_DEMAND(atts.is_array(), source << ": 'attractors' must be an array");
  for (std::size_t i = 0; i < atts.size(); ++i) {
    const std::string where = source + ": attractors[" + std::to_string(i) + "]";
    Attractor a;
    a.frame = integer(member(atts[i], "frame", where), "frame", where);
    AGP_DEMAND(0 <= a.frame && a.frame < s.frames,
               where << ": frame " << a.frame << " outside the clip");
    a.p_WE = vector3(member(atts[i], "position", where), "position", where);
    const json& o = member(atts[i], "orientation_wxyz", where);
    AGP_DEMAND(o.is_array() && o.size() == 4, where << ": 'orientation_wxyz' must be [w, x, y, z]");
    a.q_WE = Quat(number(o[0], "w", where), number(o[1], "x", where), number(o[2], "y", where),
                  number(o[3], "z", where));
    AGP_DEMAND(std::abs(a.q_WE.norm() - 1.0) < 1e-3,
               where << ": orientation is not a unit quaternion");
    a.q_WE.normalize();
    a.constraint = constraint_from(member(atts[i], "constraint", where), where + ".constraint");
    s.attractors.push_back(a);
  }
  return s;
}

Segmentation load_segmentation(const std::string& path) {
  return parse_segmentation_json(read_file(path, "segmentation file"), path);
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  AGP_DEMAND(out, "cannot write '" << path << "'");
  out << text;
  out.close();
  AGP_DEMAND(out, "cannot write '" << path << "'");
}

}  // namespace agp
