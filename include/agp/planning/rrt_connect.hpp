#pragma once
// RRT-Connect: J. J. Kuffner and S. M. LaValle, "RRT-Connect: An efficient approach to
// single-query path planning", ICRA 2000 -- the "basic bidirectional RRT" of the thesis (2.4)
// and Algorithm 2's fallback when there are no attractors (line 2).
//
// Two trees, rooted at the start and the goal. Each iteration samples uniformly, EXTENDs the
// current tree one step of at most `range` towards the sample, then CONNECTs the other tree
// towards the new node (greedy straight connect, agp/planning/tree_search.hpp), and swaps the
// trees. Trees are flat arenas with index parents; nearest neighbours by DefaultNearest;
// random numbers from Rng(settings.seed) only, so a seed and an iteration budget give the same
// path bit for bit. Start, goal and settings are checked before any sampling. A path found is
// re-validated at the fine resolution before it is accepted (a failing tree edge is pruned and
// the search goes on), then post-processed (path_simplification.hpp) and re-validated again.

#include <cstdint>

#include "agp/core/random.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/planner_result.hpp"
#include "agp/planning/planner_settings.hpp"
#include "agp/planning/tree_search.hpp"

namespace agp {

template <Space S, ValidityChecker C, class NN>
PlannerResult rrt_connect(const S& space, C& checker, ConfigView start, ConfigView goal,
                          const PlannerSettings& settings, PlannerWorkspace<NN>& ws) {
  QueryRecorder<C> rec(checker, settings.seed);
  std::string message;
  if (auto bad = check_query(space, checker, start, goal, settings, message))
    return rec.fail(*bad, std::move(message));

  const double fine_resolution = settings.validation.fine_resolution(checker);
  const Deadline deadline(settings.time_limit_s, settings.max_iterations);
  Rng rng(settings.seed);
  ws.reset(space, start, goal, settings.reserve_nodes);
  if (start_is_goal(space, start, goal, ws)) {
    rec.end_search(ws, 0);
    return rec.solve(space, checker, ws.path, settings, fine_resolution);
  }
  const ConfigSpan q_rand(ws.q_sample);
  const ConfigSpan q_new(ws.q_new);

  int a = 0;  // the tree extended this iteration; b = 1 - a is connected to it
  std::uint64_t iteration = 0;
  for (; !deadline.expired(iteration); ++iteration, a = 1 - a) {
    const int b = 1 - a;
    space.sample_uniform(rng, q_rand);
    const Neighbor near_a = ws.nearest[a].nearest(ws.trees[a], ConfigView(q_rand));
    const ExtendResult ext = extend(space, checker, ws.trees[a], ws.nearest[a], near_a.index,
                                    ConfigView(q_rand), settings.range, q_new);
    if (ext.status == ExtendStatus::kTrapped) continue;

    // The other tree grows straight towards the new node (a copy: the arena may move).
    ws.q_scratch.assign(ws.trees[a].config(ext.node).begin(), ws.trees[a].config(ext.node).end());
    const ConfigView target(ws.q_scratch);
    const Neighbor near_b = ws.nearest[b].nearest(ws.trees[b], target);
    const ExtendResult con = connect(space, checker, ws.trees[b], ws.nearest[b], near_b.index,
                                     target, settings.range, q_new);
    if (con.status != ExtendStatus::kReached) continue;

    // Trees joined: ext.node (tree a) and con.node (tree b) hold the same configuration.
    const NodeIndex n0 = a == 0 ? ext.node : con.node;
    const NodeIndex n1 = a == 0 ? con.node : ext.node;
    assemble_path(ws, n0, n1, /*b_duplicates_a=*/true);
    if (validate_candidate(space, checker, ws, n0, n1, true, fine_resolution, rec.result().stats)) {
      rec.end_search(ws, iteration + 1);
      return rec.solve(space, checker, ws.path, settings, fine_resolution);
    }
  }
  rec.end_search(ws, iteration);
  return rec.timeout();
}

// Same, with a workspace of its own.
template <Space S, ValidityChecker C>
PlannerResult rrt_connect(const S& space, C& checker, ConfigView start, ConfigView goal,
                          const PlannerSettings& settings) {
  DefaultWorkspace<S> ws;
  return rrt_connect(space, checker, start, goal, settings, ws);
}

}  // namespace agp
