// The command-line tool end to end (build/bin/agp run as a user runs it): bad input is refused
// at the boundary with a message that names the option and the offending value and a non-zero
// exit code, never a crash or a silent default; `agp plan` and `agp bench` write what the issue
// asks for, and the same seed and iteration budget give the same results, file for file.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace agp {
namespace {

namespace fs = std::filesystem;

const std::string kAgp = std::string(AGP_BINARY_DIR) + "/bin/agp";
const std::string kScene = std::string(AGP_SOURCE_DIR) + "/scenarios/thesis_a.yaml";

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string text, line;
  while (std::getline(in, line)) text += line + "\n";
  return text;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// A fresh folder per test, removed at the end.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("agp_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs agp with `args` in the test's folder (so a default database lands there).
  CliRun agp(const std::vector<std::string>& args) const {
    std::string cmd = "cd ";
    cmd.append(quoted(dir_.string())).append(" && ").append(quoted(kAgp));
    for (const std::string& a : args) cmd.append(" ").append(quoted(a));
    cmd.append(" >").append(quoted((dir_ / "stdout").string()));
    cmd.append(" 2>").append(quoted((dir_ / "stderr").string()));
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_file(dir_ / "stdout");
    r.err = read_file(dir_ / "stderr");
    return r;
  }

  // Expects a refusal: exit code `code` (0: any non-zero) and `message` on stderr.
  void expect_refused(const std::vector<std::string>& args, const std::string& message,
                      int code = 2) const {
    const CliRun r = agp(args);
    std::string line;
    for (const auto& a : args) line += " " + a;
    if (code == 0) {
      EXPECT_NE(r.exit_code, 0) << line;
    } else {
      EXPECT_EQ(r.exit_code, code) << line << "\n" << r.err;
    }
    EXPECT_NE(r.err.find(message), std::string::npos)
        << line << "\nexpected: " << message << "\nstderr: " << r.err;
  }

  fs::path dir_;
};

// A budget instead of a clock: the tests never depend on the machine's speed.
const std::vector<std::string> kBudget = {"--time-limit", "0", "--max-iterations", "20000"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(CliTest, NumbersOutOfRangeNameTheOptionAndTheValue) {
  expect_refused({"plan", "--scenario", kScene, "--seed", "-3"},
                 "must be a whole number >= 0, got '-3'", 0);
  expect_refused({"plan", "--scenario", kScene, "--planner-seed", "1e3"},
                 "must be a whole number >= 0, got '1e3'", 0);
  expect_refused({"plan", "--scenario", kScene, "--task", "-1"}, "--task must be >= 0, got -1");
  expect_refused({"plan", "--scenario", kScene, "--time-limit", "-1"},
                 "--time-limit must be a number of seconds >= 0, got -1");
  expect_refused({"plan", "--scenario", kScene, "--time-limit", "nan"},
                 "--time-limit must be a number of seconds >= 0, got nan");
  expect_refused({"plan", "--scenario", kScene, "--time-limit", "0"},
                 "no termination: --time-limit 0 needs --max-iterations > 0");
  expect_refused({"plan", "--scenario", kScene, "--range", "0"},
                 "--range must be finite and > 0, got 0");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--range", "-1"},
                 "--range must be finite and > 0, got -1");
  expect_refused({"plan", "--scenario", kScene, "--range", "inf"},
                 "--range must be finite and > 0, got inf");
  expect_refused(
      with({"bench", "--scenario", kScene, "--out", "o", "--planners", "rrtconnect,ompl-thunder"},
           kBudget),
      "ompl-thunder stops on time only: it needs --time-limit > 0, got 0");
  // 0 tasks is not "the scenario's count".
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--tasks", "0"},
                 "--tasks must be >= 1, got 0");
  EXPECT_FALSE(fs::exists(dir_ / "o")) << "a refused bench wrote its folder";
}

// --version names the collision kernel (its width decides the checks that runs count), and
// agp bench records the same in summary.json's machine.
TEST_F(CliTest, VersionAndBenchNameTheCollisionKernel) {
  const CliRun v = agp({"--version"});
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto at = v.out.find("collision kernel ");
  ASSERT_NE(at, std::string::npos) << v.out;
  const std::string kernel = v.out.substr(at, v.out.rfind(')') + 1 - at);  // "... (16 lanes)"
  EXPECT_TRUE(kernel.ends_with(" (8 lanes)") || kernel.ends_with(" (16 lanes)")) << kernel;
  const CliRun b = agp(with({"bench", "--scenario", kScene, "--tasks", "1", "--planners",
                             "rrtconnect", "--quiet", "--out", (dir_ / "o").string()},
                            kBudget));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto j = nlohmann::json::parse(read_file(dir_ / "o" / "summary.json"));
  EXPECT_NE(j.at("machine").get<std::string>().find(kernel), std::string::npos) << j.at("machine");
}

TEST_F(CliTest, BadNamesListWhatIsKnown) {
  expect_refused({"plan", "--scenario", kScene, "--planner", "rrt*"},
                 "unknown planner 'rrt*' (known: rrtconnect, agp");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--planners", "agp,prm"},
                 "unknown planner 'prm'");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--planners", "agp,rrtconnect,agp"},
                 "--planners lists 'agp' twice");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--agp", "h3=1"},
                 "unknown key 'h3'; known: h1 h2 max_distance");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--agp", "h1=abc"},
                 "'abc' is not a number");
  expect_refused({"plan", "--scenario", (dir_ / "missing.yaml").string()}, "File does not exist",
                 0);
  // --smooth would be ignored by OMPL's planners alone (with one of ours it applies to ours).
  expect_refused({"plan", "--scenario", kScene, "--planner", "ompl-rrtconnect", "--smooth"},
                 "--smooth applies to rrtconnect and agp");
  expect_refused({"bench", "--scenario", kScene, "--out", "o", "--planners",
                  "ompl-rrtconnect,ompl-lightning", "--smooth"},
                 "--smooth applies to rrtconnect and agp");
  expect_refused(
      {"plan", "--scenario", kScene, "--planner", "ompl-rrtconnect", "--partial-shortcuts", "100"},
      "--partial-shortcuts applies to rrtconnect and agp");
  expect_refused({"plan", "--scenario", kScene, "--partial-shortcuts", "-1"},
                 "must be a whole number >= 0", 0);
}

TEST_F(CliTest, ConfigurationsAreCheckedBeforeAnyPlanning) {
  expect_refused({"plan", "--scenario", kScene, "--start", "0,nan,0,0,0,0,0,0"},
                 "--start: 'nan' is not a finite number");
  expect_refused({"plan", "--scenario", kScene, "--goal", "1,2"},
                 "--goal has 2 values, the group's configuration has 8");
  expect_refused({"plan", "--scenario", kScene, "--goal", "1,,2"},
                 "--goal: '' is not a finite number");
  // Spaces around the values are fine: the same refusal as without them.
  expect_refused({"plan", "--scenario", kScene, "--goal", " 1 , 2 "},
                 "--goal has 2 values, the group's configuration has 8");
  // Well-formed but out of the joint limits: the planner's status, at once (no search).
  const CliRun r = agp(
      with({"plan", "--scenario", kScene, "--planner", "rrtconnect", "--start", "9,9,9,9,9,9,9,9"},
           kBudget));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "invalid_start");
  EXPECT_NE(j.at("message").get<std::string>().find("out of the joint limits"), std::string::npos);
  EXPECT_EQ(j.at("iterations"), 0);
  EXPECT_TRUE(j.at("path").empty());
}

TEST_F(CliTest, AnOutputFolderThatCannotBeMadeIsAClearError) {
  std::ofstream(dir_ / "file") << "not a folder";
  expect_refused(with({"bench", "--scenario", kScene, "--tasks", "1", "--quiet", "--out",
                       (dir_ / "file" / "sub").string()},
                      kBudget),
                 "cannot create the output folder");
  // Refused before planning: agp would otherwise have stored the task in its database.
  const std::string db = (dir_ / "tasks.db").string();
  expect_refused(with({"plan", "--scenario", kScene, "--planner", "agp", "--db", db, "--out",
                       (dir_ / "file" / "path.json").string()},
                      kBudget),
                 "is not an existing folder");
  expect_refused(with({"plan", "--scenario", kScene, "--planner", "agp", "--db", db, "--out",
                       (dir_ / "missing" / "path.json").string()},
                      kBudget),
                 "is not an existing folder");
  expect_refused(
      with({"plan", "--scenario", kScene, "--planner", "agp", "--db", db, "--out", dir_.string()},
           kBudget),
      "is a folder, not a file");
  EXPECT_FALSE(fs::exists(db)) << "a refused plan opened its database";
}

// The task database is checked where the tool opens it: a file that is not one, and one made
// for another robot, are refused with messages naming the file; neither is modified.
TEST_F(CliTest, ATaskDatabaseOfAnotherModelOrNoneIsRefused) {
  const fs::path text = dir_ / "notes.db";
  std::ofstream(text) << "not a database\n";
  expect_refused(with({"plan", "--scenario", kScene, "--planner", "agp", "--db", text.string(),
                       "--out", (dir_ / "p.json").string()},
                      kBudget),
                 "is not an agp task database");
  EXPECT_EQ(read_file(text), "not a database\n");
  // A database of the Panda (made by planning one of its tasks), opened for the humanoid.
  const std::string panda = std::string(AGP_SOURCE_DIR) + "/scenarios/panda_bookshelf_tall.yaml";
  const fs::path db = dir_ / "panda.db";
  const CliRun made = agp(with({"plan", "--scenario", panda, "--planner", "agp", "--db",
                                db.string(), "--out", (dir_ / "panda.json").string()},
                               kBudget));
  ASSERT_TRUE(made.exit_code == 0 || made.exit_code == 1) << made.err;
  ASSERT_TRUE(fs::exists(db));
  const auto size = fs::file_size(db);
  expect_refused(with({"plan", "--scenario", kScene, "--planner", "agp", "--db", db.string(),
                       "--out", (dir_ / "p.json").string()},
                      kBudget),
                 "was made for model");
  EXPECT_EQ(fs::file_size(db), size);
  EXPECT_FALSE(fs::exists(dir_ / "p.json"));
}

TEST_F(CliTest, PlanWritesThePathAndRepeatsItBitForBit) {
  const auto plan = with({"plan", "--scenario", kScene, "--task", "2", "--planner", "agp", "--db",
                          (dir_ / "tasks.db").string()},
                         kBudget);
  const CliRun a = agp(with(plan, {"--out", (dir_ / "a.json").string()}));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto j = nlohmann::json::parse(read_file(dir_ / "a.json"));
  EXPECT_EQ(j.at("status"), "solved");
  EXPECT_EQ(j.at("scenario"), "thesis_a");
  EXPECT_EQ(j.at("task"), 2);
  ASSERT_GE(j.at("path").size(), 2u);
  EXPECT_EQ(j.at("path").front().size(), 8u);
  EXPECT_GE(j.at("raw_path").size(), j.at("path").size());
  EXPECT_GT(j.at("collision_checks").get<long>(), 0);
  // The database now holds the task; a fresh one gives the same path again.
  for (const char* suffix : {"", "-wal", "-shm"})
    fs::remove(dir_ / ("tasks.db" + std::string(suffix)));
  const CliRun b = agp(with(plan, {"--out", (dir_ / "b.json").string()}));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto k = nlohmann::json::parse(read_file(dir_ / "b.json"));
  EXPECT_EQ(j.at("path"), k.at("path"));
  EXPECT_EQ(j.at("raw_path"), k.at("raw_path"));
  EXPECT_EQ(j.at("collision_checks"), k.at("collision_checks"));
}

// An explicit --goal replaces the generated goal and the IK target it was solved for: the file
// names no target the path was not planned to. Same values given explicitly: same path.
TEST_F(CliTest, PlanWithAnExplicitGoalNamesNoGeneratedTarget) {
  const std::string scene = std::string(AGP_SOURCE_DIR) + "/scenarios/thesis_c.yaml";
  const auto plan =
      with({"plan", "--scenario", scene, "--task", "0", "--planner", "rrtconnect"}, kBudget);
  ASSERT_EQ(agp(with(plan, {"--out", (dir_ / "a.json").string()})).exit_code, 0);
  const auto a = nlohmann::json::parse(read_file(dir_ / "a.json"));
  ASSERT_EQ(a.at("status"), "solved");
  ASSERT_TRUE(a.contains("goal_target"));  // thesis_c's goals are wrist targets
  std::string goal;
  for (const auto& v : a.at("raw_path").back()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
    if (!goal.empty()) goal += ',';
    goal += buf;
  }
  ASSERT_EQ(agp(with(plan, {"--goal", goal, "--out", (dir_ / "b.json").string()})).exit_code, 0);
  const auto b = nlohmann::json::parse(read_file(dir_ / "b.json"));
  EXPECT_FALSE(b.contains("goal_target"));
  EXPECT_EQ(a.contains("start_target"), b.contains("start_target"));
  EXPECT_EQ(a.at("raw_path"), b.at("raw_path"));
}

// --smooth and --partial-shortcuts reach the planner's post-processing and only it: the same
// search (raw path) and a shorter result over three tasks, at the price of more checks; the
// output says so.
TEST_F(CliTest, PlanSmoothChangesOnlyThePostProcessing) {
  for (const std::vector<std::string>& option :
       {std::vector<std::string>{"--smooth"},
        std::vector<std::string>{"--partial-shortcuts", "100"}}) {
    double plain_length = 0.0, smooth_length = 0.0;
    for (const char* task : {"0", "1", "2"}) {
      const auto plan =
          with({"plan", "--scenario", kScene, "--task", task, "--planner", "rrtconnect"}, kBudget);
      ASSERT_EQ(agp(with(plan, {"--out", (dir_ / "plain.json").string()})).exit_code, 0);
      ASSERT_EQ(agp(with(with(plan, option), {"--out", (dir_ / "smooth.json").string()})).exit_code,
                0);
      const auto a = nlohmann::json::parse(read_file(dir_ / "plain.json"));
      const auto b = nlohmann::json::parse(read_file(dir_ / "smooth.json"));
      ASSERT_EQ(a.at("status"), "solved");
      ASSERT_EQ(b.at("status"), "solved");
      EXPECT_FALSE(a.at("settings").at("smooth").get<bool>());
      EXPECT_EQ(a.at("settings").at("partial_shortcuts").get<int>(), 0);
      if (option[0] == "--smooth") {
        EXPECT_TRUE(b.at("settings").at("smooth").get<bool>());
      } else {
        EXPECT_EQ(b.at("settings").at("partial_shortcuts").get<int>(), 100);
      }
      EXPECT_EQ(a.at("raw_path"), b.at("raw_path")) << task;
      EXPECT_EQ(a.at("iterations"), b.at("iterations")) << task;
      EXPECT_GT(b.at("collision_checks").get<long>(), a.at("collision_checks").get<long>()) << task;
      plain_length += a.at("path_length_joint").get<double>();
      smooth_length += b.at("path_length_joint").get<double>();
    }
    EXPECT_LT(smooth_length, 0.95 * plain_length) << option[0];
  }
}

TEST_F(CliTest, BenchWritesEveryFileAndRepeatsItsCounts) {
  const auto bench = with({"bench", "--scenario", kScene, "--tasks", "4", "--seed", "7",
                           "--planners", "rrtconnect,agp", "--quiet"},
                          kBudget);
  const CliRun a = agp(with(bench, {"--out", "a"}));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  for (const char* f : {"summary.json", "tasks.csv", "report.md", "time_per_task.svg"})
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  const auto s = nlohmann::json::parse(read_file(dir_ / "a" / "summary.json"));
  for (const char* key : {"scenario", "seed", "tasks", "time_limit_s", "machine", "git_sha"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s.at("seed"), 7);
  EXPECT_EQ(s.at("tasks"), 4);
  ASSERT_EQ(s.at("planners").size(), 2u);
  for (const auto& p : s.at("planners")) {
    for (const char* key :
         {"planner", "tasks", "solved", "success_rate", "total_time_s", "median_ms", "p95_ms",
          "p99_ms", "max_ms", "mean_collision_checks", "mean_nodes", "mean_path_length_joint",
          "mean_path_length_ee_m", "db_entries"})
      EXPECT_TRUE(p.contains(key)) << p.value("planner", "?") << " " << key;
    EXPECT_EQ(p.at("tasks"), 4);
    EXPECT_EQ(p.at("solved"), 4) << p.at("planner");
  }
  // One header and a row per planner and task.
  const std::string csv = read_file(dir_ / "a" / "tasks.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 4);
  // The same seed and budget: the same machine-independent counts for every task.
  const CliRun b = agp(with(bench, {"--out", "b"}));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto counts = [](const std::string& text) {
    std::vector<std::string> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::istringstream ls(line);
      std::string cell;
      while (std::getline(ls, cell, ',')) cells.push_back(cell);
      if (cells.size() < 7) continue;
      rows.push_back(cells[0] + "," + cells[1] + "," + cells[2] + "," + cells[4] + "," + cells[5] +
                     "," + cells[6]);  // planner, task, status, checks, nodes, iters
    }
    return rows;
  };
  EXPECT_EQ(counts(csv), counts(read_file(dir_ / "b" / "tasks.csv")));
}

}  // namespace
}  // namespace agp
