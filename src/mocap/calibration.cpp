#include "agp/mocap/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agp/core/error.hpp"
#include "agp/core/line_tracking.hpp"
#include "agp/mocap/constraints.hpp"
#include "agp/mocap/pattern.hpp"

namespace agp {

namespace {

double median_of(std::vector<double> v) {
  const std::size_t mid = (v.size() - 1) / 2;  // the lower middle for an even count
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// A threshold taken as "the largest value" must be strictly above what it was taken from
// (classification tests value < threshold); the next representable double is enough, and a
// floor keeps a noise-free template from giving a zero threshold.
double threshold_from(double max_inlier, double margin) {
  const double t = std::max(max_inlier * margin, 1e-12);
  return std::nextafter(t, 2.0 * t + 1.0);
}

}  // namespace

OutlierResult reject_outliers(std::span<const double> values, OutlierRule rule, double h) {
  AGP_DEMAND(!values.empty(), "outlier rejection needs at least one value");
  AGP_DEMAND(std::isfinite(h) && h > 1.0, "the heuristic weight h must exceed 1, got " << h);
  for (double v : values)
    AGP_DEMAND(std::isfinite(v), "outlier rejection: value " << v << " is not finite");
  OutlierResult r;
  const std::size_t n = values.size();
  r.outlier.assign(n, 0);
  std::vector<double> sorted(values.begin(), values.end());
  r.median = median_of(sorted);
  r.max_value = *std::max_element(values.begin(), values.end());
  if (rule == OutlierRule::kThesis) {
    // dist_min: the smallest squared distance to the median among the other values (the median
    // value itself is skipped once; a zero distance from a tie would make every value an outlier,
    // so ties are skipped too).
    double dist_min = std::numeric_limits<double>::infinity();
    for (double v : values) {
      const double d = (v - r.median) * (v - r.median);
      if (d > 0.0) dist_min = std::min(dist_min, d);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const double d = (values[k] - r.median) * (values[k] - r.median);
      r.outlier[k] = std::isfinite(dist_min) && d > h * dist_min ? 1 : 0;
    }
  } else {
    std::vector<double> dev(n);
    for (std::size_t k = 0; k < n; ++k) dev[k] = std::abs(values[k] - r.median);
    double scale = 1.4826 * median_of(dev);
    if (!(scale > 0.0)) {
      // More than half the values equal the median: use the mean deviation instead.
      double sum = 0.0;
      for (double d : dev) sum += d;
      scale = sum / static_cast<double>(n);
    }
    for (std::size_t k = 0; k < n; ++k) {
      r.outlier[k] = scale > 0.0 && values[k] - r.median > h * scale ? 1 : 0;
    }
  }
  int run = 0;
  r.max_inlier = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    if (r.outlier[k]) {
      ++r.outliers;
      r.longest_run = std::max(r.longest_run, ++run);
    } else {
      run = 0;
      r.max_inlier = std::max(r.max_inlier, values[k]);
    }
  }
  if (!std::isfinite(r.max_inlier)) r.max_inlier = r.median;  // cannot happen: the median is kept
  return r;
}

void CalibrationSettings::validate() const {
  AGP_DEMAND(std::isfinite(heuristic_weight) && heuristic_weight > 1.0,
             "calibration: heuristic weight h must exceed 1, got " << heuristic_weight);
  AGP_DEMAND(std::isfinite(min_buffer_s) && min_buffer_s >= 0.0 && min_buffer_s <= 10.0,
             "calibration: min_buffer_s must be in [0, 10] seconds, got " << min_buffer_s);
  AGP_DEMAND(std::isfinite(margin) && margin >= 1.0 && margin <= 100.0,
             "calibration: margin must be in [1, 100], got " << margin);
  base.validate();
}

namespace {

// Line-fit threshold and buffer from a template: the distance of each pattern point from the line
// of the points before it (what detection compares with R_lf / T_lf), outliers rejected.
TemplateReport line_fit_report(const std::string& name, const Clip& clip,
                               const InstantaneousConstraints& c, PatternKind kind,
                               const CalibrationSettings& s) {
  TemplateReport rep;
  rep.name = name;
  rep.quantity = "distance from the tracked line";
  const std::vector<double> dist = pattern_distances(clip, c, s.base, kind);
  rep.values = static_cast<int>(dist.size());
  rep.result = reject_outliers(dist, s.rule, s.heuristic_weight);
  return rep;
}

TemplateReport value_report(const std::string& name, const std::string& quantity,
                            const std::vector<double>& values, const CalibrationSettings& s) {
  TemplateReport rep;
  rep.name = name;
  rep.quantity = quantity;
  rep.values = static_cast<int>(values.size());
  rep.result = reject_outliers(values, s.rule, s.heuristic_weight);
  return rep;
}

void check_template(const Clip& clip, const char* name, const MocapParams& base) {
  clip.validate();
  const int need = base.stride(clip.fps) + 2;
  AGP_DEMAND(static_cast<int>(clip.size()) >= need,
             "the " << name << " template (" << clip.source << ") has " << clip.size()
                    << " frames; at least " << need << " are needed at " << clip.fps << " fps");
}

}  // namespace

Calibration calibrate(const Clip& stationary, const Clip& rotation, const Clip& translation,
                      const CalibrationSettings& settings) {
  settings.validate();
  check_template(stationary, "stationary", settings.base);
  check_template(rotation, "rotation", settings.base);
  check_template(translation, "translation", settings.base);
  Calibration cal;
  MocapParams& p = cal.params;
  p = settings.base;
  const InstantaneousConstraints c1 = compute_constraints(stationary, settings.base);
  const InstantaneousConstraints c2 = compute_constraints(rotation, settings.base);
  const InstantaneousConstraints c3 = compute_constraints(translation, settings.base);

  cal.reports.push_back(value_report("stationary", "stationary value", c1.stationary, settings));
  cal.reports.push_back(
      value_report("rotation", "translational value", c2.translational, settings));
  cal.reports.push_back(value_report("translation", "rotational value", c3.rotational, settings));
  cal.reports.push_back(
      line_fit_report("rotation", rotation, c2, PatternKind::kRotation, settings));
  cal.reports.push_back(
      line_fit_report("translation", translation, c3, PatternKind::kTranslation, settings));

  // Buffers: the longest run of outliers, but at least min_buffer_s of frames (a template free
  // of outliers would otherwise give a buffer of zero, and one aberrant frame would split a
  // motion, which the buffers are there to prevent).
  const auto buffer = [&](const TemplateReport& r, const Clip& clip) {
    const int floor = static_cast<int>(std::lround(settings.min_buffer_s * clip.fps));
    return std::max(r.result.longest_run, floor);
  };
  p.stationary_threshold = threshold_from(cal.reports[0].result.max_inlier, settings.margin);
  p.stationary_buffer = buffer(cal.reports[0], stationary);
  p.translational_threshold = threshold_from(cal.reports[1].result.max_inlier, settings.margin);
  p.rotational_threshold = threshold_from(cal.reports[2].result.max_inlier, settings.margin);
  p.rotation_line_fit = threshold_from(cal.reports[3].result.max_inlier, settings.margin);
  p.rotation_buffer = buffer(cal.reports[3], rotation);
  p.translation_line_fit = threshold_from(cal.reports[4].result.max_inlier, settings.margin);
  p.translation_buffer = buffer(cal.reports[4], translation);
  p.validate();
  return cal;
}

}  // namespace agp
