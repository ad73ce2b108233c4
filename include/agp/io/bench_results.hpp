#pragma once
// Results of `agp bench`: per-task records of every planner on one task sequence, and the files
// written from them (summary.json, tasks.csv, report.md, time_per_task.svg — the thesis's
// figure 2.5). Every figure in docs/benchmarks.md comes from these files.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "agp/core/status.hpp"

namespace agp {

// What AGP reports of a query beside the fields every planner has (zeros for the others):
// the examples handed to guided planning, the closest one's distance (inf: none), attractors
// reached (Algorithm 2 line 23) and given up (skip_blocked), what line 4 did with the task, and
// the parts of the query's time spent on experience outside the search and post-processing:
// picking the examples (relevant obstacles included), extracting the attractors, inserting the
// task (write-behind: queueing it).
struct ExperienceRecord {
  int examples = 0;
  double example_distance = 0.0;
  std::uint64_t attractor_switches = 0, attractor_skips = 0;
  std::string insert_decision;
  double pick_time_s = 0.0, extract_time_s = 0.0, insert_time_s = 0.0;
};

struct BenchRecord {
  int task = 0;
  std::string planner;
  PlanStatus status = PlanStatus::kTimeout;
  double time_s = 0.0;  // wall time of the whole query (retrieval + planning + learning)
  std::uint64_t collision_checks = 0;  // configurations checked (states + edge samples)
  // Of them, the tree search's (the rest: post-processing and the fine re-validation); 0 for
  // the OMPL planners, which do not report the split.
  std::uint64_t search_collision_checks = 0;
  // Of the search's, the fine re-validation of candidate paths (0 for the OMPL planners).
  std::uint64_t validation_collision_checks = 0;
  // Of time_s, the tree search's (fine re-validation of candidates included) and the
  // post-processing's (shortcutting and the final re-validation); 0 for the OMPL planners.
  double search_time_s = 0.0, simplify_time_s = 0.0;
  std::uint64_t nodes = 0;  // tree vertices (both trees)
  std::uint64_t iterations = 0;
  double path_length_joint = 0.0;  // simplified path, in the configuration-space metric
  double path_length_ee_m = 0.0;   // end-effector (tool frame) travel along it, metres
  std::uint64_t db_entries = 0;    // experience size after the task (0 for planners without)
  bool used_example = false;       // AGP: an example task guided the search
  ExperienceRecord experience;     // AGP
};

struct PlannerSummary {
  std::string planner;
  int tasks = 0;
  int solved = 0;
  double success_rate = 0.0;
  double total_time_s = 0.0;
  double median_ms = 0.0, p95_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  // over all tasks
  double mean_collision_checks = 0.0;
  double mean_nodes = 0.0;
  double mean_path_length_joint = 0.0;  // over solved tasks
  double mean_path_length_ee_m = 0.0;   // over solved tasks
  std::uint64_t db_entries = 0;         // after the last task
  // Time a background thread spent for the planner outside the tasks' timed calls (agp: the
  // task database's write-behind commits), so that it is reported, not hidden.
  double background_write_s = 0.0;
  // Sums of BenchRecord's pick, extract and insert times (AGP; 0 for the others).
  double pick_time_s = 0.0, extract_time_s = 0.0, insert_time_s = 0.0;
};

struct BenchRun {
  std::string scenario;
  std::uint64_t seed = 0;
  int tasks = 0;
  double time_limit_s = 0.0;
  std::string machine;
  std::string git_sha;
  std::string command;  // the command line that produced the run
  std::vector<std::string> planners;
  std::vector<BenchRecord> records;                  // any order
  std::map<std::string, double> background_write_s;  // by planner name (see PlannerSummary)
};

// Percentile by linear interpolation between order statistics (q in [0, 1]).
double percentile(std::vector<double> values, double q);

std::vector<PlannerSummary> summarize(const BenchRun& run);

// Writes DIR/summary.json, DIR/tasks.csv, DIR/report.md and DIR/time_per_task.svg (creating
// DIR); throws agp::Error naming the file that could not be written.
void write_bench_outputs(const BenchRun& run, const std::string& dir);

}  // namespace agp
