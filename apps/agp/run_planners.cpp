#include "run_planners.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "agp/core/error.hpp"
#include "agp/experience/agp_planner.hpp"
#include "agp/experience/agp_setting_keys.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/model/kinematics.hpp"
#include "agp/planning/rrt_connect.hpp"
#ifdef AGP_HAVE_OMPL
#include "ompl/agp_ompl/ompl_peers.hpp"
#endif

namespace agp::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class RrtConnectPlanner final : public QueryPlanner {
 public:
  RrtConnectPlanner(CollisionChecker& checker, const PlannerOptions& options)
      : checker_(checker), name_("rrtconnect") {
    settings_.time_limit_s = options.time_limit_s;
    settings_.max_iterations = options.max_iterations;
    settings_.range = options.range;
    settings_.simplification.smooth = options.smooth;
    settings_.simplification.partial_shortcut_attempts = options.partial_shortcuts;
  }
  const std::string& name() const override { return name_; }
  QueryOutcome solve(const Task& task, std::uint64_t seed) override {
    QueryOutcome out;
    settings_.seed = seed;
    const auto t0 = Clock::now();
    PlannerResult r = rrt_connect(checker_.space(), checker_, as_config(task.start),
                                  as_config(task.goal), settings_, ws_);
    out.time_s = seconds_since(t0);
    out.status = r.status;
    out.message = r.message;
    out.collision_checks = r.stats.collision_checks;
    out.search_collision_checks = r.stats.search_collision_checks;
    out.validation_collision_checks = r.stats.validation_collision_checks;
    out.search_time_s = r.stats.search_time_s;
    out.simplify_time_s = r.stats.simplify_time_s;
    out.nodes = r.stats.nodes;
    out.iterations = r.stats.iterations;
    out.path_length_joint = r.length;
    out.raw_path = std::move(r.raw_path);
    out.path = std::move(r.path);
    return out;
  }

 private:
  CollisionChecker& checker_;
  std::string name_;
  PlannerSettings settings_;
  DefaultWorkspace<ConfigSpace> ws_;
};

}  // namespace

AgpSettings agp_settings_for(const Scenario& scenario, const PlannerOptions& o,
                             TaskDatabaseOptions& db_options) {
  db_options.durable = o.durable_db;
  db_options.write_behind = o.write_behind_db;
  AgpSettings settings;
  settings.scenario = scenario.name;
  settings.planning.planner.time_limit_s = o.time_limit_s;
  settings.planning.planner.max_iterations = o.max_iterations;
  settings.planning.planner.range = o.range;
  settings.planning.planner.simplification.smooth = o.smooth;
  settings.planning.planner.simplification.partial_shortcut_attempts = o.partial_shortcuts;
  for (const std::string& kv : scenario.agp_settings) {
    try {
      apply_agp_setting(kv, settings, db_options);
    } catch (const Error& e) {
      AGP_THROW("scenario '" << scenario.source << "', agp: " << e.what());
    }
  }
  for (const std::string& kv : o.agp_settings) apply_agp_setting(kv, settings, db_options);
  try {
    settings.validate();
    db_options.frames.validate();
  } catch (const Error& e) {
    // A value of the right type but out of range: say where the settings came from.
    AGP_THROW("AGP settings of scenario '" << scenario.source
                                           << "' (agp: map) and --agp: " << e.what());
  }
  return settings;
}

namespace {

class AgpQueryPlanner final : public QueryPlanner {
 public:
  AgpQueryPlanner(const Scenario& scenario, CollisionChecker& checker, const PlannerOptions& o)
      : checker_(checker), name_("agp") {
    if (o.fresh_db && !o.db_path.empty() && o.db_path != ":memory:") {
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(o.db_path + suffix);
    }
    TaskDatabaseOptions db_options;
    const AgpSettings settings = agp_settings_for(scenario, o, db_options);
    database_ = std::make_unique<TaskDatabase>(
        o.db_path, checker.space(), model_signature(scenario.model, scenario.group), db_options);
    planner_ = std::make_unique<AgpPlanner>(scenario.model, scenario.group, *database_, settings);
  }
  const std::string& name() const override { return name_; }
  double finish() override {
    database_->flush();
    return database_->background_write_s();
  }
  QueryOutcome solve(const Task& task, std::uint64_t seed) override {
    QueryOutcome out;
    const auto t0 = Clock::now();
    AgpResult r = planner_->plan(checker_, task.environment, as_config(task.start),
                                 as_config(task.goal), seed);
    out.time_s = seconds_since(t0);
    out.status = r.plan.status;
    out.message = r.plan.message;
    if (!r.db_error.empty()) out.message += (out.message.empty() ? "" : "; ") + r.db_error;
    out.collision_checks = r.collision_checks();  // attractor extraction's included
    out.search_collision_checks = r.plan.stats.search_collision_checks;
    out.validation_collision_checks = r.plan.stats.validation_collision_checks;
    out.search_time_s = r.plan.stats.search_time_s;
    out.simplify_time_s = r.plan.stats.simplify_time_s;
    out.nodes = r.plan.stats.nodes;
    out.iterations = r.plan.stats.iterations;
    out.path_length_joint = r.plan.length;
    out.db_entries = r.db_entries;
    out.used_example = r.guided();
    ExperienceRecord& x = out.experience;
    x.examples = r.examples;
    x.example_distance = r.example.distance.total;
    x.attractor_switches = r.plan.stats.attractor_switches;
    x.attractor_skips = r.plan.stats.attractor_skips;
    x.insert_decision = std::string(to_string(r.decision));
    x.pick_time_s = r.pick_time_s;
    x.extract_time_s = r.extract_time_s;
    x.insert_time_s = r.insert_time_s;
    out.raw_path = std::move(r.plan.raw_path);
    out.path = std::move(r.plan.path);
    return out;
  }

 private:
  CollisionChecker& checker_;
  std::string name_;
  std::unique_ptr<TaskDatabase> database_;
  std::unique_ptr<AgpPlanner> planner_;
};

#ifdef AGP_HAVE_OMPL
class OmplQueryPlanner final : public QueryPlanner {
 public:
  OmplQueryPlanner(OmplPeer peer, CollisionChecker& checker, const PlannerOptions& o)
      : name_(std::string(to_string(peer))), nq_(checker.space().nq()) {
    OmplPeerSettings s;
    s.range = o.range;
    s.time_limit_s = o.time_limit_s;
    s.max_iterations = o.max_iterations;
    peer_ = std::make_unique<OmplPlannerPeer>(peer, checker.space(), checker, s);
    time_limit_s_ = o.time_limit_s;
  }
  const std::string& name() const override { return name_; }
  QueryOutcome solve(const Task& task, std::uint64_t /*seed: OMPL's is process-global*/) override {
    QueryOutcome out;
    // A path that fails our fine re-validation is not a success. agp's planners prune the
    // failing edge and search on; OMPL cannot, so it plans again in the time left (the same
    // budget and the same validation as ours), counting every attempt.
    OmplPeerResult r = peer_->solve(as_config(task.start), as_config(task.goal), time_limit_s_);
    double spent = r.time_s;
    std::uint64_t checks = r.collision_checks, iterations = r.iterations;
    int attempts = 1;
    while (r.status == PlanStatus::kSolved && r.fine_validated && !r.fine_valid &&
           spent < time_limit_s_) {
      r = peer_->solve(as_config(task.start), as_config(task.goal), time_limit_s_ - spent);
      spent += r.time_s;
      checks += r.collision_checks;
      iterations += r.iterations;
      ++attempts;
    }
    out.time_s = spent;
    out.status = r.status;
    out.message = r.message;
    if (r.status == PlanStatus::kSolved && r.fine_validated && !r.fine_valid) {
      out.status = PlanStatus::kTimeout;
      out.message = "OMPL paths failed fine re-validation " + std::to_string(attempts) + " times";
    }
    r.collision_checks = checks;
    r.iterations = iterations;
    out.collision_checks = r.collision_checks;
    out.nodes = r.tree_nodes;
    out.iterations = r.iterations;
    out.path_length_joint = r.path_length;
    out.db_entries = r.experience_size;
    out.used_example = r.from_recall;
    out.path = Path(nq_);
    for (std::size_t i = 0; i < r.num_waypoints(); ++i) out.path.push_back(r.waypoint(i));
    out.raw_path = out.path;
    return out;
  }

 private:
  std::string name_;
  int nq_;
  double time_limit_s_ = 0.0;
  std::unique_ptr<OmplPlannerPeer> peer_;
};
#endif

}  // namespace

std::vector<std::string> known_planners() {
  std::vector<std::string> names = {"rrtconnect", "agp"};
#ifdef AGP_HAVE_OMPL
  for (auto p : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder})
    names.emplace_back(to_string(p));
#endif
  return names;
}

std::unique_ptr<QueryPlanner> make_planner(const std::string& name, const Scenario& scenario,
                                           CollisionChecker& checker,
                                           const PlannerOptions& options) {
  if (name == "rrtconnect") return std::make_unique<RrtConnectPlanner>(checker, options);
  if (name == "agp") return std::make_unique<AgpQueryPlanner>(scenario, checker, options);
#ifdef AGP_HAVE_OMPL
  if (const auto peer = parse_ompl_peer(name))
    return std::make_unique<OmplQueryPlanner>(*peer, checker, options);
#endif
  std::string known;
  for (const auto& n : known_planners()) known += (known.empty() ? "" : ", ") + n;
  AGP_THROW("unknown planner '" << name << "' (known: " << known << ")");
}

double end_effector_path_length(const Scenario& scenario, const ConfigSpace& space,
                                const Path& path, double resolution) {
  if (path.size() < 2) return 0.0;
  Data data(scenario.model);
  std::vector<double> q(static_cast<std::size_t>(space.nq()));
  double length = 0.0;
  Vec3 p_prev = end_effector_pose(scenario.model, scenario.group, path[0], data).translation();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double d = space.distance(path[i - 1], path[i]);
    const int steps = std::max(1, static_cast<int>(std::ceil(d / resolution)));
    for (int s = 1; s <= steps; ++s) {
      space.interpolate(path[i - 1], path[i], static_cast<double>(s) / steps, q);
      const Vec3 p = end_effector_pose(scenario.model, scenario.group, q, data).translation();
      length += (p - p_prev).norm();
      p_prev = p;
    }
  }
  return length;
}

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  // The collision kernel's width beside the CPU: the checks a run counts depend on it
  // (CollisionCounters).
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " logical cores, " +
         collision_batch_kernel().description();
}

std::string git_revision() {
#ifdef AGP_SOURCE_DIR
  const std::string cmd = std::string("git -C '") + AGP_SOURCE_DIR +
                          "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::array<char, 128> buf{};
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    while (fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (!out.empty()) return out;
#endif
  return "unknown";
}

}  // namespace agp::cli
