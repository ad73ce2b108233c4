// The OMPL validity checker and motion validator over agp's checker: the lastValid overload,
// and the per-thread checker pool (copies, counts, no concurrent use).

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <thread>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/io/scenario.hpp"
#include "ompl/agp_ompl/validity.hpp"
#include "ompl/toy_world.hpp"

namespace agp {
namespace {

namespace ob = ompl::base;

class OmplValidity : public ::testing::Test {
 protected:
  OmplValidity()
      : model_(test::make_xy_model()),
        group_(make_group(model_, "xy", {"x", "y"})),
        space_(model_, group_),
        checker_(space_, 0.01),
        map_(space_),
        si_(std::make_shared<ob::SpaceInformation>(map_.space())) {}

  ob::ScopedState<> state(double x, double y) const {
    ob::ScopedState<> s(map_.space());
    const std::vector<double> q = {x, y};
    map_.to_ompl(q, s.get());
    return s;
  }

  Model model_;
  Group group_;
  ConfigSpace space_;
  test::ToyChecker checker_;
  OmplStateMap map_;
  ob::SpaceInformationPtr si_;
};

TEST_F(OmplValidity, LastValidStepsToTheWall) {
  CheckerPool pool(map_, space_, CheckerRef(checker_), OmplThreading::kSingleThread, 0);
  const double resolution = 0.01;
  OmplMotionValidator validator(si_, pool, resolution);
  const auto a = state(0.1, 0.5), b = state(0.9, 0.5), c = state(0.3, 0.5);
  ob::ScopedState<> last(map_.space());
  std::pair<ob::State*, double> last_valid(last.get(), -1.0);
  EXPECT_FALSE(validator.checkMotion(a.get(), b.get(), last_valid));
  // The wall starts at x = 0.45, i.e. t = 0.4375 along a-b; steps are 0.01 / 0.8 of the edge.
  const double t_wall = 0.35 / 0.8, step = resolution / 0.8;
  EXPECT_LE(last_valid.second, t_wall);
  EXPECT_GT(last_valid.second, t_wall - step - 1e-12);
  std::vector<double> q(2);
  map_.from_ompl(last.get(), q);
  EXPECT_NEAR(q[0], 0.1 + last_valid.second * 0.8, 1e-12);
  EXPECT_NEAR(q[1], 0.5, 1e-12);
  EXPECT_TRUE(test::ToyChecker::free(q));
  // A free edge: true, and the fraction is left alone.
  last_valid.second = -1.0;
  EXPECT_TRUE(validator.checkMotion(a.get(), c.get(), last_valid));
  EXPECT_EQ(last_valid.second, -1.0);
  // The plain overload agrees, and checks the end state.
  EXPECT_FALSE(validator.checkMotion(a.get(), b.get()));
  EXPECT_TRUE(validator.checkMotion(a.get(), c.get()));
  EXPECT_FALSE(validator.checkMotion(a.get(), state(0.5, 0.5).get()));
  EXPECT_EQ(pool.calls_since_begin().motion_checks, 5u);
}

// A checker whose states are valid left of x = 0.5 and whose edges are always valid (interior
// only, as agp's checker): what the validator checks of the end states is then visible.
struct HalfPlaneChecker {
  struct Counters {
    std::uint64_t config_checks = 0;
  };
  bool is_valid(ConfigView q) {
    ++n.config_checks;
    return q[0] < 0.5;
  }
  bool is_motion_valid(ConfigView, ConfigView) { return true; }
  const Counters& counters() const { return n; }
  Counters n;
};

TEST_F(OmplValidity, EndStateAlwaysCheckedFirstStateOnlyWhenAsked) {
  HalfPlaneChecker half;
  CheckerPool pool(map_, space_, CheckerRef(half), OmplThreading::kSingleThread, 0);
  OmplMotionValidator trusting(si_, pool, 0.01, false);
  OmplMotionValidator checking(si_, pool, 0.01, true);
  const auto valid = state(0.3, 0.1), invalid = state(0.7, 0.1);
  EXPECT_FALSE(trusting.checkMotion(valid.get(), invalid.get()));  // s2 checked
  EXPECT_TRUE(trusting.checkMotion(invalid.get(), valid.get()));   // s1 trusted (OMPL contract)
  EXPECT_FALSE(checking.checkMotion(invalid.get(), valid.get()));  // s1 checked (Thunder)
  EXPECT_TRUE(checking.checkMotion(valid.get(), valid.get()));
  std::pair<ob::State*, double> last(nullptr, -1.0);
  EXPECT_FALSE(checking.checkMotion(invalid.get(), valid.get(), last));
  EXPECT_EQ(last.second, 0.0);
}

// kClonePerThread: concurrent threads check with copies, the original is left to its owner,
// and the counts of all copies are summed.
TEST_F(OmplValidity, ClonePerThreadGivesEachThreadItsOwnChecker) {
  CheckerPool pool(map_, space_, CheckerRef(checker_), OmplThreading::kClonePerThread, 2);
  OmplValidityChecker validity(si_, pool);
  pool.begin_query();
  const auto before = checker_.counters().config_checks;
  const auto s = state(0.3, 0.3);
  const int per_thread = 20000;
  auto work = [&] {
    for (int i = 0; i < per_thread; ++i) ASSERT_TRUE(validity.isValid(s.get()));
  };
  std::thread t1(work), t2(work);
  t1.join();
  t2.join();
  EXPECT_EQ(checker_.counters().config_checks, before);  // the original was not touched
  EXPECT_EQ(pool.counts_since_begin().config_checks, 2u * per_thread);
  EXPECT_EQ(pool.calls_since_begin().state_checks, 2u * per_thread);
  // The owner thread uses the original.
  EXPECT_TRUE(validity.isValid(s.get()));
  EXPECT_EQ(checker_.counters().config_checks, before + 1);
  EXPECT_EQ(pool.counts_since_begin().config_checks, 2u * per_thread + 1);
  EXPECT_EQ(test::concurrent_use_violations().load(), 0);
  // A new query starts from zero with fresh copies.
  pool.begin_query();
  EXPECT_EQ(pool.counts_since_begin().config_checks, 0u);
}

TEST_F(OmplValidity, SerializedSharesTheOriginalSafely) {
  CheckerPool pool(map_, space_, CheckerRef(checker_), OmplThreading::kSerialized, 2);
  OmplValidityChecker validity(si_, pool);
  pool.begin_query();
  const auto before = checker_.counters().config_checks;
  const auto s = state(0.3, 0.3);
  const int per_thread = 20000;
  auto work = [&] {
    for (int i = 0; i < per_thread; ++i) ASSERT_TRUE(validity.isValid(s.get()));
  };
  std::thread t1(work), t2(work);
  work();
  t1.join();
  t2.join();
  EXPECT_EQ(checker_.counters().config_checks, before + 3u * per_thread);
  EXPECT_EQ(pool.counts_since_begin().config_checks, 3u * per_thread);
  EXPECT_EQ(test::concurrent_use_violations().load(), 0);
}

// CollisionChecker has last_valid(): the motion validator uses it, and it agrees with the
// stepping fallback used for checkers without it.
struct WithoutLastValid {
  CollisionChecker* c;
  bool is_valid(ConfigView q) { return c->is_valid(q); }
  bool is_motion_valid(ConfigView a, ConfigView b) { return c->is_motion_valid(a, b); }
  const CollisionCounters& counters() const { return c->counters(); }
  double edge_resolution() const { return c->edge_resolution(); }
};

TEST(OmplValidityPanda, CheckersLastValidAgreesWithStepping) {
  const Scenario scenario =
      load_scenario(std::string(AGP_SOURCE_DIR) + "/scenarios/panda_bookshelf_tall.yaml");
  const ConfigSpace space(scenario.model, scenario.group);
  CollisionChecker checker(scenario.model, scenario.group, scenario.collision,
                           scenario.disabled_collisions);
  TaskGenerator generator(scenario);
  const OmplStateMap map(space);
  auto si = std::make_shared<ob::SpaceInformation>(map.space());
  WithoutLastValid plain{&checker};
  ASSERT_TRUE(CheckerRef(checker).has_last_valid());
  ASSERT_FALSE(CheckerRef(plain).has_last_valid());
  CheckerPool with_pool(map, space, CheckerRef(checker), OmplThreading::kSingleThread, 0);
  CheckerPool plain_pool(map, space, CheckerRef(plain), OmplThreading::kSingleThread, 0);
  OmplMotionValidator with(si, with_pool, checker.edge_resolution());
  OmplMotionValidator stepping(si, plain_pool, checker.edge_resolution());
  int blocked = 0;
  for (int i = 0; i < 10; ++i) {
    const Task task = generator.make(scenario.default_seed, i);
    checker.set_environment(task.environment);
    ob::ScopedState<> a(map.space()), b(map.space()), la(map.space()), lb(map.space());
    map.to_ompl(ConfigView(task.start.data(), 7), a.get());
    map.to_ompl(ConfigView(task.goal.data(), 7), b.get());
    std::pair<ob::State*, double> ra(la.get(), -1.0), rb(lb.get(), -1.0);
    const bool va = with.checkMotion(a.get(), b.get(), ra);
    const bool vb = stepping.checkMotion(a.get(), b.get(), rb);
    EXPECT_EQ(va, vb) << "task " << i;
    EXPECT_EQ(va, checker.is_motion_valid(ConfigView(task.start.data(), 7),
                                          ConfigView(task.goal.data(), 7)))
        << "task " << i;
    if (!va) {
      ++blocked;
      EXPECT_NEAR(ra.second, rb.second, 1e-12) << "task " << i;
      std::vector<double> q(7);
      map.from_ompl(la.get(), q);
      EXPECT_TRUE(checker.is_valid(q)) << "task " << i;
    }
  }
  EXPECT_GT(blocked, 0);
}

}  // namespace
}  // namespace agp
