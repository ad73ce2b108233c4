#pragma once
// Guided planning, thesis 2.3.4, Algorithm 2 (AGPPLANNER): a bidirectional RRT whose samples are
// drawn from dynamic Gaussians centred on the attractors of a similar, previously solved task.
// Line numbers of Algorithm 2 are given in the comments of guided_plan().
//
// Reading of the algorithm (and the choices the thesis leaves open, all settings below):
//  * Both trees are guided: the start tree takes the attractors in order, the goal tree in
//    reverse order (2.3.4, after Algorithm 2). Each tree has its own current attractor and
//    radius; "Swap Trinit and Trgoal" (line 26) swaps them along with the trees, so lines 8-25
//    always act on the tree of this iteration, T1.
//  * SAMPLE(a, r) (line 8): a itself when r = 0, uniform when r = inf, else
//    space.sample_gaussian(a, sigma = r).
//  * INTERPOLATIONVALID(c1, c2) (line 11): the straight edge between the closest node of each
//    tree to the sample, checked with the checker's is_motion_valid after its midpoint alone
//    (internal::interpolation_valid), every guided iteration
//    (every iteration when connect_when_uniform is off; see the uniform phase below). A pair
//    that failed is not checked again while the nearest pair stays the same (the answer could
//    not change), which saves checks when the sampler keeps returning an attractor.
//  * NODEEXPANSION(c1, crand, e) (line 14): one EXTEND step of at most `range` (the RRT's).
//  * INCREASE(radius) (line 16): "small at first and then gradually increase": 0 -> radius_first,
//    then multiplied by radius_factor (default) or incremented by radius_increment.
//  * threshold1 (line 17) and threshold2 (line 22) are space-metric distances (radians for a
//    joint space). The thesis asks that uniform sampling start (threshold1) before a blocked
//    attractor is counted as reached (threshold2): with the defaults, 9 failed expansions make
//    the Gaussian uniform while the tree must come within 0.25 rad of the attractor to move on.
//  * A blocked attractor (the thesis does not say what follows lines 17-18 if the uniform tree
//    never comes within threshold2 of a1): with `skip_blocked` (default), once a tree has
//    sampled uniformly for `blocked_uniform_iterations` of its iterations it gives a1 up and
//    takes the next attractor with radius 0 (lines 23-24), as line 22 would have had the tree
//    reached it. Past the last target (the other root, or the last attractor with kUniform)
//    the tree takes the next example's attractors, when guided_plan was given several
//    examples (closest first; AGP passes up to AgpSettings::max_examples), else it samples
//    uniformly for `recycle_iterations` iterations and takes the first example again, with
//    a uniform phase twice as long before each later round (recycling; 0: it stays uniform).
//    A tree gives an attractor up when it cannot reach it from where it stands; after a
//    uniform phase it stands elsewhere, and the attractors may lead it then. On the thesis
//    scenes the longest queries were of this kind: both trees had given every example up
//    while the goal tree was still stuck by its root in a pocket, and the rest was plain
//    RRT-Connect (docs/agp.md measures 128). Without skip_blocked (the thesis literal: one example)
//    a tree whose first attractor is blocked, e.g. by an obstacle that moved since the example,
//    keeps sampling uniformly for the rest of the query and the example's later attractors are
//    never used. On the thesis scenes most of the long queries were such (docs/agp.md gives the
//    measurements behind 32 iterations and 3 examples).
//  * Line 21, "closest node to a1 in T1", is kept incrementally: trees only grow, so only new
//    nodes can come closer; it is recomputed by one nearest-neighbour query when the attractor
//    changes (or nodes are pruned). Same result as a query per iteration.
//  * Past the last attractor (the thesis does not say): by default the tree aims at the other
//    tree's root (c_goal for the start tree, c_init for the goal tree), the end of the path the
//    attractors describe; then it samples uniformly. AfterLastAttractor::kUniform goes uniform
//    at once.
//  * Uniform phase (the thesis does not say which bidirectional RRT runs once a tree samples
//    uniformly): with `connect_when_uniform` (default), an iteration that sampled uniformly
//    (radius past threshold1, or attractors exhausted) is an RRT-Connect iteration: after the
//    EXTEND of line 14 the other tree CONNECTs greedily towards the new node, and line 11's
//    bridge test is skipped (the CONNECT joins the trees; the test cost 45 % of AGP's checks
//    on thesis_b). Algorithm 2 taken
//    literally would then be an extend-extend RRT with only line 11's bridge test, slower than
//    the RRT-Connect AGP is compared with, so a misleading example would cost more than none
//    (compare agp bench --agp connect_when_uniform=0 and =1 on thesis_c or thesis_d).
//  * An empty attractor list is plain RRT-Connect (line 2).
// Found paths are re-validated at the fine resolution and post-processed as RRT-Connect's
// (agp/planning/tree_search.hpp); the raw path is kept for attractor extraction (thesis 2.4).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/path.hpp"
#include "agp/planning/planner_result.hpp"
#include "agp/planning/planner_settings.hpp"
#include "agp/planning/rrt_connect.hpp"
#include "agp/planning/tree_search.hpp"

namespace agp {

enum class RadiusGrowth : std::uint8_t { kMultiplicative, kAdditive };
enum class AfterLastAttractor : std::uint8_t { kOtherRoot, kUniform };

struct GuidedPlanningSettings {
  PlannerSettings planner;  // range, limits, seed, post-processing, validation
  RadiusGrowth radius_growth = RadiusGrowth::kMultiplicative;
  double radius_first = 0.05;     // first radius after a failed expansion from radius 0
  double radius_factor = 1.5;     // kMultiplicative: radius *= factor (> 1)
  double radius_increment = 0.1;  // kAdditive: radius += increment (> 0)
  double threshold1 = 1.0;        // radius above which sampling is uniform (line 17)
  double threshold2 = 0.25;       // attractor reached: next attractor (line 22)
  AfterLastAttractor after_last = AfterLastAttractor::kOtherRoot;
  bool connect_when_uniform = true;  // uniform-phase iterations are RRT-Connect's (see above)
  bool skip_blocked = true;          // give a blocked attractor up (see above)
  std::uint64_t blocked_uniform_iterations = 32;  // its uniform iterations before it is given up
  // skip_blocked: a tree that gave every example up samples uniformly for this many iterations,
  // then takes the examples again; each later uniform phase twice as long (0: never again).
  std::uint64_t recycle_iterations = 128;

  std::string problem() const {
    std::ostringstream os;
    const std::string p = planner.problem();
    if (!p.empty()) {
      os << p;
    } else if (!(std::isfinite(radius_first) && radius_first > 0.0)) {
      os << "radius_first must be finite and > 0, got " << radius_first;
    } else if (radius_growth == RadiusGrowth::kMultiplicative &&
               !(std::isfinite(radius_factor) && radius_factor > 1.0)) {
      os << "radius_factor must be finite and > 1, got " << radius_factor;
    } else if (radius_growth == RadiusGrowth::kAdditive &&
               !(std::isfinite(radius_increment) && radius_increment > 0.0)) {
      os << "radius_increment must be finite and > 0, got " << radius_increment;
    } else if (!(threshold1 >= 0.0)) {  // +inf allowed: never uniform
      os << "threshold1 must be >= 0, got " << threshold1;
    } else if (!(std::isfinite(threshold2) && threshold2 > 0.0)) {
      os << "threshold2 must be finite and > 0, got " << threshold2;
    }
    return os.str();
  }
  void validate() const {
    const std::string p = problem();
    AGP_DEMAND(p.empty(), "guided planning settings: " << p);
  }
};

namespace internal {

// The guidance state of one tree: its attractor sequence and where it is in it.
struct TreeGuide {
  Path targets;                    // attractors in this tree's order (+ the other root, see above)
  std::size_t current = 0;         // index in targets; == targets.size() when exhausted
  double radius = 0.0;             // radius1 of Algorithm 2 for this tree
  std::uint64_t uniform_left = 0;  // skip_blocked: uniform iterations before a1 is given up
  std::size_t example = 0;         // index of the example whose attractors these are
  std::uint64_t cycles = 0;        // times it took the examples again (recycle_iterations)
  std::uint64_t exhausted_left = 0;  // uniform iterations before it takes them again
  bool exhausted = false;            // every target of every example given up
  double best_sq = std::numeric_limits<double>::infinity();  // line 21, squared

  bool active() const { return current < targets.size(); }
  ConfigView attractor() const { return targets[current]; }
};

// Line 11's INTERPOLATIONVALID(c1, c2): the straight edge between a node of each tree. The two
// nodes are usually far apart and the edge blocked, most often at its middle already, so the
// midpoint is checked alone first (one state costs about half of the checker's SIMD batch of
// eight, with which a failing edge check starts) and the edge only when it passed. A blocked
// midpoint refutes the edge, so the answer is the edge check's, or stricter when the midpoint
// falls between the checker's samples.
template <Space S, ValidityChecker C>
bool interpolation_valid(const S& space, C& checker, ConfigView a, ConfigView b, ConfigSpan mid) {
  space.interpolate(a, b, 0.5, mid);
  return checker.is_valid(ConfigView(mid)) && checker.is_motion_valid(a, b);
}

}  // namespace internal

// Algorithm 2. `examples` holds the attractor lists of one or more examples, closest first
// (each a Path used as a list of configurations); a tree moves on to the next example once it
// has given up the last target of the current one (skip_blocked, see above). One list is the
// thesis's Algorithm 2.
template <Space S, ValidityChecker C, class NN>
PlannerResult guided_plan(const S& space, C& checker, ConfigView start, ConfigView goal,
                          std::span<const Path> examples, const GuidedPlanningSettings& settings,
                          PlannerWorkspace<NN>& ws) {
  const PlannerSettings& ps = settings.planner;
  QueryRecorder<C> rec(checker, ps.seed);
  std::string message;
  {
    const std::string p = settings.problem();
    if (!p.empty()) return rec.fail(PlanStatus::kInvalidInput, "invalid settings: " + p);
  }
  // Line 2: no attractors, plain RRT-Connect (which validates the query itself).
  const auto has_attractors = [](const Path& p) { return !p.empty(); };
  if (std::none_of(examples.begin(), examples.end(), has_attractors))
    return rrt_connect(space, checker, start, goal, ps, ws);

  if (auto bad = check_query(space, checker, start, goal, ps, message))
    return rec.fail(*bad, std::move(message));
  const auto nq = static_cast<std::size_t>(space.nq());
  for (std::size_t e = 0; e < examples.size(); ++e) {
    const Path& attractors = examples[e];
    if (attractors.empty()) continue;
    if (attractors.nq() != nq) {
      std::ostringstream os;
      os << "attractors of example " << e << " have " << attractors.nq() << " values, the space "
         << nq;
      return rec.fail(PlanStatus::kInvalidInput, os.str());
    }
    for (std::size_t i = 0; i < attractors.size(); ++i) {
      if (!space.is_finite(attractors[i]) || !space.within_limits(attractors[i])) {
        std::ostringstream os;
        os << "attractor " << i << " of example " << e
           << " is not finite or out of the joint limits";
        return rec.fail(PlanStatus::kInvalidInput, os.str());
      }
    }
  }

  const double fine_resolution = ps.validation.fine_resolution(checker);
  const double threshold2_sq = settings.threshold2 * settings.threshold2;
  const double kInf = std::numeric_limits<double>::infinity();
  const Deadline deadline(ps.time_limit_s, ps.max_iterations);
  Rng rng(ps.seed);
  ws.reset(space, start, goal, ps.reserve_nodes);
  if (start_is_goal(space, start, goal, ws)) {
    rec.end_search(ws, 0);
    return rec.solve(space, checker, ws.path, ps, fine_resolution);
  }
  PlannerStats& stats = rec.result().stats;
  const auto& metric = ws.nearest[0].metric();  // squared space distance

  // Lines 3-6: the start tree aims at the first attractor, the goal tree at the last; radii 0.
  // A tree's targets are its example's attractors in its order, then (kOtherRoot) the other
  // tree's root; best_sq is line 21's distance for the first of them.
  internal::TreeGuide guide[2];
  const auto load_example = [&](int t, std::size_t e) {
    internal::TreeGuide& tg = guide[t];
    const Path& attractors = examples[e];
    tg.example = e;
    tg.current = 0;
    tg.radius = 0.0;
    tg.targets.reset(nq);
    tg.targets.reserve(attractors.size() + 1);
    for (std::size_t i = 0; i < attractors.size(); ++i)
      tg.targets.push_back(attractors[t == 0 ? i : attractors.size() - 1 - i]);
    if (settings.after_last == AfterLastAttractor::kOtherRoot)
      tg.targets.push_back(t == 0 ? goal : start);
    tg.best_sq = ws.nearest[t].nearest(ws.trees[t], tg.attractor()).distance_squared;
  };
  // The next example with attractors after e (examples.size() if none).
  const auto next_example = [&](std::size_t e) {
    do ++e;
    while (e < examples.size() && examples[e].empty());
    return e;
  };
  for (int t = 0; t < 2; ++t) load_example(t, next_example(static_cast<std::size_t>(-1)));
  const ConfigSpan c_rand(ws.q_sample);
  const ConfigSpan q_new(ws.q_new);
  NodeIndex failed_pair[2] = {kNoParent, kNoParent};  // last pair (start tree, goal tree) failed

  // Lines 16-19: INCREASE(radius); uniform past threshold1.
  auto increase_radius = [&](internal::TreeGuide& tg) {
    if (!tg.active() || tg.radius == kInf) return;
    ++stats.radius_increases;
    if (tg.radius == 0.0) {
      tg.radius = settings.radius_first;
    } else if (settings.radius_growth == RadiusGrowth::kMultiplicative) {
      tg.radius *= settings.radius_factor;
    } else {
      tg.radius += settings.radius_increment;
    }
    if (tg.radius > settings.threshold1) {
      tg.radius = kInf;  // line 18
      tg.uniform_left = settings.blocked_uniform_iterations;
    }
  };
  // Lines 23-24 (next attractor, radius 0), also taken by skip_blocked.
  auto next_attractor = [&](internal::TreeGuide& tg, int t) {
    ++tg.current;
    tg.radius = 0.0;
    if (!tg.active()) tg.uniform_left = settings.blocked_uniform_iterations;
    tg.best_sq =
        tg.active() ? ws.nearest[t].nearest(ws.trees[t], tg.attractor()).distance_squared : kInf;
  };
  // A candidate path failed the fine re-validation and lost a tree branch. The expansion that
  // grew that branch failed after all (its edge passed the coarse check only), so the tree's
  // radius grows as for a trapped expansion; otherwise a sampler aiming at the same attractor
  // regrows the same invalid edge forever. A pruned subtree may also have held the node
  // closest to an attractor (line 21).
  auto after_rejection = [&](const std::size_t(&alive_before)[2]) {
    for (int t = 0; t < 2; ++t) {
      if (ws.trees[t].num_alive() < alive_before[t]) increase_radius(guide[t]);
      if (guide[t].active())
        guide[t].best_sq =
            ws.nearest[t].nearest(ws.trees[t], guide[t].attractor()).distance_squared;
    }
  };

  int t1 = 0;  // the tree of this iteration (line 26 swaps it)
  std::uint64_t iteration = 0;
  // Line 7.
  for (; !deadline.expired(iteration); ++iteration, t1 = 1 - t1) {
    const int t2 = 1 - t1;
    internal::TreeGuide& g = guide[t1];
    if (settings.skip_blocked && (g.radius == kInf || !g.active())) {
      // Give a blocked attractor up (see the top); past the last target, the next example.
      const bool last = g.current + 1 >= g.targets.size();
      const std::size_t e = next_example(g.example);
      if (last && e >= examples.size()) {
        // Nothing left to give it up for: this tree stays uniform, or with recycle_iterations
        // takes the examples again after a uniform phase twice as long as the last.
        if (settings.recycle_iterations > 0) {
          if (!g.exhausted) {
            g.exhausted = true;
            const std::uint64_t k = std::min<std::uint64_t>(g.cycles, 20);  // doubling, saturated
            const std::uint64_t r = settings.recycle_iterations;
            const std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
            g.exhausted_left = r > (most >> k) ? most : (r << k);
          } else if (g.exhausted_left > 0) {
            --g.exhausted_left;
          } else {
            g.exhausted = false;
            ++g.cycles;
            ++stats.examples_recycled;
            load_example(t1, next_example(static_cast<std::size_t>(-1)));
          }
        }
      } else if (g.uniform_left > 0) {
        --g.uniform_left;
      } else if (!last) {
        ++stats.attractor_skips;
        next_attractor(g, t1);
      } else {
        ++stats.examples_switched;
        load_example(t1, e);
      }
    }
    // Line 8: c_rand <- SAMPLE(a1, radius1).
    const bool uniform = !g.active() || g.radius == kInf;
    if (uniform) {
      space.sample_uniform(rng, c_rand);
    } else if (g.radius == 0.0) {
      const ConfigView a = g.attractor();
      std::copy(a.begin(), a.end(), c_rand.begin());
    } else {
      space.sample_gaussian(rng, g.attractor(), g.radius, c_rand);
    }
    // Lines 9-10: the closest node of each tree to the sample.
    const NodeIndex c1 = ws.nearest[t1].nearest(ws.trees[t1], ConfigView(c_rand)).index;
    // A uniform-phase iteration with connect_when_uniform is RRT-Connect's own (see the top).
    const bool bridge = !(uniform && settings.connect_when_uniform);
    const NodeIndex c2 =
        bridge ? ws.nearest[t2].nearest(ws.trees[t2], ConfigView(c_rand)).index : kNoParent;
    // Lines 11-13: if the straight edge between them is valid, MAKEPATH.
    const NodeIndex n0 = t1 == 0 ? c1 : c2;  // node in the start tree
    const NodeIndex n1 = t1 == 0 ? c2 : c1;  // node in the goal tree
    if (bridge) ++stats.interpolation_tests;
    if (bridge && !(n0 == failed_pair[0] && n1 == failed_pair[1]) &&
        !is_rejected_bridge(ws, n0, n1)) {
      const ConfigView q0 = ws.trees[0].config(n0);
      const ConfigView q1 = ws.trees[1].config(n1);
      if (internal::interpolation_valid(space, checker, q0, q1, ConfigSpan(ws.q_scratch))) {
        const bool same = space.distance(q0, q1) == 0.0;
        assemble_path(ws, n0, n1, same);
        const std::size_t alive_before[2] = {ws.trees[0].num_alive(), ws.trees[1].num_alive()};
        if (validate_candidate(space, checker, ws, n0, n1, same, fine_resolution, stats)) {
          rec.end_search(ws, iteration + 1);
          return rec.solve(space, checker, ws.path, ps, fine_resolution);
        }
        after_rejection(alive_before);
      } else {
        failed_pair[0] = n0;
        failed_pair[1] = n1;
      }
    }
    // A rejected candidate may have pruned c1 (it was on the failed path): a node grown from
    // it would hang under a dead branch and bring the same invalid edge back every time.
    if (!ws.trees[t1].alive(c1)) continue;
    // Line 14: c_exp <- NODEEXPANSION(c1, c_rand, e).
    const ExtendResult exp = extend(space, checker, ws.trees[t1], ws.nearest[t1], c1,
                                    ConfigView(c_rand), ps.range, q_new);
    if (uniform && settings.connect_when_uniform && exp.status != ExtendStatus::kTrapped) {
      // Uniform phase: RRT-Connect's CONNECT of the other tree towards the new node.
      ws.q_scratch.assign(ws.trees[t1].config(exp.node).begin(),
                          ws.trees[t1].config(exp.node).end());
      const ConfigView target(ws.q_scratch);
      const Neighbor near2 = ws.nearest[t2].nearest(ws.trees[t2], target);
      const std::size_t before = ws.trees[t2].size();
      const ExtendResult con = connect(space, checker, ws.trees[t2], ws.nearest[t2], near2.index,
                                       target, ps.range, q_new);
      if (con.status == ExtendStatus::kReached) {
        const NodeIndex m0 = t1 == 0 ? exp.node : con.node;
        const NodeIndex m1 = t1 == 0 ? con.node : exp.node;
        assemble_path(ws, m0, m1, /*b_duplicates_a=*/true);
        const std::size_t alive_before[2] = {ws.trees[0].num_alive(), ws.trees[1].num_alive()};
        if (validate_candidate(space, checker, ws, m0, m1, true, fine_resolution, stats)) {
          rec.end_search(ws, iteration + 1);
          return rec.solve(space, checker, ws.path, ps, fine_resolution);
        }
        after_rejection(alive_before);
      } else if (ws.trees[t2].size() > before && guide[t2].active()) {
        // The connect grew T2: its new nodes may be closer to T2's attractor (line 21).
        guide[t2].best_sq =
            ws.nearest[t2].nearest(ws.trees[t2], guide[t2].attractor()).distance_squared;
      }
    }
    if (exp.status == ExtendStatus::kTrapped) {
      increase_radius(g);  // lines 15-20
    } else if (g.active() && exp.node != c1) {
      // Line 21 (incremental): only the new node can be closer to a1 than before.
      const double d_sq = metric.distance_squared(ws.trees[t1].config(exp.node).data(),
                                                  g.attractor().data(), g.best_sq);
      if (d_sq < g.best_sq) g.best_sq = d_sq;
    }
    // Lines 22-25: close enough to a1, move on to the next attractor with radius 0.
    if (g.active() && g.best_sq < threshold2_sq) {
      ++stats.attractor_switches;
      next_attractor(g, t1);
    }
    // Line 26: swap the trees (the loop's t1 = 1 - t1).
  }
  rec.end_search(ws, iteration);
  return rec.timeout();  // line 28
}

// One example's attractors: Algorithm 2 as the thesis writes it.
template <Space S, ValidityChecker C, class NN>
PlannerResult guided_plan(const S& space, C& checker, ConfigView start, ConfigView goal,
                          const Path& attractors, const GuidedPlanningSettings& settings,
                          PlannerWorkspace<NN>& ws) {
  return guided_plan(space, checker, start, goal, std::span<const Path>(&attractors, 1), settings,
                     ws);
}

template <Space S, ValidityChecker C>
PlannerResult guided_plan(const S& space, C& checker, ConfigView start, ConfigView goal,
                          const Path& attractors, const GuidedPlanningSettings& settings) {
  DefaultWorkspace<S> ws;
  return guided_plan(space, checker, start, goal, attractors, settings, ws);
}

// Attractors as a list of vectors (copied once into a Path).
template <Space S, ValidityChecker C>
PlannerResult guided_plan(const S& space, C& checker, ConfigView start, ConfigView goal,
                          std::span<const VecX> attractors,
                          const GuidedPlanningSettings& settings) {
  Path list(space.nq());
  for (const VecX& a : attractors) {
    if (static_cast<int>(a.size()) != space.nq()) {
      PlannerResult r;
      r.status = PlanStatus::kInvalidInput;
      r.seed = settings.planner.seed;
      std::ostringstream os;
      os << "an attractor has " << a.size() << " values, the space " << space.nq();
      r.message = os.str();
      return r;
    }
    list.push_back(ConfigView(a.data(), static_cast<std::size_t>(a.size())));
  }
  return guided_plan(space, checker, start, goal, list, settings);
}

}  // namespace agp
