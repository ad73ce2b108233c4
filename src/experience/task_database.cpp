#include "agp/experience/task_database.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <deque>
#include <iostream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>

#include "agp/core/error.hpp"
#include "agp/core/version.hpp"

namespace agp {

// ============================================================================ TaskIndex

namespace {

// Relative and absolute slack on the lower bounds so that rounding (the embedding is computed
// differently from the exact metric, and acos near 1 loses about 1e-8 rad) can never prune a
// task the linear scan would pick.
using task_index_detail::kBoundRelativeSlack;  // 1e-9
constexpr double kBoundAbsoluteSlack = 1e-6;

// Squared distance of z to the point p over n coordinates.
inline double point_gap2(const double* p, const double* z, std::size_t n) {
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = z[k] - p[k];
    sum += d * d;
  }
  return sum;
}

// Float roundings that keep a box containing its double original.
inline float round_down(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}
inline float round_up(double x) {
  const float f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// The same to a point, in double (a task that passed the float bounds), with the ball blocks'
// closer sign.
inline double config_point_gap2(const double* p, const double* z, std::size_t plain,
                                std::size_t balls) {
  double sum = point_gap2(p, z, plain);
  for (std::size_t b = 0, k0 = plain; b < balls; ++b, k0 += 4) {
    double pos = 0.0, neg = 0.0;
    for (std::size_t k = k0; k < k0 + 4; ++k) {
      const double d = z[k] - p[k], dn = z[k] + p[k];
      pos += d * d;
      neg += dn * dn;
    }
    sum += std::min(pos, neg);
  }
  return sum;
}

std::uint64_t name_key(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a: stable, no per-process seed
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

// Adds the obstacles of one frame of one task to `b`. Unused boxes stay empty (lo = +inf,
// hi = -inf: infinitely far from every point), so the bound loops run over all of them.
template <class Boxes>
void extend_boxes(const std::vector<LocalObstacle>& list, Boxes& b, int max_boxes) {
  if (list.empty()) {
    b.any_empty = true;
    return;
  }
  b.any_nonempty = true;
  for (const LocalObstacle& o : list) {
    const std::uint64_t key = name_key(o.name);
    int i = 0;
    while (i < b.count && b.name[i] != key) ++i;
    if (i == b.count) {
      if (b.count < max_boxes) {
        ++b.count;
        b.name[i] = key;
        for (int k = 0; k < 3; ++k) b.lo[k][i] = b.hi[k][i] = o.p_FO[k];
        continue;
      }
      i = max_boxes - 1;  // shared box of the extra names
    }
    for (int k = 0; k < 3; ++k) {
      b.lo[k][i] = std::min(b.lo[k][i], o.p_FO[k]);
      b.hi[k][i] = std::max(b.hi[k][i], o.p_FO[k]);
    }
  }
}

// Features the tree may also split on (never used in a bound): the centroid of the obstacles
// in each frame (the frame origin when there are none), so that tasks whose obstacles sit in
// similar places share subtrees and the per-node obstacle boxes stay tight.
constexpr std::size_t kFeatureDims = 6;
constexpr double kFeatureWeight = 0.25;    // see build_node
constexpr double kBallSplitWeight = 0.75;  // see build_node
void obstacle_features(const LocalObstacles& o, double* f) {
  for (int frame = 0; frame < 2; ++frame) {
    const std::vector<LocalObstacle>& list = frame == 0 ? o.init : o.goal;
    Vec3 c = Vec3::Zero();
    for (const LocalObstacle& x : list) c += x.p_FO;
    if (!list.empty()) c /= static_cast<double>(list.size());
    for (int k = 0; k < 3; ++k) f[3 * frame + k] = c[k];
  }
}

}  // namespace

TaskIndex::TaskIndex(const ConfigSpace& space) : space_(space), nq_(space.nq()) {
  for (const ConfigSpace::Coordinate& c : space_.coordinates()) {
    switch (c.type) {
      case JointType::kBall:
        ++balls_;
        break;
      case JointType::kContinuous:
        plain_ += 2;
        break;
      case JointType::kFixed:
        break;
      default:
        plain_ += 1;
        break;
    }
  }
  m_ = plain_ + 4 * balls_;
}

void TaskIndex::embed(ConfigView q, double* out) const {
  int k = 0, b = plain_;
  for (const ConfigSpace::Coordinate& c : space_.coordinates()) {
    const auto o = static_cast<std::size_t>(c.offset);
    if (c.type == JointType::kBall) {
      // 2 sqrt(w) q, q normalised with w >= 0: for the closer sign of two unit quaternions at
      // rotation angle theta, |qa - qb| = 2 sin(theta / 4), and 4 sin(theta / 4) <= theta.
      Quat r(q[o], q[o + 1], q[o + 2], q[o + 3]);
      const double n = r.norm();
      if (n > 0.0) r.coeffs() /= n;
      if (r.w() < 0.0) r.coeffs() = -r.coeffs();
      const double s = 2.0 * std::sqrt(c.weight);
      out[b++] = s * r.w();
      out[b++] = s * r.x();
      out[b++] = s * r.y();
      out[b++] = s * r.z();
    } else if (c.type == JointType::kContinuous) {
      // On the circle: the chord 2 sin(d / 2) never exceeds the wrapped difference d.
      const double s = std::sqrt(c.weight);
      out[k++] = s * std::cos(q[o]);
      out[k++] = s * std::sin(q[o]);
    } else if (c.type != JointType::kFixed) {
      out[k++] = std::sqrt(c.weight) * q[o];
    }
  }
  AGP_DEBUG_ASSERT(k == plain_ && b == m_, "embedding wrote " << k << " and " << b << " values");
}

void TaskIndex::Slots::clear() {
  task.clear();
  point.clear();
  config.clear();
  obstacle_begin.clear();
  obstacle_xyz.clear();
}

void TaskIndex::append_slot(Slots& slots, std::uint32_t task, const double* point) const {
  const TaskRecord& r = records_[task];
  slots.task.push_back(task);
  slots.point.insert(slots.point.end(), point, point + 2 * m_);
  slots.config.insert(slots.config.end(), r.c_init.data(), r.c_init.data() + nq_);
  slots.config.insert(slots.config.end(), r.c_goal.data(), r.c_goal.data() + nq_);
  if (slots.obstacle_begin.empty()) slots.obstacle_begin.push_back(0);
  for (const auto* list : {&r.obstacles.init, &r.obstacles.goal}) {
    for (const LocalObstacle& o : *list)
      slots.obstacle_xyz.insert(slots.obstacle_xyz.end(), {o.p_FO.x(), o.p_FO.y(), o.p_FO.z()});
    slots.obstacle_begin.push_back(static_cast<std::uint32_t>(slots.obstacle_xyz.size() / 3));
  }
}

void TaskIndex::reserve(std::size_t n) {
  records_.reserve(n);
}

void TaskIndex::add(TaskRecord record) {
  add_unindexed(std::move(record));
  if (records_.size() - indexed_ >= kMaxUnindexed) rebuild();
}

void TaskIndex::add_unindexed(TaskRecord record) {
  record.validate(nq_, "task " + std::to_string(record.id));
  AGP_DEMAND(records_.size() < std::numeric_limits<std::uint32_t>::max(),
             "task index is full (" << records_.size() << " tasks)");
  records_.push_back(std::move(record));
  std::vector<double> point(2 * static_cast<std::size_t>(m_));
  embed(records_.back().init(), point.data());
  embed(records_.back().goal(), point.data() + m_);
  append_slot(tail_, static_cast<std::uint32_t>(records_.size() - 1), point.data());
}

void TaskIndex::clear() {
  records_.clear();
  reset_index();
}

void TaskIndex::reset_index() {
  tree_.clear();
  tail_.clear();
  nodes_.clear();
  node_box_f_.clear();
  node_obstacle_f_.clear();
  wide_.clear();
  wide_h_.clear();
  point_h_.clear();
  for (int frame = 0; frame < 2; ++frame) {
    leaf_obstacle_f_[frame].clear();
    leaf_obstacle_count_[frame].clear();
  }
  leaf_scale_ = 1.0;
  half_slack_ = 0.0;
  max_abs_ = 0.0;
  max_obstacle_abs_ = 0.0;
  indexed_ = 0;
}

void TaskIndex::rebuild() {
  const auto n = static_cast<std::uint32_t>(records_.size());
  const std::size_t dim = 2 * static_cast<std::size_t>(m_);
  // Embeddings of every task, in insertion order: the tree's slots so far, then the tail's.
  std::vector<double> points(static_cast<std::size_t>(n) * dim);
  for (const Slots* slots : {&tree_, &tail_})
    for (std::size_t i = 0; i < slots->size(); ++i)
      std::copy_n(slots->point.begin() + static_cast<std::ptrdiff_t>(i * dim), dim,
                  points.begin() + static_cast<std::ptrdiff_t>(slots->task[i] * dim));
  std::vector<double> features(static_cast<std::size_t>(n) * kFeatureDims);
  for (std::uint32_t i = 0; i < n; ++i)
    obstacle_features(records_[i].obstacles, features.data() + i * kFeatureDims);
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  reset_index();
  if (n == 0) return;
  const std::size_t nodes_max = 2 * (n / kLeafSize + 1);
  nodes_.reserve(nodes_max);
  node_box_f_.reserve(nodes_max * 2 * dim);
  node_obstacle_f_.reserve(nodes_max * 2 * kObstacleFloats);
  nodes_.resize(1);
  node_box_f_.resize(2 * dim);
  node_obstacle_f_.resize(2 * kObstacleFloats);
  build_node(0, order, points, features, 0, n, 0);
  // Slots in leaf order: a node covers slots [begin, end).
  tree_.task.reserve(n);
  tree_.point.reserve(points.size());
  tree_.config.reserve(static_cast<std::size_t>(n) * 2 * static_cast<std::size_t>(nq_));
  for (const std::uint32_t t : order) append_slot(tree_, t, points.data() + t * dim);
  indexed_ = n;
  // One contiguous block per leaf, coordinate-major inside it (coordinate k of slot i of the
  // leaf [begin, end) at begin * dim + k * (end - begin) + i - begin): a leaf's scan reads one
  // run of memory, which the hardware prefetcher follows, instead of 2m short runs n apart.
  // In binary16: half the bytes of floats, the query being bound by its cache misses (the
  // rounding, below 2^-11 relative, goes into the scan's slack; docs/agp.md).
  max_abs_ = 0.0;
  for (const double x : tree_.point) max_abs_ = std::max(max_abs_, std::abs(x));
  leaf_scale_ = 1.0;
  while (max_abs_ / leaf_scale_ > 0x1p14) leaf_scale_ *= 2.0;
  // |x / s - half(float(x / s))| <= (2^-11 + 2^-22) |x / s| + 2^-24 (float, then half, each to
  // nearest; 2^-24: the subnormal halves' spacing), over m coordinates times sqrt(m).
  half_slack_ = std::sqrt(static_cast<double>(m_)) *
                ((max_abs_ / leaf_scale_) * (0x1p-11 + 0x1p-22) + 0x1p-24);
  point_h_.assign(static_cast<std::size_t>(n) * dim, 0);
  for (const Node& node : nodes_) {
    if (node.left >= 0) continue;
    const std::size_t len = node.end - node.begin;
    std::uint16_t* block = point_h_.data() + static_cast<std::size_t>(node.begin) * dim;
    for (std::size_t i = 0; i < len; ++i)
      for (std::size_t k = 0; k < dim; ++k) {
        const double x = tree_.point[(node.begin + i) * dim + k] / leaf_scale_;
        block[k * len + i] = task_index_detail::to_half(static_cast<float>(x));
      }
  }
  // Each leaf's obstacles per frame, laid out as its block (task_index_detail::LeafObstacles).
  constexpr std::size_t kSlots = task_index_detail::kLeafObstacleSlots;
  for (int frame = 0; frame < 2; ++frame) {
    std::vector<float>& xyz = leaf_obstacle_f_[frame];
    std::vector<std::uint8_t>& count = leaf_obstacle_count_[frame];
    xyz.assign(static_cast<std::size_t>(n) * 3 * kSlots, std::numeric_limits<float>::infinity());
    count.assign(n, 0);
    for (const Node& node : nodes_) {
      if (node.left >= 0) continue;
      const std::size_t len = node.end - node.begin;
      float* block = xyz.data() + static_cast<std::size_t>(node.begin) * 3 * kSlots;
      for (std::size_t i = 0; i < len; ++i) {
        const LocalObstacles& o = records_[tree_.task[node.begin + i]].obstacles;
        const std::vector<LocalObstacle>& list = frame == 0 ? o.init : o.goal;
        count[node.begin + i] = static_cast<std::uint8_t>(std::min<std::size_t>(list.size(), 255));
        if (list.size() > kSlots) continue;  // no bound of its own
        for (std::size_t slot = 0; slot < list.size(); ++slot)
          for (std::size_t k = 0; k < 3; ++k)
            block[(k * kSlots + slot) * len + i] =
                static_cast<float>(list[slot].p_FO[static_cast<Eigen::Index>(k)]);
      }
    }
  }
  // The search's tree, then the binary one is no longer needed.
  wide_.reserve(nodes_.size() / 4 + 1);
  wide_h_.reserve(wide_.capacity() * kWide * wide_fields());
  collapse(0);
  std::vector<Node>().swap(nodes_);
  std::vector<float>().swap(node_box_f_);
  std::vector<float>().swap(node_obstacle_f_);
}

// The query as the search sees it: its embedding z (2m), configurations and obstacles (flat).
struct TaskIndex::Query {
  const double* z;
  const float* z_f;      // z as floats
  const float* z_leaf;   // z / leaf_scale_ as floats (the leaf blocks' units)
  double inv_h1_rslack;  // 1 / (h1 leaf_scale_ (1 - float_rslack)): the leaf scan's divisor
  double float_slack;    // absolute slack of the float bound of one configuration half
  double float_rslack;   // its relative slack
  ConfigView c_init, c_goal;
  const double* obstacles_xyz;  // init-frame obstacles, then goal-frame ones
  const float* obstacles_f;     // the same as floats (node bounds)
  double obstacle_rslack;       // relative slack of a float obstacle bound
  double obstacle_slack;        // its absolute slack per query obstacle
  std::size_t num_init, num_goal;
  const TaskComparisonSettings* settings;
  task_index_detail::NodeQuery node;  // for the node scan
};

// The k closest tasks found so far, closest first, and the search's statistics.
struct TaskIndex::Nearest {
  ExampleMatch* match;  // k slots; [0, count) hold the answers so far
  std::size_t k = 1, count = 0;
  // What a task's total must not exceed to enter: the threshold (max_distance) until k answers
  // are found, then the k-th best. Nodes and tasks are pruned against it.
  double worst = 0.0;
  bool any = false;   // pick_any(): stop at the first answer
  bool done = false;  // any, and it is found
  std::size_t scanned = 0, evaluated = 0, visited_nodes = 0;
  double bound() const { return worst; }
};

void TaskIndex::build_node(int id, std::vector<std::uint32_t>& order,
                           const std::vector<double>& points, const std::vector<double>& features,
                           std::uint32_t begin, std::uint32_t end, int depth) {
  const std::size_t dim = 2 * static_cast<std::size_t>(m_);
  Node node;
  node.begin = begin;
  node.end = end;
  std::vector<double> box_lo(dim, std::numeric_limits<double>::infinity());
  std::vector<double> box_hi(dim, -std::numeric_limits<double>::infinity());
  ObstacleBoxes obstacles[2];  // init frame, goal frame
  double f_lo[kFeatureDims], f_hi[kFeatureDims];
  std::fill_n(f_lo, kFeatureDims, std::numeric_limits<double>::infinity());
  std::fill_n(f_hi, kFeatureDims, -std::numeric_limits<double>::infinity());
  for (std::uint32_t i = begin; i < end; ++i) {
    const double* p = points.data() + order[i] * dim;
    for (std::size_t k = 0; k < dim; ++k) {
      box_lo[k] = std::min(box_lo[k], p[k]);
      box_hi[k] = std::max(box_hi[k], p[k]);
    }
    const double* f = features.data() + order[i] * kFeatureDims;
    for (std::size_t k = 0; k < kFeatureDims; ++k) {
      f_lo[k] = std::min(f_lo[k], f[k]);
      f_hi[k] = std::max(f_hi[k], f[k]);
    }
    const LocalObstacles& o = records_[order[i]].obstacles;
    extend_boxes(o.init, obstacles[0], kBoxesPerFrame);
    extend_boxes(o.goal, obstacles[1], kBoxesPerFrame);
  }
  // The node's float records (see node_box_f_).
  float* r = node_box_f_.data() + static_cast<std::size_t>(id) * 2 * dim;
  for (std::size_t k = 0; k < dim; ++k) {
    r[k] = round_down(box_lo[k]);
    r[dim + k] = round_up(box_hi[k]);
  }
  float* ro = node_obstacle_f_.data() + static_cast<std::size_t>(id) * 2 * kObstacleFloats;
  for (int frame = 0; frame < 2; ++frame) {
    const ObstacleBoxes& b = obstacles[frame];
    node.obstacle_flags[frame] =
        static_cast<std::uint8_t>((b.any_empty ? 1u : 0u) | (b.any_nonempty ? 2u : 0u));
    float* lo = ro + static_cast<std::size_t>(frame) * kObstacleFloats;
    float* hi = lo + kObstacleFloats / 2;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < kBoxesPerFrame; ++j) {
        lo[k * kBoxesPerFrame + j] = round_down(b.lo[k][j]);
        hi[k * kBoxesPerFrame + j] = round_up(b.hi[k][j]);
        if (j < b.count)
          max_obstacle_abs_ =
              std::max({max_obstacle_abs_, std::abs(b.lo[k][j]), std::abs(b.hi[k][j])});
      }
  }
  nodes_[static_cast<std::size_t>(id)] = node;
  if (end - begin <= kLeafSize || depth >= kMaxDepth) return;
  // Split at the median of the widest coordinate, configuration or obstacle feature, weighted
  // h1 per unit of embedding and kFeatureWeight h2 per metre of obstacle centroid (a split of
  // the centroid tightens the per-name obstacle boxes far less than h2 times its width: with
  // the full h2 the humanoid benchmarks scanned up to 1.8x more tasks; features still split
  // tasks whose configurations coincide). A ball block's coordinates count kBallSplitWeight of
  // their width: a box gap of a ball block is the smaller of those to +q and -q, so a split of
  // one of its coordinates tightens the bound less than a plain coordinate's of the same width
  // (at 0.75 the humanoid benchmarks scan 12-15 % fewer tasks with static and with moving
  // obstacles at 10^4 and 10^5, and 2 % more in the uniform worst case; 0.6 and 0.85 did no
  // better, docs/agp.md).
  const TaskComparisonSettings defaults;
  std::size_t axis = 0;
  bool on_feature = false;
  double widest = -1.0;
  for (std::size_t k = 0; k < dim; ++k) {
    const bool ball = k % static_cast<std::size_t>(m_) >= static_cast<std::size_t>(plain_);
    const double w = defaults.h1 * (box_hi[k] - box_lo[k]) * (ball ? kBallSplitWeight : 1.0);
    if (w > widest) {
      widest = w;
      axis = k;
    }
  }
  for (std::size_t k = 0; k < kFeatureDims; ++k) {
    const double w = kFeatureWeight * defaults.h2 * (f_hi[k] - f_lo[k]);
    if (w > widest) {
      widest = w;
      axis = k;
      on_feature = true;
    }
  }
  if (!(widest > 0.0)) return;  // all points equal: one leaf
  const std::uint32_t mid = begin + (end - begin) / 2;
  const std::vector<double>& values = on_feature ? features : points;
  const std::size_t stride = on_feature ? kFeatureDims : dim;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return values[a * stride + axis] < values[b * stride + axis];
                   });
  const auto left = static_cast<int>(nodes_.size());
  nodes_[static_cast<std::size_t>(id)].left = left;
  nodes_.resize(nodes_.size() + 2);
  node_box_f_.resize(nodes_.size() * 2 * dim);
  node_obstacle_f_.resize(nodes_.size() * 2 * kObstacleFloats);
  build_node(left, order, points, features, begin, mid, depth + 1);
  build_node(left + 1, order, points, features, mid, end, depth + 1);
}

std::int32_t TaskIndex::collapse(int node) {
  // The lanes: the node's children, then repeatedly the inner lane with the most tasks
  // replaced by its two children, until kWide lanes or only leaves (a leaf root: one lane).
  std::vector<int> lanes;
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (n.left < 0)
    lanes.push_back(node);
  else
    lanes = {n.left, n.left + 1};
  while (lanes.size() < kWide) {
    std::size_t open = lanes.size();
    std::uint32_t most = 0;
    for (std::size_t i = 0; i < lanes.size(); ++i) {
      const Node& c = nodes_[static_cast<std::size_t>(lanes[i])];
      if (c.left >= 0 && c.end - c.begin > most) {
        most = c.end - c.begin;
        open = i;
      }
    }
    if (open == lanes.size()) break;
    const int left = nodes_[static_cast<std::size_t>(lanes[open])].left;
    lanes[open] = left;
    lanes.insert(lanes.begin() + static_cast<std::ptrdiff_t>(open) + 1, left + 1);
  }
  const auto w = static_cast<std::int32_t>(wide_.size());
  wide_.emplace_back();
  const std::size_t fields = wide_fields(), box = 4 * static_cast<std::size_t>(m_);
  const std::size_t dim = box / 2, half = kObstacleFloats / 2;
  wide_h_.resize(wide_.size() * kWide * fields);
  std::uint16_t* f = wide_h_.data() + static_cast<std::size_t>(w) * kWide * fields;
  // Lower bounds of boxes rounded down to a half, upper ones up.
  const auto is_lo = [&](std::size_t k) {
    return k < box ? k < dim : (k - box) % kObstacleFloats < half;
  };
  const auto store = [&](std::size_t k, float x) {
    return is_lo(k) ? task_index_detail::to_half_down(x) : task_index_detail::to_half_up(x);
  };
  for (std::size_t i = 0; i < kWide; ++i) {
    WideNode& wn = wide_[static_cast<std::size_t>(w)];
    if (i >= lanes.size()) {  // empty boxes: infinitely far from every query
      wn.child[i] = kNoChild;
      wn.begin[i] = wn.end[i] = 0;
      wn.obstacle_flags[0][i] = wn.obstacle_flags[1][i] = 0;
      for (std::size_t k = 0; k < fields; ++k)
        f[k * kWide + i] = store(k, is_lo(k) ? std::numeric_limits<float>::infinity()
                                             : -std::numeric_limits<float>::infinity());
      continue;
    }
    const auto b = static_cast<std::size_t>(lanes[i]);
    const Node& c = nodes_[b];
    wn.child[i] = kLeafChild;
    wn.begin[i] = c.begin;
    wn.end[i] = c.end;
    wn.obstacle_flags[0][i] = c.obstacle_flags[0];
    wn.obstacle_flags[1][i] = c.obstacle_flags[1];
    for (std::size_t k = 0; k < box; ++k) f[k * kWide + i] = store(k, node_box_f_[b * box + k]);
    for (std::size_t k = 0; k < 2 * kObstacleFloats; ++k)
      f[(box + k) * kWide + i] = store(box + k, node_obstacle_f_[b * 2 * kObstacleFloats + k]);
  }
  for (std::size_t i = 0; i < lanes.size(); ++i)
    if (nodes_[static_cast<std::size_t>(lanes[i])].left >= 0) {
      const std::int32_t child = collapse(lanes[i]);
      wide_[static_cast<std::size_t>(w)].child[i] = child;  // after: collapse grows wide_
    }
  return w;
}

// The configuration part per lane: squared gaps and their roots in float (the node scan,
// task_leaf_scan.cpp), the rest in double. The roots and their sum are three more float
// roundings (below 3 2^-24 relative), hence the further 2^-21 of relative slack.
void TaskIndex::wide_config_bounds(std::size_t w, const Query& q, double* config) const {
  float root[kWide];
  task_index_detail::node_config_roots(leaf_isa_, q.node,
                                       wide_h_.data() + w * kWide * wide_fields(), root);
  const double h1 = q.settings->h1;
  const double rslack = 1.0 - q.float_rslack - 0x1p-21;
  for (std::size_t i = 0; i < kWide; ++i)
    config[i] = h1 * (static_cast<double>(root[i]) * rslack - 2.0 * q.float_slack -
                      2.0 * kBoundAbsoluteSlack);
}

// The obstacle part per lane: per frame, a query obstacle is at least as far from the closest
// obstacle of a task under the lane as from the closest box covering them; a task with an
// empty frame costs exactly missing_obstacle_cost per query obstacle. The float sums of the
// node scan are slackened by obstacle_rslack (relative) and obstacle_slack (per obstacle).
void TaskIndex::wide_obstacle_bounds(std::size_t w, const Query& q, double* obstacle) const {
  const TaskComparisonSettings& s = *q.settings;
  std::fill_n(obstacle, kWide, 0.0);
  if (s.h2 == 0.0) return;
  float root[2][kWide];
  task_index_detail::node_obstacle_roots(leaf_isa_, q.node,
                                         wide_h_.data() + w * kWide * wide_fields(), root);
  const WideNode& node = wide_[w];
  for (std::size_t frame = 0; frame < 2; ++frame) {
    const std::size_t count = q.node.num_obstacles[frame];
    if (count == 0) continue;
    for (std::size_t i = 0; i < kWide; ++i) {
      const std::uint8_t flags = node.obstacle_flags[frame][i];
      double bound = std::numeric_limits<double>::infinity();
      if (flags & 1u) bound = s.missing_obstacle_cost * static_cast<double>(count);
      if (flags & 2u)
        bound = std::min(bound, static_cast<double>(root[frame][i]) * (1.0 - q.obstacle_rslack) -
                                    q.obstacle_slack * static_cast<double>(count));
      obstacle[i] += bound;
    }
  }
  for (std::size_t i = 0; i < kWide; ++i) obstacle[i] *= s.h2;
}

void TaskIndex::scan(const Slots& slots, std::size_t slot, const Query& q, Nearest& best,
                     double config_bound) const {
  const TaskComparisonSettings& s = *q.settings;
  if (std::isnan(config_bound)) {  // not given: from the double embedding
    const std::size_t dim = 2 * static_cast<std::size_t>(m_);
    const auto mm = static_cast<std::size_t>(m_);
    const double* p = slots.point.data() + slot * dim;
    ++best.scanned;
    const auto plain = static_cast<std::size_t>(plain_), balls = static_cast<std::size_t>(balls_);
    config_bound = s.h1 * (std::sqrt(config_point_gap2(p, q.z, plain, balls)) +
                           std::sqrt(config_point_gap2(p + mm, q.z + mm, plain, balls)) -
                           2.0 * kBoundAbsoluteSlack);
    if (config_bound * (1.0 - kBoundRelativeSlack) > best.bound()) return;
  }

  // The obstacle term is exact and cheap (a few obstacles a frame): take it before the metric,
  // the init frame's part first (alone a lower bound: the goal frame's is >= 0).
  const std::uint32_t* ob = slots.obstacle_begin.data() + 2 * slot;
  const double* xyz = slots.obstacle_xyz.data();
  const double init_term = obstacle_term_flat(q.obstacles_xyz, q.num_init, xyz + 3 * ob[0],
                                              ob[1] - ob[0], s.missing_obstacle_cost);
  if ((config_bound + s.h2 * init_term) * (1.0 - kBoundRelativeSlack) > best.bound()) return;
  TaskDistance d;
  d.obstacles = s.h2 * (init_term + obstacle_term_flat(q.obstacles_xyz + 3 * q.num_init, q.num_goal,
                                                       xyz + 3 * ob[1], ob[2] - ob[1],
                                                       s.missing_obstacle_cost));
  if ((config_bound + d.obstacles) * (1.0 - kBoundRelativeSlack) > best.bound()) return;

  const auto nq = static_cast<std::size_t>(nq_);
  const double* c = slots.config.data() + slot * 2 * nq;
  ++best.evaluated;
  d.init = s.h1 * space_.distance(q.c_init, ConfigView(c, nq));
  d.goal = s.h1 * space_.distance(q.c_goal, ConfigView(c + nq, nq));
  d.total = d.init + d.goal + d.obstacles;  // the order of task_distance: same rounding
  if (!(d.total <= best.bound())) return;
  const auto task = static_cast<std::ptrdiff_t>(slots.task[slot]);
  const std::int64_t id = records_[slots.task[slot]].id;
  // Its place in the answers; ties: the smaller id, then the earlier entry (as
  // pick_example_linear), so the i-th answer is what a pick leaving out the first i - 1 gives.
  const auto precedes = [&](const ExampleMatch& m) {
    if (d.total != m.distance.total) return d.total < m.distance.total;
    if (id != m.id) return id < m.id;
    return task < m.index;
  };
  std::size_t pos = best.count;
  while (pos > 0 && precedes(best.match[pos - 1])) --pos;
  if (pos >= best.k) return;  // ties the k-th and loses
  for (std::size_t j = std::min(best.count, best.k - 1); j > pos; --j)
    best.match[j] = best.match[j - 1];
  best.match[pos].index = task;
  best.match[pos].id = id;
  best.match[pos].distance = d;
  best.count = std::min(best.count + 1, best.k);
  if (best.count == best.k) best.worst = best.match[best.k - 1].distance.total;
  best.done = best.any;
}

// The tasks of one leaf: the configuration bound for all of them in float, coordinate by
// coordinate (the loops over tasks vectorise; task_leaf_scan.cpp), then scan() for those it
// does not prune. The kernel prunes against the bound at the start of a chunk; a task it keeps
// is tested again against the current one (which only decreases).
void TaskIndex::scan_leaf(std::uint32_t begin, std::uint32_t end, double obstacle_bound,
                          const Query& q, Nearest& best) const {
  using task_index_detail::kMaxLeafChunk;
  const std::size_t n = end - begin;  // the leaf's block (see rebuild())
  const std::uint16_t* block = point_h_.data() + static_cast<std::size_t>(begin) * 2 * m_;
  const TaskComparisonSettings& s = *q.settings;
  // The block's units are 1 / leaf_scale_: so are the query's (z_leaf) and the slack, and h1
  // takes the scale back.
  task_index_detail::LeafQuery lq{q.z_leaf,
                                  static_cast<std::size_t>(plain_),
                                  static_cast<std::size_t>(balls_),
                                  static_cast<std::size_t>(m_),
                                  s.h1 * leaf_scale_,
                                  1.0 - q.float_rslack,
                                  2.0 * (q.float_slack / leaf_scale_ + half_slack_),
                                  obstacle_bound,
                                  0.0,
                                  q.obstacles_f,
                                  q.num_init,
                                  s.h2,
                                  s.missing_obstacle_cost,
                                  q.obstacle_rslack,
                                  q.obstacle_slack,
                                  q.inv_h1_rslack,
                                  q.obstacles_f + 3 * q.num_init,
                                  q.num_goal};
  constexpr std::size_t kSlots = task_index_detail::kLeafObstacleSlots;
  const float* obstacle_block[2];
  for (int frame = 0; frame < 2; ++frame)
    obstacle_block[frame] =
        leaf_obstacle_f_[frame].data() + static_cast<std::size_t>(begin) * 3 * kSlots;
  std::uint32_t index[kMaxLeafChunk];
  double bound[kMaxLeafChunk];
  for (std::uint32_t c = begin; c < end && !best.done; c += kMaxLeafChunk) {
    const std::uint32_t len = std::min<std::uint32_t>(kMaxLeafChunk, end - c);
    lq.limit = best.bound();
    const task_index_detail::LeafObstacles obstacles{
        obstacle_block[0] + (c - begin), leaf_obstacle_count_[0].data() + c,
        obstacle_block[1] + (c - begin), leaf_obstacle_count_[1].data() + c};
    const std::size_t count = task_index_detail::leaf_candidates(leaf_isa_, lq, block + (c - begin),
                                                                 &obstacles, n, len, index, bound);
    best.scanned += len;
    for (std::size_t i = 0; i < count && !best.done; ++i) {
      // The leaf's obstacle bound holds for each of its tasks: most are pruned without reading
      // their obstacles (a cache miss each).
      if ((bound[i] + obstacle_bound) * (1.0 - kBoundRelativeSlack) > best.bound()) continue;
      scan(tree_, c + index[i], q, best, bound[i]);
    }
  }
}

void TaskIndex::set_leaf_scan_isa(task_index_detail::LeafScanIsa isa) {
  AGP_DEMAND(task_index_detail::leaf_scan_isa_available(isa),
             "task index: this CPU has no " << task_index_detail::leaf_scan_isa_name(isa));
  leaf_isa_ = isa;
}

ExampleMatch TaskIndex::pick(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                             const TaskComparisonSettings& settings) const {
  ExampleMatch best;  // not found: index -1, total +inf
  search(c_init, c_goal, obstacles, settings, 1, &best);
  return best;
}

void TaskIndex::pick_nearest(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                             const TaskComparisonSettings& settings, std::size_t k,
                             std::vector<ExampleMatch>& out) const {
  AGP_DEMAND(k >= 1, "task query: k must be at least 1, got " << k);
  out.assign(std::min(k, std::max<std::size_t>(records_.size(), 1)), ExampleMatch{});
  out.resize(search(c_init, c_goal, obstacles, settings, out.size(), out.data()));
}

ExampleMatch TaskIndex::pick_any(ConfigView c_init, ConfigView c_goal,
                                 const LocalObstacles& obstacles,
                                 const TaskComparisonSettings& settings) const {
  ExampleMatch some;
  search(c_init, c_goal, obstacles, settings, 1, &some, /*any=*/true);
  return some;
}

std::size_t TaskIndex::search(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                              const TaskComparisonSettings& settings, std::size_t k,
                              ExampleMatch* out, bool any) const {
  settings.validate();
  AGP_DEMAND(static_cast<int>(c_init.size()) == nq_,
             "task query: c_init has " << c_init.size() << " values, the space has nq = " << nq_);
  AGP_DEMAND(static_cast<int>(c_goal.size()) == nq_,
             "task query: c_goal has " << c_goal.size() << " values, the space has nq = " << nq_);
  // A NaN would make every bound fail its comparisons and answer "no example" silently.
  for (std::size_t i = 0; i < c_init.size(); ++i)
    AGP_DEMAND(std::isfinite(c_init[i]) && std::isfinite(c_goal[i]),
               "task query: coordinate " << i << " is not finite (c_init " << c_init[i]
                                         << ", c_goal " << c_goal[i] << ")");
  for (const auto* list : {&obstacles.init, &obstacles.goal})
    for (const LocalObstacle& o : *list)
      AGP_DEMAND(o.p_FO.allFinite(), "task query: obstacle '" << o.name << "' is at ("
                                                              << o.p_FO.transpose()
                                                              << "), not finite");
  Nearest best{out, k, 0, settings.max_distance, any};
  if (!records_.empty()) {
    // Query workspace: embedding (2m), then the obstacles flat (3 per obstacle).
    const std::size_t dim = 2 * static_cast<std::size_t>(m_);
    const std::size_t num_obstacles = obstacles.init.size() + obstacles.goal.size();
    std::vector<double> work(dim + 3 * num_obstacles);
    embed(c_init, work.data());
    embed(c_goal, work.data() + m_);
    std::size_t at = dim;
    for (const auto* list : {&obstacles.init, &obstacles.goal})
      for (const LocalObstacle& o : *list)
        for (int j = 0; j < 3; ++j) work[at++] = o.p_FO[j];
    // The float bound's slack: rounding each coordinate to float moves it by at most
    // |x| 2^-24, so a half's distance by at most sqrt(m) 2 max|x| 2^-24 (taken 4x); float
    // arithmetic adds a relative error below (m + 4) 2^-24 (taken 4x, plus 1e-6).
    double max_abs = max_abs_;
    for (std::size_t j = 0; j < dim; ++j) max_abs = std::max(max_abs, std::abs(work[j]));
    // The embedding, then the obstacles, as floats; then, when the leaf blocks are scaled
    // (rebuild()), the embedding divided by the same power of two.
    const bool scaled = leaf_scale_ != 1.0;
    std::vector<float> work_f(work.size() + (scaled ? dim : 0));
    for (std::size_t j = 0; j < work.size(); ++j) work_f[j] = static_cast<float>(work[j]);
    float* const z_leaf = scaled ? work_f.data() + work.size() : work_f.data();
    if (scaled)
      for (std::size_t j = 0; j < dim; ++j) z_leaf[j] = static_cast<float>(work[j] / leaf_scale_);
    const double float_slack = std::sqrt(static_cast<double>(m_)) * max_abs * 0x1p-21 + 1e-9;
    const double float_rslack = static_cast<double>(m_ + 4) * 0x1p-22 + 1e-6;
    // Node obstacle bounds in float: the query's coordinates move by at most |x| 2^-24 each, a
    // distance by sqrt(3) 2 max|x| 2^-24 (taken 4x, over the boxes' coordinates too); float
    // arithmetic (3 squares, a sum, a root, then a sum over the obstacles) adds a relative
    // error below (count + 8) 2^-24 (taken 4x, plus 1e-6).
    double obstacle_abs = max_obstacle_abs_;
    for (std::size_t j = dim; j < work.size(); ++j)
      obstacle_abs = std::max(obstacle_abs, std::abs(work[j]));
    const double obstacle_slack = std::sqrt(3.0) * obstacle_abs * 0x1p-21 + 1e-9;
    const double obstacle_rslack = static_cast<double>(num_obstacles + 8) * 0x1p-22 + 1e-6;
    const Query q{work.data(),
                  work_f.data(),
                  z_leaf,
                  1.0 / ((settings.h1 * leaf_scale_) * (1.0 - float_rslack)),
                  float_slack,
                  float_rslack,
                  c_init,
                  c_goal,
                  work.data() + dim,
                  work_f.data() + dim,
                  obstacle_rslack,
                  obstacle_slack,
                  obstacles.init.size(),
                  obstacles.goal.size(),
                  &settings,
                  task_index_detail::NodeQuery{work_f.data(),
                                               static_cast<std::size_t>(plain_),
                                               static_cast<std::size_t>(balls_),
                                               static_cast<std::size_t>(m_),
                                               work_f.data() + dim,
                                               {obstacles.init.size(), obstacles.goal.size()}}};

    // Unindexed tasks first (the most recent ones), then the tree.
    for (std::size_t i = 0; i < tail_.size() && !best.done; ++i)
      scan(tail_, i, q, best, std::numeric_limits<double>::quiet_NaN());
    if (!wide_.empty() && !best.done) {
      // Depth first, the lanes of smaller bound first, from a stack of the nodes and leaves
      // still to open. The answer does not depend on the order: every prune compares a lower
      // bound with the k-th best so far, strictly, so a task tying it is still scanned.
      // Best-first (a heap) opened up to 10 % fewer binary nodes but was up to twice as slow
      // (a sift per node, jumps between subtrees that defeat the caches).
      struct Entry {
        double bound;     // slackened lower bound of every task under it
        double obstacle;  // its obstacle part (a leaf's scan prunes with it)
        std::int32_t child;
        std::uint32_t begin, end;
      };
      // Up to kWide - 1 pending lanes per level of the binary tree, plus the last node's.
      Entry stack[kWide * (kMaxDepth + 2)];
      std::size_t top = 0;
      stack[top++] = Entry{-std::numeric_limits<double>::infinity(), 0.0, 0, 0, 0};
      double config[kWide], obstacle[kWide];
      while (top > 0 && !best.done) {
        const Entry e = stack[--top];
        if (e.bound > best.bound()) continue;
        ++best.visited_nodes;
        if (e.child == kLeafChild) {
          scan_leaf(e.begin, e.end, e.obstacle, q, best);
          continue;
        }
        const auto w = static_cast<std::size_t>(e.child);
        const WideNode& node = wide_[w];
        // The configuration parts first: the obstacle parts, costlier, only when some lane
        // survives them. The lanes' tests as bit masks, without a branch per lane (their
        // outcomes are close to random); only the lanes kept are sorted.
        const double limit = best.bound();
        wide_config_bounds(w, q, config);
        unsigned keep = 0;
        for (std::size_t i = 0; i < kWide; ++i) {
          const bool lane = node.child[i] != kNoChild;
          const bool near = std::max(e.bound, config[i] * (1.0 - kBoundRelativeSlack)) <= limit;
          keep |= static_cast<unsigned>(lane & near) << i;
        }
        if (keep == 0) continue;
        wide_obstacle_bounds(w, q, obstacle);
        double bound[kWide];
        for (std::size_t i = 0; i < kWide; ++i) {
          bound[i] = std::max(e.bound, (config[i] + obstacle[i]) * (1.0 - kBoundRelativeSlack));
          keep &= ~(static_cast<unsigned>(bound[i] > limit) << i);
        }
        // Pushed by insertion in place (a copy from a buffer compiled to rep movs), by
        // decreasing bound, so that the closest lane is on top, opened first.
        Entry* const open = stack + top;
        std::size_t n = 0;
        for (; keep != 0; keep &= keep - 1) {
          const auto i = static_cast<std::size_t>(__builtin_ctz(keep));
          const double b = bound[i];
          std::size_t pos = n++;
          for (; pos > 0 && open[pos - 1].bound < b; --pos) open[pos] = open[pos - 1];
          open[pos] = Entry{b, obstacle[i], node.child[i], node.begin[i], node.end[i]};
        }
        top += n;
      }
    }
  }
  // Every answer carries the search's statistics (out[0] also when nothing was found).
  for (std::size_t i = 0; i < std::max<std::size_t>(best.count, 1); ++i) {
    out[i].scanned = best.scanned;
    out[i].evaluated = best.evaluated;
    out[i].visited_nodes = best.visited_nodes;
  }
  return best.count;
}

// ============================================================================ SQLite

void TaskDatabaseOptions::validate() const {
  frames.validate();
  AGP_DEMAND(busy_timeout_ms >= 0 && busy_timeout_ms <= 600000,
             "task database: busy_timeout_ms must be in [0, 600000], got " << busy_timeout_ms);
}

namespace {

using json = nlohmann::json;

// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& file) : db_(db) {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
    if (rc != SQLITE_OK)
      AGP_THROW("task database '" << file << "': " << sqlite3_errmsg(db) << " (in: " << sql << ")");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  // Steps once; true on a row, false when done; throws on an error.
  bool step(const std::string& file) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    AGP_THROW("task database '" << file << "': " << sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

void exec(sqlite3* db, const std::string& sql, const std::string& file) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    const std::string what = message != nullptr ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    AGP_THROW("task database '" << file << "': " << what);
  }
}

// Doubles as IEEE-754 binary64, little endian, whatever the host.
std::string encode_doubles(const double* v, std::size_t n) {
  std::string out(n * 8, '\0');
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = std::bit_cast<std::uint64_t>(v[i]);
    for (int b = 0; b < 8; ++b)
      out[i * 8 + static_cast<std::size_t>(b)] = static_cast<char>((bits >> (8 * b)) & 0xffu);
  }
  return out;
}

std::vector<double> decode_doubles(const void* blob, int bytes) {
  const auto* p = static_cast<const unsigned char*>(blob);
  const auto n = static_cast<std::size_t>(bytes) / 8;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b)
      bits |= static_cast<std::uint64_t>(p[i * 8 + static_cast<std::size_t>(b)]) << (8 * b);
    out[i] = std::bit_cast<double>(bits);
  }
  return out;
}

json obstacles_to_json(const LocalObstacles& o) {
  auto list = [](const std::vector<LocalObstacle>& v) {
    json a = json::array();
    for (const LocalObstacle& x : v)
      a.push_back({{"name", x.name}, {"p", {x.p_FO.x(), x.p_FO.y(), x.p_FO.z()}}, {"r", x.radius}});
    return a;
  };
  return json{{"init", list(o.init)}, {"goal", list(o.goal)}};
}

LocalObstacles obstacles_from_json(const std::string& text, const std::string& what) {
  LocalObstacles out;
  try {
    const json j = json::parse(text);
    auto list = [&](const char* key, std::vector<LocalObstacle>& v) {
      for (const json& x : j.at(key)) {
        LocalObstacle o;
        o.name = x.at("name").get<std::string>();
        const json& p = x.at("p");
        AGP_DEMAND(p.is_array() && p.size() == 3, what << ": obstacle position is not 3 numbers");
        o.p_FO = Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
        o.radius = x.at("r").get<double>();
        v.push_back(std::move(o));
      }
    };
    list("init", out.init);
    list("goal", out.goal);
  } catch (const json::exception& e) {
    AGP_THROW(what << ": obstacles are not valid JSON of the agp schema: " << e.what());
  }
  return out;
}

std::string utc_now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms.count()));
  return out;
}

std::string format_range(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

constexpr const char* kFormatName = "agp-task-database";

constexpr const char* kSchemaSql = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) WITHOUT ROWID;
CREATE TABLE tasks (
  id                    INTEGER PRIMARY KEY,
  created_at            TEXT    NOT NULL,
  scenario              TEXT    NOT NULL,
  model_signature       TEXT    NOT NULL,
  group_name            TEXT    NOT NULL,
  source                TEXT    NOT NULL CHECK (source IN ('scratch', 'guided')),
  example_id            INTEGER,
  nq                    INTEGER NOT NULL CHECK (nq > 0),
  init                  BLOB    NOT NULL,
  goal                  BLOB    NOT NULL,
  num_attractors        INTEGER NOT NULL CHECK (num_attractors >= 0),
  attractors            BLOB    NOT NULL,
  validation_insertions INTEGER NOT NULL,
  obstacles             TEXT    NOT NULL
);
)sql";

}  // namespace

// Write-behind: an insert wakes the writer once this many rows wait. Waking a waiting thread
// is a futex system call, which cost the inserting (planning) thread ~40 us per insert on the
// benchmark machine; a writer polling on a timer instead slowed the planner far more (its
// wake-ups on the other logical core: thesis_d 1.16x -> 1.70x RRT-Connect's time for the same
// checks). Up to kWriterBatch - 1 rows thus wait in memory until the next batch, flush() or
// the destructor.
constexpr std::size_t kWriterBatch = 8;

struct TaskDatabase::Sqlite {
  sqlite3* db = nullptr;
  std::string path;  // for the destructor's message
  // Prepared once, reused by every insert (preparing costs about as much as the insert).
  sqlite3_stmt* begin = nullptr;
  sqlite3_stmt* insert = nullptr;
  sqlite3_stmt* commit = nullptr;
  // Written into every row (issue 3: each task carries the model and group it was planned for).
  std::string model_signature, group_name;
  ~Sqlite() {
    stop_writer(path);
    for (sqlite3_stmt* st : {begin, insert, commit}) sqlite3_finalize(st);
    if (db != nullptr) sqlite3_close_v2(db);
  }
  sqlite3_stmt* prepared(sqlite3_stmt*& slot, const char* sql, const std::string& file) {
    if (slot == nullptr && sqlite3_prepare_v2(db, sql, -1, &slot, nullptr) != SQLITE_OK)
      AGP_THROW("task database '" << file << "': " << sqlite3_errmsg(db) << " (in: " << sql << ")");
    sqlite3_reset(slot);
    sqlite3_clear_bindings(slot);
    return slot;
  }
  void step_done(sqlite3_stmt* st, const std::string& file) {
    const int rc = sqlite3_step(st);
    sqlite3_reset(st);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW)
      AGP_THROW("task database '" << file << "': " << sqlite3_errmsg(db));
  }
  // One row in its own transaction; with `id` > 0 the row gets that id. Returns the row's id.
  std::int64_t write(const TaskRecord& record, std::int64_t id, const std::string& file);

  // Write-behind (TaskDatabaseOptions::write_behind): rows queued by insert(), committed in
  // order by `writer`. Only the writer touches `db` once the database is open.
  struct Writer {
    std::mutex m;
    std::condition_variable work, idle;
    std::deque<TaskRecord> queue;
    bool busy = false, stop = false;
    bool flush = false;  // write what is queued even if fewer than kWriterBatch rows
    std::string error;   // the first failed write
    double busy_s = 0.0;
    std::thread thread;
  };
  std::unique_ptr<Writer> writer;

  void start_writer(const std::string& file) {
    writer = std::make_unique<Writer>();
    writer->thread = std::thread([this, file] {
      Writer& w = *writer;
      std::unique_lock lock(w.m);
      for (;;) {
        // Woken by insert() once kWriterBatch rows wait, and by flush() and the destructor;
        // never on a timer (see kWriterBatch). Once awake it writes the whole queue.
        w.work.wait(lock, [&] { return w.stop || w.queue.size() >= kWriterBatch || w.flush; });
        while (!w.queue.empty()) {
          TaskRecord r = std::move(w.queue.front());
          w.queue.pop_front();
          w.busy = true;
          lock.unlock();
          const auto t0 = std::chrono::steady_clock::now();
          std::string why;
          try {
            write(r, r.id, file);
          } catch (const std::exception& e) {
            why = e.what();
          }
          const double dt =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          lock.lock();
          w.busy_s += dt;
          if (!why.empty() && w.error.empty())
            w.error = "task " + std::to_string(r.id) + " was not written: " + why;
          w.busy = false;
        }
        w.flush = false;
        w.idle.notify_all();
        if (w.stop) return;
      }
    });
  }
  // Waits for the queue to drain; returns the first write error ("" if none).
  std::string drain() {
    if (!writer) return {};
    std::unique_lock lock(writer->m);
    writer->flush = true;
    writer->work.notify_one();
    writer->idle.wait(lock, [&] { return writer->queue.empty() && !writer->busy; });
    return writer->error;
  }
  void stop_writer(const std::string& file) {
    if (!writer) return;
    const std::string error = drain();
    {
      std::lock_guard lock(writer->m);
      writer->stop = true;
    }
    writer->work.notify_all();
    writer->thread.join();
    // A destructor cannot throw: a lost write is at least said (the caller skipped flush()).
    if (!error.empty()) std::cerr << "agp: task database '" << file << "': " << error << "\n";
    writer.reset();
  }
};

TaskDatabase::TaskDatabase(const std::string& path, const ConfigSpace& space,
                           const ModelSignature& signature, const TaskDatabaseOptions& options)
    : db_(std::make_unique<Sqlite>()),
      path_(path.empty() ? std::string(":memory:") : path),
      signature_(signature),
      options_(options),
      index_(space) {
  options_.validate();
  AGP_DEMAND(signature.nq == space.nq(),
             "task database '" << path_ << "': the model signature says nq = " << signature.nq
                               << " but the configuration space has nq = " << space.nq());
  const std::string& file = path_;
  const bool memory = file == ":memory:";
  int flags = options_.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!options_.read_only && options_.create_if_missing) flags |= SQLITE_OPEN_CREATE;
  flags |= SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(file.c_str(), &db_->db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_->db != nullptr ? sqlite3_errmsg(db_->db) : sqlite3_errstr(rc);
    AGP_THROW("cannot open task database '" << file << "': " << why);
  }
  sqlite3* db = db_->db;
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, options_.busy_timeout_ms);

  // What is this file? A file that is not SQLite fails on its first read (SQLITE_NOTADB).
  std::int64_t application_id = 0, user_version = 0, objects = 0;
  try {
    {
      Statement s(db, "PRAGMA application_id", file);
      if (s.step(file)) application_id = sqlite3_column_int64(s.get(), 0);
    }
    {
      Statement s(db, "PRAGMA user_version", file);
      if (s.step(file)) user_version = sqlite3_column_int64(s.get(), 0);
    }
    {
      Statement s(db, "SELECT count(*) FROM sqlite_master", file);
      if (s.step(file)) objects = sqlite3_column_int64(s.get(), 0);
    }
  } catch (const Error& e) {
    // An SQLite file whose pages do not hold together (truncated, overwritten) is not the same
    // complaint as a file that is no SQLite database at all.
    if ((sqlite3_errcode(db) & 0xff) == SQLITE_CORRUPT)
      AGP_THROW("task database '" << file << "' is corrupt or truncated (" << e.what() << ")");
    AGP_THROW("'" << file << "' is not an agp task database (" << e.what() << ")");
  }

  const bool fresh = application_id == 0 && user_version == 0 && objects == 0;
  if (fresh) {
    AGP_DEMAND(!options_.read_only,
               "task database '" << file << "' is empty and opened read-only: nothing to read");
    // Create the schema and its identity in one transaction: a crash leaves an empty file.
    exec(db, "BEGIN IMMEDIATE", file);
    try {
      exec(db, kSchemaSql, file);
      exec(db, "PRAGMA application_id = " + std::to_string(kApplicationId), file);
      exec(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion), file);
      Statement ins(db, "INSERT INTO meta (key, value) VALUES (?1, ?2)", file);
      const std::pair<std::string, std::string> meta[] = {
          {"format", kFormatName},
          {"schema_version", std::to_string(kSchemaVersion)},
          {"model_name", signature_.model_name},
          {"group_name", signature_.group_name},
          {"model_signature", signature_.hash_hex()},
          {"nq", std::to_string(signature_.nq)},
          {"obstacle_frame", std::string(to_string(options_.frames.frame))},
          {"obstacle_range", format_range(options_.frames.range)},
          {"obstacle_max_per_frame", std::to_string(options_.frames.max_per_frame)},
          {"created_at", utc_now_iso8601()},
          {"created_by", std::string("agp ") + kVersion},
      };
      for (const auto& [k, v] : meta) {
        sqlite3_reset(ins.get());
        sqlite3_bind_text(ins.get(), 1, k.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(ins.get(), 2, v.c_str(), -1, SQLITE_TRANSIENT);
        ins.step(file);
      }
      exec(db, "COMMIT", file);
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  } else {
    AGP_DEMAND(application_id == kApplicationId,
               "'" << file << "' is not an agp task database (SQLite application_id "
                   << application_id << ", expected " << kApplicationId << ")");
    AGP_DEMAND(user_version == kSchemaVersion,
               "task database '" << file << "' has schema version " << user_version
                                 << "; this agp reads version " << kSchemaVersion
                                 << (user_version > kSchemaVersion ? " (made by a newer agp)"
                                                                   : " (made by an older agp)"));
  }

  // Identity: model, group and frames must match.
  std::vector<std::pair<std::string, std::string>> meta;
  {
    Statement s(db, "SELECT key, value FROM meta", file);
    while (s.step(file)) {
      const auto* k = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0));
      const auto* v = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1));
      meta.emplace_back(k != nullptr ? k : "", v != nullptr ? v : "");
    }
  }
  auto get = [&](const std::string& key) -> std::string {
    for (const auto& [k, v] : meta)
      if (k == key) return v;
    AGP_THROW("task database '" << file << "' has no '" << key << "' entry in its meta table");
  };
  AGP_DEMAND(get("format") == kFormatName,
             "'" << file << "' is not an agp task database (format '" << get("format") << "')");
  const std::string their_hash = get("model_signature");
  const std::string their_model = get("model_name");
  const std::string their_group = get("group_name");
  if (their_hash != signature_.hash_hex() || their_group != signature_.group_name ||
      get("nq") != std::to_string(signature_.nq)) {
    AGP_THROW("task database '" << file << "' was made for model '" << their_model << "', group '"
                                << their_group << "' (signature " << their_hash
                                << "), not for model '" << signature_.model_name << "', group '"
                                << signature_.group_name << "' (signature " << signature_.hash_hex()
                                << "); use another --db file for this robot");
  }
  const std::string their_frame = get("obstacle_frame");
  const std::string their_range = get("obstacle_range");
  const std::string their_cap = get("obstacle_max_per_frame");
  if (their_frame != to_string(options_.frames.frame) ||
      their_range != format_range(options_.frames.range) ||
      their_cap != std::to_string(options_.frames.max_per_frame)) {
    AGP_THROW("task database '" << file << "' stores obstacles in frame " << their_frame
                                << " with range " << their_range << " m, at most " << their_cap
                                << " per frame, not in frame " << to_string(options_.frames.frame)
                                << " with range " << format_range(options_.frames.range)
                                << " m, at most " << options_.frames.max_per_frame
                                << " per frame; use the same settings or another database");
  }

  if (options_.write_behind && !options_.read_only && !memory) {
    // This connection assigns the ids: no other may write (or, in WAL with this mode, read).
    exec(db, "PRAGMA locking_mode = EXCLUSIVE", file);
  }
  if (!options_.read_only && !memory) {
    // WAL: readers never block the writer and a commit is one append to the log.
    Statement s(db, "PRAGMA journal_mode = WAL", file);
    s.step(file);
  }
  exec(db, options_.durable ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL", file);

  // Load every task into memory.
  Statement s(
      db,
      "SELECT id, created_at, scenario, source, example_id, nq, init, goal, num_attractors, "
      "attractors, validation_insertions, obstacles, model_signature, group_name FROM tasks "
      "ORDER BY id",
      file);
  const int nq = space.nq();
  while (s.step(file)) {
    sqlite3_stmt* st = s.get();
    TaskRecord r;
    r.id = sqlite3_column_int64(st, 0);
    const std::string what = "task database '" + file + "', task " + std::to_string(r.id);
    auto text = [&](int col) {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, col));
      return std::string(t != nullptr ? t : "");
    };
    auto blob = [&](int col, const char* name) {
      const void* b = sqlite3_column_blob(st, col);
      const int bytes = sqlite3_column_bytes(st, col);
      AGP_DEMAND(bytes % 8 == 0, what << ": " << name << " holds " << bytes
                                      << " bytes, not a whole number of doubles");
      return bytes == 0 ? std::vector<double>{} : decode_doubles(b, bytes);
    };
    // The file's meta table matched this model and group; a row that says otherwise was not
    // written by this agp for this file.
    AGP_DEMAND(text(12) == signature_.hash_hex() && text(13) == signature_.group_name,
               what << " was planned for group '" << text(13) << "' (signature " << text(12)
                    << "), not for this database's group '" << signature_.group_name
                    << "' (signature " << signature_.hash_hex() << ")");
    r.created_at = text(1);
    r.scenario = text(2);
    try {
      r.source = task_source_from_string(text(3));
    } catch (const Error& e) {
      AGP_THROW(what << ": " << e.what());
    }
    r.example_id = sqlite3_column_int64(st, 4);
    AGP_DEMAND(sqlite3_column_int64(st, 5) == nq,
               what << ": nq = " << sqlite3_column_int64(st, 5) << ", the group has " << nq);
    const std::vector<double> init = blob(6, "init"), goal = blob(7, "goal");
    AGP_DEMAND(static_cast<int>(init.size()) == nq && static_cast<int>(goal.size()) == nq,
               what << ": init/goal hold " << init.size() << "/" << goal.size()
                    << " values, expected " << nq);
    r.c_init = Eigen::Map<const VecX>(init.data(), nq);
    r.c_goal = Eigen::Map<const VecX>(goal.data(), nq);
    r.attractors = blob(9, "attractors");
    AGP_DEMAND(static_cast<std::int64_t>(r.attractors.size()) == sqlite3_column_int64(st, 8) * nq,
               what << ": attractors hold " << r.attractors.size() << " values, expected "
                    << sqlite3_column_int64(st, 8) << " x " << nq);
    r.validation_insertions = sqlite3_column_int(st, 10);
    r.obstacles = obstacles_from_json(text(11), what);
    try {
      r.validate(nq, what);
    } catch (const Error& e) {
      AGP_THROW(e.what());
    }
    next_id_ = std::max(next_id_, r.id + 1);
    index_.add_unindexed(std::move(r));
  }
  index_.rebuild();
  db_->path = file;
  db_->model_signature = signature_.hash_hex();
  db_->group_name = signature_.group_name;
  if (options_.write_behind && !options_.read_only) db_->start_writer(file);
}

TaskDatabase::~TaskDatabase() = default;
TaskDatabase::TaskDatabase(TaskDatabase&&) noexcept = default;
TaskDatabase& TaskDatabase::operator=(TaskDatabase&&) noexcept = default;

std::int64_t TaskDatabase::Sqlite::write(const TaskRecord& record, std::int64_t id,
                                         const std::string& file) {
  const std::string init =
      encode_doubles(record.c_init.data(), static_cast<std::size_t>(record.nq()));
  const std::string goal =
      encode_doubles(record.c_goal.data(), static_cast<std::size_t>(record.nq()));
  const std::string attractors = encode_doubles(record.attractors.data(), record.attractors.size());
  const std::string obstacles = obstacles_to_json(record.obstacles).dump();

  // One transaction per task: either the whole row is committed or nothing is.
  step_done(prepared(begin, "BEGIN IMMEDIATE", file), file);
  try {
    sqlite3_stmt* st =
        prepared(insert,
                 "INSERT INTO tasks (id, created_at, scenario, source, example_id, nq, init, goal, "
                 "num_attractors, attractors, validation_insertions, obstacles, model_signature, "
                 "group_name) VALUES (?12, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?13, ?14)",
                 file);
    const std::string source(to_string(record.source));
    sqlite3_bind_text(st, 1, record.created_at.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, record.scenario.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 3, source.c_str(), -1, SQLITE_TRANSIENT);
    if (record.example_id != 0)
      sqlite3_bind_int64(st, 4, record.example_id);
    else
      sqlite3_bind_null(st, 4);
    sqlite3_bind_int(st, 5, record.nq());
    sqlite3_bind_blob(st, 6, init.data(), static_cast<int>(init.size()), SQLITE_TRANSIENT);
    sqlite3_bind_blob(st, 7, goal.data(), static_cast<int>(goal.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 8, record.num_attractors());
    sqlite3_bind_blob(st, 9, attractors.data(), static_cast<int>(attractors.size()),
                      SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 10, record.validation_insertions);
    sqlite3_bind_text(st, 11, obstacles.c_str(), -1, SQLITE_TRANSIENT);
    if (id > 0)
      sqlite3_bind_int64(st, 12, id);
    else
      sqlite3_bind_null(st, 12);  // NULL: SQLite picks the next rowid
    sqlite3_bind_text(st, 13, model_signature.c_str(), -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 14, group_name.c_str(), -1, SQLITE_STATIC);
    step_done(st, file);
    const std::int64_t written = sqlite3_last_insert_rowid(db);
    step_done(prepared(commit, "COMMIT", file), file);
    return written;
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::int64_t TaskDatabase::insert(TaskRecord record) {
  const std::string& file = path_;
  AGP_DEMAND(db_ && db_->db != nullptr, "task database '" << file << "' is closed");
  AGP_DEMAND(!options_.read_only, "task database '" << file << "' is opened read-only");
  record.validate(signature_.nq, "task database '" + file + "', new task");
  record.created_at = utc_now_iso8601();
  if (db_->writer) {
    Sqlite::Writer& w = *db_->writer;
    bool batch = false;
    {
      std::lock_guard lock(w.m);
      AGP_DEMAND(w.error.empty(), "task database '" << file << "': an earlier write failed ("
                                                    << w.error << "); no more tasks are taken");
      record.id = next_id_++;
      w.queue.push_back(record);
      batch = w.queue.size() >= kWriterBatch;
    }
    if (batch) w.work.notify_one();
  } else {
    record.id = db_->write(record, 0, file);
  }
  const std::int64_t id = record.id;
  index_.add(std::move(record));
  return id;
}

void TaskDatabase::flush() {
  if (!db_) return;
  const std::string error = db_->drain();
  AGP_DEMAND(error.empty(), "task database '" << path_ << "': " << error);
}

double TaskDatabase::background_write_s() const {
  if (!db_ || !db_->writer) return 0.0;
  std::lock_guard lock(db_->writer->m);
  return db_->writer->busy_s;
}

}  // namespace agp
