// task_replay: how much the tasks of a sequence cost over many planner seeds.
//
// A 200-task total (agp bench) follows its few longest tasks, and their cost is heavy-tailed for
// both planners: one run's draw of such a task can move a scene's AGP / RRT-Connect ratio by a
// tenth. This tool plans tasks of a scenario's sequence N times each with different planner
// seeds, the first being the seed agp bench gives the task (so replay 0 is the benchmark's own
// query):
//   --task K   task K alone: the distribution of iterations, search checks and time per
//              planner; AGP first plans tasks 0 .. K-1 as agp bench does (an in-memory
//              database, the scenario's agp: settings and --agp), then replays task K with the
//              database frozen;
//   (no --task) every task: per planner the totals of replay 0 (the benchmark's draws) and of
//              each task's mean over the replays, i.e. what the sequence costs in expectation
//              over the planners' seeds. AGP's database learns from replay 0 of each task only,
//              as in agp bench, and is frozen during the other replays.
// A frozen replay stores nothing, so it extracts no attractors either. Every AGP replay (replay 0
// too, less its extraction and insert) counts lines 1-2 of Algorithm 1: the pick and the
// planning, time and checks (search and post-processing, as RRT-Connect's).
//
//   build/bin/task_replay --scenario scenarios/thesis_c.yaml --seed 2 --task 51 --replays 30
//   build/bin/task_replay --scenario scenarios/thesis_c.yaml --seed 1 --replays 10
// With --csv FILE (every task), one row per task: each planner's mean over the replays and AGP's
// example for replay 0 (whether it had one, how far, how many), to find the tasks where an
// example costs more than it saves.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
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
  std::uint64_t iterations = 0, search_checks = 0, checks = 0;  // checks: search + post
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

// Totals over tasks of replay 0 (the benchmark's draws) and of the per-task means.
struct Totals {
  double bench_checks = 0, mean_checks = 0, bench_s = 0, mean_s = 0;
  int solved = 0, replays = 0;
  void add(const std::vector<Replay>& rs) {
    bench_checks += static_cast<double>(rs.front().checks);
    bench_s += rs.front().time_s;
    for (const Replay& r : rs) {
      mean_checks += static_cast<double>(r.checks) / static_cast<double>(rs.size());
      mean_s += r.time_s / static_cast<double>(rs.size());
      solved += r.solved ? 1 : 0;
    }
    replays += static_cast<int>(rs.size());
  }
};

int run(const std::string& file, std::uint64_t seed, int task, int tasks_given, int replays,
        double time_limit_s, const std::vector<std::string>& agp_settings,
        const std::string& csv_path) {
  const Scenario sc = load_scenario(file);
  const bool all = task < 0;
  const int n = all ? (tasks_given > 0 ? tasks_given : sc.task_count) : task + 1;
  AGP_DEMAND(n >= 1, "no task to replay (--tasks " << tasks_given << ")");
  AGP_DEMAND(replays >= 1, "--replays must be >= 1, got " << replays);
  AGP_DEMAND(std::isfinite(time_limit_s) && time_limit_s > 0.0,
             "--time-limit must be finite and > 0, got " << time_limit_s);
  std::vector<Task> tasks;
  {
    TaskGenerator generator(sc);
    tasks = generator.make_range(seed, 0, n);
  }
  CollisionChecker checker(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  checker.set_attached(sc.attached);
  const auto seed_of = [&](int i, int r) {
    return Rng::derive(seed, static_cast<std::uint64_t>(i)).next() + static_cast<std::uint64_t>(r);
  };

  PlannerSettings ps;
  ps.time_limit_s = time_limit_s;
  DefaultWorkspace<ConfigSpace> ws;
  TaskDatabaseOptions db_options;
  AgpSettings settings;
  settings.scenario = sc.name;
  settings.planning.planner.time_limit_s = time_limit_s;
  for (const std::string& kv : sc.agp_settings) apply_agp_setting(kv, settings, db_options);
  for (const std::string& kv : agp_settings) apply_agp_setting(kv, settings, db_options);
  TaskDatabase db(":memory:", checker.space(), model_signature(sc.model, sc.group), db_options);
  AgpPlanner planner(sc.model, sc.group, db, settings);
  const std::uint64_t min_search = settings.conciseness.min_search_iterations;
  std::ofstream csv;
  if (!csv_path.empty()) {
    AGP_DEMAND(all, "--csv needs every task (no --task)");
    csv.open(csv_path);
    AGP_DEMAND(csv.good(), "cannot write '" << csv_path << "'");
    csv.precision(12);  // means of checks run to millions: the default 6 digits round them
    csv << "task,rrt_mean_checks,agp_mean_checks,rrt_mean_time_s,agp_mean_time_s,"
           "rrt_mean_iterations,agp_mean_iterations,rrt_solved,agp_solved,used_example,"
           "example_distance,examples\n";
  }

  Totals rrt_totals, agp_totals;
  std::vector<Replay> rrt, agp;
  std::size_t entries = 0;
  for (int i = all ? 0 : task; i < n; ++i) {
    const Task& t = tasks[static_cast<std::size_t>(i)];
    const ConfigView start(t.start.data(), static_cast<std::size_t>(t.start.size()));
    const ConfigView goal(t.goal.data(), static_cast<std::size_t>(t.goal.size()));
    checker.set_environment(t.environment);
    if (!all) {
      // AGP learns from the tasks before, as in agp bench (replay 0 of each).
      for (int k = 0; k < task; ++k) {
        const Task& tk = tasks[static_cast<std::size_t>(k)];
        checker.set_environment(tk.environment);
        planner.plan(checker, tk.environment,
                     ConfigView(tk.start.data(), static_cast<std::size_t>(tk.start.size())),
                     ConfigView(tk.goal.data(), static_cast<std::size_t>(tk.goal.size())),
                     seed_of(k, 0));
      }
      checker.set_environment(t.environment);
    }
    entries = db.size();
    rrt.clear();
    agp.clear();
    for (int r = 0; r < replays; ++r) {
      ps.seed = seed_of(i, r);
      const auto t0 = Clock::now();
      const PlannerResult res = rrt_connect(checker.space(), checker, start, goal, ps, ws);
      rrt.push_back({res.solved(), res.stats.iterations, res.stats.search_collision_checks,
                     res.stats.collision_checks, seconds_since(t0)});
    }
    // Replays 1.. first with the database frozen (no search is long enough to be stored, so
    // nothing is extracted either), then replay 0 as agp bench runs it, learning.
    planner.settings().conciseness.min_search_iterations = ~0ull;
    agp.resize(1);
    for (int r = 1; r < replays; ++r) {
      const auto t0 = Clock::now();
      const AgpResult res = planner.plan(checker, t.environment, start, goal, seed_of(i, r));
      agp.push_back({res.solved(), res.plan.stats.iterations,
                     res.plan.stats.search_collision_checks, res.plan.stats.collision_checks,
                     seconds_since(t0)});
    }
    planner.settings().conciseness.min_search_iterations = all ? min_search : ~0ull;
    {
      const auto t0 = Clock::now();
      const AgpResult res = planner.plan(checker, t.environment, start, goal, seed_of(i, 0));
      // Lines 1-2 only, as the frozen replays: its extraction and insert are left out.
      const double spent = seconds_since(t0) - res.extract_time_s - res.insert_time_s;
      agp[0] = {res.solved(), res.plan.stats.iterations, res.plan.stats.search_collision_checks,
                res.plan.stats.collision_checks, spent};
      if (csv.is_open()) {
        const auto mean = [](const std::vector<Replay>& rs, auto value) {
          double sum = 0.0;
          for (const Replay& r : rs) sum += value(r);
          return sum / static_cast<double>(rs.size());
        };
        const auto checks = [](const Replay& r) { return static_cast<double>(r.checks); };
        const auto time = [](const Replay& r) { return r.time_s; };
        const auto iterations = [](const Replay& r) { return static_cast<double>(r.iterations); };
        const auto solved = [](const Replay& r) { return r.solved ? 1.0 : 0.0; };
        csv << i << ',' << mean(rrt, checks) << ',' << mean(agp, checks) << ',' << mean(rrt, time)
            << ',' << mean(agp, time) << ',' << mean(rrt, iterations) << ','
            << mean(agp, iterations) << ',' << mean(rrt, solved) << ',' << mean(agp, solved) << ','
            << (res.example.found() ? 1 : 0) << ','
            << (res.example.found() ? res.example.distance.total : 0.0) << ',' << res.examples
            << '\n';
      }
    }
    planner.settings().conciseness.min_search_iterations = min_search;
    rrt_totals.add(rrt);
    agp_totals.add(agp);
  }

  if (csv.is_open()) {
    csv.close();  // a full disk shows here, not at the rows' writes
    AGP_DEMAND(!csv.fail(), "writing '" << csv_path << "' failed");
  }
  if (!all) {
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
  std::printf(
      "%s, seed %llu, tasks 0-%d: %d replays each, planner seeds from the benchmark's "
      "own; AGP's database learns from replay 0 of each task, as in agp bench (%zu tasks "
      "at the end)\n\n",
      sc.name.c_str(), static_cast<unsigned long long>(seed), n - 1, replays, db.size());
  std::printf("| | RRT-Connect | AGP | AGP / RRT-Connect |\n|---|---:|---:|---:|\n");
  const auto row = [](const char* what, double r, double a, int decimals) {
    std::printf("| %s | %.*f | %.*f | %.2f |\n", what, decimals, r, decimals, a,
                r > 0 ? a / r : 0.0);
  };
  row("checks per task, replay 0 (agp bench's draws)", rrt_totals.bench_checks / n,
      agp_totals.bench_checks / n, 0);
  row("checks per task, mean over the replays", rrt_totals.mean_checks / n,
      agp_totals.mean_checks / n, 0);
  row("total s, replay 0", rrt_totals.bench_s, agp_totals.bench_s, 3);
  row("total s, mean over the replays", rrt_totals.mean_s, agp_totals.mean_s, 3);
  std::printf("| solved | %d of %d | %d of %d | |\n", rrt_totals.solved, rrt_totals.replays,
              agp_totals.solved, agp_totals.replays);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan one task of a scenario's sequence many times with different planner seeds"};
  std::string scenario;
  std::uint64_t seed = 1;
  int task = -1, tasks = 0, replays = 30;
  double time_limit_s = 5.0;
  std::vector<std::string> agp_settings;
  std::string csv;
  app.add_option("--scenario", scenario, "scenario file")->required();
  app.add_option("--seed", seed, "task sequence seed (agp bench --seed)");
  CLI::Option* task_opt =
      app.add_option("--task", task, "the task to replay (0-based); omitted: every task")
          ->check(CLI::Range(0, 10000000));
  app.add_option("--tasks", tasks,
                 "without --task: tasks of the sequence (default: the "
                 "scenario's count)")
      ->check(CLI::Range(1, 10000000))
      ->excludes(task_opt);
  app.add_option("--replays", replays, "planner seeds per planner")->check(CLI::Range(1, 100000));
  app.add_option("--time-limit", time_limit_s, "seconds per query")->check(CLI::Range(1e-6, 1e6));
  app.add_option("--agp", agp_settings, "AGP setting KEY=VALUE (as agp bench --agp)");
  app.add_option("--csv", csv, "without --task: one row per task (means over the replays)")
      ->excludes(task_opt);
  CLI11_PARSE(app, argc, argv);
  try {
    return run(scenario, seed, task, tasks, replays, time_limit_s, agp_settings, csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "task_replay: %s\n", e.what());
    return 1;
  }
}
