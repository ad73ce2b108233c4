#include "agp/mocap/segmentation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace {

// How many of (rotating, translating) two types disagree on.
int type_distance(MotionType a, MotionType b) {
  const auto rot = [](MotionType t) {
    return t == MotionType::kRotation || t == MotionType::kFree;
  };
  const auto trans = [](MotionType t) {
    return t == MotionType::kTranslation || t == MotionType::kFree;
  };
  return (rot(a) != rot(b) ? 1 : 0) + (trans(a) != trans(b) ? 1 : 0);
}

}  // namespace

Segmenter::Segmenter(const MocapParams& params) : params_(params) {
  params_.validate();
}

int Segmenter::buffer_for(MotionType t) const {
  switch (t) {
    case MotionType::kStationary:
      return params_.stationary_buffer;
    case MotionType::kTranslation:
      return params_.translation_buffer;
    case MotionType::kRotation:
      return params_.rotation_buffer;
    case MotionType::kFree:
      return std::max(params_.translation_buffer, params_.rotation_buffer);
  }
  return 0;
}

// Stage 2: runs of one type. A run absorbs up to buffer_for(type) consecutive constraints of other
// types (the thesis's frame buffer, 3.3.2); one more starts a new run at the first of them, of
// the type most of the buffered constraints have (ties to the latest).
void Segmenter::type_runs() {
  const std::vector<MotionType>& type = constraints_.type;
  const int m = static_cast<int>(type.size());
  runs_.clear();
  MotionType cur = type[0];
  int start = 0;
  int buf_start = 0;
  int buf_len = 0;
  int counts[4] = {0, 0, 0, 0};
  for (int k = 1; k < m; ++k) {
    const MotionType t = type[static_cast<std::size_t>(k)];
    if (t == cur) {
      buf_len = 0;
      std::fill(std::begin(counts), std::end(counts), 0);
      continue;
    }
    if (buf_len == 0) buf_start = k;
    ++buf_len;
    ++counts[static_cast<int>(t)];
    if (buf_len <= buffer_for(cur)) continue;
    MotionType next = t;
    for (int i = 0; i < 4; ++i) {
      if (counts[i] > counts[static_cast<int>(next)]) next = static_cast<MotionType>(i);
    }
    // Buffered constraints before the first one of the new type are transition (e.g. the hand
    // stops translating a moment before it stops rotating): they stay with the run they are more
    // like, the moving one on a tie.
    int first_new = buf_start;
    while (type[static_cast<std::size_t>(first_new)] != next) ++first_new;
    int prefer_old = 0;
    for (int j = buf_start; j < first_new; ++j) {
      const MotionType tj = type[static_cast<std::size_t>(j)];
      prefer_old += type_distance(tj, cur) < type_distance(tj, next)   ? 1
                    : type_distance(tj, cur) > type_distance(tj, next) ? -1
                                                                       : 0;
    }
    const bool old_moves = cur != MotionType::kStationary,
               new_moves = next != MotionType::kStationary;
    const bool to_old = prefer_old > 0 || (prefer_old == 0 && old_moves && !new_moves);
    const int boundary = to_old ? first_new : buf_start;
    runs_.push_back({start, boundary - 1, cur, false, false});
    cur = next;
    start = boundary;
    // The buffered constraints that disagree with the new type start the new run's buffer.
    buf_len = 0;
    std::fill(std::begin(counts), std::end(counts), 0);
    for (int j = start; j <= k; ++j) {
      const MotionType tj = type[static_cast<std::size_t>(j)];
      if (tj == cur) {
        buf_len = 0;
        std::fill(std::begin(counts), std::end(counts), 0);
      } else {
        if (buf_len == 0) buf_start = j;
        ++buf_len;
        ++counts[static_cast<int>(tj)];
      }
    }
  }
  runs_.push_back({start, m - 1, cur, false, false});
  // Each boundary moves to the split that best agrees with the types around it (most
  // constraints of the run before on its side, of the run after on the other), within the
  // buffers' reach: a stray constraint of the old type just after a transition would otherwise
  // have pushed the boundary later.
  for (std::size_t i = 0; i + 1 < runs_.size(); ++i) {
    Piece& a = runs_[i];
    Piece& b = runs_[i + 1];
    const int reach = std::max(buffer_for(a.type), buffer_for(b.type)) + constraints_.stride;
    const int lo = std::max(a.start + 1, b.start - reach);
    const int hi = std::min(b.end, b.start + reach);
    // score(c) = #(type == A in [lo, c)) + #(type == B in [c, hi]); computed incrementally.
    int score = 0;
    for (int k = lo; k <= hi; ++k) score += type[static_cast<std::size_t>(k)] == b.type ? 1 : 0;
    int best = b.start, best_score = -1;
    for (int split = lo; split <= hi; ++split) {
      const bool better =
          score > best_score ||
          (score == best_score && std::abs(split - b.start) < std::abs(best - b.start));
      if (better) {
        best_score = score;
        best = split;
      }
      const MotionType t = type[static_cast<std::size_t>(split)];
      score += (t == a.type ? 1 : 0) - (t == b.type ? 1 : 0);
    }
    a.end = best - 1;
    b.start = best;
  }
}

// Stage 3: patterned motion inside each run. Stationary runs pass through. In the others each
// applicable pattern (translation for translation-only and free runs, rotation for rotation-only
// and free runs; figure 3.1) is tracked; established pattern pieces become segments of their
// own, and the stretches between them stay unpatterned.
void Segmenter::split_patterns(const Clip& clip) {
  pieces_.clear();
  for (const Piece& run : runs_) {
    if (run.type == MotionType::kStationary) {
      pieces_.push_back(run);
      continue;
    }
    // Frames of the run: constraint k joins frames k and k+1.
    const int f0 = run.start, f1 = run.end + 1;
    const bool want_t = run.type == MotionType::kTranslation || run.type == MotionType::kFree;
    const bool want_r = run.type == MotionType::kRotation || run.type == MotionType::kFree;
    // Cut frames: ends of established pieces. scratch_ holds established pieces as
    // (start, end, along_line, about_axis) in frames.
    scratch_.clear();
    if (want_t) {
      pattern_pieces_.clear();
      track_pattern(clip, constraints_, params_, PatternKind::kTranslation, f0, f1, tracker_,
                    pattern_pieces_);
      for (const PatternPiece& p : pattern_pieces_) {
        if (p.established) scratch_.push_back({p.start, p.end, run.type, true, false});
      }
    }
    if (want_r) {
      pattern_pieces_.clear();
      track_pattern(clip, constraints_, params_, PatternKind::kRotation, f0, f1, tracker_,
                    pattern_pieces_);
      for (const PatternPiece& p : pattern_pieces_) {
        if (p.established) scratch_.push_back({p.start, p.end, run.type, false, true});
      }
    }
    cuts_.clear();
    cuts_.push_back(f0);
    cuts_.push_back(f1);
    for (const Piece& p : scratch_) {
      cuts_.push_back(p.start);
      cuts_.push_back(p.end);
    }
    std::sort(cuts_.begin(), cuts_.end());
    cuts_.erase(std::unique(cuts_.begin(), cuts_.end()), cuts_.end());
    for (std::size_t i = 0; i + 1 < cuts_.size(); ++i) {
      const int a = cuts_[i], b = cuts_[i + 1];
      bool line = false, axis = false;
      for (const Piece& p : scratch_) {
        if (p.start <= a && b <= p.end) {
          line = line || p.along_line;
          axis = axis || p.about_axis;
        }
      }
      // Back to constraint indices: frames [a, b] are constraints [a, b-1].
      Piece piece{a, b - 1, run.type, line, axis};
      if (!pieces_.empty()) {
        Piece& prev = pieces_.back();
        // Consecutive unpatterned stretches of one run are one motion.
        if (prev.type == piece.type && !prev.along_line && !prev.about_axis && !line && !axis &&
            prev.end + 1 == piece.start) {
          prev.end = piece.end;
          continue;
        }
      }
      pieces_.push_back(piece);
    }
  }
}

// True when frames [first, last] follow the flagged patterns as one established motion.
bool Segmenter::patterns_hold(const Clip& clip, bool along_line, bool about_axis, int first,
                              int last) {
  const auto one_motion = [&](PatternKind kind) {
    pattern_pieces_.clear();
    track_pattern(clip, constraints_, params_, kind, first, last, tracker_, pattern_pieces_);
    return pattern_pieces_.size() == 1 && pattern_pieces_[0].established;
  };
  if (along_line && !one_motion(PatternKind::kTranslation)) return false;
  if (about_axis && !one_motion(PatternKind::kRotation)) return false;
  return true;
}

// Stage 4 (thesis 3.3.2, "merging the constraints"): neighbours of one category are joined when
// that keeps their patterns, and segments shorter than min_segment_s are absorbed.
void Segmenter::merge(const Clip& clip) {
  const int min_len = std::max(1, static_cast<int>(std::lround(params_.min_segment_s * clip.fps)));
  const auto length = [](const Piece& p) { return p.end - p.start + 1; };
  const auto try_join = [&](const Piece& a, const Piece& b, Piece& out) {
    if (a.type != b.type) return false;
    if (a.along_line != b.along_line || a.about_axis != b.about_axis) return false;
    if ((a.along_line || a.about_axis) &&
        !patterns_hold(clip, a.along_line, a.about_axis, a.start, b.end + 1)) {
      return false;
    }
    out = {a.start, b.end, a.type, a.along_line, a.about_axis};
    return true;
  };
  const auto join_neighbours = [&] {
    scratch_.clear();
    for (const Piece& p : pieces_) {
      Piece joined{};
      if (!scratch_.empty() && try_join(scratch_.back(), p, joined)) {
        scratch_.back() = joined;
      } else {
        scratch_.push_back(p);
      }
    }
    pieces_.swap(scratch_);
  };
  join_neighbours();
  // Absorb short segments, shortest first. Absorbing only lengthens segments, so the order of
  // the initial lengths stays valid; a segment that has grown past min_len is left alone.
  const std::size_t n = pieces_.size();
  prev_.resize(n);
  next_.resize(n);
  alive_.assign(n, 1);
  order_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    prev_[i] = static_cast<int>(i) - 1;
    next_[i] = i + 1 < n ? static_cast<int>(i) + 1 : -1;
    if (length(pieces_[i]) < min_len) order_.push_back(static_cast<int>(i));
  }
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
    return length(pieces_[static_cast<std::size_t>(a)]) <
           length(pieces_[static_cast<std::size_t>(b)]);
  });
  const auto unlink = [&](int i) {
    const std::size_t u = static_cast<std::size_t>(i);
    alive_[u] = 0;
    if (prev_[u] >= 0) next_[static_cast<std::size_t>(prev_[u])] = next_[u];
    if (next_[u] >= 0) prev_[static_cast<std::size_t>(next_[u])] = prev_[u];
  };
  std::size_t alive_count = n;
  for (int i : order_) {
    const std::size_t u = static_cast<std::size_t>(i);
    if (!alive_[u] || length(pieces_[u]) >= min_len || alive_count <= 1) continue;
    const int pi = prev_[u], ni = next_[u];
    if (pi >= 0 && ni >= 0 &&
        pieces_[static_cast<std::size_t>(pi)].type == pieces_[static_cast<std::size_t>(ni)].type) {
      // A short interruption of one motion: the three become one, keeping a pattern the union
      // still follows.
      Piece& a = pieces_[static_cast<std::size_t>(pi)];
      const Piece& b = pieces_[static_cast<std::size_t>(ni)];
      bool line = a.along_line && b.along_line;
      bool axis = a.about_axis && b.about_axis;
      if ((line || axis) && !patterns_hold(clip, line, axis, a.start, b.end + 1))
        line = axis = false;
      a = {a.start, b.end, a.type, line, axis};
      unlink(i);
      unlink(ni);
      alive_count -= 2;
      continue;
    }
    // Otherwise the neighbour most like it takes it over: a short moving piece next to a hold
    // is the hold's ramp into motion and joins the motion; else the one sharing more of
    // (rotating, translating), then the longer.
    bool to_prev = pi >= 0;
    if (pi >= 0 && ni >= 0) {
      const Piece& a = pieces_[static_cast<std::size_t>(pi)];
      const Piece& b = pieces_[static_cast<std::size_t>(ni)];
      const int da = type_distance(pieces_[u].type, a.type),
                db = type_distance(pieces_[u].type, b.type);
      const bool moving = pieces_[u].type != MotionType::kStationary;
      const bool a_still = a.type == MotionType::kStationary,
                 b_still = b.type == MotionType::kStationary;
      if (moving && a_still != b_still) {
        to_prev = b_still;
      } else if (da != db) {
        to_prev = da < db;
      } else {
        to_prev = length(a) >= length(b);
      }
    }
    if (to_prev) {
      pieces_[static_cast<std::size_t>(pi)].end = pieces_[u].end;
    } else if (ni >= 0) {
      pieces_[static_cast<std::size_t>(ni)].start = pieces_[u].start;
    } else {
      continue;
    }
    unlink(i);
    --alive_count;
  }
  scratch_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (alive_[i]) scratch_.push_back(pieces_[i]);
  }
  pieces_.swap(scratch_);
  join_neighbours();
}

void fit_constraint_geometry(const Clip& clip, int start, int end, MotionConstraint& c) {
  AGP_ASSERT(0 <= start && start <= end && static_cast<std::size_t>(end) < clip.size(),
             "segment [" << start << ", " << end << "] of " << clip.size() << " frames");
  const std::size_t s = static_cast<std::size_t>(start);
  const std::size_t n = static_cast<std::size_t>(end - start + 1);
  c.line = fit_line(std::span<const Vec3>(clip.p_WE.data() + s, n));
  // Rotation axis: principal axis of the axes d of the displacements from the first frame (their
  // second moment), through the least-squares centre of rotation: the point c with
  // (I - R_j) c = p_j - R_j p_start for every frame j, pinned along the axis to p_start.
  Mat3 moment = Mat3::Zero();
  for (std::size_t j = s + 1; j <= static_cast<std::size_t>(end); ++j) {
    const Displacement d =
        displacement(clip.p_WE[s], clip.q_WE[s], clip.p_WE[j], clip.q_WE[j], 1.0);
    moment.noalias() += d.axis * d.axis.transpose();
  }
  Vec3 axis = Vec3::UnitZ();
  if (moment.trace() > 0.0) {
    Eigen::SelfAdjointEigenSolver<Mat3> solver(moment);
    axis = solver.eigenvectors().col(2).normalized();
  }
  Mat3 normal = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  const Mat3 R_s = clip.q_WE[s].toRotationMatrix();
  for (std::size_t j = s + 1; j <= static_cast<std::size_t>(end); ++j) {
    const Mat3 R = clip.q_WE[j].toRotationMatrix() * R_s.transpose();
    const Mat3 A = Mat3::Identity() - R;
    normal.noalias() += A.transpose() * A;
    rhs.noalias() += A.transpose() * (clip.p_WE[j] - R * clip.p_WE[s]);
  }
  const double lambda = std::max(1e-12, normal.trace());
  normal.noalias() += lambda * axis * axis.transpose();
  rhs += lambda * axis * axis.dot(clip.p_WE[s]);
  Vec3 centre = normal.ldlt().solve(rhs);
  if (!centre.allFinite()) centre = clip.p_WE[s];
  // Orient the axis along the net rotation so that it reads as a right-handed turn.
  const Displacement net =
      displacement(clip.p_WE[s], clip.q_WE[s], clip.p_WE[static_cast<std::size_t>(end)],
                   clip.q_WE[static_cast<std::size_t>(end)], 1.0);
  if (net.axis.dot(axis) < 0.0) axis = -axis;
  c.rotation_axis.point = centre;
  c.rotation_axis.direction = axis;
}

void Segmenter::finish(const Clip& clip) {
  result_.frames = static_cast<int>(clip.size());
  result_.fps = clip.fps;
  result_.stride = constraints_.stride;
  result_.segments.clear();
  result_.attractors.clear();
  for (const Piece& p : pieces_) {
    Segment s;
    s.start = p.start;
    s.end = p.end + 1;
    s.constraint.type = p.type;
    s.constraint.along_line = p.along_line;
    s.constraint.about_axis = p.about_axis;
    fit_constraint_geometry(clip, s.start, s.end, s.constraint);
    result_.segments.push_back(s);
  }
  for (std::size_t i = 0; i + 1 < result_.segments.size(); ++i) {
    const Segment& s = result_.segments[i];
    Attractor a;
    a.frame = s.end;
    a.p_WE = clip.p_WE[static_cast<std::size_t>(s.end)];
    a.q_WE = clip.q_WE[static_cast<std::size_t>(s.end)];
    a.constraint = s.constraint;
    result_.attractors.push_back(a);
  }
}

const Segmentation& Segmenter::run(const Clip& clip) {
  clip.validate();  // a boundary: non-finite or non-unit input is the caller's error, named
  compute_constraints(clip, params_, constraints_);
  type_runs();
  split_patterns(clip);
  merge(clip);
  finish(clip);
  return result_;
}

Segmentation segment_clip(const Clip& clip, const MocapParams& params) {
  Segmenter segmenter(params);
  return segmenter.run(clip);
}

}  // namespace agp
