// task_replay: how much one task of a sequence costs over many planner seeds.
//
// A 200-task total (agp bench) follows its few longest tasks, and their cost is heavy-tailed for
// both planners: one run's draw of such a task can move a scene's AGP / RRT-Connect ratio by a
// tenth. This tool plans task K of a scenario's sequence N times with different planner seeds,
// the first being the seed agp bench gives it (so replay 0 is the benchmark's own query), and
// prints the distribution of iterations, search checks and time per planner:
//   * rrtconnect: task K from scratch;
//   * agp: the planner first plans tasks 0 .. K-1 as agp bench does (an in-memory database,
//     the scenario's agp: settings and --agp), then replays task K with the database frozen
//     (nothing is inserted during the replays, so every replay sees the same examples; nor
//     are attractors extracted, so a replay's time is the pick and the planning).
//
//   build/bin/task_replay --scenario scenarios/thesis_c.yaml --seed 2 --task 51 --replays 30

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/experience/agp_planner.hpp"
#include "agp/experience/agp_setting_keys.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/io/scenario.hpp"
#include "agp/planning/rrt_connect.hpp"

namespace {

using namespace agp;
using Clock = std::chrono::steady_clock;

struct Replay {
  bool solved = false;
  std::uint64_t iterations = 0, search_checks = 0;
  double time_s = 0.0;
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(at);
  const double f = at - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

void print_row(const char* planner, const char* what, const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  std::printf("| %s | %s | %.6g | %.6g | %.6g | %.6g | %.6g | %.6g |\n", planner, what, v.front(),
              quantile(v, 0.0), quantile(v, 0.5), sum / static_cast<double>(v.size()),
              quantile(v, 0.9), quantile(v, 1.0));
}

void print(const char* planner, const std::vector<Replay>& rs) {
  std::vector<double> it, checks, ms;
  int solved = 0;
  for (const Replay& r : rs) {
    it.push_back(static_cast<double>(r.iterations));
    checks.push_back(static_cast<double>(r.search_checks));
    ms.push_back(1e3 * r.time_s);
    solved += r.solved ? 1 : 0;
  }
  print_row(planner, "iterations", it);
  print_row(planner, "search checks", checks);
  print_row(planner, "time ms", ms);
  std::printf("| %s | solved | %d of %zu | | | | | |\n", planner, solved, rs.size());
}

int run(const std::string& file, std::uint64_t seed, int task, int replays, double time_limit_s,
        const std::vector<std::string>& agp_settings) {
  const Scenario sc = load_scenario(file);
  AGP_DEMAND(task >= 0, "--task must be >= 0, got " << task);
  AGP_DEMAND(replays >= 1, "--replays must be >= 1, got " << replays);
  std::vector<Task> tasks;
  {
    TaskGenerator generator(sc);
    tasks = generator.make_range(seed, 0, task + 1);
  }
  CollisionChecker checker(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  checker.set_attached(sc.attached);
  const auto seed_of = [&](int i, int r) {
    return Rng::derive(seed, static_cast<std::uint64_t>(i)).next() + static_cast<std::uint64_t>(r);
  };
  const Task& t = tasks[static_cast<std::size_t>(task)];
  const ConfigView start(t.start.data(), static_cast<std::size_t>(t.start.size()));
  const ConfigView goal(t.goal.data(), static_cast<std::size_t>(t.goal.size()));

  std::vector<Replay> rrt;
  {
    PlannerSettings ps;
    ps.time_limit_s = time_limit_s;
    DefaultWorkspace<ConfigSpace> ws;
    checker.set_environment(t.environment);
    for (int r = 0; r < replays; ++r) {
      ps.seed = seed_of(task, r);
      const auto t0 = Clock::now();
      const PlannerResult res = rrt_connect(checker.space(), checker, start, goal, ps, ws);
      rrt.push_back({res.solved(), res.stats.iterations, res.stats.search_collision_checks,
                     seconds_since(t0)});
    }
  }

  std::vector<Replay> agp;
  std::size_t entries = 0;
  {
    TaskDatabaseOptions db_options;
    AgpSettings settings;
    settings.scenario = sc.name;
    settings.planning.planner.time_limit_s = time_limit_s;
    for (const std::string& kv : sc.agp_settings) apply_agp_setting(kv, settings, db_options);
    for (const std::string& kv : agp_settings) apply_agp_setting(kv, settings, db_options);
    TaskDatabase db(":memory:", checker.space(), model_signature(sc.model, sc.group), db_options);
    AgpPlanner planner(sc.model, sc.group, db, settings);
    for (int i = 0; i < task; ++i) {
      const Task& ti = tasks[static_cast<std::size_t>(i)];
      checker.set_environment(ti.environment);
      planner.plan(checker, ti.environment,
                   ConfigView(ti.start.data(), static_cast<std::size_t>(ti.start.size())),
                   ConfigView(ti.goal.data(), static_cast<std::size_t>(ti.goal.size())),
                   seed_of(i, 0));
    }
    entries = db.size();
    // Frozen: no search is long enough to be stored (so nothing is extracted either).
    planner.settings().conciseness.min_search_iterations = ~0ull;
    checker.set_environment(t.environment);
    for (int r = 0; r < replays; ++r) {
      const auto t0 = Clock::now();
      const AgpResult res = planner.plan(checker, t.environment, start, goal, seed_of(task, r));
      agp.push_back({res.solved(), res.plan.stats.iterations,
                     res.plan.stats.search_collision_checks, seconds_since(t0)});
    }
  }

  std::printf(
      "%s, seed %llu, task %d: %d replays, planner seeds from the benchmark's own; AGP "
      "after tasks 0-%d, database of %zu tasks (frozen)\n\n",
      sc.name.c_str(), static_cast<unsigned long long>(seed), task, replays, task - 1, entries);
  std::printf("| planner | | replay 0 (agp bench's) | min | median | mean | p90 | max |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
  print("rrtconnect", rrt);
  print("agp", agp);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan one task of a scenario's sequence many times with different planner seeds"};
  std::string scenario;
  std::uint64_t seed = 1;
  int task = 0, replays = 30;
  double time_limit_s = 5.0;
  std::vector<std::string> agp_settings;
  app.add_option("--scenario", scenario, "scenario file")->required();
  app.add_option("--seed", seed, "task sequence seed (agp bench --seed)");
  app.add_option("--task", task, "the task to replay (0-based)")->required();
  app.add_option("--replays", replays, "planner seeds per planner");
  app.add_option("--time-limit", time_limit_s, "seconds per query");
  app.add_option("--agp", agp_settings, "AGP setting KEY=VALUE (as agp bench --agp)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(scenario, seed, task, replays, time_limit_s, agp_settings);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "task_replay: %s\n", e.what());
    return 1;
  }
}
