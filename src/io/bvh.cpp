#include "agp/io/bvh.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "agp/core/error.hpp"

namespace agp {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Deeper hierarchies than this are not skeletons; the bound keeps a hostile file from growing
// the joint stack without limit.
constexpr std::size_t kMaxJoints = 100000;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) {
      return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// Parses the whole of `s` as a finite double.
bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto result = std::from_chars(s.data(), end, out);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(out);
}

bool parse_int(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto result = std::from_chars(s.data(), end, out);
  return result.ec == std::errc() && result.ptr == end;
}

struct Token {
  std::string_view text;
  int line = 0;
};

// Whitespace-separated tokens with their line numbers; braces are tokens of their own.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  const std::string& source() const { return source_; }
  int line() const { return line_; }
  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  Token next() {
    skip_space();
    Token t;
    t.line = line_;
    if (pos_ >= text_.size()) return t;
    const std::size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '{' &&
             text_[pos_] != '}') {
        ++pos_;
      }
    }
    t.text = text_.substr(start, pos_ - start);
    return t;
  }

  Token expect_any(const char* what) {
    const Token t = next();
    AGP_DEMAND(!t.text.empty(),
               source_ << ":" << t.line << ": unexpected end of file, expected " << what);
    return t;
  }

  void expect(std::string_view keyword) {
    const Token t = expect_any(std::string(keyword).c_str());
    AGP_DEMAND(iequals(t.text, keyword), source_ << ":" << t.line << ": expected '" << keyword
                                                 << "', found '" << t.text << "'");
  }

  double number(const char* what) {
    const Token t = expect_any(what);
    double v = 0.0;
    AGP_DEMAND(parse_double(t.text, v), source_ << ":" << t.line << ": expected " << what
                                                << " (a finite number), found '" << t.text << "'");
    return v;
  }

  // The rest of the current line, trimmed (a joint name may contain spaces).
  Token rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    Token t;
    t.line = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    t.text = trim(text_.substr(start, pos_ - start));
    return t;
  }

  // Everything after the current position (the frame table).
  std::string_view remainder() const { return text_.substr(pos_); }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

bool parse_channel(std::string_view name, BvhChannel& out) {
  static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
      {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
      {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [text, channel] : kNames) {
    if (iequals(name, text)) {
      out = channel;
      return true;
    }
  }
  return false;
}

bool is_position(BvhChannel c) {
  return c == BvhChannel::kXposition || c == BvhChannel::kYposition || c == BvhChannel::kZposition;
}

Vec3 channel_axis(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition:
    case BvhChannel::kXrotation:
      return Vec3::UnitX();
    case BvhChannel::kYposition:
    case BvhChannel::kYrotation:
      return Vec3::UnitY();
    case BvhChannel::kZposition:
    case BvhChannel::kZrotation:
      return Vec3::UnitZ();
  }
  return Vec3::UnitX();
}

// Reads one joint's body after its name: "{ OFFSET .. [CHANNELS ..] (JOINT .. | End Site ..)* }".
// Iterative (explicit stack) so that a deeply nested file cannot overflow the call stack.
void parse_hierarchy(Lexer& lex, BvhMotion& motion) {
  const std::string& src = lex.source();
  std::vector<int> stack;  // open joints
  std::vector<bool> has_offset;
  std::vector<bool> has_channels;
  std::vector<bool> has_children;

  const auto open_joint = [&](std::string name, int line, bool end_site) {
    AGP_DEMAND(!name.empty(), src << ":" << line << ": joint without a name");
    AGP_DEMAND(motion.joints.size() < kMaxJoints,
               src << ":" << line << ": more than " << kMaxJoints << " joints");
    if (motion.find_joint(name) >= 0) {
      AGP_DEMAND(end_site, src << ":" << line << ": duplicate joint name '" << name << "'");
      // Two End Sites under one joint: number the second.
      int n = 2;
      while (motion.find_joint(name + std::to_string(n)) >= 0) ++n;
      name += std::to_string(n);
    }
    BvhJoint j;
    j.name = std::move(name);
    j.parent = stack.empty() ? -1 : stack.back();
    j.first_channel = motion.channel_count;
    j.end_site = end_site;
    if (!stack.empty()) has_children[static_cast<std::size_t>(stack.back())] = true;
    motion.joints.push_back(std::move(j));
    has_offset.push_back(false);
    has_channels.push_back(false);
    has_children.push_back(false);
    stack.push_back(static_cast<int>(motion.joints.size()) - 1);
  };

  const auto read_name = [&](int& line) {
    Token t = lex.rest_of_line();
    line = t.line;
    std::string_view name = t.text;
    bool brace = false;
    if (!name.empty() && name.back() == '{') {  // "JOINT name {" on one line
      name = trim(name.substr(0, name.size() - 1));
      brace = true;
    }
    if (!brace) lex.expect("{");
    return std::string(name);
  };

  Token t = lex.expect_any("HIERARCHY");
  AGP_DEMAND(iequals(t.text, "HIERARCHY"),
             src << ":" << t.line << ": expected 'HIERARCHY', found '" << t.text << "'");
  bool any_root = false;
  while (true) {
    t = lex.next();
    AGP_DEMAND(!t.text.empty(), src << ":" << t.line << ": unexpected end of file, expected "
                                    << (any_root ? "'ROOT' or 'MOTION'" : "'ROOT'"));
    if (stack.empty()) {
      if (iequals(t.text, "MOTION") && any_root) return;
      AGP_DEMAND(iequals(t.text, "ROOT"), src << ":" << t.line << ": expected "
                                              << (any_root ? "'ROOT' or 'MOTION'" : "'ROOT'")
                                              << ", found '" << t.text << "'");
      int line = 0;
      std::string name = read_name(line);
      open_joint(std::move(name), line, false);
      any_root = true;
      continue;
    }
    const std::size_t cur = static_cast<std::size_t>(stack.back());
    const bool end_site = motion.joints[cur].end_site;
    if (iequals(t.text, "OFFSET")) {
      AGP_DEMAND(!has_offset[cur], src << ":" << t.line << ": second OFFSET in joint '"
                                       << motion.joints[cur].name << "'");
      Vec3 offset;
      for (int i = 0; i < 3; ++i) offset[i] = lex.number("an OFFSET coordinate");
      motion.joints[cur].offset = offset;
      has_offset[cur] = true;
    } else if (iequals(t.text, "CHANNELS")) {
      AGP_DEMAND(!end_site, src << ":" << t.line << ": an End Site has no CHANNELS");
      AGP_DEMAND(!has_channels[cur], src << ":" << t.line << ": second CHANNELS in joint '"
                                         << motion.joints[cur].name << "'");
      AGP_DEMAND(!has_children[cur], src << ":" << t.line << ": CHANNELS of joint '"
                                         << motion.joints[cur].name << "' after its children");
      const Token n_tok = lex.expect_any("a channel count");
      long long n = 0;
      AGP_DEMAND(parse_int(n_tok.text, n) && n >= 0 && n <= 6,
                 src << ":" << n_tok.line << ": channel count must be an integer 0..6, found '"
                     << n_tok.text << "'");
      for (long long i = 0; i < n; ++i) {
        const Token c = lex.expect_any("a channel name");
        BvhChannel channel{};
        AGP_DEMAND(parse_channel(c.text, channel),
                   src << ":" << c.line << ": unknown channel '" << c.text
                       << "' (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or "
                          "Zrotation)");
        motion.joints[cur].channels.push_back(channel);
      }
      motion.joints[cur].first_channel = motion.channel_count;
      motion.channel_count += static_cast<int>(n);
      has_channels[cur] = true;
    } else if (iequals(t.text, "JOINT")) {
      AGP_DEMAND(!end_site, src << ":" << t.line << ": an End Site cannot have joints");
      AGP_DEMAND(has_offset[cur], src << ":" << t.line << ": joint '" << motion.joints[cur].name
                                      << "' has no OFFSET before its children");
      int line = 0;
      std::string name = read_name(line);
      open_joint(std::move(name), line, false);
    } else if (iequals(t.text, "End")) {
      AGP_DEMAND(!end_site, src << ":" << t.line << ": an End Site cannot have an End Site");
      lex.expect("Site");
      lex.expect("{");
      open_joint(motion.joints[cur].name + "_end", t.line, true);
    } else if (t.text == "}") {
      AGP_DEMAND(has_offset[cur], src << ":" << t.line << ": joint '" << motion.joints[cur].name
                                      << "' has no OFFSET");
      stack.pop_back();
    } else {
      AGP_THROW(src << ":" << t.line << ": unexpected '" << t.text << "' in joint '"
                    << motion.joints[cur].name
                    << "' (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
    }
  }
}

// "Frames: N" / "Frame Time: dt": returns the value text after the label, case-insensitively.
std::string_view after_label(std::string_view line, std::string_view label) {
  line = trim(line);
  if (line.size() < label.size() || !iequals(line.substr(0, label.size()), label)) return {};
  return trim(line.substr(label.size()));
}

}  // namespace

void BvhOptions::validate() const {
  AGP_DEMAND(std::isfinite(unit_scale) && unit_scale > 0.0,
             "BVH unit_scale (metres per file unit) must be positive, got " << unit_scale);
}

int BvhMotion::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int BvhMotion::joint_index(std::string_view name) const {
  const int i = find_joint(name);
  if (i >= 0) return i;
  std::ostringstream names;
  for (std::size_t k = 0; k < joints.size(); ++k) names << (k ? ", " : "") << joints[k].name;
  AGP_THROW(source << ": no joint named '" << name << "' (joints: " << names.str() << ")");
}

Iso3 BvhMotion::local_pose(int joint, int frame) const {
  AGP_ASSERT(joint >= 0 && static_cast<std::size_t>(joint) < joints.size(), "joint " << joint);
  AGP_ASSERT(frame >= 0 && frame < frame_count, "frame " << frame);
  const BvhJoint& j = joints[static_cast<std::size_t>(joint)];
  Iso3 X = Iso3::Identity();
  X.translation() = j.offset;
  const double* v = values.data() +
                    static_cast<std::size_t>(frame) * static_cast<std::size_t>(channel_count) +
                    static_cast<std::size_t>(j.first_channel);
  for (std::size_t i = 0; i < j.channels.size(); ++i) {
    const BvhChannel c = j.channels[i];
    if (is_position(c)) {
      X.translation() += X.linear() * (channel_axis(c) * v[i]);
    } else {
      X.linear() =
          X.linear() * Eigen::AngleAxisd(v[i] * kDegToRad, channel_axis(c)).toRotationMatrix();
    }
  }
  return X;
}

Iso3 BvhMotion::world_pose(int joint, int frame) const {
  Iso3 X = local_pose(joint, frame);
  for (int p = joints[static_cast<std::size_t>(joint)].parent; p >= 0;
       p = joints[static_cast<std::size_t>(p)].parent) {
    X = local_pose(p, frame) * X;
  }
  return X_WF * X;
}

BvhMotion parse_bvh(std::string_view text, const std::string& source, const BvhOptions& options) {
  options.validate();
  BvhMotion motion;
  motion.source = source;
  Lexer lex(text, source);
  parse_hierarchy(lex, motion);
  AGP_DEMAND(motion.channel_count > 0, source << ": the hierarchy has no channels");

  // MOTION header, line by line.
  std::string_view rest = lex.remainder();
  int line = lex.line();
  const auto next_line = [&](std::string_view& out) {
    if (rest.empty()) return false;
    const std::size_t nl = rest.find('\n');
    out = nl == std::string_view::npos ? rest : rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    return true;
  };
  std::string_view l;
  // The remainder starts just after "MOTION" on its line.
  next_line(l);
  AGP_DEMAND(trim(l).empty(),
             source << ":" << line << ": unexpected '" << trim(l) << "' after MOTION");
  const auto next_nonblank = [&](const char* what) {
    while (true) {
      ++line;
      AGP_DEMAND(next_line(l),
                 source << ":" << line << ": unexpected end of file, expected " << what);
      if (!trim(l).empty()) return;
    }
  };
  next_nonblank("'Frames: N'");
  std::string_view v = after_label(l, "Frames:");
  long long frames = 0;
  AGP_DEMAND(
      !v.empty() && parse_int(v, frames) && frames >= 1,
      source << ":" << line << ": expected 'Frames: N' with N >= 1, found '" << trim(l) << "'");
  next_nonblank("'Frame Time: dt'");
  v = after_label(l, "Frame Time:");
  double dt = 0.0;
  AGP_DEMAND(!v.empty() && parse_double(v, dt) && dt > 0.0,
             source << ":" << line << ": expected 'Frame Time: dt' with dt > 0 seconds, found '"
                    << trim(l) << "'");
  motion.frame_time = dt;

  // The frame table: one line per frame (blank lines are skipped).
  const std::size_t C = static_cast<std::size_t>(motion.channel_count);
  // Reserve from the text size, not from the declared count, which a bad file may inflate.
  motion.values.reserve(std::min(static_cast<std::size_t>(frames) * C, rest.size() / 2 + C));
  long long read = 0;
  std::vector<bool> is_pos(C, false);
  for (const BvhJoint& j : motion.joints) {
    for (std::size_t i = 0; i < j.channels.size(); ++i) {
      is_pos[static_cast<std::size_t>(j.first_channel) + i] = is_position(j.channels[i]);
    }
  }
  while (next_line(l)) {
    ++line;
    std::string_view s = trim(l);
    if (s.empty()) continue;
    AGP_DEMAND(read < frames, source << ":" << line << ": more frame lines than the " << frames
                                     << " declared in 'Frames:'");
    std::size_t col = 0;
    while (!s.empty()) {
      std::size_t e = 0;
      while (e < s.size() && !is_space(s[e])) ++e;
      const std::string_view tok = s.substr(0, e);
      double x = 0.0;
      AGP_DEMAND(col < C, source << ":" << line << ": frame " << read << " has more than " << C
                                 << " values");
      AGP_DEMAND(parse_double(tok, x), source << ":" << line << ": value " << col + 1
                                              << " of frame " << read
                                              << " is not a finite number: '" << tok << "'");
      motion.values.push_back(is_pos[col] ? x * options.unit_scale : x);
      ++col;
      s = trim(s.substr(e));
    }
    AGP_DEMAND(col == C, source << ":" << line << ": frame " << read << " has " << col
                                << " values, expected " << C);
    ++read;
  }
  AGP_DEMAND(read == frames, source << ":" << line << ": 'Frames:' declares " << frames
                                    << " frames but the file has " << read);
  motion.frame_count = static_cast<int>(frames);
  for (BvhJoint& j : motion.joints) j.offset *= options.unit_scale;
  if (options.drop_first_frame) {
    motion.values.erase(motion.values.begin(),
                        motion.values.begin() + static_cast<std::ptrdiff_t>(C));
    motion.frame_count -= 1;
  }
  if (options.z_up) {
    motion.X_WF.linear() = Eigen::AngleAxisd(kDegToRad * 90.0, Vec3::UnitX()).toRotationMatrix();
  }
  return motion;
}

BvhMotion load_bvh(const std::string& path, const BvhOptions& options) {
  std::ifstream in(path, std::ios::binary);
  AGP_DEMAND(in, "cannot open BVH file '" << path << "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  AGP_DEMAND(!in.bad(), "cannot read BVH file '" << path << "'");
  return parse_bvh(buffer.str(), path, options);
}

Clip bvh_clip(const BvhMotion& motion, std::string_view joint, std::string_view relative_to) {
  const int j = motion.joint_index(joint);
  const int r = relative_to.empty() ? -1 : motion.joint_index(relative_to);
  Clip clip;
  clip.fps = 1.0 / motion.frame_time;
  clip.source = motion.source;
  clip.joint = std::string(joint);
  clip.reference = std::string(relative_to);
  const std::size_t n = static_cast<std::size_t>(motion.frame_count);
  clip.time.reserve(n);
  clip.p_WE.reserve(n);
  clip.q_WE.reserve(n);
  Quat previous = Quat::Identity();
  for (int f = 0; f < motion.frame_count; ++f) {
    Iso3 X = motion.world_pose(j, f);
    if (r >= 0) X = motion.world_pose(r, f).inverse(Eigen::Isometry) * X;
    Quat q(X.linear());
    q.normalize();
    // Keep the quaternion sign continuous (q and -q are one rotation) for readable streams.
    if (f > 0 && q.dot(previous) < 0.0) q.coeffs() = -q.coeffs();
    previous = q;
    clip.push_back(f * motion.frame_time, X.translation(), q);
  }
  return clip;
}

}  // namespace agp
