#include "agp/experience/agp_setting_keys.hpp"

#include <cmath>
#include <cstdint>
#include <exception>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp {
namespace {

// kReal: any number (the settings' validate() checks the range); kWhole: a whole number in
// [0, max]; kFlag: 0 or 1.
enum class KeyKind : std::uint8_t { kReal, kWhole, kFlag };

struct AgpSettingKey {
  const char* name;
  const char* help;
  KeyKind kind;
  double max;  // kWhole only
  void (*set)(AgpSettings&, TaskDatabaseOptions&, double);
};

const AgpSettingKey kAgpSettingKeys[] = {
    {"h1", "task comparison: weight of the init and goal distances (2.3.3)", KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.comparison.h1 = v; }},
    {"h2", "task comparison: weight of the obstacle term, per metre (2.3.3)", KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.comparison.h2 = v; }},
    {"max_distance", "similarity threshold: farther examples are not used (2.3.1)", KeyKind::kReal,
     0, [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.comparison.max_distance = v; }},
    {"threshold1", "Gaussian radius past which sampling is uniform (Algorithm 2, line 17)",
     KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.planning.threshold1 = v; }},
    {"threshold2", "distance at which the next attractor is taken (Algorithm 2, line 22)",
     KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.planning.threshold2 = v; }},
    {"radius_first", "first Gaussian radius after a failed expansion (INCREASE)", KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.planning.radius_first = v; }},
    {"radius_factor", "radius growth factor per failed expansion (INCREASE)", KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.planning.radius_factor = v; }},
    {"line_tolerance", "LineTracking: wrist distance from the fitted line that breaks it (m)",
     KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.extraction.line_tracking.threshold = v;
     }},
    {"guided_insert_fraction", "conciseness: guided tasks stored beyond this x max_distance",
     KeyKind::kReal, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.conciseness.guided_insert_fraction = v;
     }},
    {"obstacle_range", "obstacles farther than this from the hand are not relevant (m)",
     KeyKind::kReal, 0, [](AgpSettings&, TaskDatabaseOptions& d, double v) { d.frames.range = v; }},
    {"max_per_frame", "at most this many relevant obstacles per frame (0: all)", KeyKind::kWhole,
     1e6,
     [](AgpSettings&, TaskDatabaseOptions& d, double v) {
       d.frames.max_per_frame = static_cast<int>(v);
     }},
    {"min_search_iterations",
     "conciseness: tasks whose search took fewer iterations are not stored", KeyKind::kWhole, 1e15,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.conciseness.min_search_iterations = static_cast<std::uint64_t>(v);
     }},
    {"unguided_search_iterations",
     "conciseness: guided tasks whose search took at least this many iterations are stored (0: "
     "off)",
     KeyKind::kWhole, 1e15,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.conciseness.unguided_search_iterations = static_cast<std::uint64_t>(v);
     }},
    {"connect_when_uniform",
     "1: uniform-phase iterations are RRT-Connect's (CONNECT, no bridge test), 0: Algorithm 2 "
     "literally",
     KeyKind::kFlag, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.planning.connect_when_uniform = v == 1.0;
     }},
    {"aim_at_other_root",
     "1: past its last attractor a tree aims at the other tree's root, 0: it samples uniformly "
     "at once (Algorithm 2 literally)",
     KeyKind::kFlag, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.planning.after_last =
           v == 1.0 ? AfterLastAttractor::kOtherRoot : AfterLastAttractor::kUniform;
     }},
    {"max_examples", "examples whose attractors guide a query, closest first (1: the thesis's)",
     KeyKind::kWhole, 64,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.max_examples = static_cast<std::size_t>(v);
     }},
    {"skip_blocked",
     "1: a tree gives a blocked attractor up after blocked_uniform_iterations uniform "
     "iterations, 0: Algorithm 2 literally (uniform until it comes within threshold2)",
     KeyKind::kFlag, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) { s.planning.skip_blocked = v == 1.0; }},
    {"blocked_uniform_iterations",
     "skip_blocked: a tree's uniform iterations before it takes its next attractor",
     KeyKind::kWhole, 1e15,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.planning.blocked_uniform_iterations = static_cast<std::uint64_t>(v);
     }},
    {"algorithm2",
     "1: Algorithm 2 exactly as the thesis writes it (skip_blocked=0 max_examples=1 "
     "aim_at_other_root=0 connect_when_uniform=0; keys after it still apply), 0: no change",
     KeyKind::kFlag, 0,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       if (v != 1.0) return;
       s.planning.skip_blocked = false;
       s.max_examples = 1;
       s.planning.after_last = AfterLastAttractor::kUniform;
       s.planning.connect_when_uniform = false;
     }},
    {"recycle_iterations",
     "skip_blocked: uniform iterations of a tree that gave every example up before it takes "
     "them again (doubling; 0: never)",
     KeyKind::kWhole, 1e15,
     [](AgpSettings& s, TaskDatabaseOptions&, double v) {
       s.planning.recycle_iterations = static_cast<std::uint64_t>(v);
     }},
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
  for (const AgpSettingKey& k : kAgpSettingKeys) {
    if (key != k.name) continue;
    if (k.kind == KeyKind::kWhole) {
      AGP_DEMAND(
          v >= 0 && v == std::floor(v) && v <= k.max,
          "AGP setting " << key << " must be a whole number in [0, " << k.max << "], got " << text);
    } else if (k.kind == KeyKind::kFlag) {
      AGP_DEMAND(v == 0.0 || v == 1.0, "AGP setting " << key << " must be 0 or 1, got " << text);
    }
    k.set(s, d, v);
    return;
  }
  std::ostringstream keys;
  for (const AgpSettingKey& k : kAgpSettingKeys) keys << " " << k.name;
  AGP_THROW("AGP setting '" << kv << "': unknown key '" << key << "'; known:" << keys.str());
}

std::vector<std::pair<std::string, std::string>> agp_setting_keys() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const AgpSettingKey& k : kAgpSettingKeys) out.emplace_back(k.name, k.help);
  return out;
}

}  // namespace agp
