#include "agp/mocap/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/mocap/constraints.hpp"

namespace agp {

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* type_colour(MotionType t) {
  switch (t) {
    case MotionType::kStationary:
      return "#b0b0b0";
    case MotionType::kTranslation:
      return "#7fb2e5";
    case MotionType::kRotation:
      return "#f2b56b";
    case MotionType::kFree:
      return "#e9a3b8";
  }
  return "#ffffff";
}

std::string escape_xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `range`.
double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * mag >= raw) return f * mag;
  }
  return 10.0 * mag;
}

// Robust top of the axis: the 99.5th percentile (tracker glitches would flatten the plot), with
// room above, and never below the threshold line.
double axis_top(std::vector<double> v, double threshold) {
  if (v.empty()) return 1.0;
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(0.995 * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  const double top = std::max(v[i] * 1.15, threshold * 1.5);
  return top > 0.0 && std::isfinite(top) ? top : 1.0;
}

struct Panel {
  double x0, y0, w, h;  // pixels
  double top;           // value at the top edge
};

[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* fmt, ...) {
  char buf[512];
  std::va_list args;
  va_start(args, fmt);
  std::va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  if (n > 0 && static_cast<std::size_t>(n) < sizeof buf) {
    out.append(buf, static_cast<std::size_t>(n));
  } else if (n > 0) {  // long text (a title): format again at full size
    std::string big(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(big.data(), big.size(), fmt, copy);
    big.resize(static_cast<std::size_t>(n));
    out += big;
  }
  va_end(copy);
}

}  // namespace

void PlotSettings::validate() const {
  AGP_DEMAND(width >= 200 && width <= 20000, "plot width must be 200..20000 pixels, got " << width);
  AGP_DEMAND(height >= 200 && height <= 20000,
             "plot height must be 200..20000 pixels, got " << height);
}

std::string speed_plot_svg(const Clip& clip, const Segmentation* segmentation,
                           const MocapParams& params, const PlotSettings& settings) {
  settings.validate();
  const InstantaneousConstraints c = compute_constraints(clip, params);
  const std::size_t m = c.size();
  const double interval = c.stride / clip.fps;  // seconds per constraint
  std::vector<double> linear(m), angular(m);
  for (std::size_t k = 0; k < m; ++k) {
    linear[k] = std::sqrt(c.translational[k]) * params.length_scale / interval * 100.0;  // cm/s
    const double half_sin = std::min(1.0, std::sqrt(c.rotational[k] / 8.0));
    angular[k] = 2.0 * std::asin(half_sin) / interval * 180.0 / kPi;  // deg/s
  }
  const double t_line =
      std::sqrt(params.translational_threshold) * params.length_scale / interval * 100.0;
  const double r_line = 2.0 *
                        std::asin(std::min(1.0, std::sqrt(params.rotational_threshold / 8.0))) /
                        interval * 180.0 / kPi;

  const double W = settings.width, H = settings.height;
  const double left = 75, right = 20, top_margin = 48, bottom = 52, gap = 36;
  const double ph = (H - top_margin - bottom - gap) / 2.0;
  const Panel lin{left, top_margin, W - left - right, ph, axis_top(linear, t_line)};
  const Panel ang{left, top_margin + ph + gap, W - left - right, ph, axis_top(angular, r_line)};
  const double duration = static_cast<double>(clip.size() - 1) / clip.fps;
  const auto x_of_frame = [&](double f) {
    return left + lin.w * (f / std::max(1.0, static_cast<double>(clip.size() - 1)));
  };

  std::string out;
  append(
      out,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n",
      settings.width, settings.height, settings.width, settings.height);
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  std::string title = settings.title;
  if (title.empty()) {
    title = clip.source + (clip.joint.empty() ? "" : " : " + clip.joint) +
            (clip.reference.empty() ? "" : " relative to " + clip.reference);
  }
  append(out, "<text x=\"%g\" y=\"20\" font-size=\"15\" font-weight=\"bold\">%s</text>\n", left,
         escape_xml(title).c_str());
  append(out,
         "<text x=\"%g\" y=\"37\" fill=\"#444\">%zu frames at %.4g fps; speeds over %d-frame "
         "intervals (%.3g s)</text>\n",
         left, clip.size(), clip.fps, c.stride, interval);

  // Legend.
  double lx = W - right - 560;
  for (MotionType t : {MotionType::kStationary, MotionType::kTranslation, MotionType::kRotation,
                       MotionType::kFree}) {
    append(out, "<rect x=\"%g\" y=\"10\" width=\"14\" height=\"14\" fill=\"%s\"/>", lx,
           type_colour(t));
    append(out, "<text x=\"%g\" y=\"22\">%s</text>\n", lx + 18, std::string(to_string(t)).c_str());
    lx += 105;
  }
  append(out,
         "<text x=\"%g\" y=\"40\" fill=\"#444\">L = along a line, A = about an axis, | = "
         "attractor</text>\n",
         W - right - 560);

  for (const Panel* p : {&lin, &ang}) {
    // Segment bands.
    if (segmentation != nullptr) {
      for (const Segment& s : segmentation->segments) {
        const double x0 = x_of_frame(s.start), x1 = x_of_frame(s.end);
        append(out,
               "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\" "
               "fill-opacity=\"0.55\"/>\n",
               x0, p->y0, std::max(0.5, x1 - x0), p->h, type_colour(s.constraint.type));
        if (p == &lin && (s.constraint.along_line || s.constraint.about_axis) && x1 - x0 > 14) {
          const std::string flags = std::string(s.constraint.along_line ? "L" : "") +
                                    (s.constraint.about_axis ? "A" : "");
          append(out,
                 "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" fill=\"#222\">%s</text>\n",
                 0.5 * (x0 + x1), p->y0 + 14, flags.c_str());
        }
      }
    }
    append(out,
           "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#333\"/>\n",
           p->x0, p->y0, p->w, p->h);
    // Value grid and labels.
    const double vstep = nice_step(p->top, 5);
    for (double v = 0.0; v <= p->top + 1e-9; v += vstep) {
      const double y = p->y0 + p->h * (1.0 - v / p->top);
      append(out, "<line x1=\"%g\" y1=\"%.2f\" x2=\"%g\" y2=\"%.2f\" stroke=\"#ddd\"/>", p->x0, y,
             p->x0 + p->w, y);
      append(out, "<text x=\"%g\" y=\"%.2f\" text-anchor=\"end\">%g</text>\n", p->x0 - 5, y + 4, v);
    }
    append(out,
           "<text transform=\"translate(16 %g) rotate(-90)\" text-anchor=\"middle\">%s</text>\n",
           p->y0 + p->h / 2, p == &lin ? "linear speed (cm/s)" : "angular speed (deg/s)");
    // Threshold line.
    const double th = p == &lin ? t_line : r_line;
    const double yth = p->y0 + p->h * (1.0 - std::min(th, p->top) / p->top);
    append(out,
           "<line x1=\"%g\" y1=\"%.2f\" x2=\"%g\" y2=\"%.2f\" stroke=\"#c00\" stroke-dasharray=\"6 "
           "4\"/>",
           p->x0, yth, p->x0 + p->w, yth);
    append(out, "<text x=\"%g\" y=\"%.2f\" text-anchor=\"end\" fill=\"#c00\">%s</text>\n",
           p->x0 + p->w - 4, yth - 4, p == &lin ? "T_th" : "R_th");
    // The curve: constraint k is centred between frames k and k+1. Long clips are reduced to
    // the maximum per pixel column so that no spike disappears.
    const std::vector<double>& v = p == &lin ? linear : angular;
    const std::size_t columns = static_cast<std::size_t>(p->w);
    const std::size_t per = std::max<std::size_t>(1, m / std::max<std::size_t>(1, columns));
    out += "<polyline fill=\"none\" stroke=\"#1f3a93\" stroke-width=\"1.2\" points=\"";
    for (std::size_t k = 0; k < m; k += per) {
      double vmax = 0.0;
      for (std::size_t j = k; j < std::min(m, k + per); ++j) vmax = std::max(vmax, v[j]);
      const double y = p->y0 + p->h * (1.0 - std::min(vmax, p->top) / p->top);
      append(out, "%.2f,%.2f ", x_of_frame(static_cast<double>(k) + 0.5), y);
    }
    out += "\"/>\n";
    // Attractors.
    if (segmentation != nullptr) {
      for (const Attractor& a : segmentation->attractors) {
        const double x = x_of_frame(a.frame);
        append(out,
               "<line x1=\"%.2f\" y1=\"%g\" x2=\"%.2f\" y2=\"%g\" stroke=\"#000\" "
               "stroke-width=\"1\"/>\n",
               x, p->y0, x, p->y0 + p->h);
      }
    }
  }
  // Time axis (seconds, with frame numbers).
  const double tstep = nice_step(duration, 12);
  for (double t = 0.0; t <= duration + 1e-9; t += tstep) {
    const double f = t * clip.fps;
    const double x = x_of_frame(f);
    for (const Panel* p : {&lin, &ang}) {
      append(out, "<line x1=\"%.2f\" y1=\"%g\" x2=\"%.2f\" y2=\"%g\" stroke=\"#333\"/>", x,
             p->y0 + p->h, x, p->y0 + p->h + 4);
    }
    append(out, "<text x=\"%.2f\" y=\"%g\" text-anchor=\"middle\">%g</text>", x,
           ang.y0 + ang.h + 17, t);
    append(out, "<text x=\"%.2f\" y=\"%g\" text-anchor=\"middle\" fill=\"#666\">%.0f</text>\n", x,
           ang.y0 + ang.h + 31, f);
    append(out, "<text x=\"%.2f\" y=\"%g\" text-anchor=\"middle\" fill=\"#666\">%.0f</text>\n", x,
           lin.y0 + lin.h + 15, f);
  }
  append(out, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">time (s); frame in grey</text>\n",
         left + lin.w / 2, H - 6);
  out += "</svg>\n";
  return out;
}

}  // namespace agp
