// Task database (thesis 2.3.1, issue item 4): the in-memory index answers exactly what the
// linear scan of task_comparison answers; SQLite round trip, schema identity and refusals,
// failed inserts that leave the file intact.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/experience/task_database.hpp"
#include "experience_test_util.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define AGP_TEST_F16C 1
#endif

namespace agp {
namespace {

namespace fs = std::filesystem;
using test::make_arm;
using test::make_arm_group;
using test::random_task;

// A fresh folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("agp_experience_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Raw SQLite access for the tests that tamper with a file.
void raw_exec(const std::string& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

std::string raw_query(const std::string& file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK);
  std::string out;
  if (sqlite3_step(st) == SQLITE_ROW) {
    const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    out = t ? t : "";
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

struct ArmFixture : ::testing::Test {
  Model model = make_arm();
  Group group = make_arm_group(model);
  ConfigSpace space{model, group};
  ModelSignature signature = model_signature(model, group);

  // The database holds exactly `written`, in order, every field bit for bit.
  static void expect_stored(const std::vector<TaskRecord>& written, const TaskDatabase& db) {
    ASSERT_EQ(db.size(), written.size());
    for (std::size_t i = 0; i < written.size(); ++i) {
      const TaskRecord& a = written[i];
      const TaskRecord& b = db.index().record(i);
      EXPECT_EQ(a.id, b.id) << i;
      EXPECT_EQ(a.c_init, b.c_init) << i;  // exact
      EXPECT_EQ(a.c_goal, b.c_goal) << i;
      EXPECT_EQ(a.attractors, b.attractors) << i;
      EXPECT_EQ(a.obstacles, b.obstacles) << i;
      EXPECT_EQ(a.scenario, b.scenario) << i;
      EXPECT_EQ(a.source, b.source) << i;
      EXPECT_EQ(a.example_id, b.example_id) << i;
      EXPECT_EQ(a.validation_insertions, b.validation_insertions) << i;
      EXPECT_EQ(a.created_at, b.created_at) << i;
    }
  }

  // A database of three tasks whose next inserts SQLite aborts mid-transaction (a trigger).
  void three_tasks_then_failing_inserts(const std::string& file, Rng& rng) const {
    {
      TaskDatabase db(file, space, signature);
      for (int i = 0; i < 3; ++i) db.insert(random_task(rng, 2, 2));
    }
    raw_exec(file,
             "CREATE TRIGGER fail_insert BEFORE INSERT ON tasks BEGIN SELECT RAISE(ABORT, "
             "'disk full (injected)'); END;");
  }
};

// ---------------------------------------------------------------------------- embedding

using TaskIndexTest = ArmFixture;

const LocalObstacles kNoObstacles;

TEST_F(TaskIndexTest, AnswersExactlyAsTheLinearScan) {
  // Clustered tasks (as a scenario makes them: a few start regions, goals around shelves) plus
  // uniform ones; queries near clusters and uniform; several thresholds and weights.
  Rng rng(42);
  std::vector<VecX> centres;
  for (int c = 0; c < 6; ++c) centres.push_back(test::random_arm_config(rng));
  std::vector<TaskRecord> tasks;
  TaskIndex index(space);
  for (int i = 0; i < 3000; ++i) {
    TaskRecord r = random_task(rng, 2, 3);
    if (i % 5 != 0) {
      r.c_init = test::perturbed_arm_config(rng, centres[rng.uniform_index(3)], 0.15);
      r.c_goal = test::perturbed_arm_config(rng, centres[3 + rng.uniform_index(3)], 0.15);
    }
    r.id = i + 1;
    tasks.push_back(r);
    index.add(r);
  }
  index.rebuild();
  std::vector<TaskComparisonSettings> settings(3);
  settings[1].max_distance = std::numeric_limits<double>::infinity();
  settings[2].h1 = 2.0;
  settings[2].h2 = 0.5;
  settings[2].max_distance = 1.0;
  std::size_t evaluated = 0, queries = 0, found = 0;
  for (int q = 0; q < 300; ++q) {
    VecX ci = test::random_arm_config(rng), cg = test::random_arm_config(rng);
    if (q % 3 != 0) {
      ci = test::perturbed_arm_config(rng, centres[rng.uniform_index(3)], 0.2);
      cg = test::perturbed_arm_config(rng, centres[3 + rng.uniform_index(3)], 0.2);
    }
    const LocalObstacles obs = test::random_obstacles(rng, 3);
    const ConfigView i(ci.data(), 6), g(cg.data(), 6);
    for (const TaskComparisonSettings& s : settings) {
      double best = 0;
      const std::ptrdiff_t linear = pick_example_linear(space, i, g, obs, tasks, s, &best);
      const ExampleMatch m = index.pick(i, g, obs, s);
      ASSERT_EQ(m.index, linear) << "query " << q;
      if (linear >= 0) {
        EXPECT_EQ(m.distance.total, best);
        EXPECT_EQ(m.id, tasks[static_cast<std::size_t>(linear)].id);
        ++found;
      } else {
        EXPECT_TRUE(std::isinf(m.distance.total));
      }
      // Without query obstacles the pick is a lower bound (AgpPlanner's first stage): no
      // example then means no example with them.
      const ExampleMatch bound = index.pick(i, g, LocalObstacles{}, s);
      if (m.found()) {
        EXPECT_TRUE(bound.found()) << "query " << q;
        EXPECT_LE(bound.distance.total, m.distance.total) << "query " << q;
      }
      // pick_any (that first stage): found exactly when pick finds, some task within the
      // threshold at its true distance, no closer than pick's; it stops early, never later.
      for (const LocalObstacles* o : {&obs, &kNoObstacles}) {
        const ExampleMatch closest = o == &obs ? m : bound;
        const ExampleMatch some = index.pick_any(i, g, *o, s);
        ASSERT_EQ(some.found(), closest.found()) << "query " << q;
        EXPECT_LE(some.scanned, closest.scanned) << "query " << q;
        if (!some.found()) continue;
        const TaskRecord& t = tasks[static_cast<std::size_t>(some.index)];
        EXPECT_EQ(some.id, t.id);
        EXPECT_EQ(some.distance.total, task_distance(space, i, g, *o, t, s).total) << "query " << q;
        EXPECT_LE(some.distance.total, s.max_distance) << "query " << q;
        EXPECT_GE(some.distance.total, closest.distance.total) << "query " << q;
      }
      // The k closest in one search are the successive linear picks, each leaving out the
      // answers before it (AgpPlanner's further examples).
      if (m.found() && q % 10 == 0) {
        std::vector<ExampleMatch> nearest;
        index.pick_nearest(i, g, obs, s, 4, nearest);
        std::vector<TaskRecord> rest = tasks;
        std::size_t k = 0;
        for (; k < 4; ++k) {
          double d = 0;
          const std::ptrdiff_t next = pick_example_linear(space, i, g, obs, rest, s, &d);
          if (next < 0) break;
          ASSERT_LT(k, nearest.size()) << "query " << q;
          EXPECT_EQ(nearest[k].id, rest[static_cast<std::size_t>(next)].id) << "query " << q;
          EXPECT_EQ(nearest[k].distance.total, d) << "query " << q;
          EXPECT_EQ(tasks[static_cast<std::size_t>(nearest[k].index)].id, nearest[k].id);
          rest.erase(rest.begin() + next);
        }
        EXPECT_EQ(nearest.size(), k) << "query " << q;
        ASSERT_FALSE(nearest.empty());
        EXPECT_EQ(nearest[0].index, m.index);
      }
      evaluated += m.evaluated;
      ++queries;
    }
  }
  EXPECT_GT(found, queries / 3);
  // The bounds prune: on average far fewer exact distances than tasks.
  EXPECT_LT(evaluated / queries, tasks.size() / 5) << "mean evaluated " << evaluated / queries;
}

// The CPU's F16C conversions, where it has them (the second computation of the test below).
#ifdef AGP_TEST_F16C
__attribute__((target("f16c"))) float f16c_to_float(std::uint16_t h) {
  return _cvtsh_ss(h);
}
__attribute__((target("f16c"))) std::uint16_t f16c_to_half(float x) {
  return _cvtss_sh(x, _MM_FROUND_TO_NEAREST_INT);
}
bool have_f16c() {
  return __builtin_cpu_supports("f16c");
}
#else
float f16c_to_float(std::uint16_t) {
  return 0.0f;
}
std::uint16_t f16c_to_half(float) {
  return 0;
}
bool have_f16c() {
  return false;
}
#endif

TEST(HalfPrecision, ConversionsAgreeWithTheHardwareAndBoundTheRounding) {
  // The leaf blocks' binary16 (task_index_detail::to_half / from_half), against the CPU's F16C
  // instructions where it has them, and on their own: every half round-trips, and rounding a
  // float moves it by at most half a half's ulp (2^-11 relative, 2^-25 below 2^-14).
  using task_index_detail::from_half;
  using task_index_detail::to_half;
  const bool hw = have_f16c();
  for (std::uint32_t h = 0; h <= 0xffff; ++h) {
    const auto b = static_cast<std::uint16_t>(h);
    const float x = from_half(b);
    if (std::isnan(x)) {
      EXPECT_EQ(b & 0x7c00, 0x7c00) << std::hex << h;
      continue;
    }
    EXPECT_EQ(to_half(x), b) << std::hex << h;  // exact, so it comes back
    if (hw) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(x), std::bit_cast<std::uint32_t>(f16c_to_float(b)))
          << std::hex << h;
    }
  }
  Rng rng(23);
  std::size_t compared = 0;
  for (int i = 0; i < 200000; ++i) {
    // Magnitudes from 2^-30 to 2^17 (subnormal halves, normal ones, past the largest), the
    // midpoints between halves (ties) and their neighbours.
    float x = static_cast<float>(
        std::ldexp(rng.uniform(1.0, 2.0), static_cast<int>(rng.uniform_index(48)) - 30));
    if (i % 3 == 0) {
      const float lo = from_half(to_half(x));
      const float hi = from_half(static_cast<std::uint16_t>(to_half(lo) + 1));
      x = std::isfinite(hi) ? lo + (hi - lo) / 2 : lo;  // a tie, exact in float
      if (i % 2 == 0) x = std::nextafter(x, 1e30f);
    }
    if (i % 5 == 0) x = -x;
    const float r = from_half(to_half(x));
    if (std::abs(x) < 65504.0f) {
      EXPECT_LE(std::abs(r - x), std::abs(x) * 0x1p-11f + 0x1p-25f) << x;
    }
    if (hw) {
      EXPECT_EQ(to_half(x), f16c_to_half(x)) << x;
      ++compared;
    }
  }
  for (const float x : {0.0f, -0.0f, 65504.0f, 65519.99f, 65520.0f, 1e6f, 0x1p-14f, 0x1p-24f,
                        0x1p-25f, 0x1.8p-25f, 0x1p-26f}) {
    if (hw) {
      EXPECT_EQ(to_half(x), f16c_to_half(x)) << x;
    }
  }
  // Rounded down and up (the wide nodes' boxes): the halves on either side of x, equal when x is
  // one.
  Rng rng2(31);
  for (int i = 0; i < 100000; ++i) {
    float x = static_cast<float>(
        std::ldexp(rng2.uniform(1.0, 2.0), static_cast<int>(rng2.uniform_index(48)) - 30));
    if (i % 2 == 0) x = -x;
    if (i % 7 == 0) x = from_half(to_half(x));  // representable
    if (i % 101 == 0) x = 0.0f;
    const std::uint16_t lo = task_index_detail::to_half_down(x);
    const std::uint16_t hi = task_index_detail::to_half_up(x);
    ASSERT_LE(from_half(lo), x) << x;
    ASSERT_GE(from_half(hi), x) << x;
    if (from_half(lo) == x) {
      EXPECT_EQ(from_half(hi), x) << x;
    } else {
      // Adjacent: no half strictly between them.
      EXPECT_EQ(task_index_detail::to_half_down(std::nextafter(from_half(hi), -1e30f)), lo) << x;
    }
  }
  EXPECT_EQ(task_index_detail::to_half_down(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(task_index_detail::to_half_up(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(task_index_detail::to_half_up(1e6f), 0x7c00);
  EXPECT_EQ(task_index_detail::to_half_down(1e6f), 0x7bff);  // 65504
  EXPECT_EQ(task_index_detail::to_half_down(1e-30f), 0x0000);
  EXPECT_EQ(task_index_detail::to_half_up(1e-30f), 0x0001);
  EXPECT_EQ(task_index_detail::to_half_down(-1e-30f), 0x8001);
  EXPECT_EQ(to_half(1e6f), 0x7c00);  // past the largest half: infinity
  EXPECT_EQ(to_half(0x1p-14f), 0x0400);
  if (hw) {
    EXPECT_EQ(compared, 200000u);
  }
}

// `n` random tasks (ids 1..n) into `tasks` and, unindexed, into `index`, then one rebuild.
void add_random_tasks(Rng& rng, int n, TaskIndex& index, std::vector<TaskRecord>& tasks) {
  for (int i = 0; i < n; ++i) {
    tasks.push_back(random_task(rng, 1, 3));
    tasks.back().id = i + 1;
    index.add_unindexed(tasks.back());
  }
  index.rebuild();
}

// `queries` random picks answer as the linear scan over `tasks` (index and distance); adds the
// tasks each scanned to `scanned`.
void expect_picks_as_linear(const ConfigSpace& space, const TaskIndex& index,
                            const std::vector<TaskRecord>& tasks, const TaskComparisonSettings& s,
                            Rng& rng, int queries, const std::string& what,
                            std::size_t* scanned = nullptr) {
  for (int q = 0; q < queries; ++q) {
    const VecX ci = test::random_arm_config(rng), cg = test::random_arm_config(rng);
    const LocalObstacles obs = test::random_obstacles(rng, 2);
    const ConfigView a(ci.data(), 6), b(cg.data(), 6);
    double best = 0;
    const std::ptrdiff_t linear = pick_example_linear(space, a, b, obs, tasks, s, &best);
    const ExampleMatch m = index.pick(a, b, obs, s);
    ASSERT_EQ(m.index, linear) << what << ", query " << q;
    EXPECT_EQ(m.distance.total, best) << what << ", query " << q;
    if (scanned != nullptr) *scanned += m.scanned;
  }
}

// A leaf block of 2m rows of `stride` binary16 values and a query embedding, uniform in [-r, r].
void random_leaf(Rng& rng, std::size_t m, std::size_t stride, double r,
                 std::vector<std::uint16_t>& block, std::vector<float>& z) {
  block.resize(2 * m * stride);
  z.resize(2 * m);
  for (std::uint16_t& x : block)
    x = task_index_detail::to_half(static_cast<float>(rng.uniform(-r, r)));
  for (float& x : z) x = static_cast<float>(rng.uniform(-r, r));
}

// The tasks' own obstacles of a leaf block of `len` tasks, per frame, as the leaf scan reads
// them (task_index_detail::LeafObstacles): each task 0 to 5 obstacles (5: more than the slots,
// no bound of its own), coordinates uniform in [-r, r]; task_xyz gets every task's obstacles
// in double (all of them), for an exact reference.
void random_leaf_obstacles(Rng& rng, std::size_t len, double r, std::vector<float> (&xyz)[2],
                           std::vector<std::uint8_t> (&count)[2],
                           std::vector<std::vector<double>> (&task_xyz)[2]) {
  using task_index_detail::kLeafObstacleSlots;
  for (int frame = 0; frame < 2; ++frame) {
    task_xyz[frame].assign(len, {});
    xyz[frame].assign(3 * kLeafObstacleSlots * len, std::numeric_limits<float>::infinity());
    count[frame].resize(len);
    for (std::size_t t = 0; t < len; ++t) {
      count[frame][t] = static_cast<std::uint8_t>(rng.uniform_index(6));
      for (std::size_t o = 0; o < count[frame][t]; ++o)
        for (std::size_t k = 0; k < 3; ++k) {
          const double x = rng.uniform(-r, r);
          task_xyz[frame][t].push_back(x);
          if (count[frame][t] <= kLeafObstacleSlots)
            xyz[frame][(k * kLeafObstacleSlots + o) * len + t] = static_cast<float>(x);
        }
    }
  }
}

TEST_F(TaskIndexTest, LeafScanIsSameOnEveryInstructionSet) {
  using task_index_detail::LeafScanIsa;
  // The kernel alone: random blocks (2 plain coordinates and a ball per half), every length.
  Rng rng(5);
  const std::size_t plain = 2, balls = 1, m = plain + 4 * balls, stride = 70;
  std::vector<std::uint16_t> block;
  std::vector<float> z;
  random_leaf(rng, m, stride, 2.0, block, z);
  task_index_detail::LeafQuery lq{z.data(), plain,   balls, m,   1.5, 1.0 - 1e-6, 1e-7, 0.25,
                                  0.0,      nullptr, 0,     0.0, 0.0, 0.0,        0.0};
  lq.limit = 10.0;  // about half pass
  std::size_t passed = 0, bounded = 0;
  for (std::size_t len = 1; len <= task_index_detail::kMaxLeafChunk; ++len) {
    std::uint32_t index_base[64], index_other[64];
    double bound_base[64], bound_other[64];
    const std::size_t n_base = task_index_detail::leaf_candidates(
        LeafScanIsa::kBase, lq, block.data(), nullptr, stride, len, index_base, bound_base);
    passed += n_base;
    bounded += len;
    for (LeafScanIsa isa : {LeafScanIsa::kAvx2}) {
      if (!task_index_detail::leaf_scan_isa_available(isa)) continue;
      const std::size_t n = task_index_detail::leaf_candidates(
          isa, lq, block.data(), nullptr, stride, len, index_other, bound_other);
      ASSERT_EQ(n, n_base) << "len " << len;
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(index_other[i], index_base[i]);
        EXPECT_EQ(bound_other[i], bound_base[i]);  // bit for bit
      }
    }
  }
  EXPECT_GT(passed, bounded / 10);  // some pass, some do not
  EXPECT_LT(passed, bounded * 9 / 10);
  // Whole searches forced onto each: the same answers and the same counters.
  std::vector<TaskRecord> tasks;
  TaskIndex index(space);
  add_random_tasks(rng, 2000, index, tasks);
  TaskComparisonSettings s;
  s.max_distance = 4.0;
  for (int q = 0; q < 50; ++q) {
    const VecX ci = test::random_arm_config(rng), cg = test::random_arm_config(rng);
    const LocalObstacles obs = test::random_obstacles(rng, 2);
    const ConfigView a(ci.data(), 6), b(cg.data(), 6);
    index.set_leaf_scan_isa(LeafScanIsa::kBase);
    const ExampleMatch base = index.pick(a, b, obs, s);
    ASSERT_EQ(base.index, pick_example_linear(space, a, b, obs, tasks, s)) << "query " << q;
    for (LeafScanIsa isa : {LeafScanIsa::kAvx2}) {
      if (!task_index_detail::leaf_scan_isa_available(isa)) {
        EXPECT_THROW(index.set_leaf_scan_isa(isa), Error);
        continue;
      }
      index.set_leaf_scan_isa(isa);
      const ExampleMatch other = index.pick(a, b, obs, s);
      EXPECT_EQ(other.index, base.index) << "query " << q;
      EXPECT_EQ(other.distance.total, base.distance.total);
      EXPECT_EQ(other.scanned, base.scanned);
      EXPECT_EQ(other.evaluated, base.evaluated);
      EXPECT_EQ(other.visited_nodes, base.visited_nodes);
    }
  }
}

TEST_F(TaskIndexTest, LeafScanKeepsEveryTaskTheExactTestKeeps) {
  // The leaf scan rejects most tasks on a float threshold with margins (reject_above) before
  // the exact double test. Reference: the same kernel with an infinite limit, which disables
  // the float threshold and returns every task with its exact bound b. With the limit placed
  // exactly at a task's (b + obstacle bound)(1 - slack) the task must pass, one ulp below it
  // it must not, and every other task passes iff the exact test says so, with the same bound.
  // In the second round the odd tasks' ball blocks equal the query's (a ball gap of exactly 0):
  // their whole distance is in the plain coordinates, which the scan tests first, alone.
  using task_index_detail::LeafScanIsa;
  Rng rng(11);
  const std::size_t plain = 3, balls = 1, m = plain + 4 * balls, stride = 64;
  std::vector<std::uint16_t> block;
  std::vector<float> z;
  std::size_t checked = 0;
  for (const double scale : {1.0, 1e-3, 1e4, 1.0}) {
    random_leaf(rng, m, stride, 2.0 * scale, block, z);
    if (checked > 0 && scale == 1.0)  // the last round
      for (std::size_t half = 0; half < 2; ++half)
        for (std::size_t k = half * m + plain; k < (half + 1) * m; ++k) {
          z[k] = task_index_detail::from_half(task_index_detail::to_half(z[k]));
          for (std::size_t t = 1; t < stride; t += 2)
            block[k * stride + t] = task_index_detail::to_half(z[k]);
        }
    for (const double obstacle_bound : {0.0, 0.7 * scale}) {
      task_index_detail::LeafQuery lq{
          z.data(), plain,   balls, m,   1.5, 1.0 - 1e-6, 1e-7 * scale, obstacle_bound,
          0.0,      nullptr, 0,     0.0, 0.0, 0.0,        0.0};
      for (std::size_t len : {std::size_t{5}, std::size_t{8}, std::size_t{29}, std::size_t{64}}) {
        for (LeafScanIsa isa : {LeafScanIsa::kBase, LeafScanIsa::kAvx2}) {
          if (!task_index_detail::leaf_scan_isa_available(isa)) continue;
          std::uint32_t all_index[64], index[64];
          double all_bound[64], bound[64];
          lq.limit = std::numeric_limits<double>::infinity();
          ASSERT_EQ(task_index_detail::leaf_candidates(isa, lq, block.data(), nullptr, stride, len,
                                                       all_index, all_bound),
                    len);
          for (std::size_t pick = 0; pick < len; pick += 3) {
            const double at =
                (all_bound[pick] + obstacle_bound) * (1.0 - task_index_detail::kBoundRelativeSlack);
            for (const double limit : {at, std::nextafter(at, -1e300)}) {
              lq.limit = limit;
              const std::size_t n = task_index_detail::leaf_candidates(
                  isa, lq, block.data(), nullptr, stride, len, index, bound);
              std::size_t j = 0;
              for (std::size_t t = 0; t < len; ++t) {
                const bool keeps = !((all_bound[t] + obstacle_bound) *
                                         (1.0 - task_index_detail::kBoundRelativeSlack) >
                                     limit);
                if (t == pick) {
                  EXPECT_EQ(keeps, limit == at);
                }
                if (!keeps) continue;
                ASSERT_LT(j, n) << "task " << t << " dropped, len " << len << " scale " << scale;
                EXPECT_EQ(index[j], t);
                EXPECT_EQ(bound[j], all_bound[t]);
                ++j;
                ++checked;
              }
              EXPECT_EQ(j, n);
            }
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST_F(TaskIndexTest, LeafScanOwnObstacleBoundsNeverDropWhatTheExactTestKeeps) {
  // With the tasks' obstacles, the leaf scan also tests each task's own float bound of h2
  // obstacle_term over its frames (the init frame, or both). Reference, in double: a task whose
  // (b + max(leaf bound, h2 (sum over those frames of obstacle_term_flat))) (1 - slack) <= limit
  // must be kept (b: its configuration bound from a scan with an infinite limit); every task
  // kept passes the configuration test alone; the own bounds do reject some tasks, and with
  // the goal frame's some that the init frame's alone keeps at the same limit.
  using task_index_detail::LeafScanIsa;
  Rng rng(17);
  const std::size_t plain = 3, balls = 1, m = plain + 4 * balls, len = 64;
  std::vector<std::uint16_t> block;
  std::vector<float> z;
  random_leaf(rng, m, len, 1.0, block, z);
  // Each task, per frame: 0 to 5 obstacles.
  std::vector<std::vector<double>> task_xyz[2];
  std::vector<float> xyz[2];
  std::vector<std::uint8_t> count[2];
  random_leaf_obstacles(rng, len, 0.5, xyz, count, task_xyz);
  // The query: 3 obstacles in the init frame, 2 in the goal frame.
  std::vector<double> query_xyz;
  std::vector<float> query_f;
  for (int i = 0; i < 15; ++i) {
    query_xyz.push_back(rng.uniform(-0.5, 0.5));
    query_f.push_back(static_cast<float>(query_xyz.back()));
  }
  const std::size_t num_init = 3, num_goal = 2;
  const double h2 = 4.0, missing = 0.5, leaf_bound = 0.3;
  const double rslack = (5 + 8) * 0x1p-22 + 1e-6, slack = std::sqrt(3.0) * 0.5 * 0x1p-21 + 1e-9;
  task_index_detail::LeafQuery lq{z.data(),   plain, balls,      m,      1.0,
                                  1.0 - 1e-6, 1e-7,  leaf_bound, 0.0,    query_f.data(),
                                  num_init,   h2,    missing,    rslack, slack};
  lq.goal_obstacles = query_f.data() + 3 * num_init;
  lq.num_goal = num_goal;
  std::size_t own_rejections = 0, kept_checked = 0, goal_rejections = 0;
  for (LeafScanIsa isa : {LeafScanIsa::kBase, LeafScanIsa::kAvx2}) {
    if (!task_index_detail::leaf_scan_isa_available(isa)) continue;
    std::uint32_t all_index[64], index[64], config_index[64];
    double all_bound[64], bound[64], config_bound[64];
    lq.limit = std::numeric_limits<double>::infinity();
    ASSERT_EQ(task_index_detail::leaf_candidates(isa, lq, block.data(), nullptr, len, len,
                                                 all_index, all_bound),
              len);
    for (int frames = 1; frames <= 2; ++frames) {
      task_index_detail::LeafObstacles obstacles{xyz[0].data(), count[0].data()};
      if (frames == 2) {
        obstacles.goal_xyz = xyz[1].data();
        obstacles.goal_count = count[1].data();
      }
      std::vector<double> exact(len);
      for (std::size_t t = 0; t < len; ++t) {
        double term = obstacle_term_flat(query_xyz.data(), num_init, task_xyz[0][t].data(),
                                         task_xyz[0][t].size() / 3, missing);
        if (frames == 2)
          term += obstacle_term_flat(query_xyz.data() + 3 * num_init, num_goal,
                                     task_xyz[1][t].data(), task_xyz[1][t].size() / 3, missing);
        exact[t] = (all_bound[t] + std::max(leaf_bound, h2 * term)) *
                   (1.0 - task_index_detail::kBoundRelativeSlack);
      }
      for (std::size_t pick = 0; pick < len; ++pick) {
        lq.limit = exact[pick];
        const std::size_t n = task_index_detail::leaf_candidates(isa, lq, block.data(), &obstacles,
                                                                 len, len, index, bound);
        const std::size_t n_config = task_index_detail::leaf_candidates(
            isa, lq, block.data(), nullptr, len, len, config_index, config_bound);
        // The init frame's bound alone, at the same limit: keeps at least as many.
        const task_index_detail::LeafObstacles init_only{xyz[0].data(), count[0].data()};
        std::uint32_t init_index[64];
        double init_bound[64];
        const std::size_t n_init = task_index_detail::leaf_candidates(
            isa, lq, block.data(), &init_only, len, len, init_index, init_bound);
        std::vector<bool> kept(len, false), config_kept(len, false);
        for (std::size_t i = 0; i < n; ++i) {
          kept[index[i]] = true;
          EXPECT_EQ(bound[i], all_bound[index[i]]);
        }
        EXPECT_LE(n, n_init);
        if (frames == 2) goal_rejections += n_init - n;
        for (std::size_t i = 0; i < n_config; ++i) config_kept[config_index[i]] = true;
        for (std::size_t t = 0; t < len; ++t) {
          if (exact[t] <= lq.limit) {
            EXPECT_TRUE(kept[t]) << "task " << t << " dropped at the limit of task " << pick << " ("
                                 << frames << " frames)";
            ++kept_checked;
          }
          if (kept[t]) {
            EXPECT_TRUE(config_kept[t]) << "task " << t;
          }
          own_rejections += config_kept[t] && !kept[t];
        }
      }
    }
  }
  EXPECT_GT(kept_checked, 200u);
  EXPECT_GT(own_rejections, 100u);
  EXPECT_GT(goal_rejections, 100u);
}

TEST_F(TaskIndexTest, LeafScanOwnFloatTestKeepsTheDoubleTestsAnswer) {
  // The float test of the configuration and own obstacle bounds together (LeafQuery::
  // own_float_test) only spares the double test work: the same tasks with the same bounds as
  // the double test alone. Checked where it could differ: for every task, the limit at which
  // the double test alone starts to keep it (found by bisection) and the double just below,
  // over scales, h1 = 0, one frame and two, tasks with 0 to 5 obstacles per frame (5: more
  // than the slots), and every length of a group's tail.
  using task_index_detail::LeafScanIsa;
  Rng rng(23);
  const std::size_t plain = 3, balls = 1, m = plain + 4 * balls, stride = 64;
  std::size_t compared = 0, kept = 0;
  for (const double scale : {1.0, 1e-3, 30.0}) {
    std::vector<std::uint16_t> block;
    std::vector<float> z;
    random_leaf(rng, m, stride, scale, block, z);
    std::vector<float> xyz[2];
    std::vector<std::uint8_t> count[2];
    std::vector<std::vector<double>> task_xyz[2];
    random_leaf_obstacles(rng, stride, scale, xyz, count, task_xyz);
    std::vector<float> query;
    for (int i = 0; i < 15; ++i) query.push_back(static_cast<float>(rng.uniform(-scale, scale)));
    for (const double h1 : {1.0, 0.0}) {
      task_index_detail::LeafQuery lq{z.data(),   plain,        balls,       m,    h1,
                                      1.0 - 1e-6, 1e-7 * scale, 0.1 * scale, 0.0,  query.data(),
                                      3,          2.0,          0.5 * scale, 4e-6, 1e-7 * scale};
      lq.goal_obstacles = query.data() + 9;
      lq.num_goal = 2;
      for (int frames = 1; frames <= 2; ++frames) {
        task_index_detail::LeafObstacles obstacles{xyz[0].data(), count[0].data()};
        if (frames == 2) {
          obstacles.goal_xyz = xyz[1].data();
          obstacles.goal_count = count[1].data();
        }
        for (LeafScanIsa isa : {LeafScanIsa::kBase, LeafScanIsa::kAvx2}) {
          if (!task_index_detail::leaf_scan_isa_available(isa)) continue;
          const auto run = [&](bool float_test, double limit, std::size_t len,
                               std::vector<std::uint32_t>& index, std::vector<double>& bound) {
            lq.own_float_test = float_test;
            lq.limit = limit;
            index.assign(stride, 0);
            bound.assign(stride, 0.0);
            const std::size_t n = task_index_detail::leaf_candidates(
                isa, lq, block.data(), &obstacles, stride, len, index.data(), bound.data());
            index.resize(n);
            bound.resize(n);
          };
          const auto keeps = [&](double limit, std::size_t t) {
            std::vector<std::uint32_t> index;
            std::vector<double> bound;
            run(false, limit, stride, index, bound);
            return std::find(index.begin(), index.end(), t) != index.end();
          };
          for (std::size_t t = 0; t < stride; t += 3) {
            double lo = -1.0, hi = 1e3 * scale;  // not kept at lo, kept at hi
            ASSERT_FALSE(keeps(lo, t));
            ASSERT_TRUE(keeps(hi, t));
            for (double mid = 0.5 * (lo + hi); mid != lo && mid != hi; mid = 0.5 * (lo + hi))
              (keeps(mid, t) ? hi : lo) = mid;
            for (const double limit : {hi, lo}) {
              for (const std::size_t len : {std::size_t{9}, std::size_t{37}, stride}) {
                std::vector<std::uint32_t> index_double, index_float;
                std::vector<double> bound_double, bound_float;
                run(false, limit, len, index_double, bound_double);
                run(true, limit, len, index_float, bound_float);
                EXPECT_EQ(index_float, index_double)
                    << "task " << t << " limit " << limit << " scale " << scale << " h1 " << h1;
                EXPECT_EQ(bound_float, bound_double);
                ++compared;
                kept += index_double.size();
              }
            }
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 500u);
  EXPECT_GT(kept, 5000u);  // the limits fall among the tasks' bounds, not beyond them all
}

TEST_F(TaskIndexTest, SmallTreesAnswerAsTheLinearScan) {
  // A root that is a leaf, wide nodes with fewer than 8 children, leaves of every size.
  Rng rng(13);
  for (const int n : {1, 2, 7, 31, 33, 65, 200, 700}) {
    std::vector<TaskRecord> tasks;
    TaskIndex index(space);
    add_random_tasks(rng, n, index, tasks);
    TaskComparisonSettings s;
    s.max_distance = std::numeric_limits<double>::infinity();
    expect_picks_as_linear(space, index, tasks, s, rng, 40, std::to_string(n) + " tasks");
  }
}

TEST_F(TaskIndexTest, LargeCoordinatesAnswerAsTheLinearScan) {
  // Joint weights of 10^10 put the embedding's coordinates near 10^5, past the largest binary16
  // (65504): the leaf blocks then hold the coordinates divided by a power of two, and the
  // rounding slack scales with them, so the search prunes as at weight 1 (the same tasks and
  // queries: the embedding only scales). Weights of 10^-10 put them among the subnormal
  // halves, whose absolute spacing then dominates the slack: exact still, pruning less.
  std::size_t scanned_at_1 = 0;
  for (const double weight : {1.0, 1e10, 1e-10}) {
    Rng rng(29);
    ConfigSpace scaled(model, group);
    scaled.set_weights(std::vector<double>(scaled.coordinates().size(), weight));
    std::vector<TaskRecord> tasks;
    TaskIndex index(scaled);
    add_random_tasks(rng, 700, index, tasks);
    TaskComparisonSettings s;
    s.max_distance = std::numeric_limits<double>::infinity();
    s.h2 = 0.0;  // the configuration part alone, at this scale
    std::size_t scanned = 0;
    expect_picks_as_linear(scaled, index, tasks, s, rng, 40, "weight " + std::to_string(weight),
                           &scanned);
    if (HasFatalFailure()) return;
    if (weight == 1.0) scanned_at_1 = scanned;
    if (weight > 1.0) {
      EXPECT_LE(scanned, scanned_at_1 + scanned_at_1 / 50) << "weight " << weight;
    }
  }
}

TEST_F(TaskIndexTest, UnindexedTailAndIncrementalAdds) {
  Rng rng(7);
  std::vector<TaskRecord> tasks;
  TaskIndex index(space);
  TaskComparisonSettings s;
  s.max_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 400; ++i) {
    TaskRecord r = random_task(rng, 1, 2);
    r.id = i + 1;
    tasks.push_back(r);
    index.add(r);  // rebuilds itself every kMaxUnindexed adds; in between the tail is scanned
    const VecX ci = test::random_arm_config(rng), cg = test::random_arm_config(rng);
    const LocalObstacles obs = test::random_obstacles(rng, 2);
    const ConfigView a(ci.data(), 6), b(cg.data(), 6);
    ASSERT_EQ(index.pick(a, b, obs, s).index, pick_example_linear(space, a, b, obs, tasks, s))
        << "after " << i + 1 << " tasks";
  }
  EXPECT_EQ(index.size(), 400u);
  index.clear();
  EXPECT_FALSE(index.pick(tasks[0].init(), tasks[0].goal(), {}, s).found());
}

TEST_F(TaskIndexTest, FindsATaskAtDistanceZeroAndRejectsBadQueries) {
  Rng rng(3);
  TaskIndex index(space);
  std::vector<TaskRecord> tasks;
  for (int i = 0; i < 200; ++i) {
    tasks.push_back(random_task(rng, 0, 2));
    tasks.back().id = 100 + i;
    index.add(tasks.back());
  }
  const TaskRecord& t = tasks[57];
  const ExampleMatch m = index.pick(t.init(), t.goal(), t.obstacles, {});
  EXPECT_EQ(m.index, 57);
  EXPECT_EQ(m.id, 157);
  EXPECT_NEAR(m.distance.total, 0.0, 1e-7);  // acos near 1 is worth ~1e-8 rad
  // Equal rotations written q and -q are the same configuration.
  VecX flipped = t.c_init;
  flipped.head<4>() *= -1.0;
  EXPECT_EQ(index.pick(ConfigView(flipped.data(), 6), t.goal(), t.obstacles, {}).index, 57);
  const double five[5] = {};
  EXPECT_THROW(index.pick(ConfigView(five, 5), t.goal(), {}, {}), Error);
  VecX nan_init = t.c_init;
  nan_init[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(index.pick(ConfigView(nan_init.data(), 6), t.goal(), {}, {}), Error);
  LocalObstacles nan_obstacles = t.obstacles;
  nan_obstacles.goal.push_back(LocalObstacle{});
  nan_obstacles.goal.back().p_FO.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(index.pick(t.init(), t.goal(), nan_obstacles, {}), Error);
  std::vector<ExampleMatch> none;
  EXPECT_THROW(index.pick_nearest(t.init(), t.goal(), {}, {}, 0, none), Error);
  TaskRecord bad = tasks[0];
  bad.c_goal.resize(4);
  EXPECT_THROW(index.add(bad), Error);
  bad = tasks[0];
  bad.attractors.push_back(1.0);  // not a multiple of nq
  EXPECT_THROW(index.add(bad), Error);
}

TEST_F(TaskIndexTest, NearestBreaksTiesByIdAsSuccessivePicks) {
  // Five copies of one task (ids 9, 3, 7, 5, 1 in insertion order) among others, indexed and
  // unindexed: the three nearest are the copies of ids 1, 3, 5 at distance 0, as three picks
  // each leaving out the ones before would answer (pick: the smaller id wins a tie).
  Rng rng(11);
  TaskIndex index(space);
  const TaskRecord copy = random_task(rng, 1, 2);
  const std::int64_t copy_ids[] = {9, 3, 7, 5, 1};
  std::int64_t next_id = 100;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 300; ++i) {
      TaskRecord r = random_task(rng, 1, 2);
      r.id = next_id++;
      index.add(r);
    }
    if (round == 0) index.rebuild();
  }
  for (std::size_t c = 0; c < 5; ++c) {
    TaskRecord r = copy;
    r.id = copy_ids[c];
    if (c < 3)
      index.add(r);
    else
      index.add_unindexed(r);
  }
  TaskComparisonSettings s;
  std::vector<ExampleMatch> nearest;
  index.pick_nearest(copy.init(), copy.goal(), copy.obstacles, s, 3, nearest);
  ASSERT_EQ(nearest.size(), 3u);
  EXPECT_EQ(nearest[0].id, 1);
  EXPECT_EQ(nearest[1].id, 3);
  EXPECT_EQ(nearest[2].id, 5);
  EXPECT_EQ(index.pick(copy.init(), copy.goal(), copy.obstacles, s).id, 1);
  for (const ExampleMatch& m : nearest) {
    EXPECT_EQ(index.record(static_cast<std::size_t>(m.index)).id, m.id);
    EXPECT_NEAR(m.distance.total, 0.0, 1e-7);
  }
  // Asked for more than the database holds within max_distance: only those.
  s.max_distance = 1e-6;
  index.pick_nearest(copy.init(), copy.goal(), copy.obstacles, s, 8, nearest);
  EXPECT_EQ(nearest.size(), 5u);
}

// ---------------------------------------------------------------------------- SQLite

using TaskDatabaseTest = ArmFixture;

TEST_F(TaskDatabaseTest, RoundTripKeepsEveryFieldBitForBit) {
  TempDir dir;
  const std::string file = dir.file("tasks.db");
  Rng rng(11);
  std::vector<TaskRecord> written;
  {
    TaskDatabase db(file, space, signature);
    EXPECT_EQ(db.size(), 0u);
    for (int i = 0; i < 6; ++i) {
      TaskRecord r = random_task(rng, i, 3);
      r.source = i % 2 == 0 ? TaskSource::kScratch : TaskSource::kGuided;
      r.example_id = i % 2 == 0 ? 0 : i;
      r.validation_insertions = i;
      r.scenario = std::string("scene \"").append(std::to_string(i)).append("\" ünïcode");
      r.c_init[4] = 1.0 / 3.0 + i * 1e-17;  // a value that must survive exactly
      const std::int64_t id = db.insert(r);
      EXPECT_EQ(id, i + 1);
      written.push_back(db.index().records().back());
    }
    EXPECT_EQ(db.size(), 6u);
  }
  EXPECT_EQ(raw_query(file, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw_query(file, "PRAGMA application_id"), std::to_string(TaskDatabase::kApplicationId));
  EXPECT_EQ(raw_query(file, "PRAGMA user_version"), std::to_string(TaskDatabase::kSchemaVersion));
  EXPECT_EQ(raw_query(file, "SELECT value FROM meta WHERE key = 'model_signature'"),
            signature.hash_hex());
  EXPECT_EQ(raw_query(file, "SELECT count(*) FROM tasks"), "6");
  // Every row names the model and group it was planned for.
  EXPECT_EQ(raw_query(file, "SELECT count(*) FROM tasks WHERE model_signature = '" +
                                signature.hash_hex() + "' AND group_name = '" +
                                signature.group_name + "'"),
            "6");

  TaskDatabase db(file, space, signature);
  expect_stored(written, db);
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(written[i].num_attractors(), static_cast<int>(i));
    EXPECT_EQ(db.index().record(i).created_at.size(), 24u);  // 2024-01-02T03:04:05.678Z
  }
  // Same answers from the reopened database.
  const TaskRecord& t = written[3];
  EXPECT_EQ(db.pick(t.init(), t.goal(), t.obstacles, {}).id, t.id);
  // New ids continue after the old ones.
  EXPECT_EQ(db.insert(random_task(rng, 1, 1)), 7);
}

// The meta table vouches for the file; a row that names another model or group (written by
// hand or by another tool) is refused by its id rather than planned with.
TEST_F(TaskDatabaseTest, ARowOfAnotherModelIsRefused) {
  TempDir dir;
  const std::string file = dir.file("rows.db");
  Rng rng(3);
  {
    TaskDatabase db(file, space, signature);
    for (int i = 0; i < 3; ++i) db.insert(random_task(rng, 1, 2));
  }
  raw_exec(file, "UPDATE tasks SET model_signature = '0123abcd' WHERE id = 2");
  std::string e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find("task 2"), std::string::npos) << e;
  EXPECT_NE(e.find("0123abcd"), std::string::npos) << e;
  raw_exec(file, "UPDATE tasks SET model_signature = '" + signature.hash_hex() +
                     "', group_name = 'left_arm' WHERE id = 2");
  e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find("left_arm"), std::string::npos) << e;
  raw_exec(file, "UPDATE tasks SET group_name = '" + signature.group_name + "' WHERE id = 2");
  TaskDatabase db(file, space, signature);
  EXPECT_EQ(db.size(), 3u);
}

TEST_F(TaskDatabaseTest, InMemoryDatabase) {
  TaskDatabase db(":memory:", space, signature);
  Rng rng(1);
  db.insert(random_task(rng, 2, 2));
  EXPECT_EQ(db.size(), 1u);
  TaskDatabase db2("", space, signature);
  EXPECT_EQ(db2.size(), 0u);
}

TEST_F(TaskDatabaseTest, OtherSchemaVersionIsRefused) {
  TempDir dir;
  const std::string file = dir.file("v.db");
  { TaskDatabase db(file, space, signature); }
  const std::string newer = std::to_string(TaskDatabase::kSchemaVersion + 1);
  raw_exec(file, "PRAGMA user_version = " + newer);
  const std::string e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find("schema version " + newer), std::string::npos) << e;
  EXPECT_NE(e.find("newer"), std::string::npos) << e;
  raw_exec(file, "PRAGMA user_version = 0");
  EXPECT_THROW(TaskDatabase(file, space, signature), Error);
}

TEST_F(TaskDatabaseTest, FilesThatAreNotAgpDatabasesAreRefused) {
  TempDir dir;
  // Another application's SQLite database.
  const std::string other = dir.file("other.db");
  raw_exec(other, "CREATE TABLE t (x); PRAGMA application_id = 1234");
  std::string e = error_of([&] { TaskDatabase db(other, space, signature); });
  EXPECT_NE(e.find("not an agp task database"), std::string::npos) << e;
  EXPECT_NE(e.find(other), std::string::npos) << e;
  // An SQLite database without an application_id but with tables: not ours either.
  const std::string plain = dir.file("plain.db");
  raw_exec(plain, "CREATE TABLE t (x)");
  EXPECT_THROW(TaskDatabase(plain, space, signature), Error);
  // A text file.
  const std::string text = dir.file("notes.txt");
  std::ofstream(text) << "this is not a database, but it is long enough to have a header....\n"
                      << std::string(5000, 'x');
  e = error_of([&] { TaskDatabase db(text, space, signature); });
  EXPECT_NE(e.find("not an agp task database"), std::string::npos) << e;
  EXPECT_NE(e.find(text), std::string::npos) << e;
  // A file that cannot be created.
  e = error_of([&] { TaskDatabase db(dir.file("no/such/folder/x.db"), space, signature); });
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
  // A missing file opened read-only or without creation.
  TaskDatabaseOptions ro;
  ro.read_only = true;
  EXPECT_THROW(TaskDatabase(dir.file("missing.db"), space, signature, ro), Error);
  // An empty file is an empty database: it becomes an agp database.
  const std::string empty = dir.file("empty.db");
  std::ofstream(empty).close();
  EXPECT_NO_THROW(TaskDatabase(empty, space, signature));
}

TEST_F(TaskDatabaseTest, DatabaseOfAnotherModelOrGroupIsRefused) {
  TempDir dir;
  const std::string file = dir.file("arm.db");
  {
    TaskDatabase db(file, space, signature);
    Rng rng(5);
    db.insert(random_task(rng, 1, 1));
  }
  // Same structure, other limits: a different robot for the planner.
  const Model other = make_arm("toy_arm", 2.0);
  const Group other_group = make_arm_group(other);
  const ModelSignature other_sig = model_signature(other, other_group);
  EXPECT_NE(other_sig.hash, signature.hash);
  std::string e =
      error_of([&] { TaskDatabase db(file, ConfigSpace(other, other_group), other_sig); });
  EXPECT_NE(e.find("was made for model 'toy_arm', group 'arm'"), std::string::npos) << e;
  EXPECT_NE(e.find(signature.hash_hex()), std::string::npos) << e;
  EXPECT_NE(e.find(file), std::string::npos) << e;
  // Another group name on the same model.
  const Group renamed = make_arm_group(model, "left_arm");
  EXPECT_THROW(TaskDatabase(file, ConfigSpace(model, renamed), model_signature(model, renamed)),
               Error);
  // Other obstacle frames.
  TaskDatabaseOptions frames;
  frames.frames.range = 0.8;
  e = error_of([&] { TaskDatabase db(file, space, signature, frames); });
  EXPECT_NE(e.find("range"), std::string::npos) << e;
  // The file is untouched by the refusals.
  TaskDatabase db(file, space, signature);
  EXPECT_EQ(db.size(), 1u);
}

TEST_F(TaskDatabaseTest, SignatureIsStableAndSensitive) {
  EXPECT_EQ(model_signature(make_arm(), make_arm_group(make_arm())).hash, signature.hash);
  EXPECT_EQ(signature.hash_hex().size(), 16u);
  EXPECT_NE(model_signature(make_arm("other_name"), make_arm_group(make_arm("other_name"))).hash,
            signature.hash);
  Group moved_tool = group;
  moved_tool.end_effector.X_LT.translation().z() += 0.01;
  EXPECT_NE(model_signature(model, moved_tool).hash, signature.hash);
  Group other_posture = group;  // the held posture is not part of the identity
  other_posture.fixed_posture.setConstant(0.1);
  EXPECT_EQ(model_signature(model, other_posture).hash, signature.hash);
}

TEST_F(TaskDatabaseTest, FailedInsertLeavesTheDatabaseIntact) {
  TempDir dir;
  const std::string file = dir.file("intact.db");
  Rng rng(9);
  three_tasks_then_failing_inserts(file, rng);
  {
    TaskDatabase db(file, space, signature);
    const std::string e = error_of([&] { db.insert(random_task(rng, 2, 2)); });
    EXPECT_NE(e.find("injected"), std::string::npos) << e;
    EXPECT_NE(e.find(file), std::string::npos) << e;
    EXPECT_EQ(db.size(), 3u);  // the index did not take it either
    // The connection is usable afterwards (the transaction was rolled back).
    raw_exec(file, "DROP TRIGGER fail_insert");
    EXPECT_EQ(db.insert(random_task(rng, 1, 1)), 4);
  }
  // A record refused before any write.
  {
    TaskDatabase db(file, space, signature);
    TaskRecord bad = random_task(rng, 1, 1);
    bad.c_init[0] = std::nan("");
    EXPECT_THROW(db.insert(bad), Error);
    EXPECT_EQ(db.size(), 4u);
  }
  // Read-only: refused, file unchanged.
  {
    TaskDatabaseOptions ro;
    ro.read_only = true;
    TaskDatabase db(file, space, signature, ro);
    EXPECT_FALSE(db.writable());
    EXPECT_EQ(db.size(), 4u);
    EXPECT_THROW(db.insert(random_task(rng, 1, 1)), Error);
  }
  EXPECT_EQ(raw_query(file, "SELECT count(*) FROM tasks"), "4");
  EXPECT_EQ(TaskDatabase(file, space, signature).size(), 4u);
}

// Write-behind: insert() indexes at once and the writer thread commits the rows in order,
// each in its own transaction; the destructor flushes; a reopened database holds every row;
// ids continue; the file is locked for this connection while it is open.
TEST_F(TaskDatabaseTest, WriteBehindCommitsEveryRowInOrder) {
  TempDir dir;
  const std::string file = dir.file("behind.db");
  Rng rng(21);
  TaskDatabaseOptions behind;
  behind.write_behind = true;
  std::vector<TaskRecord> written;
  {
    TaskDatabase db(file, space, signature, behind);
    for (int i = 0; i < 40; ++i) {
      EXPECT_EQ(db.insert(random_task(rng, i % 4, 2)), i + 1);
      EXPECT_EQ(db.size(), static_cast<std::size_t>(i + 1));  // indexed at once
      written.push_back(db.index().records().back());
    }
    db.flush();
    EXPECT_GT(db.background_write_s(), 0.0);
    EXPECT_EQ(db.pick(written[7].init(), written[7].goal(), written[7].obstacles, {}).id, 8);
    // Another connection can neither open nor read it meanwhile (clear error, no hang).
    TaskDatabaseOptions quick;
    quick.busy_timeout_ms = 50;
    const std::string e = error_of([&] { TaskDatabase other(file, space, signature, quick); });
    EXPECT_NE(e.find(file), std::string::npos) << e;
    EXPECT_NE(e.find("locked"), std::string::npos) << e;
    for (int i = 0; i < 5; ++i)
      written.push_back(db.index().record(db.insert(random_task(rng, 1, 1)) - 1));
    // No flush: the destructor drains the queue.
  }
  EXPECT_EQ(raw_query(file, "SELECT count(*) FROM tasks"), "45");
  TaskDatabase db(file, space, signature);
  expect_stored(written, db);
  EXPECT_EQ(TaskDatabase(":memory:", space, signature).background_write_s(), 0.0);
}

// A queued write that fails is reported by flush() and by the next insert(), which is refused
// from then on; the file keeps only the rows committed before.
TEST_F(TaskDatabaseTest, WriteBehindFailureIsReportedAndStopsInserts) {
  TempDir dir;
  const std::string file = dir.file("behind_fail.db");
  Rng rng(22);
  three_tasks_then_failing_inserts(file, rng);
  {
    TaskDatabaseOptions behind;
    behind.write_behind = true;
    TaskDatabase db(file, space, signature, behind);
    EXPECT_EQ(db.insert(random_task(rng, 2, 2)), 4);  // queued: the failure comes later
    const std::string e = error_of([&] { db.flush(); });
    EXPECT_NE(e.find("injected"), std::string::npos) << e;
    EXPECT_NE(e.find("task 4 was not written"), std::string::npos) << e;
    const std::string refused = error_of([&] { db.insert(random_task(rng, 1, 1)); });
    EXPECT_NE(refused.find("an earlier write failed"), std::string::npos) << refused;
    EXPECT_EQ(db.size(), 4u);  // the index kept the queued task; the file did not
  }
  EXPECT_EQ(raw_query(file, "SELECT count(*) FROM tasks"), "3");
}

TEST_F(TaskDatabaseTest, CorruptRowsAndFilesAreReportedNotLoaded) {
  TempDir dir;
  const std::string file = dir.file("corrupt.db");
  {
    TaskDatabase db(file, space, signature);
    Rng rng(2);
    for (int i = 0; i < 3; ++i) db.insert(random_task(rng, 1, 1));
  }
  raw_exec(file, "UPDATE tasks SET init = x'0102030405' WHERE id = 2");
  std::string e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find("task 2"), std::string::npos) << e;
  raw_exec(file, "UPDATE tasks SET init = goal, obstacles = '{\"init\": [' WHERE id = 2");
  e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find("task 2"), std::string::npos) << e;
  EXPECT_NE(e.find("JSON"), std::string::npos) << e;
  raw_exec(file,
           "UPDATE tasks SET obstacles = '{\"init\": [], \"goal\": []}', nq = 5 WHERE id = 2");
  e = error_of([&] { TaskDatabase db(file, space, signature); });
  EXPECT_NE(e.find("task 2: nq = 5"), std::string::npos) << e;
  raw_exec(file, "UPDATE tasks SET nq = 6 WHERE id = 2");
  EXPECT_EQ(TaskDatabase(file, space, signature).size(), 3u);  // repaired

  // A truncated file: the header survives, the pages do not.
  const std::string cut = dir.file("cut.db");
  {
    TaskDatabaseOptions fast;
    fast.durable = false;  // no fsync per insert: this part is about reading
    TaskDatabase db(cut, space, signature, fast);
    Rng rng(4);
    for (int i = 0; i < 200; ++i) db.insert(random_task(rng, 10, 3));
  }
  const auto size = fs::file_size(cut);
  ASSERT_GT(size, 40000u);
  fs::resize_file(cut, size / 3);
  e = error_of([&] { TaskDatabase db(cut, space, signature); });
  EXPECT_NE(e.find("is corrupt or truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("cut.db"), std::string::npos) << e;
  EXPECT_EQ(fs::file_size(cut), size / 3);  // refused, not repaired or rewritten
}

}  // namespace
}  // namespace agp
