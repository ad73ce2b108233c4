// agp plan: one task, from a scenario and a task index (or an explicit start and goal), to a
// path file (JSON). With --planner agp the task database (--db) is read and extended.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/io/scenario.hpp"
#include "commands.hpp"
#include "run_planners.hpp"

namespace agp::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  int task = 0;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::uint64_t planner_seed = 0;
  bool planner_seed_given = false;
  std::string start, goal;  // comma-separated group configurations
  std::string planner = "agp";
  std::string db = kDefaultTaskDatabasePath;
  double time_limit_s = 5.0;
  std::uint64_t max_iterations = 0;
  double range = 1.0;
  bool smooth = false;
  std::uint64_t partial_shortcuts = 0;
  std::string out;
};

VecX parse_config(const std::string& text, int nq, const char* what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    // Spaces around a value are allowed ("0.1, 0.2"): strtod skips the leading ones.
    item.erase(item.find_last_not_of(" \t\r\n") + 1);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    AGP_DEMAND(end != item.c_str() && *end == '\0' && std::isfinite(x),
               what << ": '" << item << "' is not a finite number");
    v.push_back(x);
  }
  AGP_DEMAND(static_cast<int>(v.size()) == nq,
             what << " has " << v.size() << " values, the group's configuration has " << nq);
  return Eigen::Map<VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

nlohmann::json path_json(const Path& p) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < p.size(); ++i)
    a.push_back(std::vector<double>(p[i].begin(), p[i].end()));
  return a;
}

int run_plan(const PlanOptions& o) {
  check_planner_options(o.time_limit_s, o.max_iterations, o.range);
  check_time_limit_for(o.planner, o.time_limit_s);
  check_post_processing_for({o.planner}, o.smooth, o.partial_shortcuts);
  if (!o.out.empty() && o.out != "-") check_writable_file(o.out, "--out");
  const Scenario scenario = load_scenario(o.scenario);
  const std::uint64_t seed = o.seed_given ? o.seed : scenario.default_seed;
  AGP_DEMAND(o.task >= 0, "--task must be >= 0, got " << o.task);
  Task task = make_task(scenario, seed, o.task);
  // An explicit configuration replaces the generated one, and with it the IK target it was
  // solved for: the path file must not name a target the path does not reach.
  if (!o.start.empty()) {
    task.start = parse_config(o.start, scenario.group.nq, "--start");
    task.start_target.reset();
  }
  if (!o.goal.empty()) {
    task.goal = parse_config(o.goal, scenario.group.nq, "--goal");
    task.goal_target.reset();
  }

  CollisionChecker checker(scenario.model, scenario.group, scenario.collision,
                           scenario.disabled_collisions);
  checker.set_attached(scenario.attached);
  checker.set_environment(task.environment);
  PlannerOptions po;
  po.time_limit_s = o.time_limit_s;
  po.max_iterations = o.max_iterations;
  po.range = o.range;
  po.smooth = o.smooth;
  po.partial_shortcuts = o.partial_shortcuts;
  po.db_path = o.db;
  auto planner = make_planner(o.planner, scenario, checker, po);
  const std::uint64_t task_seed =
      o.planner_seed_given ? o.planner_seed
                           : Rng::derive(seed, static_cast<std::uint64_t>(o.task)).next();
  QueryOutcome q = planner->solve(task, task_seed);
  const double ee =
      q.status == PlanStatus::kSolved
          ? end_effector_path_length(scenario, checker.space(), q.path, checker.edge_resolution())
          : 0.0;

  std::vector<std::string> joints;
  for (int k : scenario.group.joints) joints.push_back(scenario.model.joint(k).name);
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["seed"] = seed;
  j["task"] = o.task;
  j["planner_seed"] = task_seed;
  j["settings"] = {{"time_limit_s", o.time_limit_s},
                   {"max_iterations", o.max_iterations},
                   {"range", o.range},
                   {"smooth", o.smooth},
                   {"partial_shortcuts", o.partial_shortcuts}};
  // The tool targets the IK solved for (world frame), for ee_target starts and goals.
  for (const auto& [key, target] :
       {std::pair{"start_target", &task.start_target}, std::pair{"goal_target", &task.goal_target}})
    if (target->has_value()) {
      const Vec3 p = (*target)->translation();
      const Eigen::Quaterniond r((*target)->linear());
      j[key] = {{"position", {p.x(), p.y(), p.z()}},
                {"quaternion_xyzw", {r.x(), r.y(), r.z(), r.w()}}};
    }
  j["planner"] = o.planner;
  j["status"] = std::string(to_string(q.status));
  j["message"] = q.message;
  j["joints"] = joints;
  j["time_s"] = q.time_s;
  j["collision_checks"] = q.collision_checks;
  j["search_collision_checks"] = q.search_collision_checks;
  j["validation_collision_checks"] = q.validation_collision_checks;
  j["nodes"] = q.nodes;
  j["iterations"] = q.iterations;
  j["path_length_joint"] = q.path_length_joint;
  j["path_length_ee_m"] = ee;
  j["used_example"] = q.used_example;
  j["db_entries"] = q.db_entries;
  j["raw_path"] = path_json(q.raw_path);
  j["path"] = path_json(q.path);
  if (o.out.empty() || o.out == "-") {
    std::cout << j.dump(2) << "\n";
  } else {
    std::ofstream f(o.out);
    AGP_DEMAND(f.good(), "cannot write '" << o.out << "'");
    f << j.dump(2) << "\n";
    f.flush();
    AGP_DEMAND(f.good(), "error while writing '" << o.out << "'");
    std::cerr << o.planner << ": " << to_string(q.status) << " in " << std::fixed
              << std::setprecision(3) << q.time_s * 1e3 << " ms, " << q.collision_checks
              << " collision checks, " << q.path.size() << " waypoints -> " << o.out << "\n";
  }
  return q.status == PlanStatus::kSolved ? 0 : 1;
}

}  // namespace

void add_plan_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand("plan", "Plan one task of a scenario and write the path (JSON)");
  sub->add_option("--scenario", o->scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--task", o->task, "Task index in the scenario's sequence");
  sub->add_option("--seed", o->seed, "Task sequence seed (default: the scenario's)")
      ->check(unsigned_whole())
      ->each([o](const std::string&) { o->seed_given = true; });
  sub->add_option("--planner-seed", o->planner_seed,
                  "The planner's seed (default: the one `agp bench` gives this task, derived from "
                  "--seed and --task)")
      ->check(unsigned_whole())
      ->each([o](const std::string&) { o->planner_seed_given = true; });
  sub->add_option("--start", o->start,
                  "Start configuration, comma-separated (overrides the task's)");
  sub->add_option("--goal", o->goal, "Goal configuration, comma-separated (overrides the task's)");
  std::string help = "Planner:";
  for (const auto& p : known_planners()) help += " " + p;
  sub->add_option("--planner", o->planner, help);
  sub->add_option("--db", o->db, "Task database (SQLite) for --planner agp");
  sub->add_option("--time-limit", o->time_limit_s,
                  "Seconds; 0: none, --max-iterations ends the search");
  sub->add_option("--max-iterations", o->max_iterations, "Iteration budget (0: none)");
  sub->add_option("--range", o->range, "Extension step in the configuration-space metric");
  add_post_processing_options(sub, o->smooth, o->partial_shortcuts);
  sub->add_option("--out", o->out, "Path file to write (default: standard output)");
  sub->callback([&run, o] { run = [o] { return run_plan(*o); }; });
}

}  // namespace agp::cli
