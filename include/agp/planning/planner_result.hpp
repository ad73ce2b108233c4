#pragma once
// What a planner query returns: a status, statistics, the raw path found by the search and the
// post-processed one. The raw path is kept because attractors are extracted from it (thesis
// 2.4: attractors from unsmoothed paths "better represent the structure of the task").

#include <cstdint>
#include <string>

#include "agp/core/status.hpp"
#include "agp/planning/path.hpp"

namespace agp {

struct PlannerStats {
  std::uint64_t iterations = 0;        // main-loop iterations (one sample each)
  std::uint64_t nodes = 0;             // nodes of both trees, roots included
  std::uint64_t nodes_start = 0;       // of the tree rooted at the start
  std::uint64_t nodes_goal = 0;        // of the tree rooted at the goal
  std::uint64_t collision_checks = 0;  // configurations checked over the whole query (checker
                                       // counters' delta: search + simplification + validation)
  std::uint64_t search_collision_checks = 0;  // part of the above spent by the search
  // Part of the search's spent re-validating candidate paths at the fine resolution (the rest
  // of the above minus this is the tree search proper; collision_checks minus the search's is
  // post-processing).
  std::uint64_t validation_collision_checks = 0;
  std::uint64_t pruned_nodes = 0;              // nodes dropped after failing fine re-validation
  std::uint64_t fine_validation_failures = 0;  // candidate paths rejected by it
  // Guided planning (Algorithm 2) only.
  std::uint64_t attractor_switches = 0;   // times a tree moved on to its next attractor (line 23)
  std::uint64_t attractor_skips = 0;      // blocked attractors given up (skip_blocked)
  std::uint64_t examples_switched = 0;    // trees that moved on to the next example
  std::uint64_t examples_recycled = 0;    // trees that took the examples again (recycling)
  std::uint64_t radius_increases = 0;     // INCREASE(radius) calls (line 16)
  std::uint64_t interpolation_tests = 0;  // INTERPOLATIONVALID calls (line 11)
  double time_s = 0.0;                    // whole query
  double search_time_s = 0.0;             // tree search only
  double simplify_time_s = 0.0;           // post-processing and final validation
};

struct PlannerResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  PlannerStats stats;
  Path raw_path;  // start .. goal as found by the search (re-validated at the fine resolution)
  Path path;      // post-processed (re-validated); equals raw_path when simplification is off
  std::uint64_t seed = 0;   // the seed the query ran with
  double raw_length = 0.0;  // space metric
  double length = 0.0;      // space metric, of `path`
  std::string message;      // why, when not solved (e.g. "start in collision")

  bool solved() const { return status == PlanStatus::kSolved; }
};

}  // namespace agp
