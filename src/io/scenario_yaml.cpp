#include "scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp::io_detail {

namespace {

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string scalar_text(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "null";
  return "nothing";
}

}  // namespace

YNode make_child(const YNode& parent, YAML::Node node, std::string path) {
  YNode c(std::move(node), std::move(path), parent.file_);
  if (c.mark_.is_null()) c.mark_ = parent.mark_;
  return c;
}

YNode::YNode(YAML::Node node, std::string path, std::shared_ptr<const std::string> file)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {
  if (node_.IsDefined()) mark_ = node_.Mark();
}

std::string YNode::where() const {
  std::ostringstream os;
  os << *file_;
  if (!mark_.is_null()) os << ":" << (mark_.line + 1) << ":" << (mark_.column + 1);
  os << ": ";
  if (!path_.empty()) os << "key '" << path_ << "': ";
  return os.str();
}

void YNode::fail(const std::string& message) const {
  AGP_THROW(where() << message);
}

void YNode::require_map() const {
  if (!is_map()) fail("expected a map (key: value pairs), got " + scalar_text(node_));
}
void YNode::require_seq() const {
  if (!is_seq()) fail("expected a sequence, got " + scalar_text(node_));
}
void YNode::require_scalar() const {
  if (!is_scalar()) fail("expected a single value, got " + scalar_text(node_));
}

bool YNode::has(const std::string& key) const {
  if (!is_map()) return false;
  const YAML::Node c = node_[key];
  return c.IsDefined() && !c.IsNull();
}

YNode YNode::child(const std::string& key) const {
  require_map();
  return make_child(*this, node_[key], join_path(path_, key));
}

YNode YNode::required(const std::string& key) const {
  YNode c = child(key);
  if (!c.defined()) fail("missing required key '" + key + "'");
  return c;
}

std::vector<std::string> YNode::keys() const {
  require_map();
  std::vector<std::string> out;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail("map keys must be plain names");
    out.push_back(kv.first.Scalar());
  }
  return out;
}

void YNode::allow_keys(std::initializer_list<std::string_view> allowed) const {
  require_map();
  std::vector<std::string> names(allowed.begin(), allowed.end());
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail("map keys must be plain names");
    const std::string& k = kv.first.Scalar();
    const YNode at_key = make_child(*this, kv.first, join_path(path_, k));
    if (std::find(seen.begin(), seen.end(), k) != seen.end())
      at_key.fail("duplicate key '" + k + "'");
    seen.push_back(k);
    if (std::find(names.begin(), names.end(), k) == names.end()) {
      std::ostringstream os;
      os << "unknown key '" << k << "'";
      const std::string guess = closest_match(k, names);
      if (!guess.empty()) os << " (did you mean '" << guess << "'?)";
      os << "; allowed here:";
      for (const auto& n : names) os << " " << n;
      at_key.fail(os.str());
    }
  }
}

std::string YNode::one_of(std::initializer_list<std::string_view> alternatives) const {
  require_map();
  std::string found;
  for (auto a : alternatives) {
    const std::string k(a);
    if (!has(k)) continue;
    if (!found.empty()) fail("give only one of '" + found + "' and '" + k + "'");
    found = k;
  }
  if (found.empty()) {
    std::ostringstream os;
    os << "expected one of:";
    for (auto a : alternatives) os << " '" << a << "'";
    fail(os.str());
  }
  return found;
}

std::size_t YNode::size() const {
  require_seq();
  return node_.size();
}

YNode YNode::at(std::size_t i) const {
  require_seq();
  return make_child(*this, node_[i], path_ + "[" + std::to_string(i) + "]");
}

std::string YNode::as_string() const {
  require_scalar();
  return node_.Scalar();
}

double YNode::as_double() const {
  require_scalar();
  double v = 0.0;
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + node_.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail("expected a finite number, got '" + node_.Scalar() + "'");
  return v;
}

double YNode::as_double_in(double lo, double hi) const {
  const double v = as_double();
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "], got " << v;
    fail(os.str());
  }
  return v;
}

double YNode::as_positive() const {
  const double v = as_double();
  if (!(v > 0.0)) {
    std::ostringstream os;
    os << "must be positive, got " << v;
    fail(os.str());
  }
  return v;
}

double YNode::as_non_negative() const {
  const double v = as_double();
  if (v < 0.0) {
    std::ostringstream os;
    os << "must be >= 0, got " << v;
    fail(os.str());
  }
  return v;
}

int YNode::as_int() const {
  require_scalar();
  long long v = 0;
  try {
    v = node_.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    fail("integer out of range: " + node_.Scalar());
  return static_cast<int>(v);
}

int YNode::as_int_in(int lo, int hi) const {
  const int v = as_int();
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "must be an integer in [" << lo << ", " << hi << "], got " << v;
    fail(os.str());
  }
  return v;
}

std::uint64_t YNode::as_uint64() const {
  require_scalar();
  const std::string& s = node_.Scalar();
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    fail("expected a non-negative integer, got '" + s + "'");
  std::uint64_t v = 0;
  try {
    v = node_.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail("expected a non-negative integer below 2^64, got '" + s + "'");
  }
  return v;
}

bool YNode::as_bool() const {
  require_scalar();
  bool v = false;
  try {
    v = node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
  return v;
}

std::vector<double> YNode::as_doubles() const {
  const std::size_t n = size();
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = at(i).as_double();
  return out;
}

std::vector<double> YNode::as_doubles(std::size_t n) const {
  require_seq();
  if (node_.size() != n) {
    std::ostringstream os;
    os << "expected " << n << " numbers, got " << node_.size();
    fail(os.str());
  }
  return as_doubles();
}

std::vector<std::string> YNode::as_strings() const {
  const std::size_t n = size();
  std::vector<std::string> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = at(i).as_string();
  return out;
}

Vec3 YNode::as_vec3() const {
  const auto v = as_doubles(3);
  return Vec3(v[0], v[1], v[2]);
}

double YNode::get_double(const std::string& key, double fallback) const {
  return has(key) ? child(key).as_double() : fallback;
}
int YNode::get_int(const std::string& key, int fallback) const {
  return has(key) ? child(key).as_int() : fallback;
}
bool YNode::get_bool(const std::string& key, bool fallback) const {
  return has(key) ? child(key).as_bool() : fallback;
}
std::string YNode::get_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? child(key).as_string() : fallback;
}

YNode load_yaml_file(const std::string& path) {
  auto file = std::make_shared<const std::string>(path);
  std::error_code ec;
  AGP_DEMAND(std::filesystem::is_regular_file(path, ec),
             path << ": cannot open file (missing or not a regular file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    AGP_THROW(path << ": cannot read file");
  } catch (const YAML::Exception& e) {
    AGP_THROW(path << ":" << (e.mark.line + 1) << ":" << (e.mark.column + 1)
                   << ": YAML syntax error: " << e.msg);
  }
  return YNode(root, "", file);
}

YNode parse_yaml_string(const std::string& text, const std::string& source) {
  auto file = std::make_shared<const std::string>(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    AGP_THROW(source << ":" << (e.mark.line + 1) << ":" << (e.mark.column + 1)
                     << ": YAML syntax error: " << e.msg);
  }
  return YNode(root, "", file);
}

std::string resolve_path(const std::string& base_file, const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  const fs::path dir = fs::path(base_file).parent_path();
  return (dir / p).lexically_normal().string();
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close enough to be a typo: at most a third of the word wrong (at least one edit).
  if (best_d <= std::max<std::size_t>(1, word.size() / 3)) return best;
  return {};
}

Quat normalized_quaternion(const YNode& node, double w, double x, double y, double z) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(n > 1e-9) || !std::isfinite(n)) {
    std::ostringstream os;
    os << "quaternion (w, x, y, z) = (" << w << ", " << x << ", " << y << ", " << z
       << ") has zero norm; it is not a rotation";
    node.fail(os.str());
  }
  return Quat(w / n, x / n, y / n, z / n);
}

Quat quat_from_rpy(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

bool parse_rotation(const YNode& node, Quat& out) {
  const bool has_rpy = node.has("rpy");
  const bool has_quat = node.has("quaternion");
  if (has_rpy && has_quat) node.fail("give either 'rpy' or 'quaternion', not both");
  if (has_rpy) {
    const auto v = node.child("rpy").as_doubles(3);
    out = quat_from_rpy(v[0], v[1], v[2]);
    return true;
  }
  if (has_quat) {
    // A map, so that the (w, x, y, z) versus (x, y, z, w) order cannot be confused.
    const YNode q = node.child("quaternion");
    if (q.is_seq())
      q.fail(
          "write the quaternion as a map {w: .., x: .., y: .., z: ..} (a list is ambiguous "
          "between the w-first and w-last conventions)");
    q.allow_keys({"w", "x", "y", "z"});
    out = normalized_quaternion(q, q.required("w").as_double(), q.required("x").as_double(),
                                q.required("y").as_double(), q.required("z").as_double());
    return true;
  }
  return false;
}

Iso3 parse_pose(const YNode& node) {
  node.allow_keys({"position", "rpy", "quaternion"});
  Iso3 X = Iso3::Identity();
  if (node.has("position")) X.translation() = node.child("position").as_vec3();
  Quat q = Quat::Identity();
  if (parse_rotation(node, q)) X.linear() = q.toRotationMatrix();
  return X;
}

}  // namespace agp::io_detail
