#pragma once
// Patterned motion (thesis 3.3.2, "merging the transformations"): a rotation about one axis has
// rotation axes d = (r21 - r12, r02 - r20, r10 - r01) on one line; travel along one line has
// translation vectors on one line. The line fitting is LineTracking's (2.3.2), on the shared
// LineFit of agp/core/line_tracking.hpp, run as a stream with the frame buffers R_bu / T_bu: a
// motion ends only when more than the buffer's count of consecutive points leave its line.
//
// Points (PatternReference, params.hpp):
//  - kSegmentStart (default): displacements from the motion's first frame a to frame j. The axes
//    d(a -> j) = 2 sin(angle) * axis lie on a line through the origin (d = 0 at j = a); the
//    translation vectors (p_j - p_a) / L are the points of the path, fitted by a free line.
//  - kPreviousFrame (the thesis's letter): the instantaneous d_k and t_k of the constraints, all
//    parallel for one pattern, i.e. on a line through the origin.
// Each new point joins the sliding window (pattern_window_s) and the line is refitted; when the
// point is farther than the threshold from it, it is inconsistent and is left out of the fit.

#include <cstddef>
#include <vector>

#include "agp/core/line_tracking.hpp"
#include "agp/core/types.hpp"
#include "agp/mocap/clip.hpp"
#include "agp/mocap/constraints.hpp"
#include "agp/mocap/params.hpp"

namespace agp {

enum class PatternKind { kTranslation, kRotation };

// The pattern point of frame j of a motion that started at frame `anchor` (anchor < j).
Vec3 pattern_point(const Clip& clip, const InstantaneousConstraints& constraints,
                   const MocapParams& params, PatternKind kind, int anchor, int j);

// The streaming line fit of one patterned motion, with LineTracking's rule (2.3.2): a new point
// joins the window, the line is refitted, and the line condition is checked for the new point.
class PatternTracker {
 public:
  // through_origin: fit lines through the origin; window: points kept (0: all).
  void configure(bool through_origin, std::size_t window);
  void reset();
  // Distance of x from the line refitted with x in the window (0 while fewer points than
  // define a line). Remembers the refit for commit().
  double try_point(const Vec3& x);
  // Makes the last tried point part of the fit.
  void commit();
  std::size_t count() const { return fit_.count(); }

 private:
  LineFit fit_;
  LineFit trial_fit_;
  std::vector<Vec3> ring_;
  std::size_t window_ = 0;
  std::size_t head_ = 0;
  Vec3 dir_ = Vec3::Zero();
  Vec3 trial_dir_ = Vec3::Zero();
  Vec3 trial_x_ = Vec3::Zero();
};

struct PatternPiece {
  int start = 0;  // frame
  int end = 0;    // frame (the next piece starts here)
  // Long enough to be a pattern: the largest displacement from its first frame (|p_j - p_a|, or
  // |d| = 2 sin(angle) for rotation) reaches min_pattern_extent times the line-fit threshold and
  // min_line_length_m (min_axis_angle_rad), and it lasts min_pattern_s.
  bool established = false;
};

// Splits frames [first, last] into motions that each follow one line, appending them to `out`.
// `tracker` is the workspace.
void track_pattern(const Clip& clip, const InstantaneousConstraints& constraints,
                   const MocapParams& params, PatternKind kind, int first, int last,
                   PatternTracker& tracker, std::vector<PatternPiece>& out);

// For calibration (3.3.3): the distance of each point of frames 1..n-1 of a template from the
// line refitted with it, every point joining the fit (the quantity that track_pattern compares
// with R_lf / T_lf), anchored at frame 0.
std::vector<double> pattern_distances(const Clip& clip, const InstantaneousConstraints& constraints,
                                      const MocapParams& params, PatternKind kind);

// Whether kind's line is a line through the origin under `params`.
bool pattern_through_origin(const MocapParams& params, PatternKind kind);
// Points in the sliding window at `fps` (0: unbounded).
std::size_t pattern_window(const MocapParams& params, double fps);

}  // namespace agp
