#include "agp/io/pose_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "agp/core/error.hpp"

namespace agp {

namespace {

constexpr std::array<std::string_view, 8> kColumns = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto result = std::from_chars(s.data(), end, out);
  return !s.empty() && result.ec == std::errc() && result.ptr == end && std::isfinite(out);
}

}  // namespace

Clip parse_pose_csv(std::string_view text, const std::string& source) {
  Clip clip;
  clip.source = source;
  int line_no = 0;
  bool header = false;
  std::vector<int> lines;  // line of each frame, for the sampling check's message
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = nl == std::string_view::npos ? text : text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    std::array<std::string_view, 8> fields;
    std::size_t count = 0;
    while (true) {
      const std::size_t comma = line.find(',');
      const std::string_view field = comma == std::string_view::npos ? line : line.substr(0, comma);
      AGP_DEMAND(count < fields.size(), source << ":" << line_no << ": more than 8 fields");
      fields[count++] = trim(field);
      if (comma == std::string_view::npos) break;
      line = line.substr(comma + 1);
    }
    if (!header) {
      bool ok = count == kColumns.size();
      for (std::size_t i = 0; ok && i < count; ++i) ok = fields[i] == kColumns[i];
      AGP_DEMAND(ok, source << ":" << line_no << ": expected the header 't,x,y,z,qw,qx,qy,qz'");
      header = true;
      continue;
    }
    AGP_DEMAND(count == kColumns.size(), source << ":" << line_no << ": " << count
                                                << " fields, expected 8 (t,x,y,z,qw,qx,qy,qz)");
    double v[8];
    for (std::size_t i = 0; i < 8; ++i) {
      AGP_DEMAND(parse_double(fields[i], v[i]),
                 source << ":" << line_no << ": field '" << kColumns[i]
                        << "' is not a finite number: '" << fields[i] << "'");
    }
    Quat q(v[4], v[5], v[6], v[7]);
    const double norm = q.norm();
    AGP_DEMAND(std::abs(norm - 1.0) <= 1e-3, source << ":" << line_no
                                                    << ": quaternion (qw,qx,qy,qz) has norm "
                                                    << norm << ", expected a unit quaternion");
    q.coeffs() /= norm;
    if (!clip.time.empty()) {
      AGP_DEMAND(v[0] > clip.time.back(), source << ":" << line_no << ": time " << v[0]
                                                 << " does not increase (previous "
                                                 << clip.time.back() << ")");
    }
    clip.push_back(v[0], Vec3(v[1], v[2], v[3]), q);
    lines.push_back(line_no);
  }
  AGP_DEMAND(header, source << ": empty file, expected the header 't,x,y,z,qw,qx,qy,qz'");
  AGP_DEMAND(clip.size() >= 2, source << ": " << clip.size() << " frames, need at least 2");
  std::vector<double> dt(clip.size() - 1);
  for (std::size_t k = 0; k + 1 < clip.size(); ++k) dt[k] = clip.time[k + 1] - clip.time[k];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < dt.size(); ++k) {
    AGP_DEMAND(dt[k] >= 0.5 * median && dt[k] <= 1.5 * median,
               source << ":" << lines[k + 1] << ": sampling interval " << dt[k]
                      << " s is outside 50% of the median " << median
                      << " s (the stream must be uniformly sampled)");
  }
  clip.fps = static_cast<double>(clip.size() - 1) / (clip.time.back() - clip.time.front());
  return clip;
}

Clip load_pose_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  AGP_DEMAND(in, "cannot open pose CSV file '" << path << "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_pose_csv(buffer.str(), path);
}

std::string format_pose_csv(const Clip& clip) {
  std::string out = "t,x,y,z,qw,qx,qy,qz\n";
  char buf[256];
  for (std::size_t k = 0; k < clip.size(); ++k) {
    const Vec3& p = clip.p_WE[k];
    const Quat& q = clip.q_WE[k];
    // %.9g keeps micrometres and 1e-9 quaternion components: below any tracker's noise.
    const int n = std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                                clip.time[k], p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

void save_pose_csv(const std::string& path, const Clip& clip) {
  std::ofstream out(path, std::ios::binary);
  AGP_DEMAND(out, "cannot write pose CSV file '" << path << "'");
  out << format_pose_csv(clip);
  AGP_DEMAND(out, "cannot write pose CSV file '" << path << "'");
}

}  // namespace agp
