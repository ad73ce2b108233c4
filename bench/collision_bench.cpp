// Collision-checking kernels (issue 2, item 4): forward kinematics of the sphere model, one
// configuration check (valid and invalid configurations separately, and a mix), the same eight
// (AVX-512: sixteen) at a time (check_many: the SIMD batch path), and one edge check, for
//   - the humanoid right_arm group in the default bookshelf scene
//     (scenarios/humanoid_bookshelf.yaml, 22 box obstacles);
//   - the Panda in MotionBenchMaker bookshelf_tall problem 1 (scenarios/panda_bookshelf_tall.yaml).
// Rates are per configuration ("items_per_second"); the counters give the work per configuration
// (broad-phase link tests, narrow-phase sphere tests), independent of the machine's speed but
// not of the batch kernel's width (agp::collision_batch_kernel(), in the blocks' stamps).
//
//   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build --target collision_bench
//   build/bin/collision_bench --benchmark_min_time=1
// docs/benchmarks.md has the figures measured.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/random.hpp"
#include "agp/io/scenario.hpp"
#include "agp/model/data.hpp"
#include "agp/model/kinematics.hpp"

namespace {

using agp::CollisionChecker;
using agp::ConfigView;

struct Scene {
  agp::Scenario scenario;
  std::unique_ptr<CollisionChecker> checker;
  int nq = 0;
  std::vector<double> valid, invalid, mixed;   // configurations, nq each
  std::vector<double> edge_a, edge_b;          // edges with valid endpoints
  std::vector<double> edge_bad_a, edge_bad_b;  // edges with valid endpoints and a collision inside
  int count(const std::vector<double>& v) const { return static_cast<int>(v.size()) / nq; }
  ConfigView at(const std::vector<double>& v, int i) const {
    return ConfigView(v.data() + static_cast<std::ptrdiff_t>(i % count(v)) * nq,
                      static_cast<std::size_t>(nq));
  }
};

std::unique_ptr<Scene> make_scene(const std::string& file, int task) {
  auto s = std::make_unique<Scene>();
  s->scenario = agp::load_scenario(std::string(AGP_SOURCE_DIR) + "/scenarios/" + file);
  const agp::Scenario& sc = s->scenario;
  s->checker =
      std::make_unique<CollisionChecker>(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  s->checker->set_attached(sc.attached);
  agp::Environment env = sc.environment;
  if (task >= 0) env = agp::make_task(sc, sc.default_seed, task).environment;
  s->checker->set_environment(env);
  s->nq = sc.group.nq;
  // 4096 random configurations split by validity; 1024 edges of length <= 1 (space metric)
  // between valid configurations, split by whether the edge is valid.
  agp::Rng rng(12345);
  std::vector<double> q(static_cast<std::size_t>(s->nq)), b(q.size()), t(q.size());
  for (int i = 0; i < 4096; ++i) {
    s->checker->space().sample_uniform(rng, q);
    auto& dst = s->checker->is_valid(q) ? s->valid : s->invalid;
    dst.insert(dst.end(), q.begin(), q.end());
    s->mixed.insert(s->mixed.end(), q.begin(), q.end());
  }
  int tries = 0;
  while ((s->count(s->edge_a) < 1024 || s->count(s->edge_bad_a) < 1024) && tries++ < 200000) {
    const ConfigView a =
        s->at(s->valid,
              static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(s->count(s->valid)))));
    s->checker->space().sample_uniform(rng, b);
    const double d = s->checker->space().distance(a, b);
    if (d > 1.0) {
      s->checker->space().interpolate(a, b, 1.0 / d, t);
      b = t;
    }
    if (!s->checker->is_valid(b)) continue;
    const bool ok = s->checker->is_motion_valid(a, b);
    auto& A = ok ? s->edge_a : s->edge_bad_a;
    auto& B = ok ? s->edge_b : s->edge_bad_b;
    if (s->count(A) >= 1024) continue;
    A.insert(A.end(), a.begin(), a.end());
    B.insert(B.end(), b.begin(), b.end());
  }
  s->checker->reset_counters();
  std::fprintf(stderr,
               "%s: %d spheres, %d obstacles, %d checked pairs; %d valid / %d invalid samples, %d "
               "/ %d edges\n",
               file.c_str(), s->checker->num_spheres(), s->checker->num_obstacles(),
               s->checker->count_pairs(agp::PairRule::kChecked), s->count(s->valid),
               s->count(s->invalid), s->count(s->edge_a), s->count(s->edge_bad_a));
  return s;
}

Scene& humanoid() {
  static std::unique_ptr<Scene> s = make_scene("humanoid_bookshelf.yaml", -1);
  return *s;
}
Scene& panda() {
  static std::unique_ptr<Scene> s = make_scene("panda_bookshelf_tall.yaml", 0);
  return *s;
}

void per_config_counters(benchmark::State& state, const agp::CollisionCounters& c, double configs) {
  state.counters["link_tests/cfg"] = static_cast<double>(c.link_tests) / configs;
  state.counters["sphere_tests/cfg"] = static_cast<double>(c.sphere_tests) / configs;
}

// ---------------------------------------------------------------------------- forward kinematics

void fk_model(benchmark::State& state, Scene& (*scene)()) {
  Scene& s = scene();
  agp::Data data(s.scenario.model);
  int i = 0;
  for (auto _ : state) {
    agp::group_forward_kinematics(s.scenario.model, s.scenario.group, s.at(s.mixed, i++), data);
    benchmark::DoNotOptimize(data.X_WL.data());
  }
  state.SetItemsProcessed(state.iterations());
}

// The kernel's single-precision forward kinematics of the sphere model: every body frame and
// every sphere centre, one configuration at a time or eight per run.
void fk_spheres(benchmark::State& state, Scene& (*scene)()) {
  Scene& s = scene();
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(s.checker->sphere_kinematics(s.at(s.mixed, i++), false));
  state.SetItemsProcessed(state.iterations());
}

void fk_spheres_batch(benchmark::State& state, Scene& (*scene)()) {
  Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(s.checker->sphere_kinematics(s.mixed, true));
  state.SetItemsProcessed(state.iterations() * s.count(s.mixed));
}

// ---------------------------------------------------------------------------- configurations

void config_check(benchmark::State& state, Scene& (*scene)(), int which) {
  Scene& s = scene();
  const std::vector<double>& v = which == 0 ? s.valid : which == 1 ? s.invalid : s.mixed;
  s.checker->reset_counters();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.checker->is_valid(s.at(v, i++)));
  state.SetItemsProcessed(state.iterations());
  per_config_counters(state, s.checker->counters(), static_cast<double>(state.iterations()));
}

void config_check_batch(benchmark::State& state, Scene& (*scene)(), int which) {
  Scene& s = scene();
  const std::vector<double>& v = which == 0 ? s.valid : which == 1 ? s.invalid : s.mixed;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(s.count(v)));
  s.checker->reset_counters();
  for (auto _ : state) {
    s.checker->check_many(v, out);
    benchmark::DoNotOptimize(out.data());
  }
  const double n = static_cast<double>(state.iterations()) * s.count(v);
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  per_config_counters(state, s.checker->counters(), n);
}

// ---------------------------------------------------------------------------- edges

void edge_check(benchmark::State& state, Scene& (*scene)(), bool valid_edges) {
  Scene& s = scene();
  const auto& A = valid_edges ? s.edge_a : s.edge_bad_a;
  const auto& B = valid_edges ? s.edge_b : s.edge_bad_b;
  s.checker->reset_counters();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.checker->is_motion_valid(s.at(A, i), s.at(B, i)));
    ++i;
  }
  const auto& c = s.checker->counters();
  state.SetItemsProcessed(
      static_cast<std::int64_t>(c.motion_configs));  // configurations per second
  state.counters["edges/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cfg/edge"] =
      static_cast<double>(c.motion_configs) / static_cast<double>(state.iterations());
  per_config_counters(state, c, static_cast<double>(std::max<std::uint64_t>(c.motion_configs, 1)));
}

}  // namespace

BENCHMARK_CAPTURE(fk_model, humanoid, humanoid);
BENCHMARK_CAPTURE(fk_spheres, humanoid, humanoid);
BENCHMARK_CAPTURE(fk_spheres_batch, humanoid, humanoid);
BENCHMARK_CAPTURE(config_check, humanoid_valid, humanoid, 0);
BENCHMARK_CAPTURE(config_check, humanoid_invalid, humanoid, 1);
BENCHMARK_CAPTURE(config_check, humanoid_mixed, humanoid, 2);
BENCHMARK_CAPTURE(config_check_batch, humanoid_valid, humanoid, 0);
BENCHMARK_CAPTURE(config_check_batch, humanoid_invalid, humanoid, 1);
BENCHMARK_CAPTURE(config_check_batch, humanoid_mixed, humanoid, 2);
BENCHMARK_CAPTURE(edge_check, humanoid_valid, humanoid, true);
BENCHMARK_CAPTURE(edge_check, humanoid_invalid, humanoid, false);

BENCHMARK_CAPTURE(fk_model, panda, panda);
BENCHMARK_CAPTURE(fk_spheres, panda, panda);
BENCHMARK_CAPTURE(fk_spheres_batch, panda, panda);
BENCHMARK_CAPTURE(config_check, panda_valid, panda, 0);
BENCHMARK_CAPTURE(config_check, panda_invalid, panda, 1);
BENCHMARK_CAPTURE(config_check, panda_mixed, panda, 2);
BENCHMARK_CAPTURE(config_check_batch, panda_valid, panda, 0);
BENCHMARK_CAPTURE(config_check_batch, panda_invalid, panda, 1);
BENCHMARK_CAPTURE(config_check_batch, panda_mixed, panda, 2);
BENCHMARK_CAPTURE(edge_check, panda_valid, panda, true);
BENCHMARK_CAPTURE(edge_check, panda_invalid, panda, false);

BENCHMARK_MAIN();
