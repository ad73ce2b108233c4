#pragma once
// The task database of the Attractor Guided Planner (Jiang 2007, thesis 2.3.1; Algorithm 1
// lines 1 and 4): solved tasks T = (c_init, c_goal, A, O) kept on disk in SQLite and answered
// from memory.
//
// TaskIndex: the in-memory retrieval structure (DBPICKTASK). Exact branch and bound over a
//   kd-tree. Every configuration is embedded in R^m so that Euclidean distances there never
//   exceed the space metric: a revolute or prismatic joint j maps to sqrt(w_j) * q_j (exact), a
//   continuous joint to sqrt(w_j) * (cos q_j, sin q_j) (chord 2 sin(d/2) <= d, d the wrapped
//   difference), a ball joint to 2 sqrt(w_j) * q (its unit quaternion, w >= 0; for the closer
//   of the two signs |qa - qb| = 2 sin(theta / 4), and 4 sin(theta / 4) <= theta, the geodesic
//   angle; every bound takes the smaller of the gaps of +q and -q). A task is the point
//   (e(c_init), e(c_goal)); a kd-tree node's box gives the lower bound
//   h1 * (|box gap of the init part| + |box gap of the goal part|) of the h1 terms of every task
//   under it, plus h2 times a lower bound of the obstacle term from per-node obstacle boxes,
//   and a node is skipped when that bound exceeds the best total found so far (initially the
//   similarity threshold). The tree is searched depth first, the child of smaller bound first.
//   Node bounds are computed from float copies of the boxes rounded outwards, slackened for
//   float rounding; leaves are scanned with a float copy of the embedding (slackened bound,
//   computed by a kernel built for the baseline and for AVX2, picked at run time, both giving
//   the same bounds) plus the larger of the leaf's obstacle bound and the task's own (from
//   float copies of its obstacles in both frames), survivors with the exact obstacle term
//   (init frame first) and metric. The answer is exactly the one of pick_example_linear
//   (task_comparison.hpp), whatever the search order, which the tests check. pick_any() is
//   the same search stopped at its first answer.
//
// TaskDatabase: SQLite persistence (one row per task), schema versioned with application_id
//   (kApplicationId, "AGP1") and user_version (kSchemaVersion), WAL journal, one transaction
//   per insert, refusing files that are not agp task databases, of another schema version, or
//   made for another model, group or obstacle-frame setting. All rows are loaded into a
//   TaskIndex at open; queries never touch the file. Schema: docs/agp.md.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/experience/task.hpp"
#include "agp/experience/task_comparison.hpp"
#include "agp/model/config_space.hpp"

namespace agp {

// What DBPICKTASK found.
struct ExampleMatch {
  std::ptrdiff_t index = -1;  // into TaskIndex::records(), -1: no example within max_distance
  std::int64_t id = 0;        // the example's row id
  // Its distance to the query (total = +inf when none).
  TaskDistance distance{0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  std::size_t scanned = 0;        // tasks whose lower bound was computed
  std::size_t evaluated = 0;      // tasks whose exact configuration distance was computed
  std::size_t visited_nodes = 0;  // wide kd-tree nodes and leaves opened
  bool found() const { return index >= 0; }
};

namespace task_index_detail {

// Relative slack on every lower bound of the search (see task_database.cpp).
inline constexpr double kBoundRelativeSlack = 1e-9;
// The leaf scan's unit: the tasks of a leaf are bounded this many at a time.
inline constexpr std::size_t kMaxLeafChunk = 64;

// What the leaf scan needs of a query (src/experience/task_leaf_scan.cpp).
struct LeafQuery {
  const float* z;  // the query's embedding as floats, 2m
  std::size_t plain, balls, m;
  // A task's configuration bound: h1 ((|g_init| + |g_goal|) one_minus_rslack - two_slack), the
  // gaps g in float, their roots and the rest in double.
  double h1, one_minus_rslack, two_slack;
  double obstacle_bound;  // of every task of the leaf
  double limit;           // a task passes unless (bound + obstacle_bound)(1 - rel. slack) > limit
  // For the tasks' own obstacle bounds (leaf_candidates' `obstacles`): the query's init-frame
  // obstacles as floats (xyz), their number, h2, the missing-obstacle cost, and the float
  // slacks of an obstacle bound (relative, and absolute per query obstacle; the relative one
  // holds for a frame of up to every query obstacle).
  const float* init_obstacles;
  std::size_t num_init;
  double h2, missing_cost, obstacle_rslack, obstacle_slack;
  // 1 / (h1 one_minus_rslack) when the caller has it (0: the scan divides, once per call).
  double inv_h1_rslack = 0.0;
  // The query's goal-frame obstacles, as init_obstacles (with LeafObstacles::goal_xyz).
  const float* goal_obstacles = nullptr;
  std::size_t num_goal = 0;
  // A task passing its configuration test is tested with its own obstacle bounds first in
  // float, 8 tasks at a time, against a threshold with margins (as reject_above), and only the
  // tasks that pass that get the double bounds and the double test. false: the double test
  // alone, for every task passing its configuration test (the tests compare the two: the same
  // tasks with the same bounds).
  bool own_float_test = true;
};
// A leaf block's obstacles in one frame, laid out as its embedding: axis k of slot s of task t
// at xyz[(kLeafObstacleSlots k + s) stride + t] (axis-major, as a node's boxes; unused slots
// +inf), and each task's number of obstacles there (beyond kLeafObstacleSlots the task gets no
// bound of its own in that frame). The init frame, and optionally the goal frame.
inline constexpr std::size_t kLeafObstacleSlots = 4;
struct LeafObstacles {
  const float* xyz;
  const std::uint8_t* count;
  const float* goal_xyz = nullptr;  // null: the init frame's bound alone
  const std::uint8_t* goal_count = nullptr;
};

// IEEE binary16 (half precision), the leaf blocks' storage: to_half rounds to nearest (ties to
// even; beyond the largest half, infinity), from_half is exact. Portable code: the leaf scan
// itself converts with F16C where it runs the AVX2 kernel, to the same values.
std::uint16_t to_half(float x);
float from_half(std::uint16_t h);
// The largest half <= x and the smallest half >= x (x not NaN): the wide nodes' boxes are
// stored rounded outwards, so that a half box contains its float one.
std::uint16_t to_half_down(float x);
std::uint16_t to_half_up(float x);

enum class LeafScanIsa : std::uint8_t { kBase, kAvx2 };  // ordered: each implies the last
// The tasks t < len of a leaf block (coordinate k of task t at block[k stride + t], binary16)
// that pass: writes their t and configuration bound, returns how many. Every ISA returns the
// same. The caller folds the halves' rounding into two_slack (TaskIndex::scan_leaf).
// With `obstacles` (may be null) a task that passes on its configuration bound and the leaf's
// obstacle bound is also tested with its own obstacle bound (the sum over its frames in
// `obstacles` of a float lower bound of h2 obstacle_term over that frame): it passes unless
// (bound + max(obstacle_bound, its own))(1 - rel. slack) > limit.
std::size_t leaf_candidates(LeafScanIsa isa, const LeafQuery& q, const std::uint16_t* block,
                            const LeafObstacles* obstacles, std::size_t stride, std::size_t len,
                            std::uint32_t* index, double* bound);
// The node scan: the children of a wide node, one per lane of kNodeLanes (TaskIndex::WideNode).
// `fields` holds the node's records in binary16 (boxes rounded outwards), field f of lane i at
// fields[f kNodeLanes + i]: the configuration boxes lo[2m], hi[2m], then per frame (init, goal)
// the obstacle boxes lo[3][4], hi[3][4] (axis-major, 4 boxes). Writes per lane the float sum of
// the roots of the two halves' squared gaps to the boxes (`root`), and per frame the float sum
// over the query's obstacles of the root of its smallest squared gap to the 4 boxes
// (`obstacle_root[frame]`).
inline constexpr std::size_t kNodeLanes = 8;
struct NodeQuery {
  const float* z;  // the query's embedding as floats, 2m
  std::size_t plain, balls, m;
  const float* obstacles;  // the query's obstacles as floats, xyz: init frame, then goal frame
  std::size_t num_obstacles[2];
};
void node_config_roots(LeafScanIsa isa, const NodeQuery& q, const std::uint16_t* fields,
                       float* root);
void node_obstacle_roots(LeafScanIsa isa, const NodeQuery& q, const std::uint16_t* fields,
                         float (*obstacle_root)[kNodeLanes]);
LeafScanIsa best_leaf_scan_isa();
bool leaf_scan_isa_available(LeafScanIsa isa);
const char* leaf_scan_isa_name(LeafScanIsa isa);

}  // namespace task_index_detail

class TaskIndex {
 public:
  // Tasks added since the last kd-tree build are scanned linearly; past this many the tree is
  // rebuilt (O(n log n)), so a query never scans more than this many unindexed tasks.
  static constexpr std::size_t kMaxUnindexed = 128;
  static constexpr std::size_t kLeafSize = 32;
  static constexpr int kMaxDepth = 61;  // a node this deep is a leaf

  explicit TaskIndex(const ConfigSpace& space);

  // Adds a task (validated against the space's nq). The tree is rebuilt when kMaxUnindexed
  // tasks are waiting, or at the next rebuild() call.
  void add(TaskRecord record);
  // Adds without ever rebuilding (bulk loading): call rebuild() after the last one.
  void add_unindexed(TaskRecord record);
  void reserve(std::size_t n);
  void rebuild();  // indexes every task now
  void clear();

  std::size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  const std::vector<TaskRecord>& records() const { return records_; }
  const TaskRecord& record(std::size_t i) const { return records_.at(i); }
  const ConfigSpace& space() const { return space_; }
  int embedding_dimension() const { return m_; }  // m, per configuration
  // The leaf scan's instruction set: the best the CPU has, unless set (tests compare them;
  // demands leaf_scan_isa_available()).
  task_index_detail::LeafScanIsa leaf_scan_isa() const { return leaf_isa_; }
  void set_leaf_scan_isa(task_index_detail::LeafScanIsa isa);

  // DBPICKTASK: the example with the smallest dist(T, T') <= settings.max_distance (ties: the
  // smaller id). Thread-safe against other const calls.
  ExampleMatch pick(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                    const TaskComparisonSettings& settings) const;
  // The up to k examples of smallest distance <= settings.max_distance, closest first, ties as
  // pick() (AgpPlanner's further examples): the i-th is what pick() answers with the first
  // i - 1 left out, found in one branch and bound pruned against the k-th best so far. Every
  // entry carries that search's statistics; `out` is resized (no example: empty).
  void pick_nearest(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                    const TaskComparisonSettings& settings, std::size_t k,
                    std::vector<ExampleMatch>& out) const;
  // Whether some example has dist(T, T') <= settings.max_distance: the first such task the
  // search meets (not the closest; not found: index -1, as pick()), with the search's
  // statistics. found() is pick()'s found(); AgpPlanner's first stage asks only that, and
  // under a wide threshold nearly every task qualifies, so the search stops at once where a
  // pick would go on to the closest.
  ExampleMatch pick_any(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                        const TaskComparisonSettings& settings) const;

 private:
  // The obstacle centres of the tasks under a node in one local frame, covered by up to
  // kBoxesPerFrame boxes: one per obstacle name (obstacles keep their names from task to task
  // in a scenario, so each box stays tight), names beyond that share the last box.
  static constexpr int kBoxesPerFrame = 4;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  struct ObstacleBoxes {
    // Axis-major (lo[axis][box]); unused boxes are empty (lo = +inf, hi = -inf).
    double lo[3][kBoxesPerFrame] = {
        {kInf, kInf, kInf, kInf}, {kInf, kInf, kInf, kInf}, {kInf, kInf, kInf, kInf}};
    double hi[3][kBoxesPerFrame] = {
        {-kInf, -kInf, -kInf, -kInf}, {-kInf, -kInf, -kInf, -kInf}, {-kInf, -kInf, -kInf, -kInf}};
    std::uint64_t name[kBoxesPerFrame];
    int count = 0;
    bool any_empty = false;     // some task has no obstacle in this frame
    bool any_nonempty = false;  // some task has at least one
  };
  struct Node {
    std::uint32_t begin = 0, end = 0;  // range of slots in tree_
    // Children (inner nodes): left, and right = left + 1 (siblings are adjacent, so the two
    // boxes an expansion reads are one run of memory); -1 for a leaf.
    std::int32_t left = -1;
    // Per frame (init, goal): bit 0 some task has no obstacle there, bit 1 some task has one.
    std::uint8_t obstacle_flags[2] = {0, 0};
  };
  // A node's bounding records, as floats rounded outwards (lo down, hi up) so that float
  // bounds never exceed the double ones: its configuration box lo[2m], hi[2m] (node_box_f_),
  // and per frame its obstacle boxes lo[3][kBoxesPerFrame], hi[3][...] (node_obstacle_f_).
  static constexpr std::size_t kObstacleFloats = 2 * 3 * kBoxesPerFrame;  // per frame
  // The search runs on a tree of kWide-ary nodes collapsed from the binary kd-tree (the
  // binary nodes three levels down, or leaves met earlier, become the children of one wide
  // node): the bounds of a node's children are one pass over lanes (a child per float lane),
  // instead of a dependent chain of cache misses and scalar bounds per binary node. The binary
  // tree (nodes_, node_box_f_, node_obstacle_f_) exists only while building.
  static constexpr std::size_t kWide = task_index_detail::kNodeLanes;
  struct WideNode {
    // Per lane: a wide node's index, kLeafChild (slots [begin, end) of tree_) or kNoChild.
    std::int32_t child[kWide];
    std::uint32_t begin[kWide], end[kWide];
    std::uint8_t obstacle_flags[2][kWide];  // as Node::obstacle_flags, per lane
  };
  static constexpr std::int32_t kLeafChild = -1, kNoChild = -2;
  // Values of one lane's records in wide_h_: the binary record's fields, each field's 8 lanes
  // adjacent (field f of lane i at f kWide + i; unused lanes: empty boxes).
  std::size_t wide_fields() const { return 4 * static_cast<std::size_t>(m_) + 2 * kObstacleFloats; }
  // Flat copies of tasks in the order they are scanned (leaf order for the tree), so that a
  // leaf is one contiguous run of memory.
  struct Slots {
    std::vector<std::uint32_t> task;            // record index of each slot
    std::vector<double> point;                  // 2m per slot: (e(c_init), e(c_goal))
    std::vector<double> config;                 // 2nq per slot: c_init then c_goal
    std::vector<std::uint32_t> obstacle_begin;  // 2 per slot, plus one: init, goal, next
    std::vector<double> obstacle_xyz;           // 3 per obstacle
    std::size_t size() const { return task.size(); }
    void clear();
  };
  struct Query;
  struct Nearest;
  // The search of pick() and pick_nearest(): up to k answers into out[0, k), returns how many.
  // With `any`, it stops at the first answer (pick_any()).
  std::size_t search(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                     const TaskComparisonSettings& settings, std::size_t k, ExampleMatch* out,
                     bool any = false) const;
  // Empties the tree, the tail and their derived data (not the records).
  void reset_index();
  void embed(ConfigView q, double* out) const;
  void append_slot(Slots& slots, std::uint32_t task, const double* point) const;
  // Fills node `id` (allocated by its parent) and builds its subtree.
  void build_node(int id, std::vector<std::uint32_t>& order, const std::vector<double>& points,
                  const std::vector<double>& features, std::uint32_t begin, std::uint32_t end,
                  int depth);
  // The wide node over the binary node `node`'s descendants; returns its index.
  std::int32_t collapse(int node);
  // Lower bounds of the configuration part of dist(T, T') over the tasks under each lane of
  // wide node `w` (config[lane]); of the obstacle part (obstacle[lane], weighted by h2).
  void wide_config_bounds(std::size_t w, const Query& q, double* config) const;
  void wide_obstacle_bounds(std::size_t w, const Query& q, double* obstacle) const;
  // One task; `config_bound` is a lower bound of its configuration part already known (NaN:
  // computed here from the double embedding).
  void scan(const Slots& slots, std::size_t slot, const Query& q, Nearest& best,
            double config_bound) const;
  // A leaf's tasks; `obstacle_bound` is a lower bound of the obstacle part of every one.
  void scan_leaf(std::uint32_t begin, std::uint32_t end, double obstacle_bound, const Query& q,
                 Nearest& best) const;

  ConfigSpace space_;
  int nq_ = 0;
  int m_ = 0;      // embedding dimension of one configuration: plain_ + 4 balls_
  int plain_ = 0;  // coordinates of the real joints (first)
  int balls_ = 0;  // quaternion blocks of the ball joints (after them)
  std::vector<TaskRecord> records_;
  Slots tree_;  // tasks [0, indexed_) in kd-tree leaf order
  // The embeddings of tree_ as floats, one block per leaf, coordinate-major in it (see
  // rebuild()), so a leaf's lower bounds are computed a coordinate at a time over its tasks
  // (vectorised) from one run of memory; a task passing this slackened float bound is
  // re-checked by scan().
  // The embeddings in leaf blocks, binary16 of coordinate / leaf_scale_ (a power of two that
  // keeps them below 2^14); half_slack_ bounds the distance, in those units, between a half of
  // an embedding (m coordinates) and its rounding.
  std::vector<std::uint16_t> point_h_;
  double leaf_scale_ = 1.0;
  double half_slack_ = 0.0;
  double max_abs_ = 0.0;  // largest |coordinate| of the indexed embeddings
  // The tasks' obstacles per leaf block and frame (task_index_detail::LeafObstacles; [0] init,
  // [1] goal): floats at 3 kLeafObstacleSlots per slot, counts per slot.
  std::vector<float> leaf_obstacle_f_[2];
  std::vector<std::uint8_t> leaf_obstacle_count_[2];
  Slots tail_;                          // tasks [indexed_, size()) in insertion order
  std::vector<Node> nodes_;             // the binary tree, while building
  std::vector<float> node_box_f_;       // 4m per node, while building
  std::vector<float> node_obstacle_f_;  // 2 kObstacleFloats per node, while building
  std::vector<WideNode> wide_;          // the search's tree; wide_[0] is the root
  std::vector<std::uint16_t> wide_h_;   // kWide wide_fields() per wide node, binary16
  double max_obstacle_abs_ = 0.0;       // largest |coordinate| of the obstacle boxes
  std::size_t indexed_ = 0;
  task_index_detail::LeafScanIsa leaf_isa_ = task_index_detail::best_leaf_scan_isa();
};

struct TaskDatabaseOptions {
  // The local frames of the stored obstacles. Recorded at creation; opening a database with
  // other frame settings is refused (its stored obstacles were selected and expressed with
  // those settings and would not compare with new ones).
  ObstacleFrameSettings frames;
  bool read_only = false;
  bool create_if_missing = true;
  // synchronous=FULL (a committed insert survives power loss) rather than NORMAL (WAL stays
  // consistent, the last commits may be lost on power loss, inserts cost no fsync).
  bool durable = true;
  // How long to wait for another process's write lock before failing an insert or open.
  int busy_timeout_ms = 2000;
  // Write-behind: insert() indexes the task at once and hands the row to a writer thread,
  // which commits it in its own transaction as usual; the caller never waits for SQLite or
  // the disk (a commit costs ~0.1 ms of mostly kernel time on the benchmark machine, as much
  // as an easy query). The database is then locked for this connection alone (SQLite
  // locking_mode EXCLUSIVE: ids are assigned here, other processes can neither write nor
  // read it while it is open). flush() waits for the writer; the destructor flushes. A write
  // that fails is reported by the next insert() and by flush(), and every later insert() is
  // refused: the index then holds tasks the file does not.
  bool write_behind = false;
  void validate() const;
};

// Default database file, in the working folder (`agp --db PATH` overrides it).
inline constexpr const char* kDefaultTaskDatabasePath = "agp_tasks.db";

class TaskDatabase {
 public:
  static constexpr std::int32_t kApplicationId = 0x41475031;  // "AGP1"
  static constexpr int kSchemaVersion = 3;  // 2: obstacle_max_per_frame in meta; 3: every row
                                            // carries model_signature and group_name

  // Opens the database at `path` ("" or ":memory:" for a transient in-memory one), creating it
  // when missing (unless options say otherwise), for the model and group of `signature`, whose
  // configuration space is `space`. Throws agp::Error naming the file when it cannot be opened,
  // is not an agp task database, has another schema version, or was made for another model,
  // group or frame setting; a corrupt row names its id.
  TaskDatabase(const std::string& path, const ConfigSpace& space, const ModelSignature& signature,
               const TaskDatabaseOptions& options = {});
  ~TaskDatabase();
  TaskDatabase(TaskDatabase&&) noexcept;
  TaskDatabase& operator=(TaskDatabase&&) noexcept;
  TaskDatabase(const TaskDatabase&) = delete;
  TaskDatabase& operator=(const TaskDatabase&) = delete;

  // DBINSERTTASK: writes the task in its own transaction, then adds it to the index. Returns
  // its id (also set, with created_at, in the indexed copy). On failure nothing is written,
  // the index is unchanged and agp::Error names the file and the reason.
  // With write_behind the row is queued instead (see TaskDatabaseOptions) and a failure of an
  // earlier queued write is thrown here.
  std::int64_t insert(TaskRecord record);

  // Waits until every queued row is committed; throws the first write error, if any. Without
  // write_behind there is never anything to wait for.
  void flush();
  // Time the writer thread spent encoding and committing rows (0 without write_behind): the
  // cost that write-behind takes off the caller.
  double background_write_s() const;

  ExampleMatch pick(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                    const TaskComparisonSettings& settings) const {
    return index_.pick(c_init, c_goal, obstacles, settings);
  }
  void pick_nearest(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                    const TaskComparisonSettings& settings, std::size_t k,
                    std::vector<ExampleMatch>& out) const {
    index_.pick_nearest(c_init, c_goal, obstacles, settings, k, out);
  }
  ExampleMatch pick_any(ConfigView c_init, ConfigView c_goal, const LocalObstacles& obstacles,
                        const TaskComparisonSettings& settings) const {
    return index_.pick_any(c_init, c_goal, obstacles, settings);
  }

  const TaskIndex& index() const { return index_; }
  std::size_t size() const { return index_.size(); }
  const std::string& path() const { return path_; }
  const ModelSignature& signature() const { return signature_; }
  const ObstacleFrameSettings& frames() const { return options_.frames; }
  bool writable() const { return !options_.read_only; }

 private:
  struct Sqlite;
  std::unique_ptr<Sqlite> db_;
  std::string path_;
  ModelSignature signature_;
  TaskDatabaseOptions options_;
  TaskIndex index_;
  std::int64_t next_id_ = 1;  // write_behind: the id of the next task
};

}  // namespace agp
