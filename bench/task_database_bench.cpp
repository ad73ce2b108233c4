// Task database retrieval (DBPICKTASK, thesis 2.3.3) and persistence, issue 3 item 4: a database
// of 10^5 tasks must answer a query in at most 100 microseconds.
//
//   BM_Pick/<robot>/<dataset>/<tasks>   one query of TaskIndex::pick (default comparison settings)
//   BM_PickLinear/...                   the reference linear scan (pick_example_linear)
//   BM_PickAgp/<robot>/<dataset>/<tasks>/<scene>  what AgpPlanner's line 1 runs per query with a
//                                       scene's settings: pick_any() without the query's
//                                       obstacles (the lower bound), then, when that finds a task,
//                                       pick_nearest() of the scene's examples with them;
//                                       scene 0: thesis_c (max_distance 8, h2 1, 6 examples),
//                                       1: thesis_d (max_distance 16, 6 examples), 2: thesis_b
//                                       (max_distance 16, 3 examples). The query's obstacles
//                                       come precomputed, as in BM_Pick. Counters:
//                                       scanned_any = pick_any()'s scanned, the others
//                                       pick_nearest()'s.
//   BM_Insert/<durable>                 one insert into an SQLite file (one transaction, WAL)
//   BM_Open/<tasks>                     opening a file database and loading it into memory
//
// Robots: the Panda (7 revolute joints) and the human-gazebo right arm with merged ball joints
// (1 revolute + shoulder ball + 2 + 2 revolute, the thesis's quaternion joints). Datasets of
// tasks, each with its relevant obstacles computed by forward kinematics in the wrist frames:
//   static   the thesis's scenario (b): 3 obstacles fixed in the world, starts drawn around 8
//            postures and goals around 16 postures (Gaussian, 0.1 rad): local obstacle
//            coordinates vary only with the hand;
//   moving   the same postures, the 3 obstacles moved by up to 10 cm per axis in every task
//            (scenarios (a), (c), (d));
//   uniform  configurations uniform within the limits, obstacles anywhere within 0.6 m of the
//            shoulder: no structure at all, the worst case for any index.
// Queries come from the same distribution as the tasks (fresh draws). Counters: scanned = tasks
// whose lower bound was computed, nodes = wide nodes and leaves opened, evaluated = tasks whose
// exact metric was computed, found = fraction of queries with an example within max_distance.

#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/experience/task_database.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/data.hpp"
#include "agp/model/group.hpp"
#include "agp/model/humanoid.hpp"
#include "agp/model/kinematics.hpp"

namespace {

using namespace agp;

struct Robot {
  Model model;
  Group group;
  std::unique_ptr<ConfigSpace> space;
};

const Robot& robot(int which) {
  static std::map<int, std::unique_ptr<Robot>> cache;
  auto& r = cache[which];
  if (!r) {
    r = std::make_unique<Robot>();
    if (which == 0) {
      r->model = load_urdf(std::string(AGP_TEST_DATA_DIR) + "/urdf/panda/panda_spherized.urdf");
      r->group = make_chain_group(r->model, "panda_arm", "panda_joint1", "panda_joint7");
      set_end_effector(r->model, r->group, "panda_hand");
    } else {
      UrdfOptions o;
      o.merge_ball_joints = true;
      r->model = load_urdf(
          std::string(AGP_TEST_DATA_DIR) + "/urdf/human_gazebo/humanSubject01_48dof.urdf", o);
      r->group = make_humanoid_group(r->model, "right_arm");
    }
    r->space = std::make_unique<ConfigSpace>(r->model, r->group);
  }
  return *r;
}

enum Dataset { kStatic = 0, kMoving = 1, kUniform = 2 };

// Draws tasks of one dataset for one robot.
class Generator {
 public:
  Generator(const Robot& r, Dataset d, std::uint64_t seed)
      : r_(r), dataset_(d), rng_(seed), data_(r.model), q_(static_cast<std::size_t>(r.group.nq)) {
    Rng modes(77);  // the same postures for every generator of a robot
    for (int i = 0; i < 8 + 16; ++i) {
      r.space->sample_uniform(modes, q_);
      (i < 8 ? starts_ : goals_).push_back(q_);
    }
    const Vec3 p_WS = end_effector_pose(r.model, r.group, starts_[0], data_).translation();
    for (int i = 0; i < 3; ++i) {
      Vec3 p =
          p_WS + Vec3(modes.uniform(-0.4, 0.4), modes.uniform(-0.4, 0.4), modes.uniform(-0.4, 0.4));
      nominal_.push_back(p);
    }
  }

  TaskRecord next() {
    TaskRecord t;
    t.c_init = draw(starts_);
    t.c_goal = draw(goals_);
    Environment env;
    for (std::size_t i = 0; i < nominal_.size(); ++i) {
      Obstacle o;
      o.name = "obstacle_" + std::to_string(i);
      o.geometry.type = GeometryType::kBox;
      o.geometry.size = Vec3(0.1, 0.2, 0.3);
      Vec3 p = nominal_[i];
      if (dataset_ == kMoving)
        p += Vec3(rng_.uniform(-0.1, 0.1), rng_.uniform(-0.1, 0.1), rng_.uniform(-0.1, 0.1));
      if (dataset_ == kUniform)
        p += Vec3(rng_.uniform(-0.6, 0.6), rng_.uniform(-0.6, 0.6), rng_.uniform(-0.6, 0.6));
      o.geometry.X_LG.translation() = p;
      env.obstacles.push_back(o);
    }
    t.obstacles = relevant_obstacles(r_.model, r_.group, data_, env, t.init(), t.goal(), {});
    t.attractors.assign(static_cast<std::size_t>(3 * r_.group.nq), 0.0);
    for (int a = 0; a < 3; ++a) {
      const VecX q = draw(goals_);
      std::copy(q.data(), q.data() + q.size(), t.attractors.begin() + a * r_.group.nq);
    }
    return t;
  }

 private:
  VecX draw(const std::vector<std::vector<double>>& modes) {
    if (dataset_ == kUniform) {
      r_.space->sample_uniform(rng_, q_);
    } else {
      const auto& m = modes[rng_.uniform_index(modes.size())];
      r_.space->sample_gaussian(rng_, m, 0.1, q_);
    }
    return Eigen::Map<const VecX>(q_.data(), static_cast<Eigen::Index>(q_.size()));
  }
  const Robot& r_;
  Dataset dataset_;
  Rng rng_;
  Data data_;
  std::vector<double> q_;
  std::vector<std::vector<double>> starts_, goals_;
  std::vector<Vec3> nominal_;
};

struct Fixture {
  std::unique_ptr<TaskIndex> index;
  std::vector<TaskRecord> tasks;
  std::vector<TaskRecord> queries;
};

const Fixture& fixture(int robot_id, int dataset, int n) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{robot_id, dataset, n}];
  if (!f) {
    f = std::make_unique<Fixture>();
    const Robot& r = robot(robot_id);
    f->index = std::make_unique<TaskIndex>(*r.space);
    f->index->reserve(static_cast<std::size_t>(n));
    Generator g(r, static_cast<Dataset>(dataset), 1000 + static_cast<std::uint64_t>(n));
    for (int i = 0; i < n; ++i) {
      TaskRecord t = g.next();
      t.id = i + 1;
      f->tasks.push_back(t);
      f->index->add_unindexed(std::move(t));
    }
    f->index->rebuild();
    Generator gq(r, static_cast<Dataset>(dataset), 5);
    for (int i = 0; i < 512; ++i) f->queries.push_back(gq.next());
  }
  return *f;
}

const char* kRobot[] = {"panda", "humanoid_right_arm"};
const char* kDataset[] = {"static", "moving", "uniform"};

void BM_Pick(benchmark::State& state) {
  const int robot_id = static_cast<int>(state.range(0));
  const int dataset = static_cast<int>(state.range(1));
  const int n = static_cast<int>(state.range(2));
  const Fixture& f = fixture(robot_id, dataset, n);
  const TaskComparisonSettings settings;
  std::size_t i = 0, scanned = 0, evaluated = 0, found = 0, queries = 0, nodes = 0;
  for (auto _ : state) {
    const TaskRecord& q = f.queries[i++ % f.queries.size()];
    const ExampleMatch m = f.index->pick(q.init(), q.goal(), q.obstacles, settings);
    benchmark::DoNotOptimize(m.index);
    scanned += m.scanned;
    evaluated += m.evaluated;
    found += m.found();
    nodes += m.visited_nodes;
    ++queries;
  }
  state.SetLabel(std::string(kRobot[robot_id]) + "/" + kDataset[dataset]);
  state.counters["scanned"] = static_cast<double>(scanned) / static_cast<double>(queries);
  state.counters["evaluated"] = static_cast<double>(evaluated) / static_cast<double>(queries);
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(queries);
  state.counters["nodes"] = static_cast<double>(nodes) / static_cast<double>(queries);
}

void BM_PickLinear(benchmark::State& state) {
  const int robot_id = static_cast<int>(state.range(0));
  const int dataset = static_cast<int>(state.range(1));
  const int n = static_cast<int>(state.range(2));
  const Fixture& f = fixture(robot_id, dataset, n);
  const TaskComparisonSettings settings;
  const ConfigSpace& space = *robot(robot_id).space;
  std::size_t i = 0;
  for (auto _ : state) {
    const TaskRecord& q = f.queries[i++ % f.queries.size()];
    benchmark::DoNotOptimize(
        pick_example_linear(space, q.init(), q.goal(), q.obstacles, f.tasks, settings));
  }
  state.SetLabel(std::string(kRobot[robot_id]) + "/" + kDataset[dataset]);
}

// AgpPlanner::plan's line 1 (agp_planner.hpp) with the settings of the shipped thesis scenes
// that set a wider threshold than the library default (their agp: maps).
void BM_PickAgp(benchmark::State& state) {
  const int robot_id = static_cast<int>(state.range(0));
  const int dataset = static_cast<int>(state.range(1));
  const int n = static_cast<int>(state.range(2));
  const int scene = static_cast<int>(state.range(3));
  const Fixture& f = fixture(robot_id, dataset, n);
  TaskComparisonSettings settings;
  settings.max_distance = scene == 0 ? 8.0 : 16.0;
  if (scene == 0) settings.h2 = 1.0;
  const std::size_t examples_wanted = scene == 2 ? 3 : 6;
  std::vector<ExampleMatch> picked;
  picked.reserve(examples_wanted);
  std::size_t i = 0, queries = 0, examples = 0, found = 0;
  double scanned_any = 0, scanned = 0, evaluated = 0, nodes = 0;
  for (auto _ : state) {
    const TaskRecord& q = f.queries[i++ % f.queries.size()];
    const ExampleMatch bound = f.index->pick_any(q.init(), q.goal(), LocalObstacles{}, settings);
    scanned_any += static_cast<double>(bound.scanned);
    picked.clear();
    if (bound.found()) {
      f.index->pick_nearest(q.init(), q.goal(), q.obstacles, settings, examples_wanted, picked);
      ++found;
      if (!picked.empty()) {
        scanned += static_cast<double>(picked.front().scanned);
        evaluated += static_cast<double>(picked.front().evaluated);
        nodes += static_cast<double>(picked.front().visited_nodes);
      }
    }
    benchmark::DoNotOptimize(picked.data());
    examples += picked.size();
    ++queries;
  }
  const char* kScene[] = {"/thesis_c", "/thesis_d", "/thesis_b"};
  state.SetLabel(std::string(kRobot[robot_id]) + "/" + kDataset[dataset] + kScene[scene]);
  state.counters["examples"] = static_cast<double>(examples) / static_cast<double>(queries);
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(queries);
  state.counters["scanned_any"] = scanned_any / static_cast<double>(queries);
  state.counters["scanned"] = scanned / static_cast<double>(queries);
  state.counters["evaluated"] = evaluated / static_cast<double>(queries);
  state.counters["nodes"] = nodes / static_cast<double>(queries);
}

void pick_args(benchmark::internal::Benchmark* b) {
  for (int robot_id : {0, 1})
    for (int dataset : {0, 1, 2})
      for (int n : {1000, 10000, 100000}) b->Args({robot_id, dataset, n});
}

BENCHMARK(BM_Pick)->Apply(pick_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickAgp)
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {100000}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PickLinear)
    ->Args({0, 1, 10000})
    ->Args({1, 1, 10000})
    ->Args({0, 1, 100000})
    ->Unit(benchmark::kMicrosecond);

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("agp_task_database_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void remove_db(const std::string& file) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(file + suffix);
}

void BM_Insert(benchmark::State& state) {
  const Robot& r = robot(0);
  const std::string file = temp_file("insert.db");
  remove_db(file);
  TaskDatabaseOptions options;
  options.durable = state.range(0) != 0;
  TaskDatabase db(file, *r.space, model_signature(r.model, r.group), options);
  Generator g(r, kMoving, 3);
  std::vector<TaskRecord> tasks;
  for (int i = 0; i < 256; ++i) tasks.push_back(g.next());
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(db.insert(tasks[i++ % tasks.size()]));
  state.SetLabel(options.durable ? "synchronous=FULL" : "synchronous=NORMAL");
  remove_db(file);
}
BENCHMARK(BM_Insert)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_Open(benchmark::State& state) {
  const Robot& r = robot(0);
  const int n = static_cast<int>(state.range(0));
  const std::string file = temp_file("open.db");
  remove_db(file);
  const ModelSignature sig = model_signature(r.model, r.group);
  {
    TaskDatabaseOptions fast;
    fast.durable = false;
    TaskDatabase db(file, *r.space, sig, fast);
    Generator g(r, kMoving, 4);
    for (int i = 0; i < n; ++i) db.insert(g.next());
  }
  for (auto _ : state) {
    TaskDatabase db(file, *r.space, sig);
    benchmark::DoNotOptimize(db.size());
  }
  remove_db(file);
}
BENCHMARK(BM_Open)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
