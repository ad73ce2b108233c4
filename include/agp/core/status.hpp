#pragma once
// What a planner answers. Planners return a status, never throw on a bad query.

#include <string_view>

namespace agp {

enum class PlanStatus {
  kSolved,
  kTimeout,       // time or iteration budget exhausted
  kInvalidStart,  // start of the wrong size, not finite, out of limits or in collision
  kInvalidGoal,   // goal of the wrong size, not finite, out of limits or in collision
  kInvalidInput,  // settings, checker resolution, an empty space or attractors wrong
};

constexpr std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace agp
