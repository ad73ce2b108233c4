#pragma once
// A small XML reader for URDF and SRDF (private to src/io). urdfdom silently accepts many broken
// models (joint cycles, a link with two parents, lower > upper, zero axes, negative sizes) and
// drops elements it cannot read, so the loaders validate the raw document themselves; this
// reader keeps the line of every element so that errors can point at it. It supports what
// robot description files use: a prolog, comments, DOCTYPE, CDATA, elements, attributes and the
// predefined and numeric character references. Namespaces are kept verbatim in names.

#include <string>
#include <string_view>
#include <vector>

#include "agp/core/types.hpp"

namespace agp::io_detail {

struct XmlAttribute {
  std::string name;
  std::string value;
};

struct XmlElement {
  std::string name;
  int line = 0;
  std::vector<XmlAttribute> attributes;
  std::vector<XmlElement> children;
  std::string text;  // concatenated character data directly inside this element

  const std::string* attribute(std::string_view attribute_name) const;
  const XmlElement* first_child(std::string_view child_name) const;
  std::vector<const XmlElement*> children_named(std::string_view child_name) const;
};

// Parses a whole document; throws agp::Error "SOURCE:LINE: ..." on malformed XML. Nesting deeper
// than 256 elements is rejected rather than risking the stack.
XmlElement parse_xml(std::string_view text, const std::string& source);

// Reads a file into a string; throws agp::Error naming `what` and the path when it cannot.
std::string read_text_file(const std::string& path, const char* what);

// Helpers that read attributes as numbers and report "SOURCE:LINE: CONTEXT: ..." on failure.
class XmlReader {
 public:
  explicit XmlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  // "SOURCE:LINE: " prefix for messages about element `e`.
  std::string where(const XmlElement& e) const;

  // Required string attribute (non-empty).
  const std::string& required(const XmlElement& e, const char* attr,
                              const std::string& context) const;
  // A finite double; `fallback` when the attribute is absent and not required.
  double number(const XmlElement& e, const char* attr, const std::string& context, bool required,
                double fallback = 0.0) const;
  // Three finite doubles separated by white space; `fallback` when absent.
  Vec3 vec3(const XmlElement& e, const char* attr, const std::string& context,
            const Vec3& fallback) const;
  // The pose of an <origin xyz rpy> child of `e` (identity when absent); rpy as in URDF:
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  Iso3 origin(const XmlElement& e, const std::string& context) const;

 private:
  std::string source_;
};

// Parses a finite double from the whole of `s` (leading/trailing white space allowed).
bool parse_finite_double(std::string_view s, double& out);

}  // namespace agp::io_detail
