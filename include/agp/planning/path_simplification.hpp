#pragma once
// Path post-processing, a separate step after the search (issue 3, item 2):
//   shortcutting  random pairs of waypoints (i, j), j > i + 1, drawn from a seeded Rng for a
//                 fixed number of attempts; when the straight edge p[i]-p[j] is valid the
//                 waypoints between are dropped (Geraerts and Overmars 2007's "random
//                 shortcut"; VAMP's REDUCE);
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
  bool smooth = false;
  int smoothing_iterations = 3;               // relaxation sweeps
  double smoothing_fraction = 0.5;            // of the way towards the neighbours' midpoint, (0, 1]
  double smoothing_max_segment = 0.25;        // subdivide longer edges first (space metric)
  std::size_t smoothing_max_waypoints = 256;  // subdivision stops growing the path past this

  // Empty when the settings are usable, else what is wrong (names the field and value).
  std::string problem() const {
    std::ostringstream os;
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

// Random-pair shortcutting in place; `edge_valid(a, b)` decides whether an edge is usable.
// `ids` holds each waypoint's identity (its index in the path before shortcutting, set here)
// and follows the cuts, so that the caller knows which edges are the input's own (consecutive
// ids). Pairs found invalid are remembered by identity, so that an edge is never checked twice
// (late attempts on a short path would otherwise redraw the same few pairs).
template <class EdgeValid>
void shortcut_path(Path& path, std::uint64_t attempts, Rng& rng, EdgeValid&& edge_valid,
                   std::vector<std::size_t>& ids) {
  const std::size_t nq = path.nq();
  std::vector<double>& d = path.data();
  ids.resize(path.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  std::vector<std::pair<std::size_t, std::size_t>> failed;
  for (std::uint64_t k = 0; k < attempts && path.size() > 2; ++k) {
    const std::size_t n = path.size();
    std::size_t i = static_cast<std::size_t>(rng.uniform_index(n));
    std::size_t j = static_cast<std::size_t>(rng.uniform_index(n));
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;  // adjacent or equal: nothing to cut
    const std::pair<std::size_t, std::size_t> key{ids[i], ids[j]};
    if (std::find(failed.begin(), failed.end(), key) != failed.end()) continue;
    if (!edge_valid(path[i], path[j])) {
      failed.push_back(key);
      continue;
    }
    d.erase(d.begin() + static_cast<std::ptrdiff_t>((i + 1) * nq),
            d.begin() + static_cast<std::ptrdiff_t>(j * nq));
    ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(i + 1),
              ids.begin() + static_cast<std::ptrdiff_t>(j));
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
  // Every edge of p at the fine resolution, or (`kept`: p[i]'s index in raw, or empty when
  // waypoints moved) only those that are not raw's own when the caller validated raw already.
  // Then every waypoint is known valid (raw's, or smoothing's, which passed is_valid) and every
  // other edge passed is_motion_valid before it was kept: the fine check adds only the states
  // between the checker's own (PathHistory::kCheckerAccepted).
  const PathHistory history =
      raw_fine_valid ? PathHistory::kCheckerAccepted : PathHistory::kUnchecked;
  auto fine_valid = [&](const Path& p, const std::vector<std::size_t>& kept) {
    const auto is_raw_edge = [&](std::size_t i) {
      return raw_fine_valid && kept.size() == p.size() && kept[i + 1] == kept[i] + 1;
    };
    return first_invalid_edge(space, checker, p, fine_resolution, ConfigSpan(scratch), is_raw_edge,
                              history) == p.size();
  };
  const std::vector<std::size_t> none;
  std::vector<std::size_t> raw_ids(raw.size()), ids;
  for (std::size_t i = 0; i < raw_ids.size(); ++i) raw_ids[i] = i;
  if (raw.size() <= 2 || (!settings.shortcut && !settings.smooth)) {
    out.path = raw;
    out.valid = fine_valid(out.path, raw_ids);
    return out;
  }
  // Leaves in `ids` the raw index of each waypoint of the result (empty once smoothing moved
  // waypoints).
  auto run = [&](auto&& edge_valid) {
    Path p = raw;
    Rng rng(seed);  // the redo replays the same draws
    ids = raw_ids;
    if (settings.shortcut)
      internal::shortcut_path(p, settings.shortcut_attempts, rng, edge_valid, ids);
    // A straight edge is what relaxation converges to: nothing to smooth.
    if (settings.smooth && p.size() > 2) {
      internal::smooth_path(space, p, settings, edge_valid,
                            [&](ConfigView q) { return checker.is_valid(q); });
      std::vector<std::size_t> moved;
      if (settings.shortcut)
        internal::shortcut_path(p, settings.shortcut_attempts, rng, edge_valid, moved);
      ids.clear();
    }
    return p;
  };
  out.path = run([&](ConfigView a, ConfigView b) { return checker.is_motion_valid(a, b); });
  out.valid = fine_valid(out.path, ids);
  if (!out.valid) {
    out.used_fine_fallback = true;
    Path two(static_cast<int>(raw.nq()));
    out.path = run([&](ConfigView a, ConfigView b) {
      if (!checker.is_motion_valid(a, b)) return false;  // cheap rejection first
      two.clear();
      two.push_back(a);
      two.push_back(b);
      return fine_valid(two, none);  // a candidate edge: never raw's own
    });
    out.valid = fine_valid(out.path, ids);
    if (!out.valid) {
      out.path = raw;
      out.valid = fine_valid(out.path, raw_ids);
    }
  }
  return out;
}

}  // namespace agp
