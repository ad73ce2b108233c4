#include "agp/experience/agp_setting_keys.hpp"

#include <cmath>
#include <exception>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp {
namespace {

struct AgpSettingKey {
  const char* name;
  const char* help;
  double* (*field)(AgpSettings&, TaskDatabaseOptions&);
  bool integer;
};

const AgpSettingKey kAgpSettingKeys[] = {
    {"h1", "task comparison: weight of the init and goal distances (2.3.3)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.comparison.h1; }, false},
    {"h2", "task comparison: weight of the obstacle term, per metre (2.3.3)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.comparison.h2; }, false},
    {"max_distance", "similarity threshold: farther examples are not used (2.3.1)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.comparison.max_distance; }, false},
    {"threshold1", "Gaussian radius past which sampling is uniform (Algorithm 2, line 17)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.planning.threshold1; }, false},
    {"threshold2", "distance at which the next attractor is taken (Algorithm 2, line 22)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.planning.threshold2; }, false},
    {"radius_first", "first Gaussian radius after a failed expansion (INCREASE)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.planning.radius_first; }, false},
    {"radius_factor", "radius growth factor per failed expansion (INCREASE)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.planning.radius_factor; }, false},
    {"line_tolerance", "LineTracking: wrist distance from the fitted line that breaks it (m)",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.extraction.line_tracking.threshold; },
     false},
    {"guided_insert_fraction", "conciseness: guided tasks stored beyond this x max_distance",
     [](AgpSettings& s, TaskDatabaseOptions&) { return &s.conciseness.guided_insert_fraction; },
     false},
    {"obstacle_range", "obstacles farther than this from the hand are not relevant (m)",
     [](AgpSettings&, TaskDatabaseOptions& d) { return &d.frames.range; }, false},
};

}  // namespace

void apply_agp_setting(const std::string& kv, AgpSettings& s, TaskDatabaseOptions& d) {
  const auto eq = kv.find('=');
  AGP_DEMAND(eq != std::string::npos && eq > 0,
             "AGP setting '" << kv << "': expected KEY=VALUE (keys: h1 h2 max_distance ...)");
  const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  AGP_DEMAND(used == text.size() && !text.empty(),
             "AGP setting '" << kv << "': '" << text << "' is not a number");
  if (key == "max_per_frame") {
    AGP_DEMAND(v >= 0 && v == std::floor(v) && v < 1e6,
               "AGP setting max_per_frame must be a whole number >= 0, got " << text);
    d.frames.max_per_frame = static_cast<int>(v);
    return;
  }
  if (key == "min_search_iterations") {
    AGP_DEMAND(v >= 0 && v == std::floor(v) && v < 1e15,
               "AGP setting min_search_iterations must be a whole number >= 0, got " << text);
    s.conciseness.min_search_iterations = static_cast<std::uint64_t>(v);
    return;
  }
  if (key == "connect_when_uniform") {
    AGP_DEMAND(v == 0.0 || v == 1.0, "AGP setting " << key << " must be 0 or 1, got " << text);
    s.planning.connect_when_uniform = v == 1.0;
    return;
  }
  for (const AgpSettingKey& k : kAgpSettingKeys) {
    if (key == k.name) {
      *k.field(s, d) = v;
      return;
    }
  }
  std::ostringstream keys;
  for (const auto& [name, help] : agp_setting_keys()) keys << " " << name;
  AGP_THROW("AGP setting '" << kv << "': unknown key '" << key << "'; known:" << keys.str());
}

std::vector<std::pair<std::string, std::string>> agp_setting_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const AgpSettingKey& k : kAgpSettingKeys) out.emplace_back(k.name, k.help);
  out.emplace_back("max_per_frame", "at most this many relevant obstacles per frame (0: all)");
  out.emplace_back("min_search_iterations",
                   "conciseness: tasks whose search took fewer iterations are not stored");
  out.emplace_back(
      "connect_when_uniform",
      "1: uniform-phase iterations CONNECT the other tree (RRT-Connect), 0: extend only");
  return out;
}

}  // namespace agp
