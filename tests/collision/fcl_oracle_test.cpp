// The sphere model is conservative: on 10^4 random configurations per model and scene, every
// configuration FCL finds in collision on the exact primitives is in collision for us (world,
// self and attached object). Also: the scalar and batch paths agree on the real models, and the
// false-positive rate of the sphere model is reported.
//
// Scenes: the shipped scenarios (scenarios/*.yaml): the humanoid right arm in a 22-box
// bookshelf (revolute and ball-joint forms, with and without a book in the hand) and the Panda
// in the ten MotionBenchMaker bookshelf_tall problems.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/random.hpp"
#include "agp/io/scenario.hpp"
#include "test_models.hpp"

#ifdef AGP_HAVE_FCL
#include "fcl/agp_fcl/fcl_checker.hpp"
#endif

namespace agp {
namespace {

std::string scenario_path(const std::string& name) {
  return std::string(AGP_SOURCE_DIR) + "/scenarios/" + name;
}

struct OracleStats {
  int samples = 0;
  int ours = 0;       // in collision for the sphere model
  int fcl = 0;        // in collision for FCL
  int missed = 0;     // fcl && !ours
  int false_pos = 0;  // ours && !fcl
};

#ifdef AGP_HAVE_FCL
OracleStats compare(CollisionChecker& checker, FclChecker& fcl, int samples, std::uint64_t seed) {
  OracleStats st;
  const int nq = checker.group().nq;
  Rng rng(seed);
  std::vector<double> qs(static_cast<std::size_t>(samples * nq));
  for (int i = 0; i < samples; ++i)
    checker.space().sample_uniform(rng,
                                   std::span<double>(qs).subspan(static_cast<std::size_t>(i * nq),
                                                                 static_cast<std::size_t>(nq)));
  std::vector<std::uint8_t> batch(static_cast<std::size_t>(samples));
  checker.check_many(qs, batch);
  for (int i = 0; i < samples; ++i) {
    const ConfigView q(qs.data() + static_cast<std::ptrdiff_t>(i) * nq,
                       static_cast<std::size_t>(nq));
    const bool valid = checker.is_valid(q);
    EXPECT_EQ(valid, batch[static_cast<std::size_t>(i)] == 1)
        << "scalar and batch differ at sample " << i;
    const bool fcl_hit = fcl.in_collision(q);
    ++st.samples;
    st.ours += valid ? 0 : 1;
    st.fcl += fcl_hit ? 1 : 0;
    if (fcl_hit && valid) {
      ++st.missed;
      if (st.missed <= 5) {
        const auto c = fcl.contacts(q);
        ADD_FAILURE() << "missed collision at sample " << i << ": FCL says " << c.front().first
                      << " - " << c.front().second;
      }
    }
    st.false_pos += (!valid && !fcl_hit) ? 1 : 0;
  }
  return st;
}

void report(const char* name, const CollisionChecker& c, const OracleStats& s) {
  std::printf(
      "  %-32s %5d samples, %3d spheres, %2d obstacles, %3d checked pairs: ours %.3f, FCL %.3f in "
      "collision, "
      "missed %d, false positives %.4f of samples (%.4f of FCL-free)\n",
      name, s.samples, c.num_spheres(), c.num_obstacles(), c.count_pairs(PairRule::kChecked),
      static_cast<double>(s.ours) / s.samples, static_cast<double>(s.fcl) / s.samples, s.missed,
      static_cast<double>(s.false_pos) / s.samples,
      static_cast<double>(s.false_pos) / std::max(1, s.samples - s.fcl));
}

void check_scene(const char* name, CollisionChecker& c, int samples, std::uint64_t seed) {
  ASSERT_TRUE(c.static_contacts().empty()) << c.static_contacts().front();
  FclChecker fcl(c);
  const OracleStats s = compare(c, fcl, samples, seed);
  report(name, c, s);
  EXPECT_EQ(s.missed, 0);
  // The scene is informative: neither empty nor solid.
  EXPECT_GT(s.fcl, samples / 50);
  EXPECT_LT(s.fcl, samples * 49 / 50);
}

CollisionChecker checker_for(const Scenario& sc) {
  CollisionChecker c(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  c.set_attached(sc.attached);
  c.set_environment(sc.environment);
  return c;
}

TEST(FclOracle, HumanoidRightArmBookshelf) {
  const Scenario sc = load_scenario(scenario_path("humanoid_bookshelf.yaml"));
  ASSERT_GE(sc.environment.obstacles.size(), 20u);
  CollisionChecker c = checker_for(sc);
  check_scene("humanoid right_arm bookshelf", c, 10000, 21);
}

TEST(FclOracle, HumanoidRightArmBookshelfBallJoints) {
  const Scenario sc = load_scenario(scenario_path("humanoid_bookshelf_ball.yaml"));
  CollisionChecker c = checker_for(sc);
  check_scene("humanoid (ball joints) bookshelf", c, 10000, 22);
}

TEST(FclOracle, HumanoidHoldingABook) {
  const Scenario sc = load_scenario(scenario_path("humanoid_bookshelf.yaml"));
  CollisionChecker c = checker_for(sc);
  AttachedObject book;
  book.name = "book";
  book.link = *sc.model.find_link("RightHand");
  // A 3 x 15 x 22 cm book held across the palm (hand frame: the hand extends along -y).
  book.geometry = test::box(Vec3(0.15, 0.03, 0.22), test::at(0.0, -0.13, 0.04));
  c.set_attached(book);
  check_scene("humanoid holding a book", c, 10000, 23);
}

// set_environment keeps the held object (its sphere cover is computed once, by set_attached):
// a checker that held the book through two environments answers as one given the last
// environment first and the book after, and stays conservative against FCL.
TEST(FclOracle, HeldBookThroughEnvironmentChanges) {
  const Scenario sc = load_scenario(scenario_path("thesis_d.yaml"));
  ASSERT_TRUE(sc.attached.has_value());
  const std::vector<Task> tasks = make_tasks(sc, sc.default_seed, 2);
  CollisionChecker kept(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  kept.set_attached(sc.attached);
  kept.set_environment(tasks[0].environment);
  kept.set_environment(tasks[1].environment);
  CollisionChecker fresh(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  fresh.set_environment(tasks[1].environment);
  fresh.set_attached(sc.attached);
  ASSERT_EQ(kept.num_spheres(), fresh.num_spheres());
  ASSERT_GT(kept.num_spheres(), kept.num_robot_spheres());
  Rng rng(25);
  std::vector<double> q(static_cast<std::size_t>(kept.group().nq));
  int invalid = 0;
  for (int i = 0; i < 3000; ++i) {
    kept.space().sample_uniform(rng, q);
    const bool a = kept.is_valid(q);
    EXPECT_EQ(a, fresh.is_valid(q)) << "sample " << i;
    invalid += a ? 0 : 1;
  }
  EXPECT_GT(invalid, 30);
  EXPECT_LT(invalid, 2970);
  check_scene("thesis_d book, environment changed", kept, 5000, 26);
}

TEST(FclOracle, PandaBookshelfTall) {
  const Scenario sc = load_scenario(scenario_path("panda_bookshelf_tall.yaml"));
  CollisionChecker c = checker_for(sc);
  ASSERT_GT(c.count_pairs(PairRule::kSrdf), 0);
  // The ten shipped MotionBenchMaker problems, 1000 configurations each.
  TaskGenerator gen(sc);
  OracleStats total;
  for (int task = 0; task < 10; ++task) {
    const Task t = gen.make(sc.default_seed, task);
    c.set_environment(t.environment);
    ASSERT_TRUE(c.static_contacts().empty());
    FclChecker fcl(c);
    const OracleStats s = compare(c, fcl, 1000, 100 + static_cast<std::uint64_t>(task));
    total.samples += s.samples;
    total.ours += s.ours;
    total.fcl += s.fcl;
    total.missed += s.missed;
    total.false_pos += s.false_pos;
  }
  report("panda bookshelf_tall (10 problems)", c, total);
  EXPECT_EQ(total.missed, 0);
  EXPECT_GT(total.fcl, total.samples / 50);
  EXPECT_LT(total.fcl, total.samples * 49 / 50);
}

// The self-collision rules on the real models: adjacency through the massless _f1/_f2 links of
// human-gazebo, the Panda SRDF's pairs, and a plausible number of sampled pairs.
TEST(FclOracle, SelfCollisionPairsOfTheRealModels) {
  const Scenario human = load_scenario(scenario_path("humanoid_bookshelf.yaml"));
  const CollisionChecker h = checker_for(human);
  const Model& m = human.model;
  auto rule = [&](const CollisionChecker& c, const char* a, const char* b) {
    const int ia = *c.model().find_link(a), ib = *c.model().find_link(b);
    for (const LinkPair& p : c.link_pairs())
      if (p.link_a == std::min(ia, ib) && p.link_b == std::max(ia, ib)) return p.rule;
    return PairRule::kOff;
  };
  (void)m;
  EXPECT_EQ(rule(h, "RightUpperArm", "RightForeArm"), PairRule::kAdjacent);   // via RightForeArm_f1
  EXPECT_EQ(rule(h, "RightShoulder", "RightUpperArm"), PairRule::kAdjacent);  // via _f1, _f2
  EXPECT_EQ(rule(h, "RightForeArm", "RightHand"), PairRule::kAdjacent);
  EXPECT_EQ(rule(h, "T8", "RightShoulder"), PairRule::kAdjacent);
  EXPECT_EQ(rule(h, "RightHand", "LeftFoot"), PairRule::kNever);
  EXPECT_EQ(rule(h, "RightHand", "Pelvis"), PairRule::kChecked);  // the hand can reach the hip
  std::printf("  humanoid right_arm pairs: %d checked, %d adjacent, %d never, %d always\n",
              h.count_pairs(PairRule::kChecked), h.count_pairs(PairRule::kAdjacent),
              h.count_pairs(PairRule::kNever), h.count_pairs(PairRule::kAlways));

  const Scenario panda = load_scenario(scenario_path("panda_bookshelf_tall.yaml"));
  const CollisionChecker p = checker_for(panda);
  EXPECT_EQ(rule(p, "panda_link1", "panda_link3"), PairRule::kSrdf);
  EXPECT_EQ(rule(p, "panda_link6", "panda_link7"), PairRule::kAdjacent);
  EXPECT_EQ(rule(p, "panda_hand", "panda_leftfinger"), PairRule::kAdjacent);
  std::printf("  panda_arm pairs: %d checked, %d adjacent, %d srdf, %d never, %d always\n",
              p.count_pairs(PairRule::kChecked), p.count_pairs(PairRule::kAdjacent),
              p.count_pairs(PairRule::kSrdf), p.count_pairs(PairRule::kNever),
              p.count_pairs(PairRule::kAlways));
  EXPECT_GT(p.count_pairs(PairRule::kChecked), 0);
}
#endif

}  // namespace
}  // namespace agp
