#pragma once
// Motion segmentation (thesis 3.3.2 "merging" and 3.3.4): a clip becomes a sequence of segments,
// each with one constraint type (stationary, translation-only, rotation-only, free) and the
// pattern flags "travels along a line" / "rotates about an axis"; an attractor sits at every joint
// between two segments, holding the end-effector pose there and the constraint of the segment
// before it (what the constraint-guided planner of thesis 3.4 consumes).
//
// The stages, each one pass over flat arrays (docs/mocap.md gives the details and the departures
// from the thesis's letter):
//  1. instantaneous constraints and their types (constraints.hpp);
//  2. runs of one type: a run absorbs up to B consecutive constraints of other types (B =
//     stationary_buffer, T_bu, R_bu, max(T_bu, R_bu) for stationary, translation, rotation, free);
//  3. patterned motion inside translation / rotation / free runs (pattern.hpp): the points
//     (translation vectors t, rotation axes d) are tracked by a line as in LineTracking (2.3.2);
//     more than T_bu (R_bu) consecutive points farther than T_lf (R_lf) from it end the motion;
//  4. merging: neighbours of one category are joined unless that would join two different
//     patterned motions, and segments shorter than min_segment_s are absorbed.

#include <cstddef>
#include <optional>
#include <vector>

#include "agp/core/line_tracking.hpp"
#include "agp/core/types.hpp"
#include "agp/mocap/clip.hpp"
#include "agp/mocap/constraints.hpp"
#include "agp/mocap/params.hpp"
#include "agp/mocap/pattern.hpp"

namespace agp {

// The constraint a segment (or an attractor, for the segment before it) carries.
struct MotionConstraint {
  MotionType type = MotionType::kFree;
  bool along_line = false;  // patterned translation: the end effector travels along `line`
  bool about_axis = false;  // patterned rotation: it rotates about `rotation_axis`
  Line3 line;  // travel line in the world (point: centroid of the positions); if along_line
  Line3 rotation_axis;  // rotation axis in the world (point: closest to the start position); if
                        // about_axis
};

struct Segment {
  int start = 0;  // first frame
  int end = 0;    // last frame; equals the next segment's start (the joint between them)
  MotionConstraint constraint;
};

struct Attractor {
  int frame = 0;
  Vec3 p_WE = Vec3::Zero();
  Quat q_WE = Quat::Identity();
  MotionConstraint constraint;  // of the segment that ends here
};

struct Segmentation {
  int frames = 0;
  double fps = 0.0;
  int stride = 1;  // frames per instantaneous constraint
  std::vector<Segment> segments;
  std::vector<Attractor> attractors;  // one per joint between consecutive segments
};

// Reusable workspace: segmenting clip after clip with one Segmenter allocates nothing once its
// arrays have grown to the longest clip.
class Segmenter {
 public:
  explicit Segmenter(const MocapParams& params);
  const MocapParams& params() const { return params_; }
  // The segmentation of `clip` (at least 2 frames). The reference stays valid until the next run.
  const Segmentation& run(const Clip& clip);
  // The instantaneous constraints of the last run.
  const InstantaneousConstraints& constraints() const { return constraints_; }

 private:
  struct Piece {
    int start;  // constraint index
    int end;    // inclusive
    MotionType type;
    bool along_line;
    bool about_axis;
  };
  void type_runs();
  bool patterns_hold(const Clip& clip, bool along_line, bool about_axis, int first, int last);
  void split_patterns(const Clip& clip);
  void merge(const Clip& clip);
  void finish(const Clip& clip);
  int buffer_for(MotionType t) const;

  MocapParams params_;
  PatternTracker tracker_;
  std::vector<PatternPiece> pattern_pieces_;
  InstantaneousConstraints constraints_;
  std::vector<Piece> runs_;
  std::vector<Piece> pieces_;
  std::vector<Piece> scratch_;
  std::vector<int> cuts_;
  std::vector<int> prev_, next_, order_;
  std::vector<unsigned char> alive_;
  Segmentation result_;
};

// One-shot convenience.
Segmentation segment_clip(const Clip& clip, const MocapParams& params);

// The constraint of frames [start, end] fitted afresh: the travel line (total-least-squares line
// of the positions) and the rotation axis (line through the origin fitted to the axes d of the
// displacements from frame `start`, placed through the least-squares centre of rotation).
void fit_constraint_geometry(const Clip& clip, int start, int end, MotionConstraint& c);

}  // namespace agp
