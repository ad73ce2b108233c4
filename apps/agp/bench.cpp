// agp bench: the same task sequence for every planner (thesis 2.4: 200 consecutive tasks),
// learning planners starting from an empty experience; writes summary.json, tasks.csv,
// report.md and time_per_task.svg (the thesis's figure 2.5).

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/experience/agp_setting_keys.hpp"
#include "agp/io/bench_results.hpp"
#include "agp/io/scenario.hpp"
#include "commands.hpp"
#include "run_planners.hpp"

namespace agp::cli {
namespace {

struct BenchOptions {
  std::string scenario;
  int tasks = 0;
  bool tasks_given = false;  // else the scenario's tasks.count
  std::uint64_t seed = 0;
  bool seed_given = false;
  double time_limit_s = 5.0;
  std::uint64_t max_iterations = 0;
  double range = 1.0;
  bool smooth = false;
  std::uint64_t partial_shortcuts = 0;
  std::string planners = "rrtconnect,agp";
  std::string out;
  std::string command;
  std::vector<std::string> agp_settings;  // --agp KEY=VALUE
  bool quiet = false;
};

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void progress(const std::string& planner, int done, int total, bool tty) {
  if (!tty) return;
  const int width = 30;
  const int filled = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r%-16s [%.*s%*s] %d/%d", planner.c_str(), filled,
               "##############################", width - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int run_bench(const BenchOptions& o) {
  check_planner_options(o.time_limit_s, o.max_iterations, o.range);
  AGP_DEMAND(!o.tasks_given || o.tasks > 0, "--tasks must be >= 1, got " << o.tasks);
  const Scenario scenario = load_scenario(o.scenario);
  const int n = o.tasks_given ? o.tasks : scenario.task_count;
  AGP_DEMAND(n > 0, "scenario '" << o.scenario << "' has no tasks (tasks.count " << n << ")");
  const std::uint64_t seed = o.seed_given ? o.seed : scenario.default_seed;
  const auto names = split_names(o.planners);
  AGP_DEMAND(!names.empty(), "--planners is empty");
  for (const auto& name : names) check_time_limit_for(name, o.time_limit_s);
  check_post_processing_for(names, o.smooth, o.partial_shortcuts);
  std::set<std::string> listed;
  for (const auto& name : names)
    AGP_DEMAND(listed.insert(name).second, "--planners lists '" << name << "' twice");

  // Bad AGP settings (the scenario's or --agp) are refused before any planner runs.
  if (std::find(names.begin(), names.end(), "agp") != names.end()) {
    PlannerOptions po;
    po.agp_settings = o.agp_settings;
    TaskDatabaseOptions db_options;
    (void)agp_settings_for(scenario, po, db_options);
  }

  // Generate the whole sequence first: every planner sees the same tasks, and task generation
  // (IK, rejection sampling) is not charged to any planner.
  std::vector<Task> tasks;
  {
    TaskGenerator generator(scenario);
    tasks = generator.make_range(seed, 0, n);
  }

  // The output folder exists before the first planner runs (AGP's database lives in it).
  {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    AGP_DEMAND(!ec && std::filesystem::is_directory(o.out),
               "cannot create the output folder '" << o.out << "'"
                                                   << (ec ? ": " + ec.message() : std::string()));
  }

  BenchRun run;
  run.scenario = scenario.name;
  run.seed = seed;
  run.tasks = n;
  run.time_limit_s = o.time_limit_s;
  run.machine = machine_description();
  run.git_sha = git_revision();
  run.command = o.command;
  run.planners = names;
  const bool tty = !o.quiet && isatty(fileno(stderr));
  std::string finish_errors;

  // Every planner has its own checker and experience. The planners take turns task by task
  // (task i starts with planner i mod P), so that a change of the shared machine's load during
  // the run hits all of them alike: ratios of totals are measured in the same minutes, not
  // one planner's sequence after another's.
  struct Entrant {
    std::string name;
    std::unique_ptr<CollisionChecker> checker;
    std::unique_ptr<QueryPlanner> planner;
  };
  std::vector<Entrant> entrants;
  for (const auto& name : names) {
    auto checker = std::make_unique<CollisionChecker>(
        scenario.model, scenario.group, scenario.collision, scenario.disabled_collisions);
    checker->set_attached(scenario.attached);
    PlannerOptions po;
    po.time_limit_s = o.time_limit_s;
    po.max_iterations = o.max_iterations;
    po.range = o.range;
    po.smooth = o.smooth;
    po.partial_shortcuts = o.partial_shortcuts;
    po.agp_settings = o.agp_settings;
    po.db_path = (std::filesystem::path(o.out) / "agp_tasks.db").string();
    po.fresh_db = true;
    po.durable_db = false;  // WAL + synchronous=NORMAL: consistent, no fsync per insert
    // The task database commits on its writer thread, as a real-time user would run it; the
    // writer's time is reported as background_write_s beside the planner's.
    po.write_behind_db = true;
    auto planner = make_planner(name, scenario, *checker, po);
    entrants.push_back({name, std::move(checker), std::move(planner)});
  }
  const std::size_t num = entrants.size();
  for (int i = 0; i < n; ++i) {
    const Task& task = tasks[static_cast<std::size_t>(i)];
    const std::uint64_t task_seed = Rng::derive(seed, static_cast<std::uint64_t>(i)).next();
    for (std::size_t k = 0; k < num; ++k) {
      Entrant& e = entrants[(static_cast<std::size_t>(i) + k) % num];
      CollisionChecker& checker = *e.checker;
      checker.set_environment(task.environment);
      QueryOutcome q = e.planner->solve(task, task_seed);
      BenchRecord r;
      r.task = i;
      r.planner = e.name;
      r.status = q.status;
      r.time_s = q.time_s;
      r.collision_checks = q.collision_checks;
      r.search_collision_checks = q.search_collision_checks;
      r.validation_collision_checks = q.validation_collision_checks;
      r.search_time_s = q.search_time_s;
      r.simplify_time_s = q.simplify_time_s;
      r.nodes = q.nodes;
      r.iterations = q.iterations;
      r.path_length_joint = q.path_length_joint;
      if (q.status == PlanStatus::kSolved)
        r.path_length_ee_m =
            end_effector_path_length(scenario, checker.space(), q.path, checker.edge_resolution());
      r.db_entries = q.db_entries;
      r.used_example = q.used_example;
      r.experience = q.experience;
      run.records.push_back(r);
      if (q.status == PlanStatus::kInvalidStart || q.status == PlanStatus::kInvalidGoal ||
          q.status == PlanStatus::kInvalidInput)
        std::cerr << "\nagp bench: " << e.name << " task " << i << ": " << to_string(q.status)
                  << ": " << q.message << "\n";
    }
    progress("tasks", i + 1, n, tty);
  }
  for (Entrant& e : entrants) {
    try {
      run.background_write_s[e.name] = e.planner->finish();
    } catch (const Error& err) {
      // The tasks were planned and are measured: write the results, then fail.
      finish_errors += e.name + ": " + err.what() + "\n";
    }
  }
  write_bench_outputs(run, o.out);
  const auto sums = summarize(run);
  std::printf("%-16s %8s %12s %10s %10s %10s %12s %10s\n", "planner", "solved", "total_s",
              "median_ms", "p99_ms", "max_ms", "checks/task", "db");
  for (const auto& s : sums)
    std::printf("%-16s %4d/%-3d %12.3f %10.3f %10.3f %10.3f %12.0f %10llu\n", s.planner.c_str(),
                s.solved, s.tasks, s.total_time_s, s.median_ms, s.p99_ms, s.max_ms,
                s.mean_collision_checks, static_cast<unsigned long long>(s.db_entries));
  std::printf("results in %s\n", o.out.c_str());
  AGP_DEMAND(finish_errors.empty(), "after the last task (results written to " << o.out << "):\n"
                                                                               << finish_errors);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Runner& run, const std::string& command_line) {
  auto o = std::make_shared<BenchOptions>();
  o->command = command_line;
  auto* sub =
      app.add_subcommand("bench",
                         "Run the same task sequence with several planners and write summary.json, "
                         "tasks.csv, report.md and time_per_task.svg");
  sub->add_option("--scenario", o->scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--tasks", o->tasks, "Number of consecutive tasks (default: the scenario's)")
      ->each([o](const std::string&) { o->tasks_given = true; });
  sub->add_option("--seed", o->seed, "Task sequence seed (default: the scenario's)")
      ->check(unsigned_whole())
      ->each([o](const std::string&) { o->seed_given = true; });
  sub->add_option("--time-limit", o->time_limit_s,
                  "Seconds per task (thesis: 5); 0: none, --max-iterations ends each task");
  sub->add_option("--max-iterations", o->max_iterations, "Iteration budget per task (0: none)");
  sub->add_option("--range", o->range, "Extension step in the configuration-space metric");
  add_post_processing_options(sub, o->smooth, o->partial_shortcuts);
  std::string help = "Comma-separated planners:";
  for (const auto& p : known_planners()) help += " " + p;
  sub->add_option("--planners", o->planners, help);
  sub->add_option("--out", o->out, "Output folder")->required();
  std::string agp_help = "AGP setting KEY=VALUE (repeatable). Keys:";
  for (const auto& [key, what] : agp_setting_keys()) agp_help += "\n  " + key + ": " + what;
  sub->add_option("--agp", o->agp_settings, agp_help);
  sub->add_flag("--quiet", o->quiet, "No progress bar");
  sub->callback([&run, o] { run = [o] { return run_bench(*o); }; });
}

}  // namespace agp::cli
