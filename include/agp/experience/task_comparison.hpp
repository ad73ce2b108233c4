#pragma once
// Task comparison (Jiang 2007, thesis 2.3.3; Algorithm 1 line 1, DBPICKTASK). The distance of a
// query task T to an example task T' of the database is
//
//   dist(T, T') = h1 * dist(c_init, c'_init) + h1 * dist(c_goal, c'_goal)
//               + h2 * sum_{o in O(T)} min_{o' in O(T')} |v(o) - v(o')|
//
// where the configuration distances are the space's joint-space metric and v(o) is the
// position of obstacle o in a local frame at the initial configuration (and, separately, at the
// goal configuration; see ObstacleFrameSettings in task.hpp). The sum runs over the query's
// obstacles in each of the two frames, matched to the closest example obstacle in the same
// frame. Obstacles out of range of a frame are not in it (figure 2.2: obstacle B is ignored).
//
// The metric is asymmetric, as the thesis says: example obstacles with no counterpart in the
// query cost nothing (they "do not affect the planning of the query task"). A query obstacle
// with no example obstacle in the same frame at all costs `missing_obstacle_cost` (a choice the
// thesis leaves open: the example saw free space where the query has an obstacle).
//
// When even the closest example is farther than `max_distance`, no example is used and AGP runs
// plain RRT-Connect (2.3.1, "if the value of similarity is lower than a threshold").

#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"
#include "agp/experience/task.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct TaskComparisonSettings {
  // Weight of the motion-query terms, per unit of the space metric (radians for revolute and
  // ball joints). Default 1: the configuration distances are the reference unit of the sum.
  double h1 = 1.0;
  // Weight of the obstacle term, per metre. Default 4: 25 cm of obstacle displacement, relative
  // to the hand, weighs as much as 1 rad of joint-space distance, i.e. an obstacle moved by
  // about the size of a shelf compartment matters as much as changing the posture by an amount
  // that moves the wrist by roughly half a metre. Figure 2.2's situation (the example whose
  // obstacle A sits where the query's does wins over the one with closer c_init and c_goal)
  // needs obstacle terms of that weight.
  double h2 = 4.0;
  // Similarity threshold (in units of the total distance): examples farther than this are not
  // reused. Default 2.0: e.g. 1 rad between the initial and 1 rad between the goal postures
  // with obstacles unchanged, or about 0.5 m of total obstacle displacement with the same
  // postures. Beyond that the attractors of the example no longer describe the query's
  // structure and the guided search would first spend iterations on misleading attractors.
  double max_distance = 2.0;
  // Cost (metres, before h2) of a query obstacle when the example has no obstacle at all in that
  // frame. Default 0.5 m = the default ObstacleFrameSettings::range: the example's nearest
  // obstacle, if any, was out of range, so at least about that far from where the query has one.
  double missing_obstacle_cost = 0.5;
  void validate() const;  // throws agp::Error naming the field and value
};

// The parts of dist(T, T') (each already weighted by h1 or h2) and their sum.
struct TaskDistance {
  double init = 0.0;       // h1 * dist(c_init, c'_init)
  double goal = 0.0;       // h1 * dist(c_goal, c'_goal)
  double obstacles = 0.0;  // h2 * (init-frame sum + goal-frame sum)
  double total = 0.0;
};

// Bounding-sphere radius of an obstacle primitive about its origin (box: half diagonal,
// cylinder: sqrt(r^2 + (l/2)^2), capsule: r + l/2, sphere: r).
double bounding_radius(const Geometry& g);

// The relevant obstacles of `environment` in the frames F_init and F_goal (X_WF_* are the tool
// poses at c_init and c_goal; settings.frame says whether their rotation is used).
LocalObstacles relevant_obstacles(const Environment& environment, const Iso3& X_WF_init,
                                  const Iso3& X_WF_goal, const ObstacleFrameSettings& settings);

// The same with the tool poses computed by forward kinematics at the group configurations.
LocalObstacles relevant_obstacles(const Model& model, const Group& group, Data& data,
                                  const Environment& environment, ConfigView c_init,
                                  ConfigView c_goal, const ObstacleFrameSettings& settings);

// sum_{o in query} min_{o' in example} |v(o) - v(o')| over one frame (unweighted, metres);
// every query obstacle costs `missing_cost` when `example` is empty.
double obstacle_term(std::span<const LocalObstacle> query, std::span<const LocalObstacle> example,
                     double missing_cost);
// The same over flat x, y, z triples (the task index's layout); bit-identical results.
double obstacle_term_flat(const double* query_xyz, std::size_t num_query, const double* example_xyz,
                          std::size_t num_example, double missing_cost);

namespace detail {
// One formula for both layouts, so the index and the linear scan round alike.
inline double squared_distance3(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}
}  // namespace detail

// dist(T, T') for the query (c_init, c_goal, obstacles) against `example`, with the metric of
// `space` (anything with distance(ConfigView, ConfigView), e.g. agp::ConfigSpace).
template <class S>
TaskDistance task_distance(const S& space, ConfigView c_init, ConfigView c_goal,
                           const LocalObstacles& obstacles, const TaskRecord& example,
                           const TaskComparisonSettings& settings) {
  TaskDistance d;
  d.init = settings.h1 * space.distance(c_init, example.init());
  d.goal = settings.h1 * space.distance(c_goal, example.goal());
  d.obstacles =
      settings.h2 *
      (obstacle_term(obstacles.init, example.obstacles.init, settings.missing_obstacle_cost) +
       obstacle_term(obstacles.goal, example.obstacles.goal, settings.missing_obstacle_cost));
  d.total = d.init + d.goal + d.obstacles;
  return d;
}

// The reference DBPICKTASK: a linear scan of `examples`, keeping the smallest total distance
// that is <= settings.max_distance (ties: the smaller id, then the earlier entry). Returns the
// index into `examples`, or -1 when none is close enough. TaskIndex (task_database.hpp) answers
// the same question faster; this is its oracle.
template <class S>
std::ptrdiff_t pick_example_linear(const S& space, ConfigView c_init, ConfigView c_goal,
                                   const LocalObstacles& obstacles,
                                   std::span<const TaskRecord> examples,
                                   const TaskComparisonSettings& settings,
                                   double* best_distance = nullptr) {
  std::ptrdiff_t best = -1;
  double best_d = settings.max_distance;
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const double d = task_distance(space, c_init, c_goal, obstacles, examples[i], settings).total;
    if (!(d <= best_d)) continue;
    if (best >= 0 && d == best_d && examples[i].id >= examples[static_cast<std::size_t>(best)].id)
      continue;
    best = static_cast<std::ptrdiff_t>(i);
    best_d = d;
  }
  if (best_distance != nullptr)
    *best_distance = best >= 0 ? best_d : std::numeric_limits<double>::infinity();
  return best;
}

}  // namespace agp
