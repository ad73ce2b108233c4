#pragma once
// Strict YAML reading shared by the scenario and MoveIt parsers (private to src/io).
//
// A YNode is a yaml-cpp node together with the file it came from and the dotted key path that
// led to it, so every error can say "FILE:LINE:COL: key 'robot.group.first_joint': ...".
// Reading is strict: unknown and duplicate keys are rejected (a typo must not pass silently),
// numbers must be finite, and types must match.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agp/core/types.hpp"

namespace agp::io_detail {

class YNode {
 public:
  YNode(YAML::Node node, std::string path, std::shared_ptr<const std::string> file);
  YNode(const YNode&) = default;
  YNode(YNode&&) = default;
  // yaml-cpp's Node::operator= writes through to the referenced node; never reassign.
  YNode& operator=(const YNode&) = delete;
  YNode& operator=(YNode&&) = delete;

  const YAML::Node& raw() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

  // False for a missing key and for an explicit null (`key: ~` or `key:`).
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsDefined() && node_.IsMap(); }
  bool is_seq() const { return node_.IsDefined() && node_.IsSequence(); }
  bool is_scalar() const { return node_.IsDefined() && node_.IsScalar(); }

  // "FILE:LINE:COL: key 'a.b'" (the position of the nearest node that exists).
  std::string where() const;
  [[noreturn]] void fail(const std::string& message) const;

  // Map access. child() may be undefined; required() fails naming the missing key.
  bool has(const std::string& key) const;
  YNode child(const std::string& key) const;
  YNode required(const std::string& key) const;
  // Checks that this is a map whose keys are all in `allowed` and none repeats; the error for
  // an unknown key suggests the closest allowed one.
  void allow_keys(std::initializer_list<std::string_view> allowed) const;
  std::vector<std::string> keys() const;  // in file order
  // Exactly one of `alternatives` is present; returns it (fails if none or several).
  std::string one_of(std::initializer_list<std::string_view> alternatives) const;

  // Sequence access.
  std::size_t size() const;  // requires a sequence
  YNode at(std::size_t i) const;

  void require_map() const;
  void require_seq() const;
  void require_scalar() const;

  // Scalars. Numbers must be finite.
  std::string as_string() const;
  double as_double() const;
  double as_double_in(double lo, double hi) const;  // lo <= x <= hi
  double as_positive() const;                       // x > 0
  double as_non_negative() const;                   // x >= 0
  int as_int() const;
  int as_int_in(int lo, int hi) const;
  std::uint64_t as_uint64() const;
  bool as_bool() const;
  std::vector<double> as_doubles() const;               // a sequence of finite numbers
  std::vector<double> as_doubles(std::size_t n) const;  // exactly n of them
  std::vector<std::string> as_strings() const;
  Vec3 as_vec3() const;

  // Optional keys with defaults.
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  YAML::Mark mark_ =
      YAML::Mark::null_mark();  // of this node, or of the nearest existing ancestor when undefined
  friend YNode make_child(const YNode& parent, YAML::Node node, std::string path);
};

// Loads a YAML file (errors name the file, and the line for syntax errors).
YNode load_yaml_file(const std::string& path);
// Parses YAML text; `source` names it in errors.
YNode parse_yaml_string(const std::string& text, const std::string& source);

// `relative` resolved against the directory of `base_file` (absolute paths are kept).
std::string resolve_path(const std::string& base_file, const std::string& relative);

// Closest string in `candidates` by edit distance (empty if none is reasonably close).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// Normalises a quaternion read from a file; fails (naming `node`) if it is zero or not finite.
Quat normalized_quaternion(const YNode& node, double w, double x, double y, double z);

// The scenario's pose convention: {position: [x, y, z], rpy: [r, p, y]} or
// {position: [...], quaternion: {w, x, y, z}}; every key optional (identity).
Iso3 parse_pose(const YNode& node);
// The rotation part alone: {rpy: [...]} or {quaternion: {...}}; returns false if neither.
bool parse_rotation(const YNode& node, Quat& out);
// URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Quat quat_from_rpy(double roll, double pitch, double yaw);

}  // namespace agp::io_detail
