#pragma once
// The pieces shared by the bidirectional tree planners, RRT-Connect (rrt_connect.hpp) and
// guided planning (agp/experience/guided_planning.hpp, thesis Algorithm 2): the workspace of
// two arena trees, EXTEND and CONNECT (Kuffner and LaValle 2000), the validation of a query
// before any search, the assembly of a path from the two trees, its fine re-validation (with
// pruning of the tree edge that failed) and the post-processing into a PlannerResult.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agp/core/deadline.hpp"
#include "agp/core/random.hpp"
#include "agp/core/status.hpp"
#include "agp/core/types.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/nearest_neighbors.hpp"
#include "agp/planning/path.hpp"
#include "agp/planning/path_simplification.hpp"
#include "agp/planning/planner_result.hpp"
#include "agp/planning/planner_settings.hpp"
#include "agp/planning/tree.hpp"

namespace agp {

// Scratch of a query: two trees with their nearest-neighbour structures and buffers. Reusing
// one workspace across queries (a task sequence) makes a query allocation-free once the
// buffers have grown to its size.
template <class NN>
struct PlannerWorkspace {
  using Nearest = NN;
  Tree trees[2];  // [0] rooted at the start, [1] at the goal
  NN nearest[2];
  std::vector<double> q_sample, q_new, q_scratch;
  Path path;
  struct Label {
    std::uint8_t tree;
    NodeIndex node;
  };
  std::vector<Label> labels;  // tree node of each waypoint of `path`
  // Start tree node / goal tree node pairs whose bridge edge failed fine re-validation.
  std::vector<std::pair<NodeIndex, NodeIndex>> rejected_bridges;

  // Resets for a query of `space` from start to goal.
  template <Space S>
  void reset(const S& space, ConfigView start, ConfigView goal, std::size_t reserve_nodes) {
    const auto nq = static_cast<std::size_t>(space.nq());
    for (int t = 0; t < 2; ++t) {
      nearest[t].set_metric(make_nearest_metric(space));
      nearest[t].clear();
    }
    trees[0].reset(start, reserve_nodes);
    trees[1].reset(goal, reserve_nodes);
    nearest[0].insert(trees[0], 0);
    nearest[1].insert(trees[1], 0);
    q_sample.assign(nq, 0.0);
    q_new.assign(nq, 0.0);
    q_scratch.assign(nq, 0.0);
    path.reset(nq);
    labels.clear();
    rejected_bridges.clear();
  }
};

template <Space S>
using NearestMetricOf = decltype(make_nearest_metric(std::declval<const S&>()));

// The workspace type the planners use for a space by default.
template <Space S>
using DefaultWorkspace = PlannerWorkspace<DefaultNearest<NearestMetricOf<S>>>;

enum class ExtendStatus : std::uint8_t { kTrapped, kAdvanced, kReached };

struct ExtendResult {
  ExtendStatus status = ExtendStatus::kTrapped;
  NodeIndex node = kNoParent;  // the node added (kAdvanced, kReached) or `from` (kTrapped)
};

// EXTEND (Kuffner and LaValle 2000): one step of at most `range` from node `from` towards
// `target`. The new configuration must be within limits, valid, and joined to `from` by a
// valid edge. Reaching the target copies it exactly (bit for bit). A target at distance 0
// answers kReached with node = from and adds nothing. `target` must not point into `tree`.
template <Space S, ValidityChecker C, class NN>
ExtendResult extend(const S& space, C& checker, Tree& tree, NN& nn, NodeIndex from,
                    ConfigView target, double range, ConfigSpan q_new) {
  const ConfigView q_from = tree.config(from);
  const double d = space.distance(q_from, target);
  if (d == 0.0) return {ExtendStatus::kReached, from};
  if (!std::isfinite(d)) return {ExtendStatus::kTrapped, from};
  const bool reaches = d <= range;
  if (reaches) {
    std::copy(target.begin(), target.end(), q_new.begin());
  } else {
    space.interpolate(q_from, target, range / d, q_new);
  }
  if (!space.within_limits(ConfigView(q_new)) || !checker.is_valid(ConfigView(q_new)) ||
      !checker.is_motion_valid(q_from, ConfigView(q_new))) {
    return {ExtendStatus::kTrapped, from};
  }
  const NodeIndex node = tree.add(ConfigView(q_new), from);  // q_from is invalid from here
  nn.insert(tree, node);
  return {reaches ? ExtendStatus::kReached : ExtendStatus::kAdvanced, node};
}

// CONNECT, greedy form (as VAMP): EXTEND repeatedly from the node just added, straight towards
// the fixed target, until it is reached or the next step is invalid. Kuffner and LaValle's
// CONNECT repeats the nearest-neighbour query before each EXTEND; along a straight line the
// node just added is (up to rounding) the tree's nearest to the target, so the query is saved.
// Returns kReached (node = the copy of target), kAdvanced (node = the last node added) or
// kTrapped (nothing added).
template <Space S, ValidityChecker C, class NN>
ExtendResult connect(const S& space, C& checker, Tree& tree, NN& nn, NodeIndex from,
                     ConfigView target, double range, ConfigSpan q_new) {
  const double d0 = space.distance(tree.config(from), target);
  // Each step covers `range` of the geodesic; the cap only guards spaces whose interpolation
  // does not shorten the remaining distance.
  const double steps = std::isfinite(d0) ? std::ceil(d0 / range) + 2.0 : 0.0;
  const auto max_steps = steps < 1e9 ? static_cast<std::uint64_t>(steps) : 1000000000ull;
  NodeIndex current = from;
  bool advanced = false;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    const ExtendResult r = extend(space, checker, tree, nn, current, target, range, q_new);
    if (r.status == ExtendStatus::kReached) return r;
    if (r.status == ExtendStatus::kTrapped) break;
    current = r.node;
    advanced = true;
  }
  return {advanced ? ExtendStatus::kAdvanced : ExtendStatus::kTrapped, current};
}

// Checks a query before any search (issue 3: invalid input answers at once, never after the
// time limit): settings, the checker's edge resolution, dimensions, then start, then goal
// (finite, within limits, collision-free). Returns std::nullopt when the query may run.
template <Space S, ValidityChecker C>
std::optional<PlanStatus> check_query(const S& space, C& checker, ConfigView start, ConfigView goal,
                                      const PlannerSettings& settings, std::string& message) {
  const std::string problem = settings.problem();
  if (!problem.empty()) {
    message = "invalid settings: " + problem;
    return PlanStatus::kInvalidInput;
  }
  const double resolution = edge_resolution(checker);
  if (!(std::isfinite(resolution) && resolution >= 0.0)) {
    std::ostringstream os;
    os << "invalid checker edge resolution " << resolution;
    message = os.str();
    return PlanStatus::kInvalidInput;
  }
  const auto nq = static_cast<std::size_t>(space.nq());
  if (nq == 0) {
    message = "the space has no coordinates";
    return PlanStatus::kInvalidInput;
  }
  // The reason is a literal: no string is built unless the query is refused.
  auto check = [&](ConfigView q) -> const char* {
    if (q.size() != nq) return " has the wrong number of values";
    if (!space.is_finite(q)) return " is not finite";
    if (!space.within_limits(q)) return " is out of the joint limits";
    if (!checker.is_valid(q)) return " is in collision";
    return nullptr;
  };
  auto describe = [&](ConfigView q, const char* what, const char* why) {
    std::ostringstream os;
    os << what << why;
    if (q.size() != nq) os << " (" << q.size() << ", the space has " << nq << ")";
    return os.str();
  };
  if (const char* why = check(start)) {
    message = describe(start, "start", why);
    return PlanStatus::kInvalidStart;
  }
  if (const char* why = check(goal)) {
    message = describe(goal, "goal", why);
    return PlanStatus::kInvalidGoal;
  }
  return std::nullopt;
}

// A start equal to the goal (both checked by check_query) needs no search: the path is the two
// equal waypoints, solved at iteration 0. Without this the first EXTEND would grow a node that
// CONNECT then reaches from the goal, giving start - node - start.
template <Space S, class NN>
bool start_is_goal(const S& space, ConfigView start, ConfigView goal, PlannerWorkspace<NN>& ws) {
  if (space.distance(start, goal) != 0.0) return false;
  ws.path.clear();
  ws.path.push_back(start);
  ws.path.push_back(goal);
  return true;
}

// Writes into ws.path the path root(start tree) .. a, then b .. root(goal tree), with the tree
// node of every waypoint in ws.labels. When `b_duplicates_a` (CONNECT reached a's copy), b's
// own waypoint is left out and the edge a - parent(b) stands for the tree edge b - parent(b).
template <class NN>
void assemble_path(PlannerWorkspace<NN>& ws, NodeIndex a, NodeIndex b, bool b_duplicates_a) {
  ws.path.clear();
  ws.labels.clear();
  const Tree& t0 = ws.trees[0];
  const Tree& t1 = ws.trees[1];
  for (NodeIndex k = a; k != kNoParent; k = t0.parent(k)) {
    ws.path.push_back(t0.config(k));
    ws.labels.push_back({0, k});
  }
  ws.path.reverse_from(0);
  std::reverse(ws.labels.begin(), ws.labels.end());
  for (NodeIndex k = b_duplicates_a ? t1.parent(b) : b; k != kNoParent; k = t1.parent(k)) {
    ws.path.push_back(t1.config(k));
    ws.labels.push_back({1, k});
  }
}

// Fine re-validation of the assembled path. On failure the tree edge that failed is cut (its
// child node and that node's subtree pruned) or, for the bridge between the trees, the pair is
// remembered as rejected; the search then goes on. Returns true when the path is valid.
template <Space S, ValidityChecker C, class NN>
bool validate_candidate(const S& space, C& checker, PlannerWorkspace<NN>& ws, NodeIndex a,
                        NodeIndex b, bool b_duplicates_a, double fine_resolution,
                        PlannerStats& stats) {
  // Tree nodes passed is_valid, tree edges and the bridge is_motion_valid.
  const std::uint64_t checks0 = collision_checks(checker);
  const std::size_t i =
      first_invalid_edge(space, checker, ws.path, fine_resolution, ConfigSpan(ws.q_scratch),
                         CheckEveryEdge{}, PathHistory::kCheckerAccepted);
  stats.validation_collision_checks += collision_checks(checker) - checks0;
  if (i == ws.path.size()) return true;
  ++stats.fine_validation_failures;
  const auto la = ws.labels[i];
  const auto lb = ws.labels[std::min(i + 1, ws.labels.size() - 1)];
  auto prune = [&](int t, NodeIndex node) {
    const std::size_t before = ws.trees[t].num_alive();
    ws.trees[t].prune(node);
    stats.pruned_nodes += before - ws.trees[t].num_alive();
  };
  if (la.tree == 0 && lb.tree == 0) {
    prune(0, lb.node);
  } else if (la.tree == 1 && lb.tree == 1) {
    prune(1, la.node);
  } else if (b_duplicates_a) {
    prune(1, b);
  } else {
    ws.rejected_bridges.emplace_back(a, b);
  }
  return false;
}

template <class NN>
bool is_rejected_bridge(const PlannerWorkspace<NN>& ws, NodeIndex a, NodeIndex b) {
  for (const auto& p : ws.rejected_bridges)
    if (p.first == a && p.second == b) return true;
  return false;
}

// Tracks time and collision checks of a query and turns the search's outcome into the result.
template <ValidityChecker C>
class QueryRecorder {
 public:
  QueryRecorder(const C& checker, std::uint64_t seed)
      : checker_(&checker), checks0_(collision_checks(checker)), clock_(0.0, 0) {
    result_.seed = seed;
  }

  PlannerResult& result() { return result_; }
  const Deadline& clock() const { return clock_; }

  PlannerResult fail(PlanStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
    result_.stats.collision_checks = collision_checks(*checker_) - checks0_;
    result_.stats.time_s = clock_.elapsed_s();
    return std::move(result_);
  }

  template <class NN>
  void end_search(const PlannerWorkspace<NN>& ws, std::uint64_t iterations) {
    PlannerStats& s = result_.stats;
    s.iterations = iterations;
    s.nodes_start = ws.trees[0].size();
    s.nodes_goal = ws.trees[1].size();
    s.nodes = s.nodes_start + s.nodes_goal;
    s.search_collision_checks = collision_checks(*checker_) - checks0_;
    s.search_time_s = clock_.elapsed_s();
  }

  // Solved: post-processes the (fine-validated) raw path.
  template <Space S, ValidityChecker C2>
  PlannerResult solve(const S& space, C2& checker, const Path& raw, const PlannerSettings& settings,
                      double fine_resolution) {
    result_.status = PlanStatus::kSolved;
    result_.raw_path = raw;
    result_.raw_length = path_length(space, raw);
    if (settings.simplify && raw.size() > 2) {  // a single edge is already as short as it gets
      // The raw path passed validate_candidate at fine_resolution.
      SimplifyOutcome s =
          simplify_path(space, checker, raw, settings.simplification, fine_resolution,
                        Rng::derive(settings.seed, 1).next(), /*raw_fine_valid=*/true);
      AGP_ASSERT(s.valid, "simplification returned a path that fails re-validation");
      result_.path = std::move(s.path);
    } else {
      result_.path = raw;
    }
    result_.length = path_length(space, result_.path);
    result_.stats.collision_checks = collision_checks(*checker_) - checks0_;
    result_.stats.time_s = clock_.elapsed_s();
    result_.stats.simplify_time_s = result_.stats.time_s - result_.stats.search_time_s;
    return std::move(result_);
  }

  PlannerResult timeout() {
    return fail(PlanStatus::kTimeout, "no path within the time or iteration budget");
  }

 private:
  const C* checker_;
  std::uint64_t checks0_;
  Deadline clock_;  // used for elapsed time only
  PlannerResult result_;
};

}  // namespace agp
