// Motion capture segmentation throughput (issue 4 target: at least 10^6 frames per second on one
// core). Items are frames; Google Benchmark reports items_per_second.
//
//   build/bin/mocap_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <string>

#include "agp/core/random.hpp"
#include "agp/io/bvh.hpp"
#include "agp/mocap/calibration.hpp"
#include "agp/mocap/constraints.hpp"
#include "agp/mocap/segmentation.hpp"
#include "agp/mocap/synthetic.hpp"

namespace {

using namespace agp;

// A long demonstration: the thesis's four test motions and a turn, repeated, under FASTRAK noise.
Clip long_synthetic(double fps, int repeats) {
  Rng rng(42);
  SyntheticMotion m(fps);
  for (int i = 0; i < repeats; ++i) {
    const double s = (i % 2 == 0) ? 1.0 : -1.0;
    m.hold(0.5).translate(Vec3(0.3 * s, 0, 0), 1.0).hold(0.3).translate(Vec3(0, 0.25 * s, 0.1 * s), 1.0);
    m.hold(0.3).rotate(Vec3(0, 0, 1), 1.57 * s, 1.0).hold(0.3).translate(Vec3(0, -0.2 * s, 0.15 * s), 1.0);
    m.hold(0.3).wander(2.0, 0.25, 1.0, rng).hold(0.3).turn(m.clean().p_WE.back() + Vec3(0, 0.1, 0), Vec3::UnitZ(), 1.5 * s, 1.5);
  }
  m.hold(0.5);
  return m.observed(TrackerNoise{}, rng);
}

MocapParams synthetic_params(double fps) {
  Rng rng(7);
  SyntheticMotion st(fps), ro(fps), tr(fps);
  st.hold(3.0);
  ro.rotate(Vec3(0.2, 0.3, 1), 1.5, 1.5).rotate(Vec3(0.2, 0.3, 1), -1.5, 1.5);
  tr.translate(Vec3(0.3, 0.1, 0), 1.0).translate(Vec3(-0.3, -0.1, 0), 1.0);
  return calibrate(st.observed(TrackerNoise{}, rng), ro.observed(TrackerNoise{}, rng),
                   tr.observed(TrackerNoise{}, rng))
      .params;
}

Clip cmu_hand(const char* trial) {
  BvhOptions o;
  o.drop_first_frame = true;
  return bvh_clip(load_bvh(std::string(AGP_TEST_DATA_DIR) + "/mocap/cmu/" + trial + ".bvh", o), "rHand");
}

void BM_SegmentSynthetic(benchmark::State& state) {
  const double fps = static_cast<double>(state.range(0));
  const Clip clip = long_synthetic(fps, 10);
  Segmenter segmenter(synthetic_params(fps));
  std::size_t segments = 0;
  for (auto _ : state) {
    const Segmentation& s = segmenter.run(clip);
    segments = s.segments.size();
    benchmark::DoNotOptimize(segments);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(clip.size()));
  state.counters["frames"] = static_cast<double>(clip.size());
  state.counters["segments"] = static_cast<double>(segments);
}
BENCHMARK(BM_SegmentSynthetic)->Arg(60)->Arg(120)->Unit(benchmark::kMillisecond);

void BM_SegmentCmu(benchmark::State& state) {
  const char* trial = state.range(0) == 3 ? "62_03" : "62_12";
  const Clip clip = cmu_hand(trial);
  Segmenter segmenter{MocapParams{}};
  for (auto _ : state) {
    const Segmentation& s = segmenter.run(clip);
    benchmark::DoNotOptimize(s.segments.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(clip.size()));
  state.SetLabel(trial);
}
BENCHMARK(BM_SegmentCmu)->Arg(3)->Arg(12)->Unit(benchmark::kMicrosecond);

void BM_InstantaneousConstraints(benchmark::State& state) {
  const Clip clip = long_synthetic(120.0, 10);
  const MocapParams params;
  InstantaneousConstraints c;
  for (auto _ : state) {
    compute_constraints(clip, params, c);
    benchmark::DoNotOptimize(c.type.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(clip.size()));
}
BENCHMARK(BM_InstantaneousConstraints)->Unit(benchmark::kMillisecond);

void BM_BvhImport(benchmark::State& state) {
  const std::string path = std::string(AGP_TEST_DATA_DIR) + "/mocap/cmu/62_03.bvh";
  std::size_t frames = 0;
  for (auto _ : state) {
    const BvhMotion m = load_bvh(path);
    const Clip clip = bvh_clip(m, "rHand");
    frames = clip.size();
    benchmark::DoNotOptimize(clip.p_WE.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(frames));
}
BENCHMARK(BM_BvhImport)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
