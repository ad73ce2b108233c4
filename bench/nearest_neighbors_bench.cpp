// Nearest-neighbour structures for the planners' trees (docs/planning.md, "Nearest
// neighbours"): the brute-force scan of the flat arena against an incremental kd-tree, for
// tree sizes 10 .. 10^4, on a 7-coordinate joint space (the Panda) and on a humanoid arm
// layout with ball joints (shoulder ball, elbow, wrist ball: 9 coordinates).
//
// Trees are grown like an RRT (each node one step of `range` from its nearest node towards a
// uniform sample), so that they are spatially clustered as the planners' are; queries are
// uniform samples (RRT's EXTEND) and node-to-node (CONNECT's target, near the other tree).
//
//   bench/nearest_neighbors_bench --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "agp/core/random.hpp"
#include "agp/planning/nearest_neighbors.hpp"
#include "agp/planning/tree.hpp"

namespace {

using agp::ConfigView;
using agp::JointMetric;
using agp::Neighbor;
using agp::NodeIndex;
using agp::Rng;
using agp::Tree;

// The same metric without the early exit (the bound is ignored).
struct NoEarlyExit {
  JointMetric m;
  std::size_t nq() const { return m.nq(); }
  double axis_weight(std::size_t d) const { return m.axis_weight(d); }
  double distance_squared(const double* a, const double* b, double) const {
    return m.distance_squared(a, b, std::numeric_limits<double>::infinity());
  }
};

// Layout 0: 7 real coordinates in [-pi, pi]. Layout 1: ball (4), real, ball (4).
struct Layout {
  int nq;
  JointMetric metric;
  std::vector<std::size_t> ball_offsets;
};

Layout make_layout(int which) {
  if (which == 0) return {7, JointMetric(std::vector<double>(7, 1.0)), {}};
  std::vector<double> w(9, 0.0);
  w[4] = 1.0;
  return {9, JointMetric(w, {{0, 1.0}, {5, 1.0}}), {0, 5}};
}

void sample(const Layout& l, Rng& rng, std::vector<double>& q) {
  for (auto& x : q) x = rng.uniform(-std::numbers::pi, std::numbers::pi);
  for (std::size_t o : l.ball_offsets) {
    double n = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      q[o + i] = rng.normal();
      n += q[o + i] * q[o + i];
    }
    for (std::size_t i = 0; i < 4; ++i) q[o + i] /= std::sqrt(n);
  }
}

// RRT-like growth: step of `range` (linear, renormalising quaternions) towards each sample.
void grow(const Layout& l, std::size_t n, Rng& rng, Tree& tree) {
  std::vector<double> q(static_cast<std::size_t>(l.nq)), s(q.size());
  sample(l, rng, q);
  tree.reset(q, n);
  agp::LinearNearest<JointMetric> nn(l.metric);
  const double range = 0.5;
  while (tree.size() < n) {
    sample(l, rng, s);
    const Neighbor near = nn.nearest(tree, s);
    const ConfigView p = tree.config(near.index);
    const double d = std::sqrt(l.metric.distance_squared(p.data(), s.data(), 1e300));
    const double t = d > range ? range / d : 1.0;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = p[i] + t * (s[i] - p[i]);
    for (std::size_t o : l.ball_offsets) {
      double m = 0.0;
      for (std::size_t i = 0; i < 4; ++i) m += q[o + i] * q[o + i];
      for (std::size_t i = 0; i < 4; ++i) q[o + i] /= std::sqrt(m);
    }
    tree.add(q, near.index);
  }
}

// A grown tree and the random stream after it, per layout and size: growing is quadratic
// (a linear scan per node), and Google Benchmark calls a benchmark several times.
struct Grown {
  Tree tree;
  Rng rng{1};
};
const Grown& grown(int layout, std::size_t n) {
  static std::map<std::pair<int, std::size_t>, std::unique_ptr<Grown>> cache;
  auto& g = cache[{layout, n}];
  if (!g) {
    g = std::make_unique<Grown>();
    grow(make_layout(layout), n, g->rng, g->tree);
  }
  return *g;
}

template <class NN>
void query_bench(benchmark::State& state, NN nn, int layout, bool node_queries) {
  const Layout l = make_layout(layout);
  const auto n = static_cast<std::size_t>(state.range(0));
  const Grown& g = grown(layout, n);
  Rng rng = g.rng;
  const Tree& tree = g.tree;
  for (NodeIndex i = 0; i < tree.size(); ++i) nn.insert(tree, i);
  // 256 queries, cycled.
  std::vector<std::vector<double>> queries(256,
                                           std::vector<double>(static_cast<std::size_t>(l.nq)));
  for (auto& q : queries) {
    sample(l, rng, q);
    if (node_queries) {  // a point near the tree: a node moved by a small step
      const ConfigView p = tree.config(static_cast<NodeIndex>(rng.uniform_index(tree.size())));
      for (std::size_t i = 0; i < q.size(); ++i) q[i] = p[i] + 0.1 * (q[i] - p[i]);
      for (std::size_t o : l.ball_offsets) {
        double m = 0.0;
        for (std::size_t i = 0; i < 4; ++i) m += q[o + i] * q[o + i];
        for (std::size_t i = 0; i < 4; ++i) q[o + i] /= std::sqrt(m);
      }
    }
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Neighbor r = nn.nearest(tree, queries[k++ & 255]);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Cost of building the kd-tree, per node (the linear scan builds nothing).
void BM_KdTreeInsert(benchmark::State& state, int layout) {
  const Layout l = make_layout(layout);
  const auto n = static_cast<std::size_t>(state.range(0));
  const Tree& tree = grown(layout, n).tree;
  agp::KdTreeNearest<JointMetric> kd(l.metric);
  for (auto _ : state) {
    kd.clear();
    for (NodeIndex i = 0; i < tree.size(); ++i) kd.insert(tree, i);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void sizes(benchmark::internal::Benchmark* b) {
  // The thesis scenes' trees (both trees of a query, agp bench seeds 1-5): medians 7-280
  // nodes, p99 mostly below 5000 (35 000 on thesis_c seed 4), the longest 81 000.
  for (int n : {10, 30, 100, 300, 1000, 3000, 10000, 30000}) b->Arg(n);
}

#define AGP_NN_BENCH(name, layout, nodes, expr) \
  void name(benchmark::State& state) {          \
    query_bench(state, expr, layout, nodes);    \
  }                                             \
  BENCHMARK(name)->Apply(sizes)

AGP_NN_BENCH(BM_Linear_Panda7_Uniform, 0, false,
             agp::LinearNearest<JointMetric>(make_layout(0).metric));
AGP_NN_BENCH(BM_LinearNoEarlyExit_Panda7_Uniform, 0, false,
             agp::LinearNearest<NoEarlyExit>(NoEarlyExit{make_layout(0).metric}));
AGP_NN_BENCH(BM_KdTree_Panda7_Uniform, 0, false,
             agp::KdTreeNearest<JointMetric>(make_layout(0).metric));
AGP_NN_BENCH(BM_Linear_Panda7_NearTree, 0, true,
             agp::LinearNearest<JointMetric>(make_layout(0).metric));
AGP_NN_BENCH(BM_KdTree_Panda7_NearTree, 0, true,
             agp::KdTreeNearest<JointMetric>(make_layout(0).metric));
AGP_NN_BENCH(BM_Linear_HumanoidArm9_Uniform, 1, false,
             agp::LinearNearest<JointMetric>(make_layout(1).metric));
AGP_NN_BENCH(BM_KdTree_HumanoidArm9_Uniform, 1, false,
             agp::KdTreeNearest<JointMetric>(make_layout(1).metric));
AGP_NN_BENCH(BM_Block_Panda7_Uniform, 0, false, agp::BlockNearest(make_layout(0).metric));
AGP_NN_BENCH(BM_Block_Panda7_NearTree, 0, true, agp::BlockNearest(make_layout(0).metric));
AGP_NN_BENCH(BM_Block_HumanoidArm9_Uniform, 1, false, agp::BlockNearest(make_layout(1).metric));
BENCHMARK_CAPTURE(BM_KdTreeInsert, Panda7, 0)->Apply(sizes);
BENCHMARK_CAPTURE(BM_KdTreeInsert, HumanoidArm9, 1)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
