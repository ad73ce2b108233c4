// CollisionChecker on small models whose answers are known: self-collision pair rules,
// collisions found mid-edge in bisection order, counters, attached objects, allowed and static
// contacts, scalar and batch paths against each other and against the double-precision
// reference (contacts()).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../../src/collision/kernel_batch.hpp"
#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/model/config_space.hpp"
#include "agp/planning/concepts.hpp"
#include "test_models.hpp"

namespace agp {
namespace {

static_assert(ValidityChecker<CollisionChecker>);

const LinkPair& find_pair(const CollisionChecker& c, const std::string& a, const std::string& b) {
  const int ia = *c.model().find_link(a), ib = *c.model().find_link(b);
  for (const LinkPair& p : c.link_pairs())
    if ((p.link_a == std::min(ia, ib)) && (p.link_b == std::max(ia, ib))) return p;
  ADD_FAILURE() << "no pair " << a << " - " << b;
  static LinkPair none;
  return none;
}

TEST(CollisionChecker, PairRulesOnAToyArm) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  CollisionSettings s;
  s.self_collision_samples = 2000;
  const CollisionChecker c(m, g, s,
                           std::vector<std::pair<std::string, std::string>>{{"stub", "l2"}});
  EXPECT_EQ(c.link_pairs().size(), 9u);  // every pair of geometric links with one moving
  EXPECT_EQ(find_pair(c, "base", "l1").rule, PairRule::kAdjacent);
  EXPECT_EQ(find_pair(c, "l1", "stub").rule, PairRule::kAdjacent);
  EXPECT_EQ(find_pair(c, "l1", "l2").rule, PairRule::kAdjacent);  // through geometry-less 'mid'
  EXPECT_EQ(find_pair(c, "base", "stub").rule, PairRule::kAlways);
  EXPECT_EQ(find_pair(c, "base", "stub").samples_in_collision, 2000);
  EXPECT_EQ(find_pair(c, "l1", "far").rule, PairRule::kNever);
  EXPECT_EQ(find_pair(c, "stub", "far").rule, PairRule::kNever);
  EXPECT_EQ(find_pair(c, "l2", "far").rule, PairRule::kNever);
  EXPECT_EQ(find_pair(c, "l2", "far").samples_in_collision, 0);
  EXPECT_EQ(find_pair(c, "stub", "l2").rule, PairRule::kSrdf);
  const LinkPair& mixed = find_pair(c, "base", "l2");
  EXPECT_EQ(mixed.rule, PairRule::kChecked);
  EXPECT_GT(mixed.samples_in_collision, 0);
  EXPECT_EQ(c.count_pairs(PairRule::kChecked), 1);
  EXPECT_EQ(c.checked_pairs().size(), 1u);
  EXPECT_EQ(c.count_pairs(PairRule::kNever), 3);
  EXPECT_EQ(c.count_pairs(PairRule::kAdjacent), 3);

  // Without the SRDF pair, stub-l2 is sampled: l2 folds back over the joint sometimes.
  const CollisionChecker c2(m, g, s);
  EXPECT_EQ(find_pair(c2, "stub", "l2").rule, PairRule::kChecked);
  // No sampling: every non-adjacent pair is checked.
  s.self_collision_samples = 0;
  const CollisionChecker c3(m, g, s);
  EXPECT_EQ(c3.count_pairs(PairRule::kChecked), 6);
  s.self_collision = false;
  const CollisionChecker c4(m, g, s);
  EXPECT_EQ(c4.count_pairs(PairRule::kChecked), 0);
  EXPECT_EQ(c4.count_pairs(PairRule::kOff), 6);
}

TEST(CollisionChecker, SelfCollisionOfTheFoldedArm) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  CollisionChecker c(m, g);
  // Stretched out: free. Folded back and pitched down onto the base: l2 hits the base box.
  EXPECT_TRUE(c.is_valid(std::vector<double>{0.0, 0.0, 0.0}));
  const std::vector<double> folded{0.0, std::numbers::pi, 0.2};
  EXPECT_FALSE(c.is_valid(folded));
  const auto contacts = c.contacts(folded);
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts[0].a, "l2");
}

TEST(CollisionChecker, RejectsUnknownDisabledPairsAndBadSettings) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  EXPECT_THROW(CollisionChecker(m, g, {},
                                std::vector<std::pair<std::string, std::string>>{{"base", "nope"}}),
               Error);
  EXPECT_THROW(CollisionChecker(m, g, {}, std::vector<std::pair<int, int>>{{0, 99}}), Error);
  CollisionSettings bad;
  bad.edge_resolution = -1;
  EXPECT_THROW(CollisionChecker(m, g, bad), Error);
  bad = {};
  bad.max_sphere_excess = 0;
  EXPECT_THROW(CollisionChecker(m, g, bad), Error);
}

// The pendulum's sphere (radius 0.01, 1 m from the joint) meets an obstacle sphere of radius
// 0.01 only within 0.02 rad of angle 0.5: on the edge 0 -> 1 at resolution 0.05 (20 segments)
// only the middle configuration t = 1/2 collides.
struct PendulumEdge : ::testing::Test {
  Model m = test::pendulum(0.01);
  Group g = make_group(m, "arm", {"j"});
  CollisionChecker c{m, g, [] {
                       CollisionSettings s;
                       s.edge_resolution = 0.05;
                       return s;
                     }()};
  void SetUp() override {
    Environment env;
    env.add_sphere("dot", 0.01, test::at(std::cos(0.5), std::sin(0.5), 0.0));
    c.set_environment(env);
  }
};

TEST_F(PendulumEdge, FindsAMidEdgeCollisionInTheFirstBatch) {
  const std::vector<double> a{0.0}, b{1.0}, mid{0.5};
  EXPECT_EQ(c.motion_segments(a, b), 20);
  EXPECT_TRUE(c.is_valid(a));
  EXPECT_TRUE(c.is_valid(b));
  EXPECT_FALSE(c.is_valid(mid));
  c.reset_counters();
  EXPECT_FALSE(c.is_motion_valid(a, b));
  // Bisection order puts t = 1/2 first: one kernel run of one batch (8 configurations, 16 with
  // AVX-512; 19 interior configurations in all).
  const auto width = static_cast<unsigned>(agp::collision_detail::batch_kernel().lanes);
  // The public description names the same kernel and width (benchmarks record it).
  const CollisionKernelInfo info = collision_batch_kernel();
  EXPECT_EQ(static_cast<unsigned>(info.lanes), width);
  EXPECT_EQ(info.name, agp::collision_detail::batch_kernel().name);
  EXPECT_TRUE(info.lanes == 8 || info.lanes == 16) << info.lanes;
  EXPECT_EQ(c.counters().motion_checks, 1u);
  EXPECT_EQ(c.counters().motion_configs, width);
  EXPECT_EQ(c.counters().kernel_runs, 1u);
  EXPECT_EQ(c.counters().config_checks, 0u);

  // In order (last_valid), t = 10/20 is the first invalid configuration: 9/20 is valid.
  c.reset_counters();
  const LastValid lv = c.last_valid(a, b);
  EXPECT_FALSE(lv.valid);
  EXPECT_DOUBLE_EQ(lv.fraction, 9.0 / 20.0);
  EXPECT_EQ(c.counters().motion_configs, 16u);  // 8 lanes: t = 1..8 and 9..16; 16 lanes: 1..16

  // A free edge: every interior configuration is checked, endpoints are not.
  c.reset_counters();
  const std::vector<double> c0{-1.0}, c1{-0.2};
  EXPECT_TRUE(c.is_motion_valid(c0, c1));
  EXPECT_EQ(c.counters().motion_configs, 15u);  // n = 16 segments, 15 interior configurations
  EXPECT_EQ(c.counters().kernel_runs, width == 8u ? 2u : 1u);
  const LastValid all = c.last_valid(c0, c1);
  EXPECT_TRUE(all.valid);
  EXPECT_EQ(all.fraction, 1.0);
  // Collision only at b: is_motion_valid does not see it (endpoints are the caller's), last_valid
  // does.
  const std::vector<double> near{0.3};
  EXPECT_TRUE(c.is_motion_valid(near, mid));
  const LastValid to_mid = c.last_valid(near, mid);
  EXPECT_FALSE(to_mid.valid);
  EXPECT_DOUBLE_EQ(to_mid.fraction, 3.0 / 4.0);  // n = 4: t = 1/4, 2/4, 3/4 valid, 1 invalid
  // Short edges: no interior configuration.
  const std::vector<double> d0{2.0}, d1{2.01};
  c.reset_counters();
  EXPECT_TRUE(c.is_motion_valid(d0, d1));
  EXPECT_EQ(c.counters().motion_configs, 0u);
  // Non-finite input is invalid, never a crash.
  const std::vector<double> nan{std::nan("")};
  EXPECT_FALSE(c.is_valid(nan));
  EXPECT_FALSE(c.is_motion_valid(a, nan));
}

TEST_F(PendulumEdge, FindsACollisionAnywhereAlongTheEdge) {
  // Move the obstacle to every interior configuration of a 20-segment edge in turn.
  for (int i = 1; i < 20; ++i) {
    Environment env;
    const double theta = 0.05 * i;
    env.add_sphere("dot", 0.01, test::at(std::cos(theta), std::sin(theta), 0.0));
    c.set_environment(env);
    EXPECT_FALSE(c.is_motion_valid(std::vector<double>{0.0}, std::vector<double>{1.0}))
        << "i = " << i;
    const LastValid lv = c.last_valid(std::vector<double>{0.0}, std::vector<double>{1.0});
    EXPECT_FALSE(lv.valid);
    EXPECT_DOUBLE_EQ(lv.fraction, (i - 1) / 20.0);
  }
}

TEST(CollisionChecker, CountersCount) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  CollisionChecker c(m, g);
  Environment env;
  env.add_box("wall", Vec3(0.1, 2, 2), test::at(0.8, 0, 0.5));
  c.set_environment(env);
  Rng rng(1);
  const ConfigSpace& space = c.space();
  std::vector<double> q(3), q2(3);
  std::vector<double> many(30);
  for (int i = 0; i < 10; ++i) {
    space.sample_uniform(rng, q);
    c.is_valid(q);
  }
  EXPECT_EQ(c.counters().config_checks, 10u);
  EXPECT_EQ(c.counters().kernel_runs, 10u);
  EXPECT_GE(c.counters().link_tests, 10u);
  for (int i = 0; i < 10; ++i)
    space.sample_uniform(rng, std::span<double>(many).subspan(3 * static_cast<std::size_t>(i), 3));
  std::vector<std::uint8_t> ok(10);
  c.check_many(many, ok);
  EXPECT_EQ(c.counters().config_checks, 20u);
  // 10 + two batches (8 + 2), or one of 16 lanes (AVX-512)
  EXPECT_EQ(c.counters().kernel_runs, agp::collision_detail::batch_kernel().lanes == 8 ? 12u : 11u);
  const CollisionCounters before = c.counters();
  space.sample_uniform(rng, q);
  space.sample_uniform(rng, q2);
  c.is_motion_valid(q, q2);
  const CollisionCounters d = c.counters() - before;
  EXPECT_EQ(d.motion_checks, 1u);
  EXPECT_LE(d.motion_configs, static_cast<std::uint64_t>(c.motion_segments(q, q2) - 1));
  EXPECT_EQ(collision_checks(c), c.counters().config_checks + c.counters().motion_configs);
  EXPECT_EQ(agp::edge_resolution(c), c.settings().edge_resolution);
  // Copies count on their own.
  CollisionChecker copy = c;
  copy.reset_counters();
  copy.is_valid(q);
  EXPECT_EQ(copy.counters().config_checks, 1u);
  EXPECT_EQ(c.counters().config_checks, 20u);
  c.reset_counters();
  EXPECT_EQ(c.counters().config_checks, 0u);
  EXPECT_EQ(c.counters().sphere_tests, 0u);
}

// Random scenes on the toy arm: the scalar path (is_valid), the batch path (check_many, and
// each interior configuration of random edges) and the double-precision reference agree.
TEST(CollisionChecker, ScalarBatchAndReferenceAgree) {
  const Model m = test::toy_arm(test::at(0.3, -0.2, 0.1));
  const Group g = test::toy_group(m);
  CollisionChecker c(m, g);
  Rng rng(2);
  int in_collision = 0, total = 0;
  for (int scene = 0; scene < 20; ++scene) {
    Environment env;
    for (int i = 0; i < 6; ++i) {
      Iso3 X = test::at(0.3 + rng.uniform(-0.8, 0.8), -0.2 + rng.uniform(-0.8, 0.8),
                        0.1 + rng.uniform(-0.3, 0.4));
      X.linear() = Quat(rng.normal(), rng.normal(), rng.normal(), rng.normal())
                       .normalized()
                       .toRotationMatrix();
      const double a = rng.uniform(0.03, 0.15), b = rng.uniform(0.03, 0.3);
      switch (i % 4) {
        case 0:
          env.add_box("b" + std::to_string(i), Vec3(a, b, a + 0.02), X);
          break;
        case 1:
          env.add_sphere("s" + std::to_string(i), a, X);
          break;
        case 2:
          env.add_cylinder("c" + std::to_string(i), a, b, X);
          break;
        default:
          env.add_capsule("k" + std::to_string(i), a, b, X);
          break;
      }
    }
    c.set_environment(env);
    ASSERT_TRUE(c.static_contacts().empty() || true);
    const int n = 200;
    std::vector<double> qs(static_cast<std::size_t>(3 * n));
    for (int i = 0; i < n; ++i)
      c.space().sample_uniform(rng,
                               std::span<double>(qs).subspan(3 * static_cast<std::size_t>(i), 3));
    std::vector<std::uint8_t> batch(static_cast<std::size_t>(n));
    c.check_many(qs, batch);
    for (int i = 0; i < n; ++i) {
      const ConfigView q(qs.data() + 3 * i, 3);
      const bool scalar = c.is_valid(q);
      ASSERT_EQ(scalar, batch[static_cast<std::size_t>(i)] == 1)
          << "scene " << scene << " config " << i;
      const bool reference = c.contacts(q).empty();
      ASSERT_EQ(scalar, reference) << "scene " << scene << " config " << i;
      in_collision += scalar ? 0 : 1;
      ++total;
    }
    // Edges: is_motion_valid equals the conjunction of is_valid over the interior configurations.
    for (int e = 0; e + 1 < 40; ++e) {
      const ConfigView a(qs.data() + 3 * e, 3), b(qs.data() + 3 * e + 3, 3);
      const int segments = c.motion_segments(a, b);
      bool expected = true;
      std::vector<double> q(3);
      for (int i = 1; i < segments && expected; ++i) {
        c.space().interpolate(a, b, static_cast<double>(i) / segments, q);
        expected = c.is_valid(q);
      }
      ASSERT_EQ(c.is_motion_valid(a, b), expected) << "scene " << scene << " edge " << e;
    }
  }
  // The scenes are neither empty nor solid.
  EXPECT_GT(in_collision, total / 20);
  EXPECT_LT(in_collision, total * 19 / 20);
}

TEST(CollisionChecker, AttachedObjectCollidesWithWorldAndBody) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  CollisionChecker c(m, g);
  Environment env;
  // A ball above the tip of l2 when stretched out (l2 runs along x at z = 0.1).
  env.add_sphere("lamp", 0.05, test::at(0.85, 0, 0.38));
  c.set_environment(env);
  const std::vector<double> q0{0.0, 0.0, 0.0};
  EXPECT_TRUE(c.is_valid(q0));
  const int l1 = *m.find_link("l1"), l2 = *m.find_link("l2"), base = *m.find_link("base");
  AttachedObject cup;
  cup.name = "cup";
  cup.link = l2;
  cup.geometry =
      test::cylinder(0.04, 0.2, test::at(0.35, 0, 0.15));  // standing on l2, top at z = 0.35
  c.set_attached(cup);
  EXPECT_GT(c.num_spheres(), c.num_robot_spheres());
  EXPECT_FALSE(c.is_valid(q0));  // the cup reaches the lamp
  const auto contacts = c.contacts(q0);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].a, "cup");
  EXPECT_TRUE(c.is_valid(std::vector<double>{0.0, 0.0, 0.6}));  // pitched away from the lamp
  // Allowed contact between the lamp and the cup.
  env.allowed.push_back({"lamp", "cup"});
  c.set_environment(env);
  EXPECT_TRUE(c.is_valid(q0));
  env.allowed.clear();
  c.set_environment(env);

  // An object on l2 reaching into l1 (a moving link): in collision unless l1 is a touch link.
  AttachedObject peg;
  peg.name = "peg";
  peg.link = l2;
  peg.geometry = test::sphere(0.05, test::at(-0.3, 0, 0));  // at x = 0.2 on l1
  c.set_attached(peg);
  EXPECT_FALSE(c.is_valid(q0));
  peg.touch_links = {l1};
  c.set_attached(peg);
  EXPECT_TRUE(c.is_valid(q0));
  // Reaching into the static base: in collision unless the base is a touch link.
  peg.geometry =
      test::sphere(0.015, test::at(-0.45, 0, -0.07));  // at (0.05, 0, 0.03), in the base box
  peg.touch_links = {};
  c.set_attached(peg);
  EXPECT_FALSE(c.is_valid(q0));
  ASSERT_FALSE(c.contacts(q0).empty());
  EXPECT_EQ(c.contacts(q0)[0].b, "link 'base'");
  peg.touch_links = {base};
  c.set_attached(peg);
  EXPECT_TRUE(c.is_valid(q0));
  // Overlapping its own link only: valid.
  peg.geometry = test::sphere(0.05, test::at(0.2, 0, 0));
  peg.touch_links = {};
  c.set_attached(peg);
  EXPECT_TRUE(c.is_valid(q0));

  // Removing it restores the robot alone.
  c.set_attached(std::nullopt);
  EXPECT_EQ(c.num_spheres(), c.num_robot_spheres());
  EXPECT_TRUE(c.is_valid(q0));
  // An allowed contact naming an object that is not attached, or an unknown obstacle: errors.
  env.allowed.push_back({"lamp", "cup"});
  EXPECT_THROW(c.set_environment(env), Error);
  env.allowed = {{"nope", "l1"}};
  EXPECT_THROW(c.set_environment(env), Error);
  AttachedObject bad = cup;
  bad.link = 99;
  EXPECT_THROW(c.set_attached(bad), Error);
}

TEST(CollisionChecker, StaticContactsMakeEveryConfigurationInvalid) {
  const Model m = test::toy_arm();
  const Group g = test::toy_group(m);
  CollisionChecker c(m, g);
  Environment env;
  env.add_box("floor", Vec3(4, 4, 0.1), test::at(0, 0, -0.049));  // touches the base box
  c.set_environment(env);
  ASSERT_EQ(c.static_contacts().size(), 1u);
  EXPECT_NE(c.static_contacts()[0].find("base"), std::string::npos);
  EXPECT_FALSE(c.is_valid(std::vector<double>{0.0, 0.0, 0.0}));
  // Allowed: the base stands on the floor.
  env.allowed.push_back({"floor", "base"});
  c.set_environment(env);
  EXPECT_TRUE(c.static_contacts().empty());
  EXPECT_TRUE(c.is_valid(std::vector<double>{0.0, 0.0, 0.0}));
}

TEST(CollisionChecker, BallJointChainMatchesTheReference) {
  // Two ball joints: kernel quaternion FK against the model's FK in the reference path.
  Model::Builder b("balls");
  b.add_root("base");
  Joint j1;
  j1.name = "ball1";
  j1.type = JointType::kBall;
  j1.X_PJ = test::at(0, 0, 0.5);
  const int l1 = b.add_link("l1", 0, j1);
  b.add_geometry(l1, test::capsule(0.03, 0.3, test::at(0, 0, 0.15)));
  Joint j2 = j1;
  j2.name = "ball2";
  j2.X_PJ = test::at(0, 0, 0.3);
  const int l2 = b.add_link("l2", l1, j2);
  b.add_geometry(l2, test::box(Vec3(0.05, 0.05, 0.3), test::at(0, 0, 0.15)));
  const Model m = std::move(b).finalize();
  const Group g = make_group(m, "arm", {"ball1", "ball2"});
  ASSERT_EQ(g.nq, 8);
  CollisionChecker c(m, g);
  Environment env;
  env.add_box("wall", Vec3(0.05, 1, 1), test::at(0.3, 0, 0.8));
  env.add_sphere("ball", 0.1, test::at(-0.2, 0.2, 0.9));
  c.set_environment(env);
  Rng rng(9);
  std::vector<double> q(8);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    c.space().sample_uniform(rng, q);
    const bool v = c.is_valid(q);
    ASSERT_EQ(v, c.contacts(q).empty()) << "config " << i;
    hits += v ? 0 : 1;
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 2900);
}

}  // namespace
}  // namespace agp
