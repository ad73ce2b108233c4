// Cost of scenario files and task generation (docs/scenarios.md, "Determinism"): loading a
// scenario, building a TaskGenerator (collision checker with its self-collision sampling), and
// drawing tasks (obstacle motions, rejection sampling, IK). Task generation must stay far below
// planning time: 200 humanoid tasks well under a second.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/io/scenario.hpp"

namespace {

const std::string kScenarios = std::string(AGP_SOURCE_DIR) + "/scenarios/";

void BM_LoadScenario(benchmark::State& state, const char* file) {
  for (auto _ : state) {
    agp::Scenario s = agp::load_scenario(kScenarios + file);
    benchmark::DoNotOptimize(s.model.nq());
  }
}
BENCHMARK_CAPTURE(BM_LoadScenario, humanoid_bookshelf, "humanoid_bookshelf.yaml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadScenario, panda_bookshelf_tall, "panda_bookshelf_tall.yaml")
    ->Unit(benchmark::kMillisecond);

void BM_BuildGenerator(benchmark::State& state, const char* file) {
  const agp::Scenario s = agp::load_scenario(kScenarios + file);
  for (auto _ : state) {
    agp::TaskGenerator g(s);
    benchmark::DoNotOptimize(&g);
  }
}
BENCHMARK_CAPTURE(BM_BuildGenerator, humanoid_bookshelf, "humanoid_bookshelf.yaml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildGenerator, panda_bookshelf_tall, "panda_bookshelf_tall.yaml")
    ->Unit(benchmark::kMillisecond);

// One task per iteration, cycling through the first 200 indices of the default seed.
void BM_MakeTask(benchmark::State& state, const char* file) {
  const agp::Scenario s = agp::load_scenario(kScenarios + file);
  agp::TaskGenerator g(s);
  int i = 0;
  for (auto _ : state) {
    agp::Task t = g.make(s.default_seed, i);
    benchmark::DoNotOptimize(t.goal.data());
    i = (i + 1) % 200;
  }
}
BENCHMARK_CAPTURE(BM_MakeTask, humanoid_bookshelf, "humanoid_bookshelf.yaml")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MakeTask, humanoid_bookshelf_ball, "humanoid_bookshelf_ball.yaml")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MakeTask, panda_bookshelf_tall, "panda_bookshelf_tall.yaml")
    ->Unit(benchmark::kMicrosecond);

// The whole default sequence: generator and 200 tasks.
void BM_Make200HumanoidTasks(benchmark::State& state) {
  const agp::Scenario s = agp::load_scenario(kScenarios + "humanoid_bookshelf.yaml");
  for (auto _ : state) {
    auto tasks = agp::make_tasks(s, s.default_seed, 200);
    benchmark::DoNotOptimize(tasks.data());
  }
}
BENCHMARK(BM_Make200HumanoidTasks)->Unit(benchmark::kMillisecond)->Iterations(3);

// The thesis scenes' 200 tasks; (c) and (d) hold a book, whose checker data every environment
// the generator tries is rebuilt with.
void BM_Make200ThesisTasks(benchmark::State& state, const char* file) {
  const agp::Scenario s = agp::load_scenario(kScenarios + file);
  for (auto _ : state) {
    auto tasks = agp::make_tasks(s, s.default_seed, 200);
    benchmark::DoNotOptimize(tasks.data());
  }
}
BENCHMARK_CAPTURE(BM_Make200ThesisTasks, thesis_a, "thesis_a.yaml")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_Make200ThesisTasks, thesis_d, "thesis_d.yaml")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// CollisionChecker::set_environment with a task's obstacles, as agp bench does before every
// query (cycling through 16 tasks of the default seed), with the scene's held object attached.
void BM_SetEnvironment(benchmark::State& state, const char* file) {
  const agp::Scenario s = agp::load_scenario(kScenarios + file);
  const std::vector<agp::Task> tasks = agp::make_tasks(s, s.default_seed, 16);
  agp::CollisionChecker checker(s.model, s.group, s.collision, s.disabled_collisions);
  checker.set_attached(s.attached);
  std::size_t i = 0;
  for (auto _ : state) {
    checker.set_environment(tasks[i++ % tasks.size()].environment);
    benchmark::ClobberMemory();
  }
  state.counters["obstacles"] = static_cast<double>(tasks[0].environment.obstacles.size());
}
BENCHMARK_CAPTURE(BM_SetEnvironment, thesis_a, "thesis_a.yaml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SetEnvironment, thesis_c_book, "thesis_c.yaml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SetEnvironment, thesis_d_book, "thesis_d.yaml")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
