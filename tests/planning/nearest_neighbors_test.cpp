#include "agp/planning/nearest_neighbors.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "agp/core/random.hpp"
#include "planning/toy_world.hpp"

namespace agp {
namespace {

// Brute force through space.distance(), the reference.
template <class S>
Neighbor reference_nearest(const S& space, const Tree& tree, ConfigView q) {
  Neighbor best;
  for (NodeIndex i = 0; i < tree.size(); ++i) {
    if (!tree.alive(i)) continue;
    const double d = space.distance(q, tree.config(i));
    if (d * d < best.distance_squared) best = {i, d * d};
  }
  return best;
}

void random_tree(const test::BoxSpace& space, int n, Rng& rng, Tree& tree) {
  std::vector<double> q(static_cast<std::size_t>(space.nq()));
  space.sample_uniform(rng, q);
  tree.reset(q);
  for (int i = 1; i < n; ++i) {
    space.sample_uniform(rng, q);
    tree.add(q, static_cast<NodeIndex>(rng.uniform_index(tree.size())));
  }
}

TEST(NearestNeighbors, LinearAndKdTreeAgreeWithBruteForce) {
  for (int nq : {2, 7}) {
    const test::BoxSpace space(nq, -3.0, 3.0);
    Rng rng(42 + static_cast<std::uint64_t>(nq));
    for (int n : {1, 10, 100, 2000}) {
      Tree tree;
      random_tree(space, n, rng, tree);
      LinearNearest<JointMetric> linear(space.nearest_metric());
      KdTreeNearest<JointMetric> kd(space.nearest_metric());
      LinearNearest<SpaceMetric<test::BoxSpace>> generic{SpaceMetric<test::BoxSpace>(space)};
      for (NodeIndex i = 0; i < tree.size(); ++i) kd.insert(tree, i);
      std::vector<double> q(static_cast<std::size_t>(nq));
      for (int k = 0; k < 200; ++k) {
        space.sample_uniform(rng, q);
        const Neighbor ref = reference_nearest(space, tree, q);
        const Neighbor a = linear.nearest(tree, q);
        const Neighbor b = kd.nearest(tree, q);
        const Neighbor c = generic.nearest(tree, q);
        ASSERT_EQ(a.index, ref.index) << "nq " << nq << " n " << n;
        ASSERT_EQ(b.index, ref.index) << "nq " << nq << " n " << n;
        ASSERT_EQ(c.index, ref.index);
        EXPECT_NEAR(a.distance_squared, ref.distance_squared, 1e-12);
      }
    }
  }
}

TEST(NearestNeighbors, SkipDeadNodes) {
  const test::BoxSpace space(3, 0.0, 1.0);
  Rng rng(7);
  Tree tree;
  random_tree(space, 500, rng, tree);
  for (NodeIndex i = 1; i < tree.size(); i += 7) tree.prune(i);
  ASSERT_LT(tree.num_alive(), tree.size());
  LinearNearest<JointMetric> linear(space.nearest_metric());
  KdTreeNearest<JointMetric> kd(space.nearest_metric());
  for (NodeIndex i = 0; i < tree.size(); ++i) kd.insert(tree, i);
  std::vector<double> q(3);
  for (int k = 0; k < 300; ++k) {
    space.sample_uniform(rng, q);
    const Neighbor ref = reference_nearest(space, tree, q);
    ASSERT_TRUE(tree.alive(ref.index));
    EXPECT_EQ(linear.nearest(tree, q).index, ref.index);
    EXPECT_EQ(kd.nearest(tree, q).index, ref.index);
  }
}

TEST(NearestNeighbors, JointMetricWithBallJoints) {
  // Layout: real, ball (4), real; weights 2, 3, 0.5.
  const JointMetric m({2.0, 0.0, 0.0, 0.0, 0.0, 0.5}, {{1, 3.0}});
  Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    std::vector<double> a(6), b(6);
    for (auto* q : {&a, &b}) {
      (*q)[0] = rng.uniform(-1, 1);
      (*q)[5] = rng.uniform(-1, 1);
      Vec4 quat(rng.normal(), rng.normal(), rng.normal(), rng.normal());
      quat.normalize();
      for (int i = 0; i < 4; ++i) (*q)[static_cast<std::size_t>(1 + i)] = quat[i];
    }
    if (k % 2 == 0) {  // the antipodal quaternion is the same rotation
      for (int i = 1; i < 5; ++i) b[static_cast<std::size_t>(i)] = -a[static_cast<std::size_t>(i)];
    }
    double dot = 0.0;
    for (int i = 1; i < 5; ++i)
      dot += a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(dot)));
    const double expected = 2.0 * (a[0] - b[0]) * (a[0] - b[0]) + 3.0 * angle * angle +
                            0.5 * (a[5] - b[5]) * (a[5] - b[5]);
    EXPECT_NEAR(m.distance_squared(a.data(), b.data(), 1e300), expected, 1e-12);
    // Early exit returns something above the bound, never below the truth's side of it.
    const double bound = expected * 0.5;
    EXPECT_GT(m.distance_squared(a.data(), b.data(), bound), bound);
  }
}

// A tree over a mixed layout, real, continuous, ball (4), real, real, with weights that are
// not all 1, and with clustered nodes (RRT-like steps) so that many distances are close.
Tree mixed_tree(int n, Rng& rng) {
  auto random_config = [&](std::vector<double>& q) {
    for (std::size_t i : {0u, 1u, 6u, 7u}) q[i] = rng.uniform(-3.0, 3.0);
    Vec4 quat(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    quat.normalize();
    for (int i = 0; i < 4; ++i) q[static_cast<std::size_t>(2 + i)] = quat[i];
  };
  std::vector<double> q(8);
  random_config(q);
  Tree tree;
  tree.reset(q);
  for (int i = 1; i < n; ++i) {
    random_config(q);
    if (i % 3 == 0) {  // a near copy of an existing node: close distances, some exact ties
      const ConfigView p = tree.config(static_cast<NodeIndex>(rng.uniform_index(tree.size())));
      q.assign(p.begin(), p.end());
      if (i % 6 == 0) q[0] += 1e-9;
    }
    tree.add(q, static_cast<NodeIndex>(rng.uniform_index(tree.size())));
  }
  return tree;
}

// BlockNearest must answer exactly as LinearNearest (same node, same distance bits) on every
// instruction set the CPU has, with and without wrapped and quaternion terms, dead nodes and a
// tree that grows between queries (the mirror follows the arena).
TEST(NearestNeighbors, BlockScanIsBitIdenticalToTheLinearScan) {
  const JointMetric real_only({2.0, 0.7, 0.0, 1.0, 1.0, 0.3, 1.5, 0.5});
  const JointMetric mixed({2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5, 0.5}, {{2, 3.0}}, {{1, 0.7}});
  // Without dead nodes and wrapped or quaternion terms the fused scan (block_nearest) answers.
  for (const bool prune : {false, true})
    for (const JointMetric* metric : {&real_only, &mixed}) {
      for (int n : {1, 7, 8, 9, 100, 1500}) {
        Rng rng(11 + static_cast<std::uint64_t>(n));
        Tree tree = mixed_tree(n, rng);
        if (prune)
          for (NodeIndex i = 1; i < tree.size(); i += 5) tree.prune(i);
        LinearNearest<JointMetric> linear(*metric);
        BlockNearest block(*metric);
        std::vector<double> q(8);
        for (int k = 0; k < 200; ++k) {
          if (k % 4 == 0) {  // query on an existing node: distance 0 and ties
            const ConfigView p =
                tree.config(static_cast<NodeIndex>(rng.uniform_index(tree.size())));
            q.assign(p.begin(), p.end());
          } else {
            for (double& v : q) v = rng.uniform(-3.0, 3.0);
          }
          const Neighbor a = linear.nearest(tree, q);
          const Neighbor b = block.nearest(tree, q);
          ASSERT_EQ(b.index, a.index) << "n " << n << " query " << k;
          ASSERT_EQ(std::bit_cast<std::uint64_t>(b.distance_squared),
                    std::bit_cast<std::uint64_t>(a.distance_squared))
              << "n " << n << " query " << k;
          if (k % 50 == 49) tree.add(q, 0);  // grows between queries
        }
        Tree smaller = mixed_tree(3, rng);  // a reset to a smaller tree is re-read
        EXPECT_EQ(block.nearest(smaller, q).index, linear.nearest(smaller, q).index);
      }
    }
}

// Each instruction-set build of the block kernel against a scalar evaluation of the same sums.
TEST(NearestNeighbors, BlockKernelIsTheSameOnEveryInstructionSet) {
  constexpr std::size_t kReal = 5, kBlocks = 3, kL = nearest_detail::kBlockLanes;
  Rng rng(5);
  std::vector<double> blocks(kBlocks * kReal * kL), q(kReal), w(kReal);
  for (double& v : blocks) v = rng.uniform(-3.0, 3.0);
  for (std::size_t k = 0; k < kReal; ++k) {
    q[k] = rng.uniform(-3.0, 3.0);
    w[k] = rng.uniform(0.1, 2.0);
  }
  std::vector<double> expected(kBlocks * kL);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    double s = 0.0;
    for (std::size_t k = 0; k < kReal; ++k) {
      const double d = q[k] - blocks[((i / kL) * kReal + k) * kL + i % kL];
      s += w[k] * d * d;
    }
    expected[i] = s;
  }
  using nearest_detail::ScanIsa;
  int tested = 0;
  for (ScanIsa isa : {ScanIsa::kBase, ScanIsa::kAvx, ScanIsa::kAvx512}) {
    if (!nearest_detail::scan_isa_available(isa)) continue;
    ++tested;
    std::vector<double> out(expected.size(), -1.0);
    nearest_detail::block_distances(isa, blocks.data(), kBlocks, kReal, q.data(), w.data(),
                                    out.data());
    for (std::size_t i = 0; i < out.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(out[i]), std::bit_cast<std::uint64_t>(expected[i]))
          << nearest_detail::scan_isa_name(isa) << " node " << i;
    }
  }
  EXPECT_GE(tested, 1);
}

// The fused scan of each instruction set against the scalar argmin of the same sums: the lowest
// index among the smallest distances below the bound, for sizes around the block width, with
// duplicated nodes (ties within a lane and across lanes) and a bound that excludes everything.
// Also with the single-precision filter in front (block_nearest_filtered).
TEST(NearestNeighbors, FusedBlockNearestIsTheScalarArgminOnEveryInstructionSet) {
  constexpr std::size_t kReal = 7, kL = nearest_detail::kBlockLanes;
  using nearest_detail::ScanIsa;
  int tested = 0;
  for (std::size_t n : {1u, 7u, 8u, 9u, 16u, 17u, 33u, 100u, 1001u}) {
    Rng rng(3 + n);
    const std::size_t blocks_n = (n + kL - 1) / kL;
    std::vector<double> blocks(blocks_n * kReal * kL, 0.0), q(kReal), w(kReal);
    constexpr std::size_t kF = nearest_detail::kFilterLanes;
    std::vector<float> fblocks(((n + kF - 1) / kF) * kReal * kF, 0.0f);
    double max_abs = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      // Every third node repeats an earlier one (equal distances in other lanes and blocks),
      // every fifth moves one by 1e-9 (distances that single precision cannot tell apart).
      const std::size_t src = (i % 3 == 2 || i % 5 == 4) ? rng.uniform_index(i) : i;
      for (std::size_t k = 0; k < kReal; ++k) {
        double v =
            src == i ? rng.uniform(-3.0, 3.0) : blocks[((src / kL) * kReal + k) * kL + src % kL];
        if (src != i && i % 5 == 4 && k == 0) v += 1e-9;
        blocks[((i / kL) * kReal + k) * kL + i % kL] = v;
        fblocks[((i / kF) * kReal + k) * kF + i % kF] = static_cast<float>(v);
        max_abs = std::max(max_abs, std::abs(v));
      }
    }
    double weight_sum = 0.0;
    for (std::size_t k = 0; k < kReal; ++k) weight_sum += (w[k] = rng.uniform(0.1, 2.0));
    for (int query = 0; query < 50; ++query) {
      // On a node: distance 0, tied with its duplicates; next to one: a near-tie.
      const bool on_node = query % 3 == 0, near_node = query % 3 == 1;
      const std::size_t at = rng.uniform_index(n);
      for (std::size_t k = 0; k < kReal; ++k) {
        const double x = blocks[((at / kL) * kReal + k) * kL + at % kL];
        q[k] = on_node ? x : near_node ? x + 3e-10 : rng.uniform(-3.0, 3.0);
      }
      const double bound = query == 7 ? 0.0 : std::numeric_limits<double>::infinity();
      std::size_t expected = n;
      double expected_d = bound;
      for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (std::size_t k = 0; k < kReal; ++k) {
          const double d = q[k] - blocks[((i / kL) * kReal + k) * kL + i % kL];
          s += w[k] * d * d;
        }
        if (s < expected_d) {
          expected_d = s;
          expected = i;
        }
      }
      for (ScanIsa isa : {ScanIsa::kBase, ScanIsa::kAvx, ScanIsa::kAvx512}) {
        if (!nearest_detail::scan_isa_available(isa)) continue;
        ++tested;
        double got_d = bound;
        const std::size_t got =
            nearest_detail::block_nearest(isa, blocks.data(), n, kReal, q.data(), w.data(), &got_d);
        ASSERT_EQ(got, expected) << nearest_detail::scan_isa_name(isa) << " n " << n;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(got_d), std::bit_cast<std::uint64_t>(expected_d))
            << nearest_detail::scan_isa_name(isa) << " n " << n;
        // The single-precision filter in front of it: the same answer.
        double filtered_d = bound;
        const std::size_t filtered = nearest_detail::block_nearest_filtered(
            isa, fblocks.data(), blocks.data(), n, kReal, q.data(), w.data(), max_abs, weight_sum,
            &filtered_d);
        ASSERT_EQ(filtered, expected)
            << nearest_detail::scan_isa_name(isa) << " filtered, n " << n << " query " << query;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(filtered_d),
                  std::bit_cast<std::uint64_t>(expected_d))
            << nearest_detail::scan_isa_name(isa) << " filtered, n " << n;
      }
    }
  }
  EXPECT_GE(tested, 1);
}

}  // namespace
}  // namespace agp
