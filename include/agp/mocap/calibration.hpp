#pragma once
// Parameter computation (thesis 3.3.3) from three template motions of the performer:
//   m1 stationary         -> S_th (and the stationary buffer)
//   m2 rotation-only      -> T_th (its translational values), R_lf and R_bu (its rotation axes)
//   m3 translation-only   -> R_th (its rotational values), T_lf and T_bu (its translation vectors)
// Each threshold is the largest value left once outliers (a shake of the hand, a tracker glitch)
// are rejected around the median; each buffer is the longest run of consecutive outliers.
//
// The thesis's outlier rule: with sigma_m the median and dist_k = (sigma_k - sigma_m)^2, a value
// is an outlier when dist_k > h * dist_min, dist_min the smallest dist_k (k != m). dist_min is
// the gap between the median and its nearest neighbour, which shrinks like 1/n: on a template of a
// few hundred frames the rule keeps only a sliver around the median and the threshold collapses
// to about the median (half the template's own frames would then fail it). The default rule is
// therefore the robust version of the same idea: outlier when sigma_k - sigma_m > h * 1.4826 MAD
// (the median absolute deviation, scaled to a standard deviation for Gaussian data). The thesis's
// rule stays available (OutlierRule::kThesis).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "agp/mocap/clip.hpp"
#include "agp/mocap/params.hpp"

namespace agp {

enum class OutlierRule : std::uint8_t {
  kMedianAbsoluteDeviation,  // sigma_k - sigma_m > h * 1.4826 * MAD (one-sided: large values)
  kThesis,                   // (sigma_k - sigma_m)^2 > h * dist_min (3.3.3, literally)
};

struct OutlierResult {
  std::vector<std::uint8_t> outlier;  // per value: 1 for an outlier
  double median = 0.0;
  double max_inlier = 0.0;  // the threshold the thesis takes
  double max_value = 0.0;   // before rejection
  int outliers = 0;
  int longest_run = 0;  // longest run of consecutive outliers (R_bu, T_bu)
};

// `values` must be non-empty and finite.
OutlierResult reject_outliers(std::span<const double> values, OutlierRule rule, double h);

struct CalibrationSettings {
  OutlierRule rule = OutlierRule::kMedianAbsoluteDeviation;
  // h, the heuristic weight (> 1). For the MAD rule: how many robust standard deviations above
  // the median a value may be. 5 keeps the upper tail of tracker noise (a squared-norm value is
  // skewed) while rejecting shakes that are tens of deviations out.
  double heuristic_weight = 5.0;
  // Thresholds are the largest inlier times this factor (1: the thesis). A margin above one
  // guards thresholds taken from short templates against values just beyond what they showed.
  double margin = 1.0;
  // Buffers are at least this long (seconds, rounded to frames at the template's rate).
  double min_buffer_s = 0.05;
  // The settings the thresholds are computed for (length_scale, interval_s, pattern_reference,
  // min_pattern_extent, min_segment_s are copied into the result).
  MocapParams base;
  void validate() const;
};

struct TemplateReport {
  std::string name;      // "stationary", ...
  std::string quantity;  // what was measured, e.g. "stationary value"
  int values = 0;
  OutlierResult result;
};

struct Calibration {
  MocapParams params;
  std::vector<TemplateReport> reports;  // one per measured quantity, for the user to check
};

// Templates need at least stride + 2 frames each.
Calibration calibrate(const Clip& stationary, const Clip& rotation, const Clip& translation,
                      const CalibrationSettings& settings = {});

}  // namespace agp
