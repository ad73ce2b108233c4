#pragma once
// Nearest-neighbour search over a flat arena Tree (agp/planning/tree.hpp).
//
// Three structures with the same interface, compared in bench/nearest_neighbors_bench.cpp:
//   LinearNearest   brute-force scan of the contiguous arena with the squared weighted distance
//                   (early exit before the costly ball-joint terms once the partial sum exceeds
//                   the best so far);
//   KdTreeNearest   an incremental (insertion-only, unbalanced) kd-tree over the real
//                   coordinates; ball-joint quaternion coordinates are never split on (their
//                   geodesic distance is not bounded below by a coordinate difference of one
//                   representative, because q and -q are the same rotation), so they only
//                   enter at the leaves;
//   BlockNearest    LinearNearest for JointMetric over a structure-of-arrays mirror of the
//                   arena, eight nodes per vector operation, bit-identical answers.
// The planners use DefaultNearest; docs/planning.md gives the measurement behind the choice.
//
// A metric returns the SQUARED distance (no sqrt per node) and may stop early: when the result
// exceeds `bound` the exact value is irrelevant and any value > bound may be returned.

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>
#include <utility>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"
#include "agp/planning/concepts.hpp"
#include "agp/planning/tree.hpp"

namespace agp {

template <class M>
concept NearestMetric = requires(const M& m, const double* a, const double* b, double bound) {
  { m.distance_squared(a, b, bound) } -> std::convertible_to<double>;
  { m.nq() } -> std::convertible_to<std::size_t>;
};

// Any Space through its distance() (no early exit): the reference the others are tested against.
template <Space S>
class SpaceMetric {
 public:
  explicit SpaceMetric(const S& space)
      : space_(&space), nq_(static_cast<std::size_t>(space.nq())) {}
  std::size_t nq() const { return nq_; }
  double distance_squared(const double* a, const double* b, double /*bound*/) const {
    const double d = space_->distance(ConfigView(a, nq_), ConfigView(b, nq_));
    return d * d;
  }
  // Lower bound of the squared distance from the coordinate difference along `dim`: none.
  double axis_weight(std::size_t /*dim*/) const { return 0.0; }

 private:
  const S* space_;
  std::size_t nq_;
};

// sum_j w_j d_j^2 over joints, the metric of agp::ConfigSpace: d_j = |a_j - b_j| for a real
// (revolute, prismatic) coordinate, the difference wrapped into [0, pi] for a continuous joint,
// and the geodesic angle 2 acos(|<qa, qb>|) for a ball joint (4 coordinates w, x, y, z). The
// real coordinates form a weighted squared Euclidean distance over the contiguous row (weight 0
// on the others); the early exit is tested before each wrapped or quaternion term.
class JointMetric {
 public:
  struct Joint {  // a continuous (1 coordinate) or ball (4 coordinates) joint
    std::size_t offset;
    double weight;
  };

  JointMetric() = default;
  // Real coordinates only, with the given weights (one per coordinate, > 0).
  explicit JointMetric(std::vector<double> weights) : weights_(std::move(weights)) {}
  JointMetric(std::vector<double> real_weights, std::vector<Joint> balls,
              std::vector<Joint> continuous = {})
      : weights_(std::move(real_weights)),
        balls_(std::move(balls)),
        continuous_(std::move(continuous)) {}

  std::size_t nq() const { return weights_.size(); }
  bool has_balls() const { return !balls_.empty(); }
  // Weight of each real coordinate; 0 on ball and continuous coordinates.
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<Joint>& balls() const { return balls_; }
  const std::vector<Joint>& continuous() const { return continuous_; }
  // Lower bound factor: distance^2 >= axis_weight(d) * (a_d - b_d)^2 (0 for wrapped or
  // quaternion coordinates, whose difference bounds nothing).
  double axis_weight(std::size_t dim) const { return weights_[dim]; }

  double distance_squared(const double* a, const double* b, double bound) const {
    // The real part without a branch: for 7 coordinates an exit test inside this loop cost
    // more than it saved (bench/nearest_neighbors_bench.cpp); the exit is worth it before the
    // acos of each ball joint.
    const std::size_t n = weights_.size();
    const double* w = weights_.data();
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = a[i] - b[i];
      s += w[i] * d * d;
    }
    for (const Joint& c : continuous_) {
      if (s > bound) return s;
      double d = std::abs(a[c.offset] - b[c.offset]);
      d = std::fmod(d, 2.0 * std::numbers::pi);
      if (d > std::numbers::pi) d = 2.0 * std::numbers::pi - d;
      s += c.weight * d * d;
    }
    for (const Joint& ball : balls_) {
      if (s > bound) return s;
      const double* qa = a + ball.offset;
      const double* qb = b + ball.offset;
      const double dot = std::abs(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]);
      const double angle = 2.0 * std::acos(dot < 1.0 ? dot : 1.0);
      s += ball.weight * angle * angle;
    }
    return s;
  }

 private:
  std::vector<double> weights_;
  std::vector<Joint> balls_;
  std::vector<Joint> continuous_;
};

// The metric the planners use for a space: space.nearest_metric() when the space provides one
// (the test worlds do), the JointMetric of its coordinates() when it lists joints like
// agp::ConfigSpace, SpaceMetric otherwise.
template <Space S>
auto make_nearest_metric(const S& space) {
  if constexpr (requires { space.nearest_metric(); }) {
    return space.nearest_metric();
  } else if constexpr (requires {
                         space.coordinates().front().type == JointType::kBall;
                         static_cast<std::size_t>(space.coordinates().front().offset);
                         static_cast<double>(space.coordinates().front().weight);
                       }) {
    std::vector<double> weights(static_cast<std::size_t>(space.nq()), 0.0);
    std::vector<JointMetric::Joint> balls, continuous;
    for (const auto& c : space.coordinates()) {
      const auto offset = static_cast<std::size_t>(c.offset);
      if (c.type == JointType::kBall) {
        balls.push_back({offset, static_cast<double>(c.weight)});
      } else if (c.type == JointType::kContinuous) {
        continuous.push_back({offset, static_cast<double>(c.weight)});
      } else {
        weights[offset] = static_cast<double>(c.weight);
      }
    }
    return JointMetric(std::move(weights), std::move(balls), std::move(continuous));
  } else {
    return SpaceMetric<S>(space);
  }
}

struct Neighbor {
  NodeIndex index = kNoParent;
  double distance_squared = std::numeric_limits<double>::infinity();
  double distance() const { return std::sqrt(distance_squared); }
};

// Brute force over the arena. insert() has nothing to do: the arena is the structure.
template <NearestMetric M>
class LinearNearest {
 public:
  using Metric = M;
  LinearNearest() = default;
  explicit LinearNearest(M metric) : metric_(std::move(metric)) {}

  void set_metric(M metric) { metric_ = std::move(metric); }
  const M& metric() const { return metric_; }
  void clear() {}
  void insert(const Tree& /*tree*/, NodeIndex /*node*/) {}

  // Nearest alive node to q (ties: the lowest index). index == kNoParent if none is alive.
  Neighbor nearest(const Tree& tree, ConfigView q) const {
    const std::size_t nq = tree.nq();
    const std::size_t n = tree.size();
    const double* x = tree.configs();
    const std::uint8_t* alive = tree.alive_flags();
    Neighbor best;
    for (std::size_t i = 0; i < n; ++i) {
      if (alive[i] == 0) continue;
      const double d = metric_.distance_squared(q.data(), x + i * nq, best.distance_squared);
      if (d < best.distance_squared) {
        best.distance_squared = d;
        best.index = static_cast<NodeIndex>(i);
      }
    }
    return best;
  }

 private:
  M metric_{};
};

// Incremental kd-tree over the arena: node i splits on the coordinate cycling with its depth
// among the coordinates of positive axis_weight(); the far side of a split is visited only when
// the weighted squared distance to the splitting plane can beat the best so far. Exact for
// metrics whose squared distance is at least axis_weight(d) * (a_d - b_d)^2 for every d
// (JointMetric). Ties between equidistant nodes may resolve differently from LinearNearest.
template <NearestMetric M>
class KdTreeNearest {
 public:
  using Metric = M;
  KdTreeNearest() = default;
  explicit KdTreeNearest(M metric) : metric_(std::move(metric)) { set_axes(); }

  void set_metric(M metric) {
    metric_ = std::move(metric);
    set_axes();
    clear();
  }
  const M& metric() const { return metric_; }

  void clear() {
    nodes_.clear();
    root_ = kNoParent;
  }

  // Must be called for every node of `tree`, in index order (root first).
  void insert(const Tree& tree, NodeIndex node) {
    AGP_DEBUG_ASSERT(node == nodes_.size(), "kd-tree insertion out of order: " << node);
    nodes_.push_back(KdNode{});
    if (root_ == kNoParent) {
      root_ = node;
      nodes_[node].axis = axes_.empty() ? 0 : axes_[0];
      return;
    }
    const ConfigView q = tree.config(node);
    NodeIndex k = root_;
    std::size_t depth = 0;
    for (;;) {
      const std::size_t axis = nodes_[k].axis;
      const bool left = q[axis] < tree.config(k)[axis];
      NodeIndex& child = left ? nodes_[k].left : nodes_[k].right;
      ++depth;
      if (child == kNoParent) {
        child = node;
        nodes_[node].axis = axes_.empty() ? 0 : axes_[depth % axes_.size()];
        return;
      }
      k = child;
    }
  }

  Neighbor nearest(const Tree& tree, ConfigView q) const {
    Neighbor best;
    if (root_ == kNoParent) return best;
    const std::size_t nq = tree.nq();
    const double* x = tree.configs();
    stack_.clear();
    stack_.push_back({root_, 0.0});
    while (!stack_.empty()) {
      const Pending p = stack_.back();
      stack_.pop_back();
      if (p.plane_distance_squared >= best.distance_squared) continue;
      const NodeIndex k = p.node;
      const double* xk = x + static_cast<std::size_t>(k) * nq;
      if (tree.alive(k)) {
        const double d = metric_.distance_squared(q.data(), xk, best.distance_squared);
        if (d < best.distance_squared || (d == best.distance_squared && k < best.index)) {
          best.distance_squared = d;
          best.index = k;
        }
      }
      const KdNode& n = nodes_[k];
      const double diff = q[n.axis] - xk[n.axis];
      const double plane = metric_.axis_weight(n.axis) * diff * diff;
      const NodeIndex near = diff < 0.0 ? n.left : n.right;
      const NodeIndex far = diff < 0.0 ? n.right : n.left;
      // The near side keeps this node's bound, the far side also lies beyond the splitting
      // plane. Push far first so that the near side is explored first (LIFO).
      const double far_bound = plane > p.plane_distance_squared ? plane : p.plane_distance_squared;
      if (far != kNoParent) stack_.push_back({far, far_bound});
      if (near != kNoParent) stack_.push_back({near, p.plane_distance_squared});
    }
    return best;
  }

 private:
  struct KdNode {
    NodeIndex left = kNoParent;
    NodeIndex right = kNoParent;
    std::size_t axis = 0;
  };
  struct Pending {
    NodeIndex node;
    double plane_distance_squared;
  };
  void set_axes() {
    axes_.clear();
    for (std::size_t d = 0; d < metric_.nq(); ++d)
      if (metric_.axis_weight(d) > 0.0) axes_.push_back(d);
  }

  M metric_{};
  std::vector<std::size_t> axes_;
  std::vector<KdNode> nodes_;
  NodeIndex root_ = kNoParent;
  mutable std::vector<Pending> stack_;
};

namespace nearest_detail {

inline constexpr std::size_t kBlockLanes = 8;
enum class ScanIsa : std::uint8_t { kBase, kAvx, kAvx512 };  // ordered: each implies the last

// out[8 b + l] = sum_k w[k] (q[k] - x)^2, x = blocks[(b num_real + k) 8 + l], the sum in k
// order (src/planning/nearest_scan.cpp): JointMetric's real part, bit for bit, on every ISA.
void block_distances(const double* blocks, std::size_t num_blocks, std::size_t num_real,
                     const double* q, const double* w, double* out);
// The same with a chosen instruction set (tests compare them); demands scan_isa_available().
void block_distances(ScanIsa isa, const double* blocks, std::size_t num_blocks,
                     std::size_t num_real, const double* q, const double* w, double* out);
// The nearest of nodes 0 .. n-1 by the same distances, fused with the scan (a running minimum
// per lane, no distance stored): the lowest index among those with the smallest distance below
// *best_distance, which receives that distance; n when none is below it.
std::size_t block_nearest(const double* blocks, std::size_t n, std::size_t num_real,
                          const double* q, const double* w, double* best_distance);
std::size_t block_nearest(ScanIsa isa, const double* blocks, std::size_t n, std::size_t num_real,
                          const double* q, const double* w, double* best_distance);
// block_nearest with a single-precision filter: the real coordinates are also mirrored as floats
// in blocks of kFilterLanes (`fblocks`, node i's coordinate k at
// [(i / 16) num_real 16 + 16 k + i % 16]), each node's float distance is compared with a bound
// that no node nearer than the best so far can exceed (the rounding of coordinates, differences,
// products and sums; `max_abs` bounds the magnitude of every mirrored coordinate, `weight_sum`
// is the sum of w), and only the nodes that pass get their exact double distance, as
// block_distances computes it. Same answer as block_nearest, with half the bytes read per node.
// The base instruction set, more than kFilterMaxReal coordinates or unbounded magnitudes fall
// back to block_nearest.
inline constexpr std::size_t kFilterLanes = 16;
inline constexpr std::size_t kFilterMaxReal = 64;
std::size_t block_nearest_filtered(const float* fblocks, const double* blocks, std::size_t n,
                                   std::size_t num_real, const double* q, const double* w,
                                   double max_abs, double weight_sum, double* best_distance);
std::size_t block_nearest_filtered(ScanIsa isa, const float* fblocks, const double* blocks,
                                   std::size_t n, std::size_t num_real, const double* q,
                                   const double* w, double max_abs, double weight_sum,
                                   double* best_distance);
ScanIsa best_scan_isa();
bool scan_isa_available(ScanIsa isa);
const char* scan_isa_name(ScanIsa isa);

}  // namespace nearest_detail

// LinearNearest for JointMetric with the arena's real coordinates mirrored in blocks of eight
// nodes (structure of arrays, as VAMP lays out spheres), scanned eight nodes per vector
// operation (AVX-512F, AVX or SSE2, chosen at run time). The wrapped and quaternion terms are
// added, through JointMetric itself, only for nodes whose real part beats the best so far. Same
// answer as LinearNearest<JointMetric>, bit for bit (same operations in the same order, same
// tie rule: the lowest index). The mirror follows the arena: insert() or nearest() appends the
// nodes added since (trees only grow). With no wrapped or quaternion terms and no dead node the
// nearest is selected inside the vector scan (block_nearest), from kFilterMinNodes on behind a
// single-precision filter over a float copy of the mirror (block_nearest_filtered); both give
// the same answer as the scan. A tree that is reset must be followed by clear(), as
// for KdTreeNearest (PlannerWorkspace::reset does both); a tree found smaller than the mirror
// is re-read, but one reset to as many nodes or more cannot be told from a grown one.
class BlockNearest {
 public:
  using Metric = JointMetric;
  BlockNearest() = default;
  explicit BlockNearest(JointMetric metric) { set_metric(std::move(metric)); }

  void set_metric(JointMetric metric) {
    metric_ = std::move(metric);
    real_.clear();
    w_real_.clear();
    const std::vector<double>& w = metric_.weights();
    for (std::size_t d = 0; d < w.size(); ++d) {
      if (w[d] > 0.0) {  // zero weights add +0 to the scalar sum: leaving them out changes no bit
        real_.push_back(d);
        w_real_.push_back(w[d]);
      }
    }
    q_real_.assign(real_.size(), 0.0);
    weight_sum_ = 0.0;
    for (double v : w_real_) weight_sum_ += v;
    has_rest_ = !metric_.balls().empty() || !metric_.continuous().empty();
    clear();
  }
  const JointMetric& metric() const { return metric_; }
  void clear() {
    blocks_.clear();
    fblocks_.clear();
    max_abs_ = 0.0;
    count_ = 0;
  }
  void insert(const Tree& tree, NodeIndex /*node*/) { sync(tree); }

  // Nearest alive node to q (ties: the lowest index). index == kNoParent if none is alive.
  Neighbor nearest(const Tree& tree, ConfigView q) const {
    sync(tree);
    const std::size_t n = tree.size();
    for (std::size_t k = 0; k < real_.size(); ++k) q_real_[k] = q[real_[k]];
    if (!has_rest_ && tree.num_alive() == n) {
      // The real part is the whole distance and every node counts: the fused scan, through the
      // single-precision filter once the tree is large enough for it to pay.
      Neighbor best;
      const std::size_t i =
          n >= kFilterMinNodes
              ? nearest_detail::block_nearest_filtered(
                    fblocks_.data(), blocks_.data(), n, real_.size(), q_real_.data(),
                    w_real_.data(), max_abs_, weight_sum_, &best.distance_squared)
              : nearest_detail::block_nearest(blocks_.data(), n, real_.size(), q_real_.data(),
                                              w_real_.data(), &best.distance_squared);
      if (i < n) best.index = static_cast<NodeIndex>(i);
      return best;
    }
    const std::size_t num_blocks =
        (n + nearest_detail::kBlockLanes - 1) / nearest_detail::kBlockLanes;
    if (dist_.size() < num_blocks * nearest_detail::kBlockLanes)
      dist_.resize(num_blocks * nearest_detail::kBlockLanes);
    nearest_detail::block_distances(blocks_.data(), num_blocks, real_.size(), q_real_.data(),
                                    w_real_.data(), dist_.data());
    const std::uint8_t* alive = tree.alive_flags();
    const double* d = dist_.data();
    const double* x = tree.configs();
    const std::size_t nq = tree.nq();
    Neighbor best;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(d[i] < best.distance_squared) || alive[i] == 0) continue;
      // The real part is the whole distance unless the metric has wrapped or ball terms.
      const double full =
          has_rest_ ? metric_.distance_squared(q.data(), x + i * nq, best.distance_squared) : d[i];
      if (full < best.distance_squared) {
        best.distance_squared = full;
        best.index = static_cast<NodeIndex>(i);
      }
    }
    return best;
  }

 private:
  void sync(const Tree& tree) const {
    const std::size_t n = tree.size();
    if (n < count_) {
      blocks_.clear();
      fblocks_.clear();
      max_abs_ = 0.0;
      count_ = 0;
    }
    const std::size_t nr = real_.size();
    constexpr std::size_t kL = nearest_detail::kBlockLanes;
    constexpr std::size_t kF = nearest_detail::kFilterLanes;
    for (; count_ < n; ++count_) {
      const std::size_t lane = count_ % kL;
      if (lane == 0) blocks_.resize(blocks_.size() + nr * kL, 0.0);
      double* block = blocks_.data() + (count_ / kL) * nr * kL;
      const ConfigView c = tree.config(static_cast<NodeIndex>(count_));
      for (std::size_t k = 0; k < nr; ++k) block[k * kL + lane] = c[real_[k]];
      if (has_rest_) continue;  // the filter serves the real-only metric alone
      if (count_ % kF == 0) fblocks_.resize(fblocks_.size() + nr * kF, 0.0f);
      float* fblock = fblocks_.data() + (count_ / kF) * nr * kF;
      for (std::size_t k = 0; k < nr; ++k) {
        const double v = c[real_[k]];
        fblock[k * kF + count_ % kF] = static_cast<float>(v);
        // NaN makes the bound NaN, and the filter then steps aside (block_nearest_filtered).
        max_abs_ = std::isnan(v) ? v : std::max(max_abs_, std::abs(v));
      }
    }
  }

  JointMetric metric_{};
  std::vector<std::size_t> real_;  // coordinates with a positive weight
  std::vector<double> w_real_;
  bool has_rest_ = false;  // ball or continuous terms
  mutable std::vector<double> blocks_;
  mutable std::vector<float> fblocks_;  // the same coordinates in float, blocks of 16
  mutable double max_abs_ = 0.0;        // largest magnitude mirrored (NaN once a NaN is)
  double weight_sum_ = 0.0;             // of w_real_
  mutable std::size_t count_ = 0;       // nodes mirrored
  // Trees from this size on are scanned through the single-precision filter.
  static constexpr std::size_t kFilterMinNodes = 1024;
  mutable std::vector<double> q_real_, dist_;
};

// The structure the planners use (see docs/planning.md for the measurement): the block scan for
// JointMetric (every agp::ConfigSpace), the plain scan for any other metric.
template <NearestMetric M>
using DefaultNearest =
    std::conditional_t<std::is_same_v<M, JointMetric>, BlockNearest, LinearNearest<M>>;

}  // namespace agp
