#pragma once
// A path: a sequence of configurations joined by straight edges (geodesics of the space),
// stored flat (waypoint i is the nq doubles at data()[i*nq]). Its length is measured in the
// space metric; end-effector length is the caller's business (forward kinematics, see
// agp/model/kinematics.hpp), through path_length_with().
//
// Fine re-validation (issue 3, item 2): before a planner returns a path, every edge is checked
// state by state with the space's own interpolation at a resolution finer than the checker's
// (edge_resolution(checker) / divisor), through is_valid / check_many, not the checker's edge
// routine, so a thin obstacle between two of the checker's samples cannot reach a caller. With
// PathHistory::kCheckerAccepted (the planners' own paths) the states the checker already
// accepted (the waypoints, and its own edge states when it says how it segments an edge) are
// trusted and only the states between them are checked: the spacing bound is the same, but
// those states are not checked twice. kUnchecked checks every state, for paths from outside.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/core/types.hpp"
#include "agp/planning/concepts.hpp"

namespace agp {

class Path {
 public:
  Path() = default;
  explicit Path(int nq) : nq_(static_cast<std::size_t>(nq)) {}

  std::size_t nq() const { return nq_; }
  std::size_t size() const { return nq_ == 0 ? 0 : data_.size() / nq_; }
  bool empty() const { return data_.empty(); }

  ConfigView operator[](std::size_t i) const { return ConfigView(data_.data() + i * nq_, nq_); }
  ConfigSpan operator[](std::size_t i) { return ConfigSpan(data_.data() + i * nq_, nq_); }
  ConfigView front() const { return (*this)[0]; }
  ConfigView back() const { return (*this)[size() - 1]; }

  // Sets the configuration size and empties the path (keeps capacity).
  void reset(std::size_t nq) {
    nq_ = nq;
    data_.clear();
  }
  void clear() { data_.clear(); }
  void reserve(std::size_t waypoints) { data_.reserve(waypoints * nq_); }
  void push_back(ConfigView q) {
    AGP_DEBUG_ASSERT(q.size() == nq_, "waypoint of " << q.size() << " values, path has " << nq_);
    data_.insert(data_.end(), q.begin(), q.end());
  }
  // Reverses the order of waypoints [first, size()).
  void reverse_from(std::size_t first) {
    std::size_t i = first, j = size();
    while (j > i + 1) {
      --j;
      std::swap_ranges(data_.begin() + static_cast<std::ptrdiff_t>(i * nq_),
                       data_.begin() + static_cast<std::ptrdiff_t>((i + 1) * nq_),
                       data_.begin() + static_cast<std::ptrdiff_t>(j * nq_));
      ++i;
    }
  }

  const std::vector<double>& data() const { return data_; }
  std::vector<double>& data() { return data_; }

  friend bool operator==(const Path& a, const Path& b) {
    return a.nq_ == b.nq_ && a.data_ == b.data_;  // bit-for-bit comparison of waypoints
  }

 private:
  std::size_t nq_ = 0;
  std::vector<double> data_;
};

// Length in the space metric: the sum of distance(p[i], p[i+1]).
template <Space S>
double path_length(const S& space, const Path& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += space.distance(path[i - 1], path[i]);
  return length;
}

// Length under any edge measure `edge(a, b)`, e.g. end-effector travel computed with FK.
template <class EdgeLength>
double path_length_with(const Path& path, EdgeLength&& edge) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += edge(path[i - 1], path[i]);
  return length;
}

struct PathValidationSettings {
  // Paths are re-validated at edge_resolution(checker) / resolution_divisor.
  double resolution_divisor = 4.0;
  // Used when the checker does not expose its resolution (space-metric units).
  double fallback_resolution = 0.0125;
  void validate() const {
    AGP_DEMAND(
        std::isfinite(resolution_divisor) && resolution_divisor >= 1.0,
        "path validation: resolution_divisor must be finite and >= 1, got " << resolution_divisor);
    AGP_DEMAND(
        std::isfinite(fallback_resolution) && fallback_resolution > 0.0,
        "path validation: fallback_resolution must be finite and > 0, got " << fallback_resolution);
  }
  // The resolution used for `checker`.
  template <class C>
  double fine_resolution(const C& checker) const {
    const double r = edge_resolution(checker);
    return r > 0.0 ? r / resolution_divisor : fallback_resolution;
  }
};

// Checkers that can check many configurations in one call (agp::CollisionChecker::check_many,
// eight per SIMD kernel run) get the states of an edge in batches; others one by one.
template <class C>
concept BatchValidityChecker = ValidityChecker<C> &&
    requires(C& c, std::span<const double> qs, std::span<std::uint8_t> ok) {
  c.check_many(qs, ok);
};

// Every edge is checked (first_invalid_edge's default).
struct CheckEveryEdge {
  bool operator()(std::size_t) const { return false; }
};

// Checkers that say how many segments their edge check uses (agp::CollisionChecker: states
// t = i/n, i = 1..n-1, n = motion_segments(a, b)).
template <class C>
concept SegmentCountingChecker = requires(const C& c, ConfigView a, ConfigView b) {
  { c.motion_segments(a, b) } -> std::convertible_to<int>;
};

// What first_invalid_edge may assume of a path.
enum class PathHistory : std::uint8_t {
  kUnchecked,  // nothing: every waypoint and every state is checked
  // Every waypoint passed checker.is_valid and every edge checker.is_motion_valid (the
  // planners' paths: tree nodes, tree edges and bridges, shortcuts that passed the checker).
  // The waypoints are not checked again, and when the checker says how it segments an edge, the
  // fine states are laid on a refinement of its grid and its own states are not checked again:
  // the fine check then adds only the states between them (about a quarter fewer at the
  // default divisor of 4), with the same spacing bound. Requires that the checker interpolate as
  // `space` does (agp::CollisionChecker uses the same ConfigSpace interpolation).
  kCheckerAccepted,
};

namespace internal {

// The fine states of one edge: t = k / total for k = 1 .. last, without the multiples of
// `stride` (states the checker checked already) when stride > 0.
struct EdgeGrid {
  std::size_t total = 1;
  std::size_t last = 1;
  std::size_t stride = 0;
  std::size_t count() const { return last - (stride > 0 ? last / stride : 0); }
};

// n: the fine segment count ceil(length / resolution) (>= 1); nc: the checker's own segment
// count for the edge, 0 if unknown; accepted: PathHistory::kCheckerAccepted.
inline EdgeGrid fine_edge_grid(std::size_t n, std::size_t nc, bool accepted) {
  if (!accepted) return {n, n, 0};                 // k = 1..n, the end waypoint included
  EdgeGrid plain{n, n - 1, 0};                     // the end waypoint is known valid
  if (nc < 2) return plain;                        // the checker checked no state inside
  const std::size_t m = nc * ((n + nc - 1) / nc);  // smallest multiple of nc >= n: spacing <=
  EdgeGrid aligned{m, m - 1, m / nc};              // the required one, nc states known valid
  return aligned.count() < plain.count() ? aligned : plain;
}

}  // namespace internal

// First edge (index i: the edge p[i] - p[i+1]) that is not valid when checked state by state at
// spacing <= `resolution` in the space metric: the states t = k/n, k = 1..n, n = ceil(length /
// resolution), the last one being p[i+1] itself; p[0] is checked first and an invalid p[0]
// reports edge 0. Returns path.size() when the path is valid (a single valid waypoint is a
// valid path). `scratch` holds at least nq doubles. Edges i with `known_valid(i)` are not
// checked (they passed this same check before: post-processing keeps edges of the raw path).
// With PathHistory::kCheckerAccepted only the states the checker has not seen are checked
// (above): the waypoints are skipped, and the grid may be a finer one (n rounded up to a
// multiple of the checker's own segment count) that contains the checker's states.
template <Space S, ValidityChecker C, class KnownValid = CheckEveryEdge>
std::size_t first_invalid_edge(const S& space, C& checker, const Path& path, double resolution,
                               ConfigSpan scratch, KnownValid&& known_valid = {},
                               PathHistory history = PathHistory::kUnchecked) {
  AGP_ASSERT(resolution > 0.0, "resolution must be positive, got " << resolution);
  if (path.empty()) return 0;
  const bool accepted = history == PathHistory::kCheckerAccepted;
  if (!accepted && !checker.is_valid(path[0])) return 0;
  const std::size_t nq = path.nq();
  constexpr std::size_t kBatch = 32;
  std::vector<double> batch;
  std::vector<std::uint8_t> ok;
  if constexpr (BatchValidityChecker<C>) {
    batch.resize(kBatch * nq);
    ok.resize(kBatch);
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (known_valid(i)) continue;
    const ConfigView a = path[i], b = path[i + 1];
    const double steps = std::ceil(space.distance(a, b) / resolution);
    if (!(steps < 1e9)) return i;  // non-finite or absurd edge: refuse rather than hang
    const std::size_t n = steps < 1.0 ? 1 : static_cast<std::size_t>(steps);
    std::size_t nc = 0;
    if constexpr (SegmentCountingChecker<C>) {
      if (accepted) nc = static_cast<std::size_t>(std::max(checker.motion_segments(a, b), 1));
    }
    const internal::EdgeGrid grid = internal::fine_edge_grid(n, nc, accepted);
    const auto state = [&](std::size_t k, ConfigSpan q) {
      if (k == grid.total) {
        std::copy(b.begin(), b.end(), q.begin());
      } else {
        space.interpolate(a, b, static_cast<double>(k) / static_cast<double>(grid.total), q);
      }
    };
    const auto skipped = [&](std::size_t k) { return grid.stride > 0 && k % grid.stride == 0; };
    if constexpr (BatchValidityChecker<C>) {
      std::size_t k = 1;
      while (k <= grid.last) {
        std::size_t m = 0;
        for (; m < kBatch && k <= grid.last; ++k) {
          if (skipped(k)) continue;
          state(k, ConfigSpan(batch.data() + m * nq, nq));
          ++m;
        }
        if (m == 0) break;
        checker.check_many(std::span<const double>(batch.data(), m * nq),
                           std::span<std::uint8_t>(ok.data(), m));
        for (std::size_t j = 0; j < m; ++j)
          if (ok[j] == 0) return i;
      }
    } else {
      for (std::size_t k = 1; k <= grid.last; ++k) {
        if (skipped(k)) continue;
        state(k, scratch);
        if (!checker.is_valid(ConfigView(scratch))) return i;
      }
    }
  }
  return path.size();
}

template <Space S, ValidityChecker C>
bool is_path_valid(const S& space, C& checker, const Path& path, double resolution) {
  std::vector<double> scratch(path.nq());
  return first_invalid_edge(space, checker, path, resolution, ConfigSpan(scratch)) == path.size();
}

}  // namespace agp
