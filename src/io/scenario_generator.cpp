// Drawing the tasks of a scenario (agp/io/scenario.hpp, TaskGenerator; docs/scenarios.md).
//
// Task i of seed s uses only Rng::derive(s, i), split into independent streams for the
// obstacles, the start and the goal (so changing how the goal is drawn does not move the
// obstacles). Order: fixed start / goal (config, named, moveit_request, previous_goal), then
// the obstacle motions (redrawn until clear of a fixed start / goal when asked), then the
// environment-dependent start / goal (random_free, ee_target) by rejection sampling in it.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/io/scenario.hpp"
#include "agp/io/scenario_spec.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/data.hpp"
#include "agp/model/inverse_kinematics.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {

namespace {

ConfigView view(const VecX& q) {
  return {q.data(), static_cast<std::size_t>(q.size())};
}
ConfigSpan span(VecX& q) {
  return {q.data(), static_cast<std::size_t>(q.size())};
}

enum Stream : std::uint64_t { kObstacles = 0, kStart = 1, kGoal = 2 };

// The result of drawing a start or a goal.
struct Drawn {
  VecX q;
  std::optional<Iso3> target;
};

std::string task_prefix(int index) {
  return "task " + std::to_string(index) + ": ";
}

}  // namespace

struct TaskGenerator::Impl {
  const Scenario sc;  // a copy: the generator does not depend on the caller's scenario living
  const TaskGeneratorSpec& gen;
  ConfigSpace space;
  Data data;
  CollisionChecker checker;
  Environment scratch_env;  // for keep_free checks of one motion's obstacles
  // The last task's goal, for previous_goal starts drawn in sequence.
  bool cached = false;
  std::uint64_t cached_seed = 0;
  int cached_index = -1;
  VecX cached_goal;
  std::optional<Iso3> cached_goal_target;
  const Environment no_obstacles;

  explicit Impl(const Scenario& s)
      : sc(s),
        gen(*sc.generator),
        space(sc.model, sc.group),
        data(sc.model),
        checker(sc.model, sc.group, sc.collision, sc.disabled_collisions) {
    checker.set_attached(sc.attached);
  }

  // ---------------------------------------------------------------- diagnostics
  std::string describe_contacts(const VecX& q) const {
    const auto contacts = checker.contacts(view(q));
    if (contacts.empty()) return "no contact found by the reference check";
    std::ostringstream os;
    const std::size_t n = std::min<std::size_t>(contacts.size(), 4);
    for (std::size_t i = 0; i < n; ++i)
      os << (i ? ", " : "") << "'" << contacts[i].a << "' touches '" << contacts[i].b << "'";
    if (contacts.size() > n) os << " and " << contacts.size() - n << " more";
    return os.str();
  }

  // ---------------------------------------------------------------- poses in the task
  struct Placement {
    std::vector<Iso3> X_WF;  // per frame
    std::vector<Iso3> X_WO;  // per own obstacle
  };

  Iso3 frame_pose(const Placement& p, int frame) const {
    return frame < 0 ? Iso3::Identity() : p.X_WF[static_cast<std::size_t>(frame)];
  }

  static Iso3 rigid_motion(const Vec3& t, double yaw, const Vec3& pivot) {
    Iso3 X = Iso3::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    X.translation() = t + pivot - X.linear() * pivot;
    return X;
  }

  void place_obstacles_of_frame(Placement& p, int frame) const {
    for (std::size_t k = 0; k < gen.obstacles.size(); ++k) {
      const PlacedObstacle& po = gen.obstacles[k];
      if (po.frame == frame) p.X_WO[k] = frame_pose(p, frame) * po.obstacle.geometry.X_LG;
    }
  }

  // Obstacles moved by motion m, for keep_free checks.
  std::vector<int> moved_by(const ObstacleMotion& m) const {
    if (m.frame < 0) return m.obstacles;
    std::vector<int> out;
    for (std::size_t k = 0; k < gen.obstacles.size(); ++k)
      if (gen.obstacles[k].frame == m.frame) out.push_back(static_cast<int>(k));
    return out;
  }

  bool clear_of(const std::vector<int>& obstacles, const Placement& p,
                const std::vector<const VecX*>& configs) {
    if (configs.empty() || obstacles.empty()) return true;
    scratch_env.obstacles.clear();
    scratch_env.allowed.clear();
    for (const int k : obstacles) {
      Obstacle o = gen.obstacles[static_cast<std::size_t>(k)].obstacle;
      o.geometry.X_LG = p.X_WO[static_cast<std::size_t>(k)];
      for (const auto& a : gen.obstacles[static_cast<std::size_t>(k)].touch_links)
        scratch_env.allowed.push_back({o.name, a});
      scratch_env.obstacles.push_back(std::move(o));
    }
    checker.set_environment(scratch_env);
    for (const VecX* q : configs)
      if (!checker.is_valid(view(*q))) return false;
    return true;
  }

  Placement draw_placement(int index, Rng& rng, const std::vector<const VecX*>& keep_start,
                           const std::vector<const VecX*>& keep_goal) {
    Placement p;
    p.X_WF.reserve(gen.frames.size());
    for (const auto& f : gen.frames) p.X_WF.push_back(f.X_WF);
    p.X_WO.resize(gen.obstacles.size());
    for (std::size_t k = 0; k < gen.obstacles.size(); ++k)
      p.X_WO[k] = frame_pose(p, gen.obstacles[k].frame) * gen.obstacles[k].obstacle.geometry.X_LG;

    // Frame motions first (their obstacles follow), then obstacle motions in world.
    for (const bool frames_pass : {true, false}) {
      for (const ObstacleMotion& m : gen.motions) {
        if ((m.frame >= 0) != frames_pass) continue;
        std::vector<const VecX*> keep;
        if (m.keep_free_start) keep.insert(keep.end(), keep_start.begin(), keep_start.end());
        if (m.keep_free_goal) keep.insert(keep.end(), keep_goal.begin(), keep_goal.end());
        const std::vector<int> moved = moved_by(m);
        const Placement before = p;
        bool ok = false;
        for (int attempt = 0; attempt < m.max_attempts && !ok; ++attempt) {
          Vec3 t;
          for (int a = 0; a < 3; ++a)
            t[a] = rng.uniform(m.translation.lower[a], m.translation.upper[a]);
          const double yaw = rng.uniform(m.yaw_lower, m.yaw_upper);
          t = frame_pose(before, m.translation_frame).linear() * t;
          if (m.frame >= 0) {
            const auto f = static_cast<std::size_t>(m.frame);
            const Vec3 pivot = m.pivot;  // the frame's nominal origin unless given
            p.X_WF[f] = rigid_motion(t, yaw, pivot) * before.X_WF[f];
            place_obstacles_of_frame(p, m.frame);
          } else {
            Vec3 pivot = m.pivot;
            if (!m.pivot_given) {
              pivot.setZero();
              for (const int k : m.obstacles)
                pivot += before.X_WO[static_cast<std::size_t>(k)].translation();
              pivot /= static_cast<double>(m.obstacles.size());
            }
            const Iso3 M = rigid_motion(t, yaw, pivot);
            for (const int k : m.obstacles)
              p.X_WO[static_cast<std::size_t>(k)] = M * before.X_WO[static_cast<std::size_t>(k)];
          }
          ok = clear_of(moved, p, keep);
        }
        if (!ok)
          AGP_THROW(sc.source << ": " << task_prefix(index) << m.key << ": no pose of the moved "
                              << "obstacles clear of the "
                              << (m.keep_free_start && m.keep_free_goal ? "start and goal"
                                  : m.keep_free_start                   ? "start"
                                                                        : "goal")
                              << " in " << m.max_attempts
                              << " draws; narrow the ranges or raise max_attempts");
      }
    }
    return p;
  }

  Environment build_environment(int problem, const Placement& p) const {
    Environment env;
    if (problem >= 0) env = gen.problems[static_cast<std::size_t>(problem)].environment;
    env.obstacles.reserve(env.obstacles.size() + gen.obstacles.size());
    for (std::size_t k = 0; k < gen.obstacles.size(); ++k) {
      Obstacle o = gen.obstacles[k].obstacle;
      o.geometry.X_LG = p.X_WO[k];
      for (const auto& a : gen.obstacles[k].touch_links) env.allowed.push_back({o.name, a});
      env.obstacles.push_back(std::move(o));
    }
    return env;
  }

  // ---------------------------------------------------------------- starts and goals
  // The spec actually used (choice resolved, previous_goal of task 0 resolved).
  const QuerySpec& resolve_spec(const QuerySpec& q, int index, Rng& rng) const {
    if (q.kind == QueryKind::kPreviousGoal && index == 0) return resolve_spec(*q.first, 0, rng);
    if (q.kind != QueryKind::kChoice) return q;
    double total = 0.0;
    for (const double w : q.weights) total += w;
    double u = rng.uniform(0.0, total);
    std::size_t pick = 0;
    for (; pick + 1 < q.weights.size(); ++pick) {
      if (u < q.weights[pick]) break;
      u -= q.weights[pick];
    }
    return resolve_spec(*q.options[pick], index, rng);
  }

  // Fixed kinds (drawn before the obstacles).
  Drawn draw_fixed(const QuerySpec& q, bool is_start, int index, int problem, std::uint64_t seed) {
    Drawn d;
    switch (q.kind) {
      case QueryKind::kConfig:
      case QueryKind::kNamed:
        d.q = q.config;
        break;
      case QueryKind::kMoveItRequest: {
        if (q.request >= 0) {
          const auto& r = gen.requests[static_cast<std::size_t>(q.request)];
          d.q = is_start ? r.start : r.goal;
        } else {
          const auto& pr = gen.problems[static_cast<std::size_t>(problem)];
          d.q = is_start ? pr.start : pr.goal;
        }
        break;
      }
      case QueryKind::kPreviousGoal:
        d = goal_of(seed, index - 1);
        break;
      default:
        AGP_ASSERT(false, "draw_fixed on a drawn kind");
    }
    return d;
  }

  bool tool_in_region(const QuerySpec& q, const VecX& cfg, const Placement& p) {
    const Iso3 X_WT = end_effector_pose(sc.model, sc.group, view(cfg), data);
    const Vec3 p_FT = frame_pose(p, q.frame).inverse() * X_WT.translation();
    return q.region.contains(p_FT, 1e-12);
  }

  Drawn draw_random_free(const QuerySpec& q, int index, Rng& rng, const Placement& p) {
    Drawn d;
    d.q.resize(sc.group.nq);
    int in_region = 0;
    for (int attempt = 0; attempt < q.max_attempts; ++attempt) {
      space.sample_uniform(rng, span(d.q));
      if (q.has_region && !tool_in_region(q, d.q, p)) continue;
      ++in_region;
      if (checker.is_valid(view(d.q))) return d;
    }
    AGP_THROW(sc.source << ": " << task_prefix(index) << q.key
                        << " (random_free): no collision-free configuration in " << q.max_attempts
                        << " draws (" << in_region
                        << (q.has_region ? " with the tool in ee_region" : " drawn")
                        << ", all in collision); enlarge the region or raise max_attempts");
  }

  Drawn draw_ee_target(const QuerySpec& q, int index, Rng& rng, const Placement& p) {
    IkSettings ik;
    ik.max_iterations = q.ik_iterations;
    ik.max_restarts = 0;  // restarts are ours, so that each solution is collision-checked
    ik.position_tolerance = q.position_tolerance;
    ik.rotation_tolerance = q.angle_tolerance;
    ik.rotation_weight = q.has_orientation ? 1.0 : 0.0;
    const Iso3 X_WF = frame_pose(p, q.frame);
    Drawn d;
    d.q.resize(sc.group.nq);
    int unreachable = 0, colliding = 0;
    for (int attempt = 0; attempt < q.max_attempts; ++attempt) {
      Iso3 X_FT = Iso3::Identity();
      for (int a = 0; a < 3; ++a)
        X_FT.translation()[a] = rng.uniform(q.region.lower[a], q.region.upper[a]);
      if (q.has_orientation) {
        // A rotation of angle uniform in [0, tolerance] about a uniformly random axis.
        Vec3 axis(rng.normal(), rng.normal(), rng.normal());
        const double angle = rng.uniform(0.0, q.orientation_tolerance);
        if (axis.norm() < 1e-12) axis = Vec3::UnitZ();
        X_FT.linear() =
            (q.R_FT * Quat(Eigen::AngleAxisd(angle, axis.normalized()))).toRotationMatrix();
      }
      const Iso3 X_WT = X_WF * X_FT;
      bool reached = false;
      for (int r = 0; r < q.ik_restarts; ++r) {
        space.sample_uniform(rng, span(d.q));
        const IkResult res = solve_ik(sc.model, sc.group, space, X_WT, ik, rng, span(d.q), data);
        if (!res.converged) continue;
        reached = true;
        if (!space.within_limits(view(d.q))) continue;
        if (!checker.is_valid(view(d.q))) continue;
        if (q.has_orientation) {
          d.target = X_WT;
        } else {
          // Position only: the target's orientation is the one reached.
          Iso3 X = end_effector_pose(sc.model, sc.group, view(d.q), data);
          X.translation() = X_WT.translation();
          d.target = X;
        }
        return d;
      }
      ++(reached ? colliding : unreachable);
    }
    AGP_THROW(sc.source << ": " << task_prefix(index) << q.key << " (ee_target): no "
                        << "collision-free IK solution for " << q.max_attempts << " targets ("
                        << unreachable << " not reached in " << q.ik_restarts << " IK runs, "
                        << colliding << " reached only in collision); move the "
                        << "target region within reach or raise max_attempts / ik_restarts");
  }

  Drawn draw_in_environment(const QuerySpec& q, int index, Rng& rng, const Placement& p) {
    switch (q.kind) {
      case QueryKind::kRandomFree:
        return draw_random_free(q, index, rng, p);
      case QueryKind::kEeTarget:
        return draw_ee_target(q, index, rng, p);
      default:
        AGP_ASSERT(false, "draw_in_environment on a fixed kind");
    }
    return {};
  }

  void validate(const Task& t, const char* what, const VecX& q, const QuerySpec& spec) {
    if (!space.is_finite(view(q)) || !space.within_limits(view(q), 1e-9))
      AGP_THROW(sc.source << ": " << task_prefix(t.index) << "the " << what << " (" << spec.key
                          << ", " << to_string(spec.kind) << ") is outside the joint limits");
    if (!checker.is_valid(view(q)))
      AGP_THROW(sc.source << ": " << task_prefix(t.index) << "the " << what << " (" << spec.key
                          << ", " << to_string(spec.kind)
                          << ") is in collision: " << describe_contacts(q)
                          << (spec.is_fixed() ? "; add keep_free to the obstacle motions that "
                                                "reach it, or change the configuration"
                                              : ""));
  }

  void validate_alone(int index, const char* what, const VecX& q, const QuerySpec& spec) {
    if (!space.is_finite(view(q)) || !space.within_limits(view(q), 1e-9))
      AGP_THROW(sc.source << ": " << task_prefix(index) << "the " << what << " (" << spec.key
                          << ", " << to_string(spec.kind) << ") is outside the joint limits");
    if (!checker.is_valid(view(q)))
      AGP_THROW(sc.source << ": " << task_prefix(index) << "the " << what << " (" << spec.key
                          << ", " << to_string(spec.kind)
                          << ") is in collision without any obstacle: " << describe_contacts(q));
  }

  // ---------------------------------------------------------------- a task
  Task make(std::uint64_t seed, int index) {
    AGP_DEMAND(index >= 0, "task index must be >= 0, got " << index);
    Rng task_rng = Rng::derive(seed, static_cast<std::uint64_t>(index));
    const std::uint64_t task_seed = task_rng.next();
    Rng rng_obstacles = Rng::derive(task_seed, kObstacles);
    Rng rng_start = Rng::derive(task_seed, kStart);
    Rng rng_goal = Rng::derive(task_seed, kGoal);

    Task t;
    t.index = index;
    t.problem = gen.problems.empty()
                    ? -1
                    : static_cast<int>(static_cast<std::size_t>(index) % gen.problems.size());

    const QuerySpec& start_spec = resolve_spec(gen.start, index, rng_start);
    const QuerySpec& goal_spec = resolve_spec(gen.goal, index, rng_goal);
    std::optional<Drawn> start, goal;
    if (start_spec.is_fixed()) start = draw_fixed(start_spec, true, index, t.problem, seed);
    if (goal_spec.is_fixed()) goal = draw_fixed(goal_spec, false, index, t.problem, seed);

    // A fixed start or goal the robot itself makes invalid (self-collision, the held posture,
    // the attached object) is named here rather than as a keep_free failure.
    if (gen.validate && (start || goal)) {
      checker.set_environment(no_obstacles);
      if (start) validate_alone(index, "start", start->q, start_spec);
      if (goal) validate_alone(index, "goal", goal->q, goal_spec);
    }
    std::vector<const VecX*> keep_start, keep_goal;
    if (start) keep_start.push_back(&start->q);
    if (goal) keep_goal.push_back(&goal->q);
    const Placement placement = draw_placement(index, rng_obstacles, keep_start, keep_goal);
    t.environment = build_environment(t.problem, placement);
    checker.set_environment(t.environment);
    if (!checker.static_contacts().empty())
      AGP_THROW(sc.source << ": " << task_prefix(index) << "every configuration is in collision: "
                          << checker.static_contacts().front());

    if (!start) start = draw_in_environment(start_spec, index, rng_start, placement);
    if (!goal) goal = draw_in_environment(goal_spec, index, rng_goal, placement);
    t.start = std::move(start->q);
    t.start_target = start->target;
    t.goal = std::move(goal->q);
    t.goal_target = goal->target;
    if (gen.validate) {
      validate(t, "start", t.start, start_spec);
      validate(t, "goal", t.goal, goal_spec);
    }
    cached = true;
    cached_seed = seed;
    cached_index = index;
    cached_goal = t.goal;
    cached_goal_target = t.goal_target;
    return t;
  }

  // The goal of task `index` (for a previous_goal start), from the cache when the tasks are
  // drawn in order, else by drawing the tasks from the last one known.
  Drawn goal_of(std::uint64_t seed, int index) {
    if (!(cached && cached_seed == seed && cached_index == index)) {
      int from = 0;
      if (cached && cached_seed == seed && cached_index < index) from = cached_index + 1;
      for (int i = from; i <= index; ++i) (void)make(seed, i);
    }
    return {cached_goal, cached_goal_target};
  }
};

TaskGenerator::TaskGenerator(const Scenario& scenario) {
  AGP_DEMAND(scenario.generator != nullptr,
             "scenario '" << scenario.name << "' has no task generator (not loaded from a file?)");
  impl_ = std::make_unique<Impl>(scenario);
}
TaskGenerator::~TaskGenerator() = default;
TaskGenerator::TaskGenerator(TaskGenerator&&) noexcept = default;
TaskGenerator& TaskGenerator::operator=(TaskGenerator&&) noexcept = default;

Task TaskGenerator::make(std::uint64_t seed, int index) {
  return impl_->make(seed, index);
}

std::vector<Task> TaskGenerator::make_range(std::uint64_t seed, int first, int count) {
  AGP_DEMAND(first >= 0 && count >= 0,
             "task range must be non-negative, got first = " << first << ", count = " << count);
  std::vector<Task> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) out.push_back(impl_->make(seed, first + i));
  return out;
}

Task make_task(const Scenario& scenario, std::uint64_t seed, int index) {
  TaskGenerator g(scenario);
  return g.make(seed, index);
}

std::vector<Task> make_tasks(const Scenario& scenario, std::uint64_t seed, int count) {
  TaskGenerator g(scenario);
  return g.make_range(seed, 0, count);
}

}  // namespace agp
