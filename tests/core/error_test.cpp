#include "agp/core/error.hpp"

#include <gtest/gtest.h>

#include "agp/core/deadline.hpp"
#include "agp/core/status.hpp"

namespace agp {
namespace {

TEST(Error, DemandThrowsWithTheOffendingValue) {
  const double r = -0.5;
  try {
    AGP_DEMAND(r > 0, "sphere radius must be positive, got " << r);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sphere radius must be positive, got -0.5");
  }
  EXPECT_NO_THROW(AGP_DEMAND(r < 0, "unused"));
}

TEST(Status, NamesAreStable) {
  EXPECT_EQ(to_string(PlanStatus::kSolved), "solved");
  EXPECT_EQ(to_string(PlanStatus::kTimeout), "timeout");
  EXPECT_EQ(to_string(PlanStatus::kInvalidStart), "invalid_start");
  EXPECT_EQ(to_string(PlanStatus::kInvalidGoal), "invalid_goal");
  EXPECT_EQ(to_string(PlanStatus::kInvalidInput), "invalid_input");
}

TEST(Deadline, IterationBudgetIsExact) {
  Deadline d(0.0, 10);
  EXPECT_FALSE(d.expired(0));
  EXPECT_FALSE(d.expired(9));
  EXPECT_TRUE(d.expired(10));
  Deadline unlimited(0.0, 0);
  EXPECT_FALSE(unlimited.expired(1000000));
}

}  // namespace
}  // namespace agp
