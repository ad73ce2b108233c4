// Kernels of the kinematic model: forward kinematics of the humanoid right_arm group and of the
// Panda arm (full sweep and moving-links-only update), end-effector Jacobian, configuration
// sampling and distance, and one IK solve. Each benchmark cycles through 1024 configurations
// drawn beforehand so that the branch predictor and caches see realistic inputs.

#include <benchmark/benchmark.h>

#include <vector>

#include "agp/core/random.hpp"
#include "agp/core/types.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/humanoid.hpp"
#include "agp/model/inverse_kinematics.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {
namespace {

const std::string kHuman =
    std::string(AGP_SOURCE_DIR) + "/data/human_gazebo/humanSubject01_48dof.urdf";
const std::string kPanda = std::string(AGP_SOURCE_DIR) + "/data/panda/panda_spherized.urdf";

struct Setup {
  Model model;
  Group group;
  std::vector<int> moving;
  std::vector<VecX> group_configs;  // 1024 group configurations
  std::vector<VecX> full_configs;   // the same as full configurations
};

Setup make_setup(const std::string& which, bool ball) {
  Setup s;
  UrdfOptions o;
  o.merge_ball_joints = ball;
  if (which == "human") {
    s.model = load_urdf(kHuman, o);
    s.group = make_humanoid_group(s.model, "right_arm");
  } else {
    s.model = load_urdf(kPanda, o);
    s.group = make_chain_group(s.model, "panda_arm", "panda_joint1", "panda_joint7");
    set_end_effector(s.model, s.group, "panda_hand");
  }
  s.moving = moving_links(s.model, s.group);
  const ConfigSpace cs(s.model, s.group);
  Rng rng(1);
  for (int i = 0; i < 1024; ++i) {
    VecX q(s.group.nq), full(s.model.nq());
    cs.sample_uniform(rng, ConfigSpan(q.data(), static_cast<std::size_t>(q.size())));
    s.group.to_full(s.model, ConfigView(q.data(), static_cast<std::size_t>(q.size())), full);
    s.group_configs.push_back(q);
    s.full_configs.push_back(full);
  }
  return s;
}

const Setup& setup(const std::string& which, bool ball) {
  static const Setup human = make_setup("human", false);
  static const Setup human_ball = make_setup("human", true);
  static const Setup panda = make_setup("panda", false);
  if (which == "panda") return panda;
  return ball ? human_ball : human;
}

// Full sweep over every link (the whole body for the human: 51 links, 35 when merged).
void BM_FkFull(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  Data d(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(s.model, as_config(s.full_configs[i++ & 1023]), d);
    benchmark::DoNotOptimize(d.X_WL.back());
  }
  state.counters["links"] = s.model.num_links();
}

// Only the group's moving links (the planner's path: held joints never change).
void BM_FkMovingLinks(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  Data d(s.model);
  forward_kinematics(s.model, as_config(s.full_configs[0]), d);
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(s.model, s.moving, as_config(s.full_configs[i++ & 1023]), d);
    benchmark::DoNotOptimize(d.X_WL.back());
  }
  state.counters["links"] = static_cast<double>(s.moving.size());
}

// Group configuration -> tool pose (to_full + the tool chain's links).
void BM_EndEffectorPose(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  Data d(s.model);
  std::size_t i = 0;
  for (auto _ : state) {
    const Iso3 X = end_effector_pose(s.model, s.group, as_config(s.group_configs[i++ & 1023]), d);
    benchmark::DoNotOptimize(X);
  }
}

void BM_Jacobian(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  Data d(s.model);
  Jacobian6X J(6, s.group.nv);
  std::size_t i = 0;
  for (auto _ : state) {
    end_effector_pose(s.model, s.group, as_config(s.group_configs[i++ & 1023]), d);
    end_effector_jacobian(s.model, s.group, d, J);
    benchmark::DoNotOptimize(J.data());
  }
}

void BM_SampleUniform(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  const ConfigSpace cs(s.model, s.group);
  Rng rng(2);
  VecX q(s.group.nq);
  for (auto _ : state) {
    cs.sample_uniform(rng, ConfigSpan(q.data(), static_cast<std::size_t>(q.size())));
    benchmark::DoNotOptimize(q.data());
  }
}

void BM_SampleGaussian(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  const ConfigSpace cs(s.model, s.group);
  Rng rng(3);
  VecX q(s.group.nq);
  std::size_t i = 0;
  for (auto _ : state) {
    cs.sample_gaussian(rng, as_config(s.group_configs[i++ & 1023]), 0.2,
                       ConfigSpan(q.data(), static_cast<std::size_t>(q.size())));
    benchmark::DoNotOptimize(q.data());
  }
}

void BM_Distance(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  const ConfigSpace cs(s.model, s.group);
  std::size_t i = 0;
  for (auto _ : state) {
    const double d = cs.distance(as_config(s.group_configs[i & 1023]),
                                 as_config(s.group_configs[(i + 1) & 1023]));
    ++i;
    benchmark::DoNotOptimize(d);
  }
}

// One IK solve for a reachable target (FK of a random configuration), from the neutral posture.
void BM_SolveIk(benchmark::State& state, const char* which, bool ball) {
  const Setup& s = setup(which, ball);
  const ConfigSpace cs(s.model, s.group);
  Data d(s.model);
  std::vector<Iso3> targets;
  for (const VecX& q : s.group_configs)
    targets.push_back(end_effector_pose(s.model, s.group, as_config(q), d));
  Rng rng(4);
  VecX q0(s.group.nq), q(s.group.nq);
  s.group.from_full(s.model, s.model.neutral(),
                    ConfigSpan(q0.data(), static_cast<std::size_t>(q0.size())));
  std::size_t i = 0;
  int converged = 0, solves = 0;
  for (auto _ : state) {
    q = q0;
    const IkResult r = solve_ik(s.model, s.group, cs, targets[i++ & 1023], IkSettings{}, rng,
                                ConfigSpan(q.data(), static_cast<std::size_t>(q.size())), d);
    converged += r.converged ? 1 : 0;
    ++solves;
  }
  state.counters["success"] = solves > 0 ? double(converged) / solves : 0.0;
}

#define AGP_KIN_BENCH(fn)                                     \
  BENCHMARK_CAPTURE(fn, human_right_arm, "human", false);     \
  BENCHMARK_CAPTURE(fn, human_right_arm_ball, "human", true); \
  BENCHMARK_CAPTURE(fn, panda_arm, "panda", false)

AGP_KIN_BENCH(BM_FkFull);
AGP_KIN_BENCH(BM_FkMovingLinks);
AGP_KIN_BENCH(BM_EndEffectorPose);
AGP_KIN_BENCH(BM_Jacobian);
AGP_KIN_BENCH(BM_SampleUniform);
AGP_KIN_BENCH(BM_SampleGaussian);
AGP_KIN_BENCH(BM_Distance);
BENCHMARK_CAPTURE(BM_SolveIk, human_right_arm, "human", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SolveIk, human_right_arm_ball, "human", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SolveIk, panda_arm, "panda", false)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace agp

BENCHMARK_MAIN();
