// Cost of scenario files and task generation (docs/scenarios.md, "Determinism"): loading a
// scenario, building a TaskGenerator (collision checker with its self-collision sampling), and
// drawing tasks (obstacle motions, rejection sampling, IK). Task generation must stay far below
// planning time: 200 humanoid tasks well under a second.

#include <benchmark/benchmark.h>

#include <string>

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

}  // namespace

BENCHMARK_MAIN();
