#pragma once
// Settings shared by the tree planners (RRT-Connect, guided planning): an aggregate with
// defaults and validate(). Planners do not throw on bad settings: they answer kInvalidInput
// with problem() as the message; validate() is for callers that prefer an exception.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "agp/core/error.hpp"
#include "agp/planning/path.hpp"
#include "agp/planning/path_simplification.hpp"

namespace agp {

struct PlannerSettings {
  // Largest step of one extension, in the space metric (Kuffner and LaValle's epsilon; OMPL's
  // "range"). 1 rad suits 7-DoF arms whose edges are checked in batches: longer edges mean
  // fewer nodes and fewer nearest-neighbour scans.
  double range = 1.0;
  // Wall-clock limit (thesis 2.4: "a 5-second time allowance"); <= 0 or infinite: none.
  double time_limit_s = 5.0;
  // Iteration budget; 0: none. Tests use budgets, never time. One of the two must be set.
  std::uint64_t max_iterations = 0;
  std::uint64_t seed = 0;
  // Post-processing of the raw path (a separate step, agp/planning/path_simplification.hpp);
  // seeded with Rng::derive(seed, 1) so that it never shifts the search's random stream.
  bool simplify = true;
  SimplifySettings simplification;
  // Fine re-validation of every returned path.
  PathValidationSettings validation;
  // Nodes reserved per tree up front (the arena grows geometrically past it).
  std::size_t reserve_nodes = 256;

  std::string problem() const {
    std::ostringstream os;
    if (!(std::isfinite(range) && range > 0.0)) {
      os << "range must be finite and > 0, got " << range;
    } else if (std::isnan(time_limit_s)) {
      os << "time_limit_s must not be NaN";
    } else if (!(time_limit_s > 0.0 && time_limit_s < 1e9) && max_iterations == 0) {
      os << "no termination: time_limit_s = " << time_limit_s << " and max_iterations = 0";
    } else if (!(std::isfinite(validation.resolution_divisor) &&
                 validation.resolution_divisor >= 1.0)) {
      os << "validation.resolution_divisor must be finite and >= 1, got "
         << validation.resolution_divisor;
    } else if (!(std::isfinite(validation.fallback_resolution) &&
                 validation.fallback_resolution > 0.0)) {
      os << "validation.fallback_resolution must be finite and > 0, got "
         << validation.fallback_resolution;
    } else if (simplify) {
      const std::string p = simplification.problem();
      if (!p.empty()) os << "simplification: " << p;
    }
    return os.str();
  }
  void validate() const {
    const std::string p = problem();
    AGP_DEMAND(p.empty(), "planner settings: " << p);
  }
};

// The paper's name for the same settings.
using RrtConnectSettings = PlannerSettings;

}  // namespace agp
