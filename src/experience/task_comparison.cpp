#include "agp/experience/task_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agp/core/error.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {

void TaskComparisonSettings::validate() const {
  AGP_DEMAND(std::isfinite(h1) && h1 >= 0.0,
             "task comparison: h1 must be finite and >= 0, got " << h1);
  AGP_DEMAND(std::isfinite(h2) && h2 >= 0.0,
             "task comparison: h2 must be finite and >= 0, got " << h2);
  AGP_DEMAND(h1 > 0.0 || h2 > 0.0, "task comparison: h1 and h2 are both 0");
  AGP_DEMAND(!std::isnan(max_distance) && max_distance >= 0.0,
             "task comparison: max_distance must be >= 0 (may be infinite), got " << max_distance);
  AGP_DEMAND(std::isfinite(missing_obstacle_cost) && missing_obstacle_cost >= 0.0,
             "task comparison: missing_obstacle_cost must be finite and >= 0, got "
                 << missing_obstacle_cost);
}

double bounding_radius(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kBox:
      return 0.5 * g.size.norm();
    case GeometryType::kSphere:
      return g.radius;
    case GeometryType::kCylinder:
      return std::hypot(g.radius, 0.5 * g.length);
    case GeometryType::kCapsule:
      return g.radius + 0.5 * g.length;
  }
  return 0.0;
}

namespace {

void collect(const Environment& environment, const Iso3& X_WF, const ObstacleFrameSettings& s,
             std::vector<LocalObstacle>& out) {
  const Iso3 X_FW = X_WF.inverse();
  std::vector<std::pair<double, LocalObstacle>> in_range;
  for (const Obstacle& o : environment.obstacles) {
    const Vec3 p_WO = o.geometry.X_LG.translation();
    const Vec3 p_FO =
        s.frame == ObstacleFrame::kToolPose ? Vec3(X_FW * p_WO) : Vec3(p_WO - X_WF.translation());
    const double r = bounding_radius(o.geometry);
    // In range when the gap between the frame origin and the obstacle's bounding sphere is at
    // most `range`: a large table whose centre is far but whose edge is at hand is relevant.
    const double gap = p_FO.norm() - r;
    if (gap <= s.range) in_range.emplace_back(gap, LocalObstacle{o.name, p_FO, r});
  }
  // Over the cap: the nearest max_per_frame by gap, nearest first (stable, so ties keep the
  // environment's order and the selection is deterministic). Otherwise the environment's order.
  const auto cap = static_cast<std::size_t>(s.max_per_frame);
  if (cap > 0 && in_range.size() > cap) {
    std::stable_sort(in_range.begin(), in_range.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    in_range.resize(cap);
  }
  for (auto& entry : in_range) out.push_back(std::move(entry.second));
}

}  // namespace

LocalObstacles relevant_obstacles(const Environment& environment, const Iso3& X_WF_init,
                                  const Iso3& X_WF_goal, const ObstacleFrameSettings& settings) {
  settings.validate();
  LocalObstacles out;
  collect(environment, X_WF_init, settings, out.init);
  collect(environment, X_WF_goal, settings, out.goal);
  return out;
}

LocalObstacles relevant_obstacles(const Model& model, const Group& group, Data& data,
                                  const Environment& environment, ConfigView c_init,
                                  ConfigView c_goal, const ObstacleFrameSettings& settings) {
  AGP_DEMAND(static_cast<int>(c_init.size()) == group.nq,
             "relevant obstacles: c_init has " << c_init.size() << " values, group '" << group.name
                                               << "' has nq = " << group.nq);
  AGP_DEMAND(static_cast<int>(c_goal.size()) == group.nq,
             "relevant obstacles: c_goal has " << c_goal.size() << " values, group '" << group.name
                                               << "' has nq = " << group.nq);
  const Iso3 X_WF_init = end_effector_pose(model, group, c_init, data);
  const Iso3 X_WF_goal = end_effector_pose(model, group, c_goal, data);
  return relevant_obstacles(environment, X_WF_init, X_WF_goal, settings);
}

double obstacle_term(std::span<const LocalObstacle> query, std::span<const LocalObstacle> example,
                     double missing_cost) {
  if (example.empty()) return missing_cost * static_cast<double>(query.size());
  double sum = 0.0;
  for (const LocalObstacle& o : query) {
    double best = std::numeric_limits<double>::infinity();
    for (const LocalObstacle& e : example)
      best = std::min(best, detail::squared_distance3(o.p_FO.data(), e.p_FO.data()));
    sum += std::sqrt(best);
  }
  return sum;
}

double obstacle_term_flat(const double* query_xyz, std::size_t num_query, const double* example_xyz,
                          std::size_t num_example, double missing_cost) {
  if (num_example == 0) return missing_cost * static_cast<double>(num_query);
  double sum = 0.0;
  for (std::size_t i = 0; i < num_query; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < num_example; ++j)
      best = std::min(best, detail::squared_distance3(query_xyz + 3 * i, example_xyz + 3 * j));
    sum += std::sqrt(best);
  }
  return sum;
}

}  // namespace agp
