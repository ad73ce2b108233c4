#pragma once
// What the planners need of a configuration space and of a validity checker, as C++20
// concepts: the planners are templates over them, so a query makes no virtual call per state
// (VAMP's design; OMPL makes several per checked state).
//
// agp::ConfigSpace (agp/model/config_space.hpp) is a Space and agp::CollisionChecker
// (agp/collision/collision_checker.hpp) a ValidityChecker; the tests use small box worlds.
//
// Edge resolution: the CHECKER owns it. `is_motion_valid(a, b)` checks the straight edge at the
// checker's own resolution (for CollisionChecker: CollisionSettings::edge_resolution, in the
// space metric), because that is where the edge is batched and ordered coarse-to-fine; keeping
// the number in one place means the search and the checker agree on what "a valid edge" is.
// The planners read it through `edge_resolution(checker)` (below) only to validate it and to
// derive the finer resolution at which every returned path is re-validated state by state
// (agp/planning/path.hpp), an independent second computation of the same answer.

#include <concepts>
#include <cstdint>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"

namespace agp {

// A configuration space: flat configurations of nq() doubles.
//   distance      metric of the space (thesis: "distance in joint space")
//   interpolate   out = the point at fraction t in [0, 1] of the geodesic from a to b
//   sample_*      random configurations within the limits; sample_gaussian draws around
//                 `center` with standard deviation sigma (space units per coordinate)
//   within_limits / is_finite   validity of user-given configurations
template <class S>
concept Space = requires(const S& s, ConfigView a, ConfigView b, double t, ConfigSpan out,
                         Rng& rng) {
  { s.nq() } -> std::convertible_to<int>;
  { s.distance(a, b) } -> std::convertible_to<double>;
  s.interpolate(a, b, t, out);
  s.sample_uniform(rng, out);
  s.sample_gaussian(rng, a, t, out);
  { s.within_limits(a) } -> std::convertible_to<bool>;
  { s.is_finite(a) } -> std::convertible_to<bool>;
};

// A validity checker. Not const: checkers count their work (and may keep scratch).
//   is_valid(q)             configuration q is collision-free
//   is_motion_valid(a, b)   the straight edge a-b is collision-free at the checker's own
//                           resolution; a and b are assumed valid (the planners only ask about
//                           edges whose endpoints they checked)
template <class C>
concept ValidityChecker = requires(C& c, ConfigView a, ConfigView b) {
  { c.is_valid(a) } -> std::convertible_to<bool>;
  { c.is_motion_valid(a, b) } -> std::convertible_to<bool>;
};

// Number of configurations the checker has checked so far (single states plus states checked
// along edges). Planners report the difference over a query. Checkers with
// counters() {config_checks, motion_configs} (agp::CollisionChecker) or collision_checks() are
// read; others report 0.
template <class C>
std::uint64_t collision_checks(const C& c) {
  if constexpr (requires { c.counters().config_checks + c.counters().motion_configs; }) {
    return static_cast<std::uint64_t>(c.counters().config_checks + c.counters().motion_configs);
  } else if constexpr (requires { c.collision_checks(); }) {
    return static_cast<std::uint64_t>(c.collision_checks());
  } else {
    return 0;
  }
}

// The checker's edge resolution (largest space-metric distance between two states it checks on
// an edge), read from edge_resolution() or settings().edge_resolution; 0 when the checker does
// not say (the planners then re-validate paths at PathValidationSettings::fallback_resolution).
template <class C>
double edge_resolution(const C& c) {
  if constexpr (requires { c.edge_resolution(); }) {
    return static_cast<double>(c.edge_resolution());
  } else if constexpr (requires { c.settings().edge_resolution; }) {
    return static_cast<double>(c.settings().edge_resolution);
  } else {
    return 0.0;
  }
}

}  // namespace agp
