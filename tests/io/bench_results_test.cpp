// agp bench outputs: summary statistics from hand-made records, and the files with their keys.
#include "agp/io/bench_results.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace agp {
namespace {

TEST(BenchResults, PercentileInterpolatesOrderStatistics) {
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({5}, 0.99), 5.0);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
  // 101 values 0..100: the p99 is 99 exactly.
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 99.0);
}

BenchRun make_run() {
  BenchRun run;
  run.scenario = "toy";
  run.seed = 7;
  run.tasks = 4;
  run.time_limit_s = 5;
  run.machine = "test machine";
  run.git_sha = "abc";
  run.command = "agp bench --scenario toy";
  run.planners = {"agp", "rrtconnect"};
  for (int t = 0; t < 4; ++t) {
    BenchRecord a;
    a.task = t;
    a.planner = "agp";
    a.status = t == 3 ? PlanStatus::kTimeout : PlanStatus::kSolved;
    a.time_s = 0.001 * (t + 1);
    a.collision_checks = 100 * (t + 1);
    a.search_collision_checks = 60 * (t + 1);
    a.validation_collision_checks = 25 * (t + 1);
    a.search_time_s = 0.5e-3 * (t + 1);
    a.simplify_time_s = 0.25e-3 * (t + 1);
    a.experience.examples = 2;
    a.experience.example_distance = 1.5;
    a.experience.attractor_switches = 3;
    a.experience.attractor_skips = 1;
    a.experience.insert_decision = "skipped_similar";
    a.experience.pick_time_s = 0.25e-3;
    a.experience.extract_time_s = 0.125e-3;
    a.experience.insert_time_s = 0.0625e-3;
    a.nodes = 10;
    a.path_length_joint = 2.0;
    a.path_length_ee_m = 0.5;
    a.db_entries = static_cast<std::uint64_t>(t < 2 ? t + 1 : 2);
    run.records.push_back(a);
    BenchRecord r = a;
    r.planner = "rrtconnect";
    r.status = PlanStatus::kSolved;
    r.time_s = 0.004;
    r.db_entries = 0;
    r.experience = ExperienceRecord{};
    r.path_length_joint = 3.0;
    run.records.push_back(r);
  }
  return run;
}

TEST(BenchResults, SummaryCountsAndMeans) {
  const auto s = summarize(make_run());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].planner, "agp");
  EXPECT_EQ(s[0].tasks, 4);
  EXPECT_EQ(s[0].solved, 3);
  EXPECT_DOUBLE_EQ(s[0].success_rate, 0.75);
  EXPECT_NEAR(s[0].total_time_s, 0.010, 1e-12);
  EXPECT_NEAR(s[0].median_ms, 2.5, 1e-9);
  EXPECT_NEAR(s[0].max_ms, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(s[0].mean_collision_checks, 250.0);
  EXPECT_DOUBLE_EQ(s[0].mean_path_length_joint, 2.0);  // over solved tasks only
  EXPECT_EQ(s[0].db_entries, 2u);
  EXPECT_DOUBLE_EQ(s[1].mean_path_length_joint, 3.0);
  EXPECT_NEAR(s[1].total_time_s, 0.016, 1e-12);
}

TEST(BenchResults, WritesTheFourFilesWithTheDocumentedKeys) {
  const auto dir = std::filesystem::path(AGP_BINARY_DIR) / "test_out" / "bench_results";
  std::filesystem::remove_all(dir);
  write_bench_outputs(make_run(), dir.string());
  for (const char* f : {"summary.json", "tasks.csv", "report.md", "time_per_task.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"scenario", "seed", "tasks", "time_limit_s", "machine", "git_sha"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["planners"].size(), 2u);
  for (const char* k : {"planner", "tasks", "solved", "success_rate", "total_time_s", "median_ms",
                        "p95_ms", "p99_ms", "max_ms", "mean_collision_checks", "mean_nodes",
                        "mean_path_length_joint", "mean_path_length_ee_m", "db_entries"})
    EXPECT_TRUE(j["planners"][0].contains(k)) << k;
  EXPECT_EQ(j["planners"][0]["solved"], 3);
  // AGP's experience time, summed over its 4 tasks (exact in binary: 4 x 2^-k ms).
  EXPECT_DOUBLE_EQ(j["planners"][0]["pick_time_s"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(j["planners"][0]["extract_time_s"].get<double>(), 0.5e-3);
  EXPECT_DOUBLE_EQ(j["planners"][0]["insert_time_s"].get<double>(), 0.25e-3);
  EXPECT_EQ(j["planners"][1]["pick_time_s"].get<double>(), 0.0);
  std::ifstream csv(dir / "tasks.csv");
  std::string line;
  int lines = 0;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) {
    ++lines;
    rows.push_back(line);
  }
  EXPECT_EQ(lines, 1 + 8);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0],
            "planner,task,status,time_s,collision_checks,nodes,iterations,path_length_joint,"
            "path_length_ee_m,db_entries,used_example,search_collision_checks,examples,"
            "example_distance,attractor_switches,attractor_skips,insert_decision,pick_time_s,"
            "extract_time_s,insert_time_s,validation_collision_checks,search_time_s,"
            "simplify_time_s");
  // The first agp row: task 0, 100 checks of which 60 by the search (25 of them validating),
  // two examples.
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[1].substr(0, 4), "agp,");
  EXPECT_NE(
      rows[1].find(",0,60,2,1.5,3,1,skipped_similar,0.00025,0.000125,6.25e-05,25,0.0005,0.00025"),
      std::string::npos)
      << rows[1];
  // The figure's legend gives each planner's total in a unit that shows it: agp's 10 ms and
  // rrtconnect's 16 ms, not "0.01 s" and "0.02 s".
  std::ifstream svg_in(dir / "time_per_task.svg");
  std::stringstream svg_text;
  svg_text << svg_in.rdbuf();
  const std::string svg = svg_text.str();
  EXPECT_NE(svg.find("agp: total 10 ms, 3/4 solved"), std::string::npos) << svg;
  EXPECT_NE(svg.find("rrtconnect: total 16 ms, 4/4 solved"), std::string::npos) << svg;
}

TEST(BenchResults, UnwritableFolderIsAClearError) {
  EXPECT_THROW(write_bench_outputs(make_run(), "/proc/agp_cannot_write_here"), std::exception);
}

}  // namespace
}  // namespace agp
