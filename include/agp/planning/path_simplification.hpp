#pragma once
// Path post-processing, a separate step after the search (issue 3, item 2):
//   shortcutting  random pairs of waypoints (i, j), j > i + 1, drawn from a seeded Rng for a
//                 fixed number of attempts; when the straight edge p[i]-p[j] is valid the
//                 waypoints between are dropped (Geraerts and Overmars 2007's "random
//                 shortcut"; VAMP's REDUCE);
//   partial       optional: random pairs of points on two different edges (arc length: the
//   shortcutting  first uniform, the second near it); when the straight edge between them is
//                 valid it replaces the stretch between (Geraerts and Overmars 2007's partial
//                 shortcut, OMPL's PathSimplifier::shortcutPath): vertex shortcutting can only
//                 cut from corner to corner, so the corners it leaves against an obstacle stay;
//   smoothing     optional: edges longer than `smoothing_max_segment` are subdivided, then each
//                 interior waypoint is moved part of the way towards the midpoint of its
//                 neighbours when both new edges are valid (a Laplacian relaxation; it rounds
//                 the corners that shortcutting leaves against obstacles);
// then the result is re-validated at the fine resolution (agp/planning/path.hpp; only the edges
// that shortcutting made, when the caller validated the raw path already). If that fails
// (an edge the checker accepted clips an obstacle between its samples) the whole step is redone
// from the raw path with the same random draws, accepting an edge only when it also passes the
// fine check, so the returned path is valid by construction as well as by the final test.
// Candidates are checked by the checker first in both passes: most are rejected by its
// coarse-to-fine edge check after a few states, and only accepted edges pay the fine check.
//
// The raw path is left untouched; callers keep both (PlannerResult::raw_path and ::path).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/path.hpp"

namespace agp {

struct SimplifySettings {
  bool shortcut = true;
  std::uint64_t shortcut_attempts = 100;  // random pairs tried (stops early at 2 waypoints)
  // Partial shortcuts tried after the vertex shortcutting (0: none). Each accepted one checks
  // its new edge, its two new waypoints and the two pieces of the edges it cuts into (so that
  // every edge of the result passed is_motion_valid itself, as the fine re-validation assumes).
  // Default 0: post-processing is vertex shortcutting unless asked (agp --partial-shortcuts);
  // 100 gives paths about as short as OMPL's PathSimplifier (docs/benchmarks.md).
  std::uint64_t partial_shortcut_attempts = 0;
  // The second point of a pair lies within this fraction of the path's length of the first
  // (in (0, 1]; OMPL's rangeRatio default, 0.33).
  double partial_shortcut_range = 0.33;
  bool smooth = false;
  int smoothing_iterations = 3;               // relaxation sweeps
  double smoothing_fraction = 0.5;            // of the way towards the neighbours' midpoint, (0, 1]
  double smoothing_max_segment = 0.25;        // subdivide longer edges first (space metric)
  std::size_t smoothing_max_waypoints = 256;  // subdivision stops growing the path past this

  // Empty when the settings are usable, else what is wrong (names the field and value).
  std::string problem() const {
    std::ostringstream os;
    if (partial_shortcut_attempts > 0 &&
        !(partial_shortcut_range > 0.0 && partial_shortcut_range <= 1.0)) {
      os << "partial_shortcut_range must be in (0, 1], got " << partial_shortcut_range;
      return os.str();
    }
    if (smooth) {
      if (smoothing_iterations < 0)
        os << "smoothing_iterations must be >= 0, got " << smoothing_iterations;
      else if (!(smoothing_fraction > 0.0 && smoothing_fraction <= 1.0))
        os << "smoothing_fraction must be in (0, 1], got " << smoothing_fraction;
      else if (!(std::isfinite(smoothing_max_segment) && smoothing_max_segment > 0.0))
        os << "smoothing_max_segment must be finite and > 0, got " << smoothing_max_segment;
      else if (smoothing_max_waypoints < 2)
        os << "smoothing_max_waypoints must be >= 2, got " << smoothing_max_waypoints;
    }
    return os.str();
  }
  void validate() const {
    const std::string p = problem();
    AGP_DEMAND(p.empty(), "simplify settings: " << p);
  }
};

namespace internal {

// Where each waypoint of a post-processed path lies on the raw path: waypoint i of raw at i, a
// point that partial shortcutting took at fraction f of raw edge u at u + f, NaN for a point
// off the raw path. An edge from x to y (x < y along the path) is then a piece of raw edge
// floor(x) when both are finite and y <= floor(x) + 1.
inline bool within_raw_edge(double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && y <= std::floor(x) + 1.0;
}

// Random-pair shortcutting in place; `edge_valid(a, b)` decides whether an edge is usable.
// `pos` holds each waypoint's position on the path before shortcutting (set here to 0, 1, ...)
// and follows the cuts, so that the caller knows which edges are the input's own. Pairs found
// invalid are remembered by position, so that an edge is never checked twice (late attempts on
// a short path would otherwise redraw the same few pairs).
template <class EdgeValid>
void shortcut_path(Path& path, std::uint64_t attempts, Rng& rng, EdgeValid&& edge_valid,
                   std::vector<double>& pos) {
  const std::size_t nq = path.nq();
  std::vector<double>& d = path.data();
  pos.resize(path.size());
  for (std::size_t i = 0; i < pos.size(); ++i) pos[i] = static_cast<double>(i);
  std::vector<std::pair<double, double>> failed;
  for (std::uint64_t k = 0; k < attempts && path.size() > 2; ++k) {
    const std::size_t n = path.size();
    std::size_t i = static_cast<std::size_t>(rng.uniform_index(n));
    std::size_t j = static_cast<std::size_t>(rng.uniform_index(n));
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;  // adjacent or equal: nothing to cut
    const std::pair<double, double> key{pos[i], pos[j]};
    if (std::find(failed.begin(), failed.end(), key) != failed.end()) continue;
    if (!edge_valid(path[i], path[j])) {
      failed.push_back(key);
      continue;
    }
    d.erase(d.begin() + static_cast<std::ptrdiff_t>((i + 1) * nq),
            d.begin() + static_cast<std::ptrdiff_t>(j * nq));
    pos.erase(pos.begin() + static_cast<std::ptrdiff_t>(i + 1),
              pos.begin() + static_cast<std::ptrdiff_t>(j));
  }
}

// Partial shortcutting in place (see the top): `attempts` pairs of arc-length positions drawn
// from `rng`, the first uniform on the path, the second within `range` times the path's length
// of it (local cuts succeed more often, as OMPL's rangeRatio); a pair on the same edge, or one
// that would not shorten the path, is skipped.
// `pos` follows the waypoints as in shortcut_path. The new edge and the two new waypoints are
// checked; so are the two pieces of the edges cut into, unless `raw_fine_valid` and the edge
// cut into is a piece of a raw edge (the raw path passed the fine check: every point of the
// piece is as close to a checked state as on the raw edge).
template <Space S, class EdgeValid, class StateValid>
void partial_shortcut_path(const S& space, Path& path, std::uint64_t attempts, double range,
                           Rng& rng, EdgeValid&& edge_valid, StateValid&& state_valid,
                           std::vector<double>& pos, bool raw_fine_valid) {
  const std::size_t nq = path.nq();
  std::vector<double> cum, q1(nq), q2(nq), next_pos;
  Path next(static_cast<int>(nq));
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t k = 0; k < attempts && path.size() > 2; ++k) {
    const std::size_t n = path.size();
    cum.assign(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) cum[i] = cum[i - 1] + space.distance(path[i - 1], path[i]);
    const double span = range * cum.back();
    double t1 = rng.uniform(0.0, cum.back());
    double t2 = std::clamp(t1 + rng.uniform(-span, span), 0.0, cum.back());
    if (t1 > t2) std::swap(t1, t2);
    // The edges s1, s2 holding them: cum[s] <= t < cum[s + 1].
    const auto edge_of = [&](double t) {
      const auto it = std::upper_bound(cum.begin(), cum.end(), t);
      const auto s = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cum.begin() - 1, 0));
      return std::min(s, n - 2);
    };
    const std::size_t s1 = edge_of(t1), s2 = edge_of(t2);
    if (s1 == s2) continue;  // one straight edge: nothing to cut
    const double f1 = (t1 - cum[s1]) / (cum[s1 + 1] - cum[s1]);
    const double f2 = (t2 - cum[s2]) / (cum[s2 + 1] - cum[s2]);
    // Points at a waypoint are vertex shortcuts' business (and would duplicate a waypoint).
    constexpr double kEnd = 1e-6;
    if (!(f1 > kEnd && f1 < 1.0 - kEnd && f2 > kEnd && f2 < 1.0 - kEnd)) continue;
    space.interpolate(path[s1], path[s1 + 1], f1, ConfigSpan(q1));
    space.interpolate(path[s2], path[s2 + 1], f2, ConfigSpan(q2));
    const ConfigView a(q1), b(q2);
    // Only a cut that shortens the path by more than rounding is worth its checks.
    if (!(space.distance(a, b) < (t2 - t1) * (1.0 - 1e-9))) continue;
    const bool raw1 = raw_fine_valid && within_raw_edge(pos[s1], pos[s1 + 1]);
    const bool raw2 = raw_fine_valid && within_raw_edge(pos[s2], pos[s2 + 1]);
    // The new edge first: it is the one likely to fail, after a few states.
    if (!edge_valid(a, b) || !state_valid(a) || !state_valid(b) ||
        (!raw1 && !edge_valid(path[s1], a)) || (!raw2 && !edge_valid(b, path[s2 + 1])))
      continue;
    const auto at = [&](std::size_t s, double f) {
      return within_raw_edge(pos[s], pos[s + 1]) ? pos[s] + f * (pos[s + 1] - pos[s]) : kNaN;
    };
    next.reset(nq);
    next.reserve(n - (s2 - s1) + 2);
    next_pos.clear();
    for (std::size_t i = 0; i <= s1; ++i) {
      next.push_back(path[i]);
      next_pos.push_back(pos[i]);
    }
    next.push_back(a);
    next.push_back(b);
    next_pos.push_back(at(s1, f1));
    next_pos.push_back(at(s2, f2));
    for (std::size_t i = s2 + 1; i < n; ++i) {
      next.push_back(path[i]);
      next_pos.push_back(pos[i]);
    }
    std::swap(path, next);
    std::swap(pos, next_pos);
  }
}

template <Space S, class EdgeValid, class StateValid>
void smooth_path(const S& space, Path& path, const SimplifySettings& s, EdgeValid&& edge_valid,
                 StateValid&& state_valid) {
  const std::size_t nq = path.nq();
  std::vector<double> q(nq), mid(nq);
  // Subdivide long edges so that the relaxation has waypoints to move.
  Path fine(static_cast<int>(nq));
  fine.push_back(path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = space.distance(path[i - 1], path[i]);
    std::size_t pieces = static_cast<std::size_t>(std::ceil(len / s.smoothing_max_segment));
    const std::size_t room = s.smoothing_max_waypoints > fine.size() + (path.size() - i)
                                 ? s.smoothing_max_waypoints - fine.size() - (path.size() - i)
                                 : 0;
    pieces = std::clamp<std::size_t>(pieces, 1, room + 1);
    for (std::size_t k = 1; k < pieces; ++k) {
      space.interpolate(path[i - 1], path[i], static_cast<double>(k) / static_cast<double>(pieces),
                        ConfigSpan(q));
      fine.push_back(q);
    }
    fine.push_back(path[i]);
  }
  for (int it = 0; it < s.smoothing_iterations; ++it) {
    for (std::size_t i = 1; i + 1 < fine.size(); ++i) {
      space.interpolate(fine[i - 1], fine[i + 1], 0.5, ConfigSpan(mid));
      space.interpolate(fine[i], mid, s.smoothing_fraction, ConfigSpan(q));
      if (!state_valid(ConfigView(q))) continue;
      if (!edge_valid(fine[i - 1], ConfigView(q)) || !edge_valid(ConfigView(q), fine[i + 1]))
        continue;
      std::copy(q.begin(), q.end(), fine[i].begin());
    }
  }
  path = std::move(fine);
}

}  // namespace internal

struct SimplifyOutcome {
  Path path;
  bool used_fine_fallback = false;  // the checker-validated result failed fine re-validation
  bool valid = false;               // the returned path passed the fine re-validation
};

// Post-processes `raw` with random draws from `seed`; returns a path that passed the fine
// re-validation at `fine_resolution`, or `raw` itself when even the fine-checked redo fails (it
// cannot unless the checker changes its answers). `raw_fine_valid`: the caller has validated
// `raw` at `fine_resolution` (the planners do, before post-processing), so the re-validation
// checks only the edges that shortcutting made; an edge of `raw` kept as it is passed the same
// check already (with the same checker, whose answers are deterministic). Otherwise every edge
// is re-validated, and `raw` too when it is returned as it is.
template <Space S, ValidityChecker C>
SimplifyOutcome simplify_path(const S& space, C& checker, const Path& raw,
                              const SimplifySettings& settings, double fine_resolution,
                              std::uint64_t seed, bool raw_fine_valid = false) {
  SimplifyOutcome out;
  std::vector<double> scratch(raw.nq());
  // Every edge of p at the fine resolution, or (`kept`: p[i]'s position on raw, or empty when
  // waypoints moved) only those that are not pieces of raw's edges when the caller validated raw
  // already. Without smoothing every waypoint is then known valid (raw's, or a partial
  // shortcut's, which passed is_valid) and every other edge passed is_motion_valid before it
  // was kept: the fine check adds only the states between the checker's own
  // (PathHistory::kCheckerAccepted).
  const PathHistory accepted =
      raw_fine_valid ? PathHistory::kCheckerAccepted : PathHistory::kUnchecked;
  auto fine_valid = [&](const Path& p, const std::vector<double>& kept, PathHistory history) {
    const auto is_raw_edge = [&](std::size_t i) {
      return raw_fine_valid && kept.size() == p.size() &&
             internal::within_raw_edge(kept[i], kept[i + 1]);
    };
    return first_invalid_edge(space, checker, p, fine_resolution, ConfigSpan(scratch), is_raw_edge,
                              history) == p.size();
  };
  // Smoothing's subdivision points that it did not move were never checked, nor were the
  // pieces of the edges they split: a smoothed result is re-validated state by state.
  bool smoothed = false;
  auto result_valid = [&](const Path& p, const std::vector<double>& kept) {
    return fine_valid(p, kept, smoothed ? PathHistory::kUnchecked : accepted);
  };
  const std::vector<double> none;
  std::vector<double> raw_pos(raw.size()), pos;
  for (std::size_t i = 0; i < raw_pos.size(); ++i) raw_pos[i] = static_cast<double>(i);
  if (raw.size() <= 2 ||
      (!settings.shortcut && settings.partial_shortcut_attempts == 0 && !settings.smooth)) {
    out.path = raw;
    out.valid = fine_valid(out.path, raw_pos, accepted);
    return out;
  }
  // Leaves in `pos` where each waypoint of the result lies on raw (empty once smoothing moved
  // waypoints).
  auto run = [&](auto&& edge_valid) {
    Path p = raw;
    smoothed = false;
    Rng rng(seed);  // the redo replays the same draws
    pos = raw_pos;
    const auto state_valid = [&](ConfigView q) { return checker.is_valid(q); };
    if (settings.shortcut)
      internal::shortcut_path(p, settings.shortcut_attempts, rng, edge_valid, pos);
    if (settings.partial_shortcut_attempts > 0)
      internal::partial_shortcut_path(space, p, settings.partial_shortcut_attempts,
                                      settings.partial_shortcut_range, rng, edge_valid, state_valid,
                                      pos, raw_fine_valid);
    // A straight edge is what relaxation converges to: nothing to smooth.
    if (settings.smooth && p.size() > 2) {
      internal::smooth_path(space, p, settings, edge_valid, state_valid);
      std::vector<double> moved;
      if (settings.shortcut)
        internal::shortcut_path(p, settings.shortcut_attempts, rng, edge_valid, moved);
      pos.clear();
      smoothed = true;
    }
    return p;
  };
  out.path = run([&](ConfigView a, ConfigView b) { return checker.is_motion_valid(a, b); });
  out.valid = result_valid(out.path, pos);
  if (!out.valid) {
    out.used_fine_fallback = true;
    Path two(static_cast<int>(raw.nq()));
    out.path = run([&](ConfigView a, ConfigView b) {
      if (!checker.is_motion_valid(a, b)) return false;  // cheap rejection first
      two.clear();
      two.push_back(a);
      two.push_back(b);
      return fine_valid(two, none, accepted);  // a candidate edge: never raw's own
    });
    out.valid = result_valid(out.path, pos);
    if (!out.valid) {
      out.path = raw;
      out.valid = fine_valid(out.path, raw_pos, accepted);
    }
  }
  return out;
}

}  // namespace agp
