// Whole planning queries on the spherized Panda (agp::ConfigSpace + agp::CollisionChecker):
// RRT-Connect from scratch, and guided planning (thesis Algorithm 2) with attractors taken
// from a solution of a similar task. Each benchmark iteration is one task with its own seed;
// the counters give per-task medians and 99th percentiles over the tasks run (ms), and the
// mean iterations, tree nodes and collision checks. `agp bench` measures task sequences and
// the OMPL peers; this is the kernel-level view.
//
//   bench/planner_bench --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/experience/guided_planning.hpp"
#include "agp/io/srdf.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "agp/planning/rrt_connect.hpp"

namespace {

using namespace agp;

struct PandaWall {
  Model model;
  Srdf srdf;
  Group group;
  ConfigSpace space;
  CollisionChecker checker;
  std::vector<double> start{-1.2, 0.4, 0.0, -1.8, 0.0, 2.2, 0.785};
  std::vector<double> goal{1.2, 0.4, 0.0, -1.8, 0.0, 2.2, 0.785};

  static PandaWall& get() {
    static PandaWall w;
    return w;
  }

 private:
  PandaWall()
      : model(load_urdf(std::string(AGP_TEST_DATA_DIR) + "/urdf/panda/panda_spherized.urdf")),
        srdf(load_srdf(std::string(AGP_TEST_DATA_DIR) + "/urdf/panda/panda.srdf", model)),
        group(make_srdf_group(model, srdf, "panda_arm")),
        space(model, group),
        checker(model, group, CollisionSettings{}, disabled_collision_pairs(model, srdf)) {
    Environment env;
    Iso3 X_WO = Iso3::Identity();
    X_WO.translation() = Vec3(0.55, 0.0, 0.35);
    env.add_box("wall", Vec3(0.3, 0.04, 0.7), X_WO);
    X_WO.translation() = Vec3(0.0, 0.0, -0.05);
    env.add_box("floor", Vec3(2.0, 2.0, 0.02), X_WO);
    checker.set_environment(env);
  }
};

struct Tally {
  std::vector<double> ms;
  double iterations = 0, nodes = 0, checks = 0, solved = 0;
  void add(const PlannerResult& r) {
    ms.push_back(r.stats.time_s * 1e3);
    iterations += static_cast<double>(r.stats.iterations);
    nodes += static_cast<double>(r.stats.nodes);
    checks += static_cast<double>(r.stats.collision_checks);
    solved += r.solved() ? 1.0 : 0.0;
  }
  void report(benchmark::State& state) {
    if (ms.empty()) return;
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) {
      return ms[std::min(ms.size() - 1,
                         static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
    };
    const double n = static_cast<double>(ms.size());
    state.counters["median_ms"] = at(0.5);
    state.counters["p99_ms"] = at(0.99);
    state.counters["iterations"] = iterations / n;
    state.counters["nodes"] = nodes / n;
    state.counters["checks"] = checks / n;
    state.counters["solved"] = solved / n;
  }
};

// A goal near the nominal one (a "similar task", thesis 2.3.3).
std::vector<double> perturbed(const ConfigSpace& space, const std::vector<double>& q, double sigma,
                              std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> out(q.size());
  space.sample_gaussian(rng, q, sigma, out);
  return out;
}

void BM_RrtConnect_PandaWall(benchmark::State& state) {
  PandaWall& w = PandaWall::get();
  DefaultWorkspace<ConfigSpace> ws;
  PlannerSettings s;
  s.range = static_cast<double>(state.range(0)) / 10.0;
  Tally tally;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    s.seed = seed++;
    tally.add(rrt_connect(w.space, w.checker, w.start, w.goal, s, ws));
  }
  tally.report(state);
}
BENCHMARK(BM_RrtConnect_PandaWall)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// Attractors: the simplified solution's interior waypoints for the nominal task; each query has
// a goal perturbed by sigma = range(0) / 100 rad (0: the same task, the replay of 2.3.2).
void BM_Guided_PandaWall(benchmark::State& state) {
  PandaWall& w = PandaWall::get();
  PlannerSettings s0;
  s0.seed = 12345;
  const PlannerResult example = rrt_connect(w.space, w.checker, w.start, w.goal, s0);
  if (!example.solved()) {
    state.SkipWithError("no example solution");
    return;
  }
  Path attractors(7);
  for (std::size_t i = 1; i + 1 < example.raw_path.size(); ++i)
    attractors.push_back(example.raw_path[i]);
  const double sigma = static_cast<double>(state.range(0)) / 100.0;
  DefaultWorkspace<ConfigSpace> ws;
  GuidedPlanningSettings g;
  Tally tally;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    g.planner.seed = seed++;
    std::vector<double> goal = w.goal;
    if (sigma > 0.0) {
      do {
        goal = perturbed(w.space, w.goal, sigma, seed * 7919);
        ++seed;
      } while (!w.checker.is_valid(goal));
    }
    tally.add(guided_plan(w.space, w.checker, w.start, goal, attractors, g, ws));
  }
  tally.report(state);
}
BENCHMARK(BM_Guided_PandaWall)->Arg(0)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

// The same perturbed tasks from scratch, for comparison.
void BM_RrtConnect_PandaWallPerturbed(benchmark::State& state) {
  PandaWall& w = PandaWall::get();
  const double sigma = static_cast<double>(state.range(0)) / 100.0;
  DefaultWorkspace<ConfigSpace> ws;
  PlannerSettings s;
  Tally tally;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    s.seed = seed++;
    std::vector<double> goal;
    do {
      goal = perturbed(w.space, w.goal, sigma, seed * 7919);
      ++seed;
    } while (!w.checker.is_valid(goal));
    tally.add(rrt_connect(w.space, w.checker, w.start, goal, s, ws));
  }
  tally.report(state);
}
BENCHMARK(BM_RrtConnect_PandaWallPerturbed)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
