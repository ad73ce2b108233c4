#include "agp/planning/path_simplification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agp/planning/path.hpp"
#include "planning/toy_world.hpp"

namespace agp {
namespace {

using test::BoxChecker;
using test::BoxSpace;

// A zig-zag path of n waypoints from (0.1, 0.1) to (0.9, 0.1) around a wall at x in
// [0.45, 0.55], y < 0.6 (the way over it is y >= 0.6).
Path zigzag_over_wall(int n, Rng& rng) {
  Path p(2);
  p.push_back(std::vector<double>{0.1, 0.1});
  for (int i = 1; i + 1 < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    const double x = 0.1 + 0.8 * t;
    // Stay high near the wall, jitter elsewhere.
    const double y = (x > 0.3 && x < 0.7) ? rng.uniform(0.7, 0.9) : rng.uniform(0.1, 0.9);
    p.push_back(std::vector<double>{x, y});
  }
  p.push_back(std::vector<double>{0.9, 0.1});
  return p;
}

std::vector<test::Box> wall() {
  return {test::Box{{0.45, 0.0}, {0.55, 0.6}}};
}

TEST(PathSimplification, ShortcutKeepsEndpointsValidityAndShortens) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Path raw = zigzag_over_wall(30, rng);
    BoxChecker checker(2, wall(), 0.01);
    ASSERT_TRUE(is_path_valid(space, checker, raw, 0.0025)) << trial;
    const Path copy = raw;
    const SimplifyOutcome out =
        simplify_path(space, checker, raw, SimplifySettings{}, 0.0025, 77 + trial);
    EXPECT_TRUE(raw == copy);  // the raw path is untouched
    ASSERT_TRUE(out.valid);
    EXPECT_TRUE(std::equal(raw.front().begin(), raw.front().end(), out.path.front().begin()));
    EXPECT_TRUE(std::equal(raw.back().begin(), raw.back().end(), out.path.back().begin()));
    EXPECT_LT(path_length(space, out.path), path_length(space, raw));
    EXPECT_LT(out.path.size(), raw.size());
    BoxChecker oracle(2, wall(), 0.0001);
    EXPECT_TRUE(is_path_valid(space, oracle, out.path, 0.0001));
    // Lower bound: over the wall's top corner at (0.5, 0.6).
    const double best = std::hypot(0.4, 0.5) + std::hypot(0.4, 0.5);
    EXPECT_GE(path_length(space, out.path), best - 1e-9);
  }
}

// A raw path the caller validated: the re-validation skips exactly the edges kept from it. Two
// computations must agree: the configuration checks saved equal the fine states of the kept
// raw edges (n = ceil(length / resolution) each), and the path is the same.
TEST(PathSimplification, ValidatedRawEdgesAreNotCheckedTwice) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(5);
  SimplifySettings s;
  s.shortcut_attempts = 4;  // few cuts: most raw edges stay
  std::size_t trials_with_kept = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Path raw = zigzag_over_wall(12, rng);
    BoxChecker all(2, wall(), 0.01), skip(2, wall(), 0.01);
    const SimplifyOutcome a = simplify_path(space, all, raw, s, 0.0025, 40 + trial);
    const SimplifyOutcome b = simplify_path(space, skip, raw, s, 0.0025, 40 + trial, true);
    ASSERT_TRUE(a.valid && b.valid) << trial;
    ASSERT_TRUE(a.path == b.path) << trial;
    std::uint64_t kept_states = 0, kept_edges = 0;
    for (std::size_t i = 0; i + 1 < a.path.size(); ++i)
      for (std::size_t j = 0; j + 1 < raw.size(); ++j)
        if (std::equal(raw[j].begin(), raw[j].end(), a.path[i].begin()) &&
            std::equal(raw[j + 1].begin(), raw[j + 1].end(), a.path[i + 1].begin())) {
          const double n = std::ceil(space.distance(raw[j], raw[j + 1]) / 0.0025);
          kept_states += static_cast<std::uint64_t>(std::max(n, 1.0));
          ++kept_edges;
        }
    trials_with_kept += kept_states > 0;
    // The promise also says every waypoint is valid and every new edge passed is_motion_valid:
    // p[0] and each new edge's end waypoint are not checked again either (BoxChecker does not
    // say how it segments an edge, so no other state is skipped).
    ASSERT_FALSE(a.used_fine_fallback) << trial;
    const std::uint64_t new_edges = (a.path.size() - 1) - kept_edges;
    EXPECT_EQ(all.counters().config_checks - skip.counters().config_checks,
              kept_states + 1 + new_edges)
        << trial;
    // Without the promise every edge is checked: the same count as `all`.
    BoxChecker again(2, wall(), 0.01);
    (void)simplify_path(space, again, raw, s, 0.0025, 40 + trial, false);
    EXPECT_EQ(again.counters().config_checks, all.counters().config_checks) << trial;
  }
  EXPECT_GT(trials_with_kept, 10u);
}

TEST(PathSimplification, FreeSpaceCollapsesToTheStraightEdge) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(2);
  const Path raw = zigzag_over_wall(20, rng);
  BoxChecker checker(2, {}, 0.01);
  const SimplifyOutcome out = simplify_path(space, checker, raw, SimplifySettings{}, 0.0025, 3);
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(out.path.size(), 2u);
}

TEST(PathSimplification, DeterministicPerSeed) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(3);
  const Path raw = zigzag_over_wall(40, rng);
  SimplifySettings s;
  s.shortcut_attempts = 5;  // few attempts: the result depends on the draws
  BoxChecker c1(2, wall(), 0.01), c2(2, wall(), 0.01);
  const Path a = simplify_path(space, c1, raw, s, 0.0025, 10).path;
  const Path b = simplify_path(space, c2, raw, s, 0.0025, 10).path;
  EXPECT_TRUE(a == b);
  bool some_differ = false;
  for (std::uint64_t seed = 11; seed < 20 && !some_differ; ++seed)
    some_differ = !(simplify_path(space, c1, raw, s, 0.0025, seed).path == a);
  EXPECT_TRUE(some_differ);
}

TEST(PathSimplification, SmoothingKeepsValidity) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(4);
  SimplifySettings s;
  s.smooth = true;
  s.smoothing_iterations = 5;
  for (int trial = 0; trial < 10; ++trial) {
    const Path raw = zigzag_over_wall(25, rng);
    BoxChecker checker(2, wall(), 0.01);
    const SimplifyOutcome out = simplify_path(space, checker, raw, s, 0.0025, trial);
    ASSERT_TRUE(out.valid);
    EXPECT_LE(out.path.size(), s.smoothing_max_waypoints);
    BoxChecker oracle(2, wall(), 0.0001);
    EXPECT_TRUE(is_path_valid(space, oracle, out.path, 0.0001));
    EXPECT_LT(path_length(space, out.path), path_length(space, raw));
  }
}

// Partial shortcuts run after the vertex shortcutting with the same draws before them: they
// only shorten its result, never below the way over the wall's corner, and the result clears
// the wall but for what the fine resolution allows. With the raw path known fine-valid, the pieces
// of raw edges a cut leaves are not checked again (fewer checks, the same path: the wall is thick,
// so no check of a piece could fail).
TEST(PathSimplification, PartialShortcutsShortenWhatVertexShortcutsLeave) {
  const BoxSpace space(2, 0.0, 1.0);
  Rng rng(8);
  SimplifySettings vertex, partial;
  partial.partial_shortcut_attempts = 100;
  int shorter = 0;
  std::uint64_t saved = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Path raw = zigzag_over_wall(30, rng);
    BoxChecker c0(2, wall(), 0.01), c1(2, wall(), 0.01), c2(2, wall(), 0.01);
    const SimplifyOutcome a = simplify_path(space, c0, raw, vertex, 0.0025, 90 + trial, true);
    const SimplifyOutcome b = simplify_path(space, c1, raw, partial, 0.0025, 90 + trial, true);
    const SimplifyOutcome c = simplify_path(space, c2, raw, partial, 0.0025, 90 + trial, false);
    ASSERT_TRUE(a.valid && b.valid && c.valid) << trial;
    EXPECT_TRUE(b.path == c.path) << trial;
    EXPECT_TRUE(std::equal(raw.front().begin(), raw.front().end(), b.path.front().begin()));
    EXPECT_TRUE(std::equal(raw.back().begin(), raw.back().end(), b.path.back().begin()));
    const double la = path_length(space, a.path), lb = path_length(space, b.path);
    EXPECT_LE(lb, la + 1e-12) << trial;
    shorter += lb < la - 1e-6;
    const double best = std::hypot(0.4, 0.5) + std::hypot(0.4, 0.5);
    EXPECT_GE(lb, best - 1e-9) << trial;
    // Cuts hug the wall's corner: the fine guarantee is states spaced <= 0.0025, so an edge
    // may clip the corner by half that between two of them.
    EXPECT_FALSE(test::path_hits_boxes(b.path, wall(), 0.0025 / 2.0)) << trial;
    const std::uint64_t known = c1.counters().config_checks + c1.counters().motion_configs;
    const std::uint64_t unknown = c2.counters().config_checks + c2.counters().motion_configs;
    EXPECT_LE(known, unknown) << trial;
    saved += unknown - known;
  }
  EXPECT_GT(shorter, 15);
  EXPECT_GT(saved, 0u);
  SimplifySettings bad;
  bad.partial_shortcut_attempts = 1;
  bad.partial_shortcut_range = 0.0;
  EXPECT_NE(bad.problem().find("partial_shortcut_range"), std::string::npos);
}

// The pieces of raw edges that partial shortcuts keep unchecked still lie within half the fine
// resolution of a checked state: behind a coarse checker that steps over thin walls, the result
// clears the walls shrunk by that much, whether the raw path was validated by the caller or not.
TEST(PathSimplification, PartialShortcutsKeepTheFineGuarantee) {
  const BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> thin{test::Box{{0.49, 0.0}, {0.51, 0.6}}};
  Rng rng(6);
  SimplifySettings s;
  s.partial_shortcut_attempts = 200;
  s.partial_shortcut_range = 1.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Path raw = zigzag_over_wall(30, rng);
    ASSERT_FALSE(test::path_hits_boxes(raw, thin, 0.0));
    for (const bool raw_valid : {true, false}) {
      BoxChecker checker(2, thin, 0.05);
      ASSERT_TRUE(is_path_valid(space, checker, raw, 0.0125));
      const SimplifyOutcome out = simplify_path(space, checker, raw, s, 0.0125, trial, raw_valid);
      ASSERT_TRUE(out.valid);
      EXPECT_FALSE(test::path_hits_boxes(out.path, thin, 0.0125 / 2.0)) << trial << raw_valid;
    }
  }
}

// A SegmentingBoxChecker that also records the states its edge checks visit.
class RecordingChecker : public test::SegmentingBoxChecker {
 public:
  using SegmentingBoxChecker::SegmentingBoxChecker;
  bool is_motion_valid(ConfigView a, ConfigView b) {
    const int n = motion_segments(a, b);
    std::vector<double> q(a.size());
    for (int k = 1; k < n; ++k) {
      for (std::size_t i = 0; i < a.size(); ++i)
        q[i] = a[i] + static_cast<double>(k) / n * (b[i] - a[i]);
      if (!is_valid(ConfigView(q))) return false;  // is_valid records it
    }
    return true;
  }
};

// The fine guarantee, computed apart from the validation code: along every edge of a returned
// path, the states some check visited (on the edge's segment: the raw path's fine check
// covers the pieces of raw edges) include both ends and are spaced <= the fine resolution.
// For every post-processing (vertex and partial shortcuts, smoothing) with the raw path
// validated by the caller as the planners do, behind a coarse checker that steps over thin
// walls.
TEST(PathSimplification, EveryReturnedEdgeIsCoveredAtTheFineResolution) {
  const BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> thin{test::Box{{0.49, 0.0}, {0.51, 0.6}}};
  const double coarse = 0.05, fine = 0.0125;
  Rng rng(12);
  for (int variant = 0; variant < 4; ++variant) {
    SimplifySettings s;
    s.partial_shortcut_attempts = variant & 1 ? 100 : 0;
    s.smooth = (variant & 2) != 0;
    for (int trial = 0; trial < 12; ++trial) {
      const Path raw = zigzag_over_wall(20, rng);
      RecordingChecker checker(2, thin, coarse);
      // The planners' history of a raw path: waypoints checked, edges checked, then the fine
      // re-validation between the checker's states.
      for (std::size_t i = 0; i < raw.size(); ++i) ASSERT_TRUE(checker.is_valid(raw[i]));
      for (std::size_t i = 0; i + 1 < raw.size(); ++i)
        ASSERT_TRUE(checker.is_motion_valid(raw[i], raw[i + 1]));
      std::vector<double> scratch(2);
      ASSERT_EQ(first_invalid_edge(space, checker, raw, fine, ConfigSpan(scratch), CheckEveryEdge{},
                                   PathHistory::kCheckerAccepted),
                raw.size());
      const SimplifyOutcome out = simplify_path(space, checker, raw, s, fine, trial, true);
      ASSERT_TRUE(out.valid);
      for (std::size_t e = 0; e + 1 < out.path.size(); ++e) {
        const ConfigView a = out.path[e], b = out.path[e + 1];
        const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
        std::vector<double> ts;
        for (const auto& q : checker.checked) {
          const double t = len > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (len * len) : 0;
          if (t < -1e-9 || t > 1 + 1e-9) continue;
          if (std::hypot(a[0] + t * dx - q[0], a[1] + t * dy - q[1]) > 1e-9) continue;
          ts.push_back(std::clamp(t, 0.0, 1.0));
        }
        std::sort(ts.begin(), ts.end());
        ASSERT_FALSE(ts.empty()) << variant << " " << trial << " " << e;
        EXPECT_LE(ts.front() * len, 1e-9) << variant << " " << trial << " " << e;
        EXPECT_GE(ts.back() * len, len - 1e-9) << variant << " " << trial << " " << e;
        double gap = 0.0;
        for (std::size_t k = 1; k < ts.size(); ++k) gap = std::max(gap, (ts[k] - ts[k - 1]) * len);
        EXPECT_LE(gap, fine + 1e-9) << "variant " << variant << " trial " << trial << " edge " << e;
      }
    }
  }
}

// A coarse checker (resolution 0.05) steps over a wall 0.02 thick: shortcuts it accepts cross
// the wall, the fine re-validation (0.0125) catches them, and the redo with fine-checked edges
// returns a path that an exact oracle finds clear of the wall shrunk by 0.0125 / 2.
TEST(PathSimplification, FineRevalidationCatchesWhatTheCheckerMissed) {
  const BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> thin{test::Box{{0.49, 0.0}, {0.51, 0.6}}};
  Rng rng(5);
  int fallbacks = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Path raw = zigzag_over_wall(30, rng);
    BoxChecker checker(2, thin, 0.05);
    ASSERT_FALSE(test::path_hits_boxes(raw, thin, 0.0));
    const SimplifyOutcome out =
        simplify_path(space, checker, raw, SimplifySettings{}, 0.0125, trial);
    ASSERT_TRUE(out.valid);
    fallbacks += out.used_fine_fallback ? 1 : 0;
    EXPECT_FALSE(test::path_hits_boxes(out.path, thin, 0.0125 / 2.0)) << trial;
  }
  EXPECT_GT(fallbacks, 0);
}

// PathHistory::kCheckerAccepted: an edge the checker accepted is re-validated only between its
// own states. Checked against an independent computation on single edges of every length (zero
// and shorter than the coarse spacing included) at an integer and a non-integer ratio of the
// two resolutions: no state the checker or a waypoint already covered is checked again, the
// union of the checker's states and the new ones is spaced <= the fine resolution, never more
// states are checked than without the promise, and on long edges fewer.
TEST(PathValidation, CheckerAcceptedEdgesAddOnlyTheStatesBetween) {
  const BoxSpace space(2, 0.0, 1.0);
  const double coarse = 0.01;
  Rng rng(11);
  for (const double fine : {coarse / 4.0, 0.003}) {
    std::uint64_t plain_long = 0, checked_long = 0;
    for (int trial = 0; trial < 400; ++trial) {
      test::SegmentingBoxChecker checker(2, {}, coarse);
      const std::vector<double> a{rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)};
      const double length = trial % 10 == 0 ? 0.0 : coarse * rng.uniform(0.0, 40.0);
      const double angle = rng.uniform(0.0, 6.283185307179586);
      const std::vector<double> b{a[0] + length * std::cos(angle), a[1] + length * std::sin(angle)};
      Path p(2);
      p.push_back(a);
      p.push_back(b);
      ASSERT_TRUE(checker.is_motion_valid(p[0], p[1]));
      std::vector<double> scratch(2);
      ASSERT_EQ(first_invalid_edge(space, checker, p, fine, ConfigSpan(scratch), CheckEveryEdge{},
                                   PathHistory::kCheckerAccepted),
                2u);
      // Parameters along the edge: the checker's own states, the endpoints, the new ones.
      const int nc = checker.motion_segments(p[0], p[1]);
      std::vector<double> covered{0.0, 1.0};
      for (int j = 1; j < nc; ++j) covered.push_back(static_cast<double>(j) / nc);
      std::vector<double> added;
      for (const auto& q : checker.checked) {
        ASSERT_GT(length, 0.0) << trial;
        added.push_back(((q[0] - a[0]) * (b[0] - a[0]) + (q[1] - a[1]) * (b[1] - a[1])) /
                        (length * length));
      }
      for (const double t : added)
        for (const double c : covered) EXPECT_GT(std::abs(t - c) * length, 1e-12) << trial;
      std::vector<double> all = covered;
      all.insert(all.end(), added.begin(), added.end());
      std::sort(all.begin(), all.end());
      for (std::size_t i = 1; i < all.size(); ++i)
        EXPECT_LE((all[i] - all[i - 1]) * length, fine * (1.0 + 1e-9)) << trial;
      const double n = std::max(1.0, std::ceil(length / fine));
      const auto plain = static_cast<std::uint64_t>(n) - 1;  // interior states, waypoints known
      EXPECT_LE(added.size(), plain) << trial;
      if (length >= 8.0 * coarse) {
        plain_long += plain;
        checked_long += added.size();
      }
    }
    // A ratio of 4 saves a quarter of the states of a long edge; 3.33 rounds the grid up to 4
    // per checker segment and saves about a tenth.
    ASSERT_GT(plain_long, 0u);
    const double bound = fine == coarse / 4.0 ? 0.8 : 0.95;
    EXPECT_LT(static_cast<double>(checked_long), bound * static_cast<double>(plain_long)) << fine;
  }
}

// The promise skips states, never the check: a wall thinner than the checker's spacing, which
// its edge check steps over, is still found between its states.
TEST(PathValidation, CheckerAcceptedEdgesStillFindAThinWall) {
  const BoxSpace space(2, 0.0, 1.0);
  const std::vector<test::Box> thin{test::Box{{0.5, 0.0}, {0.504, 1.0}}};
  Rng rng(12);
  int stepped_over = 0;
  for (int trial = 0; trial < 300; ++trial) {
    test::SegmentingBoxChecker checker(2, thin, 0.01);
    Path p(2);
    p.push_back(std::vector<double>{rng.uniform(0.3, 0.49), rng.uniform(0.1, 0.9)});
    p.push_back(std::vector<double>{rng.uniform(0.51, 0.7), rng.uniform(0.1, 0.9)});
    if (!checker.is_motion_valid(p[0], p[1])) continue;  // the coarse check saw the wall
    ++stepped_over;
    std::vector<double> scratch(2);
    EXPECT_EQ(first_invalid_edge(space, checker, p, 0.0025, ConfigSpan(scratch), CheckEveryEdge{},
                                 PathHistory::kCheckerAccepted),
              0u)
        << trial;
  }
  EXPECT_GT(stepped_over, 50);
}

TEST(PathSimplification, FirstInvalidEdgeFindsTheEdge) {
  const BoxSpace space(2, 0.0, 1.0);
  BoxChecker checker(2, wall(), 0.01);
  Path p(2);
  p.push_back(std::vector<double>{0.1, 0.1});
  p.push_back(std::vector<double>{0.1, 0.8});
  p.push_back(std::vector<double>{0.9, 0.8});
  p.push_back(std::vector<double>{0.2, 0.2});  // crosses the wall
  std::vector<double> scratch(2);
  EXPECT_EQ(first_invalid_edge(space, checker, p, 0.01, ConfigSpan(scratch)), 2u);
  Path q(2);
  q.push_back(std::vector<double>{0.5, 0.3});  // inside the wall
  EXPECT_EQ(first_invalid_edge(space, checker, q, 0.01, ConfigSpan(scratch)), 0u);
  Path one(2);
  one.push_back(std::vector<double>{0.1, 0.1});
  EXPECT_EQ(first_invalid_edge(space, checker, one, 0.01, ConfigSpan(scratch)), 1u);
  EXPECT_TRUE(is_path_valid(space, checker, one, 0.01));
}

}  // namespace
}  // namespace agp
