#include "agp/mocap/pattern.hpp"

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

Vec3 pattern_point(const Clip& clip, const InstantaneousConstraints& c, const MocapParams& params,
                   PatternKind kind, int anchor, int j) {
  if (params.pattern_reference == PatternReference::kPreviousFrame) {
    // Instantaneous: the constraint of the pair (j-1, j).
    const std::size_t k = static_cast<std::size_t>(j - 1);
    return kind == PatternKind::kTranslation ? c.translation[k] : c.axis[k];
  }
  const std::size_t a = static_cast<std::size_t>(anchor), b = static_cast<std::size_t>(j);
  const Displacement d = displacement(clip.p_WE[a], clip.q_WE[a], clip.p_WE[b], clip.q_WE[b],
                                      1.0 / params.length_scale);
  return kind == PatternKind::kTranslation ? d.translation : d.axis;
}

bool pattern_through_origin(const MocapParams& params, PatternKind kind) {
  return kind == PatternKind::kRotation ||
         params.pattern_reference == PatternReference::kPreviousFrame;
}

std::size_t pattern_window(const MocapParams& params, double fps) {
  if (!(params.pattern_window_s > 0.0)) return 0;
  return static_cast<std::size_t>(std::max(3.0, std::round(params.pattern_window_s * fps)));
}

void PatternTracker::configure(bool through_origin, std::size_t window) {
  fit_ = LineFit(through_origin);
  window_ = window;
  if (ring_.size() < window) ring_.resize(window);
  reset();
}

void PatternTracker::reset() {
  fit_.clear();
  dir_.setZero();
  head_ = 0;
}

double PatternTracker::try_point(const Vec3& x) {
  trial_fit_ = fit_;
  if (window_ > 0 && trial_fit_.count() == window_) trial_fit_.remove(ring_[head_]);
  trial_fit_.add(x);
  trial_dir_ = dir_;
  trial_x_ = x;
  const Line3 line = trial_fit_.track(trial_dir_);
  const std::size_t seed = fit_.through_origin() ? 1 : 2;
  return trial_fit_.count() <= seed ? 0.0 : line.distance(x);
}

void PatternTracker::commit() {
  fit_ = trial_fit_;
  dir_ = trial_dir_;
  if (window_ > 0) {
    ring_[head_] = trial_x_;
    head_ = (head_ + 1) % window_;
  }
}

namespace {

// How far frame j got from the motion's first frame a: |p_j - p_a| / L, or |d(a -> j)|.
double reach(const Clip& clip, const MocapParams& params, PatternKind kind, int a, int j) {
  const std::size_t ua = static_cast<std::size_t>(a), uj = static_cast<std::size_t>(j);
  if (kind == PatternKind::kTranslation) {
    return (clip.p_WE[uj] - clip.p_WE[ua]).norm() / params.length_scale;
  }
  const Quat q = clip.q_WE[uj] * clip.q_WE[ua].conjugate();
  return (4.0 * q.w() * q.vec()).norm();
}

// The first inconsistent frame is where a point first strayed beyond the threshold, a few
// frames after the path actually turned when the new motion starts slowly. The corner is the
// point farthest from the chord that joins the path some frames before and after it (the split
// point of Douglas-Peucker), searched back from the first inconsistent frame.
int refine_corner(const Clip& clip, const InstantaneousConstraints& c, const MocapParams& params,
                  PatternKind kind, int anchor, int first_bad, int last) {
  if (params.pattern_reference != PatternReference::kSegmentStart) return first_bad;
  const int reach_back = c.stride + (kind == PatternKind::kTranslation ? params.translation_buffer
                                                                       : params.rotation_buffer);
  const int lo = std::max(anchor + 1, first_bad - reach_back);
  if (lo >= first_bad) return first_bad;
  const int before = std::max(anchor, first_bad - 2 * reach_back);
  const int after = std::min(last, first_bad + reach_back);
  const Vec3 a =
      before == anchor ? Vec3::Zero() : pattern_point(clip, c, params, kind, anchor, before);
  const Vec3 b = pattern_point(clip, c, params, kind, anchor, after);
  const Vec3 chord = b - a;
  const double len = chord.norm();
  if (!(len > 0.0)) return first_bad;
  const Vec3 u = chord / len;
  int best = first_bad;
  double best_d = -1.0;
  for (int j = lo; j <= first_bad; ++j) {
    const Vec3 v = pattern_point(clip, c, params, kind, anchor, j) - a;
    const double d = (v - v.dot(u) * u).norm();
    if (d > best_d) {
      best_d = d;
      best = j;
    }
  }
  return best;
}

}  // namespace

void track_pattern(const Clip& clip, const InstantaneousConstraints& c, const MocapParams& params,
                   PatternKind kind, int first, int last, PatternTracker& tracker,
                   std::vector<PatternPiece>& out) {
  AGP_ASSERT(0 <= first && first <= last && static_cast<std::size_t>(last) < clip.size(),
             "frames " << first << ".." << last << " of " << clip.size());
  const bool translation = kind == PatternKind::kTranslation;
  const double threshold = translation ? params.translation_line_fit : params.rotation_line_fit;
  const int buffer = translation ? params.translation_buffer : params.rotation_buffer;
  const double needed = std::max(
      params.min_pattern_extent * threshold,
      translation ? params.min_line_length_m / params.length_scale
                  : 2.0 * std::sin(std::min(params.min_axis_angle_rad, 1.5707963267948966)));
  const int min_frames = static_cast<int>(std::lround(params.min_pattern_s * clip.fps));
  const bool anchored = params.pattern_reference == PatternReference::kSegmentStart;
  tracker.configure(pattern_through_origin(params, kind), pattern_window(params, clip.fps));
  int anchor = first;
  int buf_start = 0;
  int buf_len = 0;
  double extent = 0.0;
  const auto established = [&](int start, int end) {
    return extent >= needed && end - start >= min_frames;
  };
  const auto restart = [&](int a) {
    anchor = a;
    tracker.reset();
    extent = 0.0;
    buf_len = 0;
    // Anchored, the first frame is the motion's point 0.
    if (anchored) {
      tracker.try_point(Vec3::Zero());
      tracker.commit();
    }
  };
  restart(first);
  for (int j = first + 1; j <= last; ++j) {
    const Vec3 x = pattern_point(clip, c, params, kind, anchor, j);
    if (tracker.try_point(x) <= threshold) {
      tracker.commit();
      extent = std::max(extent, reach(clip, params, kind, anchor, j));
      buf_len = 0;
      continue;
    }
    if (buf_len == 0) buf_start = j;
    if (++buf_len <= buffer) continue;
    // The motion ended at the first inconsistent frame (refined to the corner); the next one
    // starts there, and the frames after it are examined again against the new motion.
    const int corner = refine_corner(clip, c, params, kind, anchor, buf_start, last);
    out.push_back({anchor, corner, established(anchor, corner)});
    restart(corner);
    j = anchor;
  }
  out.push_back({anchor, last, established(anchor, last)});
}

std::vector<double> pattern_distances(const Clip& clip, const InstantaneousConstraints& c,
                                      const MocapParams& params, PatternKind kind) {
  AGP_DEMAND(clip.size() >= 2, clip.source << ": " << clip.size() << " frames, need at least 2");
  PatternTracker tracker;
  tracker.configure(pattern_through_origin(params, kind), pattern_window(params, clip.fps));
  if (params.pattern_reference == PatternReference::kSegmentStart) {
    tracker.try_point(Vec3::Zero());
    tracker.commit();
  }
  std::vector<double> d;
  d.reserve(clip.size() - 1);
  for (int j = 1; j < static_cast<int>(clip.size()); ++j) {
    d.push_back(tracker.try_point(pattern_point(clip, c, params, kind, 0, j)));
    tracker.commit();
  }
  return d;
}

}  // namespace agp
