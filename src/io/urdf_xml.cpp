#include "urdf_xml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp::io_detail {

const std::string* XmlElement::attribute(std::string_view attribute_name) const {
  for (const auto& a : attributes)
    if (a.name == attribute_name) return &a.value;
  return nullptr;
}

const XmlElement* XmlElement::first_child(std::string_view child_name) const {
  for (const auto& c : children)
    if (c.name == child_name) return &c;
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::children_named(std::string_view child_name) const {
  std::vector<const XmlElement*> out;
  for (const auto& c : children)
    if (c.name == child_name) out.push_back(&c);
  return out;
}

namespace {

constexpr int kMaxDepth = 256;

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : s_(text), source_(source) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < s_.size(); ++i)
      if (s_[i] == '\n') line_starts_.push_back(i + 1);
  }

  XmlElement parse_document() {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
    skip_misc();
    if (at_end() || s_[pos_] != '<') fail(pos_, "expected the root element");
    XmlElement root = parse_element(0);
    skip_misc();
    if (!at_end()) fail(pos_, "content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    AGP_THROW(source_ << ":" << line_of(at) << ": malformed XML: " << what);
  }

  int line_of(std::size_t at) const {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), at);
    return static_cast<int>(it - line_starts_.begin());
  }

  bool at_end() const { return pos_ >= s_.size(); }
  bool starts_with(std::string_view p) const { return s_.substr(pos_, p.size()) == p; }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static bool is_name_char(char c) {
    const auto u = static_cast<unsigned char>(c);
    return std::isalnum(u) || c == '_' || c == ':' || c == '-' || c == '.' || u >= 0x80;
  }

  void skip_space() {
    while (!at_end() && is_space(s_[pos_])) ++pos_;
  }

  // Skips `open ... close`, failing when `close` is missing.
  void skip_past(std::string_view close, const char* what) {
    const std::size_t start = pos_;
    const std::size_t end = s_.find(close, pos_);
    if (end == std::string_view::npos) fail(start, std::string("unterminated ") + what);
    pos_ = end + close.size();
  }

  void skip_doctype() {
    const std::size_t start = pos_;
    int bracket = 0;
    for (; !at_end(); ++pos_) {
      const char c = s_[pos_];
      if (c == '[') ++bracket;
      if (c == ']') --bracket;
      if (c == '>' && bracket <= 0) {
        ++pos_;
        return;
      }
    }
    fail(start, "unterminated DOCTYPE");
  }

  // White space, comments, processing instructions and DOCTYPE outside the root element.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts_with("<?")) {
        skip_past("?>", "processing instruction");
      } else if (starts_with("<!--")) {
        skip_past("-->", "comment");
      } else if (starts_with("<!DOCTYPE")) {
        skip_doctype();
      } else {
        return;
      }
    }
  }

  std::string parse_name() {
    const std::size_t start = pos_;
    while (!at_end() && is_name_char(s_[pos_])) ++pos_;
    if (pos_ == start) fail(start, "expected a name");
    return std::string(s_.substr(start, pos_ - start));
  }

  // Appends the character data s_[from, to) to out, decoding references.
  void decode(std::size_t from, std::size_t to, std::string& out) const {
    for (std::size_t i = from; i < to; ++i) {
      if (s_[i] != '&') {
        out.push_back(s_[i]);
        continue;
      }
      const std::size_t semi = s_.find(';', i);
      if (semi == std::string_view::npos || semi >= to) fail(i, "unterminated character reference");
      const std::string_view ref = s_.substr(i + 1, semi - i - 1);
      if (ref == "lt") {
        out.push_back('<');
      } else if (ref == "gt") {
        out.push_back('>');
      } else if (ref == "amp") {
        out.push_back('&');
      } else if (ref == "quot") {
        out.push_back('"');
      } else if (ref == "apos") {
        out.push_back('\'');
      } else if (ref.size() >= 2 && ref[0] == '#') {
        const bool hex = ref[1] == 'x' || ref[1] == 'X';
        const std::string_view digits = ref.substr(hex ? 2 : 1);
        unsigned long cp = 0;
        const auto r =
            std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
        if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size() ||
            cp == 0 || cp > 0x10FFFF)
          fail(i, "bad numeric character reference '&" + std::string(ref) + ";'");
        encode_utf8(cp, out);
      } else {
        fail(i, "unknown entity '&" + std::string(ref) + ";'");
      }
      i = semi;
    }
  }

  static void encode_utf8(unsigned long cp, std::string& out) {
    if (cp < 0x80) {
      out.push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }

  XmlElement parse_element(int depth) {
    if (depth >= kMaxDepth) fail(pos_, "elements nested deeper than 256 levels");
    XmlElement e;
    const std::size_t start = pos_;
    e.line = line_of(start);
    ++pos_;  // '<'
    e.name = parse_name();
    // Attributes.
    for (;;) {
      const std::size_t before = pos_;
      skip_space();
      if (at_end()) fail(start, "unterminated start tag <" + e.name + ">");
      if (s_[pos_] == '/') {
        if (pos_ + 1 >= s_.size() || s_[pos_ + 1] != '>') fail(pos_, "expected '/>'");
        pos_ += 2;
        return e;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      if (pos_ == before)
        fail(pos_, "expected white space before an attribute in <" + e.name + ">");
      XmlAttribute a;
      a.name = parse_name();
      skip_space();
      if (at_end() || s_[pos_] != '=') fail(pos_, "expected '=' after attribute '" + a.name + "'");
      ++pos_;
      skip_space();
      if (at_end() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail(pos_, "expected a quoted value");
      const char quote = s_[pos_++];
      const std::size_t vend = s_.find(quote, pos_);
      if (vend == std::string_view::npos) fail(pos_, "unterminated attribute value");
      if (s_.substr(pos_, vend - pos_).find('<') != std::string_view::npos)
        fail(pos_, "'<' inside attribute value");
      decode(pos_, vend, a.value);
      pos_ = vend + 1;
      if (e.attribute(a.name) != nullptr)
        fail(start, "attribute '" + a.name + "' repeated in <" + e.name + ">");
      e.attributes.push_back(std::move(a));
    }
    // Content.
    for (;;) {
      if (at_end()) fail(start, "element <" + e.name + "> is not closed");
      if (starts_with("</")) {
        pos_ += 2;
        const std::size_t name_at = pos_;
        const std::string close = parse_name();
        if (close != e.name)
          fail(name_at,
               "</" + close + "> closes <" + e.name + "> opened at line " + std::to_string(e.line));
        skip_space();
        if (at_end() || s_[pos_] != '>') fail(pos_, "expected '>'");
        ++pos_;
        return e;
      }
      if (starts_with("<!--")) {
        skip_past("-->", "comment");
      } else if (starts_with("<![CDATA[")) {
        const std::size_t from = pos_ + 9;
        skip_past("]]>", "CDATA section");
        e.text.append(s_.substr(from, pos_ - 3 - from));
      } else if (starts_with("<?")) {
        skip_past("?>", "processing instruction");
      } else if (s_[pos_] == '<') {
        e.children.push_back(parse_element(depth + 1));
      } else {
        const std::size_t from = pos_;
        while (!at_end() && s_[pos_] != '<') ++pos_;
        decode(from, pos_, e.text);
      }
    }
  }

  std::string_view s_;
  const std::string& source_;
  std::vector<std::size_t> line_starts_;
  std::size_t pos_ = 0;
};

}  // namespace

XmlElement parse_xml(std::string_view text, const std::string& source) {
  Parser p(text, source);
  return p.parse_document();
}

std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  AGP_DEMAND(in.good(), "cannot open " << what << " file '" << path << "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  AGP_DEMAND(!in.bad(), "cannot read " << what << " file '" << path << "'");
  return ss.str();
}

bool parse_finite_double(std::string_view s, double& out) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\n' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\n' || s[e - 1] == '\r'))
    --e;
  if (b == e) return false;
  if (s[b] == '+') ++b;  // from_chars rejects a leading '+', XML number lists may carry one
  const auto r = std::from_chars(s.data() + b, s.data() + e, out);
  return r.ec == std::errc() && r.ptr == s.data() + e && std::isfinite(out);
}

std::string XmlReader::where(const XmlElement& e) const {
  return source_ + ":" + std::to_string(e.line) + ": ";
}

const std::string& XmlReader::required(const XmlElement& e, const char* attr,
                                       const std::string& context) const {
  const std::string* v = e.attribute(attr);
  AGP_DEMAND(v != nullptr,
             where(e) << context << ": <" << e.name << "> has no '" << attr << "' attribute");
  AGP_DEMAND(!v->empty(), where(e) << context << ": <" << e.name << " " << attr << "> is empty");
  return *v;
}

double XmlReader::number(const XmlElement& e, const char* attr, const std::string& context,
                         bool is_required, double fallback) const {
  const std::string* v = e.attribute(attr);
  if (v == nullptr) {
    AGP_DEMAND(!is_required,
               where(e) << context << ": <" << e.name << "> has no '" << attr << "' attribute");
    return fallback;
  }
  double x = 0.0;
  AGP_DEMAND(parse_finite_double(*v, x), where(e) << context << ": <" << e.name << " " << attr
                                                  << "> is not a finite number: '" << *v << "'");
  return x;
}

Vec3 XmlReader::vec3(const XmlElement& e, const char* attr, const std::string& context,
                     const Vec3& fallback) const {
  const std::string* v = e.attribute(attr);
  if (v == nullptr) return fallback;
  std::istringstream ss(*v);
  std::string tok;
  std::vector<std::string> toks;
  while (ss >> tok) toks.push_back(tok);
  AGP_DEMAND(toks.size() == 3, where(e) << context << ": <" << e.name << " " << attr
                                        << "> needs three numbers, got '" << *v << "'");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    AGP_DEMAND(parse_finite_double(toks[static_cast<std::size_t>(i)], out[i]),
               where(e) << context << ": <" << e.name << " " << attr
                        << "> is not three finite numbers: '" << *v << "'");
  }
  return out;
}

Iso3 XmlReader::origin(const XmlElement& e, const std::string& context) const {
  Iso3 X = Iso3::Identity();
  const auto origins = e.children_named("origin");
  if (origins.empty()) return X;
  AGP_DEMAND(origins.size() == 1, where(*origins[1]) << context << ": more than one <origin>");
  const XmlElement& o = *origins[0];
  const Vec3 xyz = vec3(o, "xyz", context, Vec3::Zero());
  const Vec3 rpy = vec3(o, "rpy", context, Vec3::Zero());
  X.linear() =
      (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
          .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

}  // namespace agp::io_detail
