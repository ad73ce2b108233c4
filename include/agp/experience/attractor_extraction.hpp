#pragma once
// Attractor extraction (Jiang 2007, thesis 2.3.2; Algorithm 1 line 3). From a solution path
// p = (c_1 .. c_n) and the path of the end effector (the thesis's right wrist) at its
// waypoints:
//   1. LineTracking (agp/core/line_tracking.hpp, window of at most ten points) fits the wrist
//      path with straight segments; each waypoint where the line condition breaks gives an
//      attractor, the configuration c_i at that point;
//   2. validation: while a straight segment (a_i, a_i+1) between consecutive attractors is not
//      collision-free, the middle waypoint of the original path between them (by path index)
//      is inserted as a new attractor. The chain checked is c_1, a_1 .. a_k, c_n, so that
//      "the solution path will be trivially solved by the attractors" in the same environment.
//      When the two attractors are adjacent waypoints the segment is a path edge, valid by
//      construction; if the checker still refuses it (a finer checker than the planner's) the
//      segment is left as it is and counted in `invalid_path_edges`.
//
// Thesis 2.4: extract from the RAW path (no shortcutting): attractors of smoothed paths lie
// closer to obstacles and are more sensitive to their motion.
//
// Whether c_1 and c_n are attractors is a choice the thesis leaves open. Default: no. They are
// stored with the task as c_init / c_goal anyway, and Algorithm 2 roots its trees at the new
// task's own c_init and c_goal: guiding the init tree first to the example's c'_init (a point
// next to its own root) and the goal tree last to c'_goal would spend iterations for nothing.

#include <cstddef>
#include <span>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/line_tracking.hpp"
#include "agp/core/types.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/path.hpp"

namespace agp {

struct AttractorExtractionSettings {
  // The line condition (largest distance of a window point to the fitted line) in metres of the
  // wrist path. Default 2 cm: about 3 % of an arm's reach, well above the numerical noise of a
  // planned path (there is none, thesis 2.3.2) and below the bends an RRT path makes around an
  // obstacle, so corners are found and the gentle curvature of a joint-space straight edge in
  // Cartesian space is not mistaken for one. Window: ten points (thesis 2.3.2).
  LineTrackingSettings line_tracking{.threshold = 0.02, .max_window = 10};
  // Validation step on (default) or off (then A is LineTracking's breakpoints only).
  bool validate_segments = true;
  // Put c_1 and c_n in A as first and last attractor (see the header comment). Default false.
  bool include_endpoints = false;
  void validate() const;  // throws agp::Error naming the field and value
};

struct AttractorExtraction {
  // Waypoint indices of the attractors, ascending, strictly inside (0, n-1) unless
  // include_endpoints is set (then they start with 0 and end with n-1).
  std::vector<std::size_t> indices;
  int line_tracking_attractors = 0;  // found by LineTracking
  int validation_insertions = 0;     // added by the validation step
  int invalid_path_edges = 0;        // adjacent-waypoint segments the checker refused
  std::size_t segment_checks = 0;    // is_motion_valid calls of the validation step

  // The attractor configurations, flat (indices.size() * nq doubles).
  std::vector<double> configurations(const Path& path) const;
};

// Step 1 alone: LineTracking over the wrist path; returns the breakpoint waypoint indices.
std::vector<std::size_t> line_tracking_attractors(std::span<const Vec3> p_WE,
                                                  const AttractorExtractionSettings& settings);

// Step 2 alone: inserts mid-path waypoints between consecutive entries of `chain` (ascending
// waypoint indices that start with 0 and end with n-1) until `segment_valid(i, j)` holds for
// every pair of consecutive entries i < j, or j == i + 1. Returns the number of insertions and
// counts refused adjacent pairs in *invalid_path_edges and calls in *checks.
template <class SegmentValid>
int insert_validation_attractors(std::vector<std::size_t>& chain, SegmentValid&& segment_valid,
                                 int* invalid_path_edges, std::size_t* checks) {
  int inserted = 0;
  // Left to right: a refused segment is split at its middle waypoint and its left half checked
  // again before moving on, so the chain stays sorted and every segment is checked once valid.
  std::size_t s = 0;
  while (s + 1 < chain.size()) {
    const std::size_t i = chain[s], j = chain[s + 1];
    ++*checks;
    if (segment_valid(i, j)) {
      ++s;
      continue;
    }
    if (j == i + 1) {
      ++*invalid_path_edges;
      ++s;
      continue;
    }
    chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(s + 1), i + (j - i) / 2);
    ++inserted;
  }
  return inserted;
}

// The whole of 2.3.2 on a path with its wrist positions p_WE (one per waypoint, computed by
// the caller, e.g. with wrist_path()). `checker.is_motion_valid` decides the validation step.
template <ValidityChecker C>
AttractorExtraction extract_attractors(const Path& path, std::span<const Vec3> p_WE, C& checker,
                                       const AttractorExtractionSettings& settings) {
  settings.validate();
  AGP_DEMAND(p_WE.size() == path.size(), "attractor extraction: " << p_WE.size()
                                                                  << " wrist points for a path of "
                                                                  << path.size() << " waypoints");
  AttractorExtraction out;
  const std::size_t n = path.size();
  if (n < 2) {
    if (settings.include_endpoints && n == 1) out.indices = {0};
    return out;
  }
  const std::vector<std::size_t> corners = line_tracking_attractors(p_WE, settings);
  out.line_tracking_attractors = static_cast<int>(corners.size());

  std::vector<std::size_t> chain;
  chain.reserve(corners.size() + 2);
  chain.push_back(0);
  chain.insert(chain.end(), corners.begin(), corners.end());
  chain.push_back(n - 1);
  if (settings.validate_segments) {
    out.validation_insertions = insert_validation_attractors(
        chain,
        [&](std::size_t i, std::size_t j) { return checker.is_motion_valid(path[i], path[j]); },
        &out.invalid_path_edges, &out.segment_checks);
  }
  if (settings.include_endpoints) {
    out.indices = std::move(chain);
  } else {
    out.indices.assign(chain.begin() + 1, chain.end() - 1);
  }
  return out;
}

// The end-effector (tool frame origin) position at every waypoint of a group path, by forward
// kinematics (`data` is scratch).
std::vector<Vec3> wrist_path(const Model& model, const Group& group, const Path& path, Data& data);

}  // namespace agp
