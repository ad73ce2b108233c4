// The body of the leaf scan and the node scan (task_leaf_scan.cpp), included there twice: at
// the x86-64 baseline in namespace `base`, and in namespace `avx2` inside a GCC target region
// with AGP_LEAF_SCAN_AVX2 defined. No include guard and no includes of its own, so that nothing
// shared with other translation units is compiled for AVX2 (the includer includes what it
// needs before the region).

// Eight tasks at a time (GCC/Clang vector extensions: one AVX register, or two SSE2 ones on
// the baseline), every coordinate of a group summed in registers in the order the scalar
// formula gives: the same IEEE operations whatever the instruction set.
using F8 = float __attribute__((vector_size(32)));
constexpr std::size_t kGroup = 8;

// (An out parameter: returning a 32-byte vector from a function built for the baseline would
// change the ABI, which GCC rightly warns about.)
template <class V>
[[gnu::always_inline]] inline void load(V& v, const float* p) {
  std::memcpy(&v, p, sizeof(v));
}
// The leaf blocks' binary16 values, 8 at a time or one (exact conversions: the same floats in
// both builds).
[[gnu::always_inline]] inline void load(F8& v, const std::uint16_t* p) {
#if defined(AGP_LEAF_SCAN_AVX2)
  const __m256 x = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  std::memcpy(&v, &x, sizeof(v));
#else
  for (std::size_t i = 0; i < kGroup; ++i) v[i] = half_to_float(p[i]);
#endif
}
[[gnu::always_inline]] inline void load(float& v, const std::uint16_t* p) {
  v = half_to_float(*p);
}

// Squared embedding gap of one half (0: c_init, 1: c_goal) to the query, of the task
// (V = float) or the 8 tasks (V = F8) whose coordinate k is at p[k stride (+ i)]: the plain
// coordinates in order, then each ball block with the closer sign. One body for both, so a
// task's gaps do not depend on how it was grouped. The scan of 8 adds them in two stages
// (add_plain_gap2, then add_ball_gap2): the same sums in the same order, and the partial sum
// is a lower bound of the whole (the ball terms are >= 0, and a float sum never drops when a
// term >= 0 is added).
template <class V>
[[gnu::always_inline]] inline void add_plain_gap2(const LeafQuery& q, const std::uint16_t* p,
                                                  std::size_t stride, std::size_t half, V& gap2) {
  const std::size_t k0 = half * q.m;
  for (std::size_t k = k0; k < k0 + q.plain; ++k) {
    V x;
    load(x, p + k * stride);
    const V d = q.z[k] - x;
    gap2 += d * d;
  }
}
template <class V>
[[gnu::always_inline]] inline void add_ball_gap2(const LeafQuery& q, const std::uint16_t* p,
                                                 std::size_t stride, std::size_t half, V& gap2) {
  const std::size_t k0 = half * q.m;
  for (std::size_t ball = 0; ball < q.balls; ++ball) {
    V pos = {}, neg = {};
    const std::size_t kb = k0 + q.plain + 4 * ball;
    for (std::size_t k = kb; k < kb + 4; ++k) {
      V x;
      load(x, p + k * stride);
      const V d = q.z[k] - x, e = q.z[k] + x;
      pos += d * d;
      neg += e * e;
    }
    gap2 += neg < pos ? neg : pos;
  }
}
// Both halves at once, each in its own order as above (so the same sums bit for bit): two
// independent chains of additions instead of one, which the latency of each addition bounds.
[[gnu::always_inline]] inline void add_plain_gap2_both(const LeafQuery& q, const std::uint16_t* p,
                                                       std::size_t stride, F8 (&gap2)[2]) {
  F8 a0 = gap2[0], a1 = gap2[1];
  const std::uint16_t* p1 = p + q.m * stride;
  for (std::size_t k = 0; k < q.plain; ++k) {
    F8 x0, x1;
    load(x0, p + k * stride);
    load(x1, p1 + k * stride);
    const F8 d0 = q.z[k] - x0, d1 = q.z[q.m + k] - x1;
    a0 += d0 * d0;
    a1 += d1 * d1;
  }
  gap2[0] = a0;
  gap2[1] = a1;
}
[[gnu::always_inline]] inline void add_ball_gap2_both(const LeafQuery& q, const std::uint16_t* p,
                                                      std::size_t stride, F8 (&gap2)[2]) {
  const std::uint16_t* p1 = p + q.m * stride;
  for (std::size_t ball = 0; ball < q.balls; ++ball) {
    F8 pos0 = {}, neg0 = {}, pos1 = {}, neg1 = {};
    const std::size_t kb = q.plain + 4 * ball;
    for (std::size_t k = kb; k < kb + 4; ++k) {
      F8 x0, x1;
      load(x0, p + k * stride);
      load(x1, p1 + k * stride);
      const float z0 = q.z[k], z1 = q.z[q.m + k];
      const F8 d0 = z0 - x0, e0 = z0 + x0, d1 = z1 - x1, e1 = z1 + x1;
      pos0 += d0 * d0;
      neg0 += e0 * e0;
      pos1 += d1 * d1;
      neg1 += e1 * e1;
    }
    gap2[0] += neg0 < pos0 ? neg0 : pos0;
    gap2[1] += neg1 < pos1 ? neg1 : pos1;
  }
}
template <class V>
[[gnu::always_inline]] inline void half_gap2(const LeafQuery& q, const std::uint16_t* p,
                                             std::size_t stride, std::size_t half, V& gap2) {
  gap2 = V{};
  add_plain_gap2(q, p, stride, half, gap2);
  add_ball_gap2(q, p, stride, half, gap2);
}

// v = sqrt(v) per lane (one vector square root under AVX; IEEE either way).
[[gnu::always_inline]] inline void sqrt8(F8& v) {
  for (std::size_t i = 0; i < kGroup; ++i) v[i] = std::sqrt(v[i]);
}

// The float value of |g_init| + |g_goal| above which a task surely fails the exact test of
// candidates() (+inf: no such value is safe to use). The exact test, as a function of the
// double sum S of the roots, only grows with S (every rounding is monotone, h1 and the factors
// are positive): s0 is its root with margins (1e-4 relative, 1e-9 of the magnitudes involved)
// far above the double roundings of both the root and the test; a float sum exceeds the
// double one by less than 2^-22 relative (three float roundings), hence the 2^-20.
float reject_above(const LeafQuery& q) {
  constexpr float kNever = std::numeric_limits<float>::infinity();
  constexpr double kInvRel = 1.0 / (1.0 - kBoundRelativeSlack);
  if (!(q.h1 > 0.0) || !(q.one_minus_rslack > 0.0)) return kNever;
  // One division per query (the caller's), or per leaf.
  const double inv = q.inv_h1_rslack > 0.0 ? q.inv_h1_rslack : 1.0 / (q.h1 * q.one_minus_rslack);
  const double root = (q.limit * kInvRel - q.obstacle_bound + q.two_slack * q.h1) * inv;
  const double scale =
      (std::abs(q.limit) + std::abs(q.obstacle_bound) + std::abs(q.two_slack) * q.h1) * inv;
  const double s0 = root + 1e-4 * std::abs(root) + 1e-9 * scale;
  if (!(s0 < std::numeric_limits<double>::infinity()) || s0 != s0) return kNever;
  if (s0 <= 0.0) return 0.0f;  // only tasks at distance 0 can pass: the exact test decides
  const double t = s0 * (1.0 + 0x1p-19);  // >= s0 / (1 - 2^-20)
  const float f = static_cast<float>(t);
  // The next float up (f is positive; +inf stays: it is never below t).
  return static_cast<double>(f) < t ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1u)
                                    : f;
}

// A task's configuration bound, in double, from its float squared gaps.
[[gnu::always_inline]] inline double config_bound(const LeafQuery& q, float g_init, float g_goal) {
  return q.h1 * ((std::sqrt(static_cast<double>(g_init)) + std::sqrt(static_cast<double>(g_goal))) *
                     q.one_minus_rslack -
                 q.two_slack);
}
// Whether a task of configuration bound b passes with `obstacle`, a lower bound of its obstacle
// part (at least the leaf's).
[[gnu::always_inline]] inline bool passes(const LeafQuery& q, double b, double obstacle) {
  return !((b + obstacle) * (1.0 - kBoundRelativeSlack) > q.limit);
}
// The exact test, in double, of a task the float root did not reject: kept with its bound b.
[[gnu::always_inline]] inline void keep_if_passes(const LeafQuery& q, std::size_t t, double b,
                                                  double obstacle, std::uint32_t* index,
                                                  double* bound, std::size_t& count) {
  if (!passes(q, b, obstacle)) return;
  index[count] = static_cast<std::uint32_t>(t);
  bound[count] = b;
  ++count;
}

// Lanes i >= from of v <= x, as bits.
[[gnu::always_inline]] inline unsigned lanes_at_most(const F8& v, float x, std::size_t from) {
#if defined(AGP_LEAF_SCAN_AVX2)
  __m256 a;
  std::memcpy(&a, &v, sizeof(a));
  const auto bits =
      static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(a, _mm256_set1_ps(x), _CMP_LE_OQ)));
#elif defined(AGP_LEAF_SCAN_X86)
  __m128 lo, hi;
  std::memcpy(&lo, &v, sizeof(lo));
  std::memcpy(&hi, reinterpret_cast<const char*>(&v) + sizeof(lo), sizeof(hi));
  const __m128 t = _mm_set1_ps(x);
  const auto bits = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(lo, t)) |
                                          (_mm_movemask_ps(_mm_cmple_ps(hi, t)) << 4));
#else
  unsigned bits = 0;
  for (std::size_t i = 0; i < kGroup; ++i) bits |= (v[i] <= x ? 1u : 0u) << i;
#endif
  return bits & (0xffu << from);
}

// g2 = max(lo - x, x - hi, 0)^2 per lane.
template <class E>
[[gnu::always_inline]] inline void box_gap2(const E* lo, const E* hi, float x, F8& g2) {
  F8 l, h;
  load(l, lo);
  load(h, hi);
  const F8 a = l - x, b = x - h, zero = {};
  F8 g = a > b ? a : b;
  g = g > zero ? g : zero;
  g2 = g * g;
}

// Per lane, the float sum over `count` query obstacles (xyz) of the root of the smallest
// squared gap to 4 boxes, axis k of box j at lo / hi[(4 k + j) lane_stride] (unused boxes
// empty or at +inf): a lower bound of obstacle_term over the obstacles they cover, but for
// float rounding. Shared by the node scan (the boxes of a frame per lane) and, with kPoints,
// the leaf scan (a task's own obstacles per lane, boxes of one point: hi is lo, and the gap
// is the plain difference, the same value for one subtraction instead of four operations).
constexpr std::size_t kBoxes = 4;
static_assert(kBoxes == kLeafObstacleSlots, "a task's obstacle slots are scanned as boxes");
// kUsed < kBoxes reads only the first kUsed boxes, for lanes whose others are all empty (the
// same minimum: an empty box's gap is +inf).
template <bool kPoints, std::size_t kUsed = kBoxes, class E>
[[gnu::always_inline]] inline void closest_box_roots(const float* query, std::size_t count,
                                                     const E* lo, const E* hi,
                                                     std::size_t lane_stride, F8& sum) {
  static_assert(kUsed >= 1 && kUsed <= kBoxes);
  sum = F8{};
  for (std::size_t o = 0; o < count; ++o, query += 3) {
    F8 closest, acc, g2;
    for (std::size_t box = 0; box < kUsed; ++box) {
      acc = F8{};
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t f = (k * kBoxes + box) * lane_stride;
        if constexpr (kPoints) {
          F8 x;
          load(x, lo + f);
          const F8 d = query[k] - x;
          g2 = d * d;
        } else {
          box_gap2(lo + f, hi + f, query[k], g2);
        }
        acc += g2;
      }
      closest = box == 0 ? acc : (acc < closest ? acc : closest);
    }
    sqrt8(closest);
    sum += closest;
  }
}

// The leaf scan's closest_box_roots over the tasks' own obstacles (the 8 tasks of a group from
// xyz, their counts from count): only as many slots as the most of them has (the scenes' tasks
// have at most 3 obstacles a frame, the slots are 4): up to a fourth of the work spared.
[[gnu::always_inline]] inline void own_roots(const float* query, std::size_t num, const float* xyz,
                                             const std::uint8_t* count, std::size_t stride,
                                             F8& sum) {
  std::uint8_t most = 0;
  for (std::size_t i = 0; i < kGroup; ++i) most = std::max(most, count[i]);
  switch (most) {
    case 0:
    case 1:
      closest_box_roots<true, 1>(query, num, xyz, xyz, stride, sum);
      break;
    case 2:
      closest_box_roots<true, 2>(query, num, xyz, xyz, stride, sum);
      break;
    case 3:
      closest_box_roots<true, 3>(query, num, xyz, xyz, stride, sum);
      break;
    default:
      closest_box_roots<true>(query, num, xyz, xyz, stride, sum);
  }
}

// A task's own obstacle bound in one frame with `num` query obstacles (h2 times a lower bound
// of obstacle_term over that frame, slackened as a node's), or 0 when it has more obstacles
// there than slots.
[[gnu::always_inline]] inline double own_obstacle_bound(const LeafQuery& q, std::size_t num,
                                                        std::uint8_t count, float root_sum) {
  const auto n = static_cast<double>(num);
  if (count == 0) return q.h2 * q.missing_cost * n;
  if (count > kLeafObstacleSlots) return 0.0;
  return q.h2 * (static_cast<double>(root_sum) * (1.0 - q.obstacle_rslack) - q.obstacle_slack * n);
}

// The float sum of the two halves' roots of gap2 (an out parameter, as load's).
[[gnu::always_inline]] inline void root_sum(const F8 (&gap2)[2], F8& sum) {
  F8 root[2] = {gap2[0], gap2[1]};
  sqrt8(root[0]);
  sqrt8(root[1]);
  sum = root[0] + root[1];
}
// The lanes i >= from whose float sum of the two halves' roots of gap2 is at most `reject`.
[[gnu::always_inline]] inline unsigned passing(const F8 (&gap2)[2], float reject,
                                               std::size_t from) {
  F8 sum;
  root_sum(gap2, sum);
  return lanes_at_most(sum, reject, from);
}

// Which frames of the tasks' own obstacles the scan bounds (the init frame, the goal frame).
[[gnu::always_inline]] inline bool own_frame(const LeafQuery& q, const LeafObstacles* obstacles,
                                             std::size_t frame) {
  if (obstacles == nullptr || !(q.h2 > 0.0)) return false;
  return frame == 0 ? q.num_init > 0 : obstacles->goal_xyz != nullptr && q.num_goal > 0;
}

// The float value of h1 (|g_init| + |g_goal|) + h2 (S_init + S_goal) (S a frame's float sum of
// roots of closest_box_roots; for a task with no obstacle there the float missing-obstacle
// cost of the query's, at most the double one; 0 for a frame the scan does not bound or where
// the task has more obstacles than slots) above which the double test of own_stage surely
// rejects a task; +inf: no such value is safe to use (the double test alone). Why it is safe:
// with rho = min(1 - rslack, 1 - obstacle_rslack) and c = h1 two_slack + h2 obstacle_slack n
// (n the query's obstacles in the frames bounded), the double test's bound b + max(leaf, mine)
// is at least rho X - c for the X above in exact arithmetic (each own frame's term is taken at
// least 0, and at least h2 (S (1 - obstacle_rslack) - obstacle_slack n_frame)), so X > X0 =
// (limit / (1 - rel. slack) + c) / rho means rejection; the float X is within 2^-20 of the
// exact one, and the margins (1e-4 relative, 1e-9 of the magnitudes) cover that and every
// double rounding, as reject_above's.
float reject_total_above(const LeafQuery& q, const LeafObstacles* obstacles) {
  constexpr float kNever = std::numeric_limits<float>::infinity();
  if (!q.own_float_test || !(own_frame(q, obstacles, 0) || own_frame(q, obstacles, 1)))
    return kNever;
  // Weights a float holds (a float product by them neither overflows for bounded roots nor
  // turns 0 times infinity into NaN: h1 = 0 drops the configuration term instead).
  constexpr double kMaxWeight = 1e30;
  if (!(q.h1 >= 0.0 && q.h1 <= kMaxWeight && q.h2 <= kMaxWeight)) return kNever;
  const double rho = std::min(q.one_minus_rslack, 1.0 - q.obstacle_rslack);
  if (!(rho > 0.0)) return kNever;
  const double n = static_cast<double>((own_frame(q, obstacles, 0) ? q.num_init : 0) +
                                       (own_frame(q, obstacles, 1) ? q.num_goal : 0));
  const double c = q.h1 * q.two_slack + q.h2 * q.obstacle_slack * n;
  const double limit = q.limit / (1.0 - kBoundRelativeSlack);
  const double x0 = (limit + c) / rho;
  const double scale = (std::abs(limit) + std::abs(c)) / rho;
  const double s0 = x0 + 1e-4 * std::abs(x0) + 1e-9 * scale + 1e-30;
  if (!(s0 < std::numeric_limits<double>::infinity()) || s0 != s0) return kNever;
  if (s0 <= 0.0) return 0.0f;  // only tasks at X = 0 can pass: the double test decides
  const double t = s0 * (1.0 + 0x1p-19);
  const float f = static_cast<float>(t);
  return static_cast<double>(f) < t ? std::bit_cast<float>(std::bit_cast<std::uint32_t>(f) + 1u)
                                    : f;
}

// The float missing-obstacle cost of `num` query obstacles, at most the double one (0 when it is
// not a float: the double test decides).
float missing_f(const LeafQuery& q, std::size_t num) {
  const double cost = q.missing_cost * static_cast<double>(num);
  if (!(cost > 0.0) || !(cost < 1e30)) return 0.0f;
  const float f = static_cast<float>(cost);
  return static_cast<double>(f) > cost ? std::nextafter(f, 0.0f) : f;
}
// What the float test of the own bounds needs: computed once per call, when a group first
// reaches that test (most calls of a query end before, and its divisions would cost more than
// the whole scan of such a leaf).
struct TotalTest {
  float reject = std::numeric_limits<float>::infinity();  // +inf: no such test
  float h1 = 0.0f, h2 = 0.0f;                             // the weights as floats
  float missing[2] = {};  // per frame, the missing-obstacle cost of the query's obstacles
};
[[gnu::noinline]] TotalTest total_test(const LeafQuery& q, const LeafObstacles* obstacles) {
  TotalTest t;
  t.reject = reject_total_above(q, obstacles);
  if (!(t.reject < std::numeric_limits<float>::infinity())) return t;
  t.h1 = static_cast<float>(q.h1);
  t.h2 = static_cast<float>(q.h2);
  t.missing[0] = missing_f(q, q.num_init);
  t.missing[1] = missing_f(q, q.num_goal);
  return t;
}

struct Scan {
  const LeafQuery& q;
  const std::uint16_t* block;
  const LeafObstacles* obstacles;
  std::size_t stride;
  float reject;
  bool frame[2];  // own_frame
  std::uint32_t* index;
  double* bound;
  std::size_t count = 0;
  bool total_known = false;
  TotalTest total;  // once total_known
};
// A group is the 8 tasks from `base`, those from base + from on, tested in two stages: a lane
// whose sum of roots over the coordinates read so far exceeds the threshold fails (the whole
// sum is at least as large), and when every lane does, the group's other rows are never read.
// Without ball joints the first stage is the init half (the float sum of two roots is at least
// either); with them it is the plain coordinates of both halves, whose bound rejects far more
// groups (on the humanoid's uniform workload 72 % against the init half's 30 %, for 10 of the
// 18 rows), then the ball blocks. The tasks' own obstacle bounds only for a group some task of
// which passes the rest.
// The first stage: the group's partial sums in gap2, and the lanes that pass them.
[[gnu::always_inline]] inline unsigned first_stage(const Scan& s, std::size_t base,
                                                   std::size_t from, F8 (&gap2)[2]) {
  const std::uint16_t* p = s.block + base;
  gap2[0] = F8{};
  gap2[1] = F8{};
  if (s.q.balls == 0) {
    // The init half alone first.
    add_plain_gap2(s.q, p, s.stride, 0, gap2[0]);
    F8 root = gap2[0];
    sqrt8(root);
    return lanes_at_most(root, s.reject, from);
  }
  // The plain coordinates of both halves first, then the ball blocks.
  add_plain_gap2_both(s.q, p, s.stride, gap2);
  return passing(gap2, s.reject, from);
}
// The tasks' own obstacle bounds of the lanes `keep` of a group that passed its configuration
// test (its squared gaps gap2, float root sum roots), and the exact test of the lanes that pass
// them. Not inlined: most groups end at the configuration test (last_stage), whose loop stays
// small.
[[gnu::noinline]] void own_stage(Scan& s, std::size_t base, std::size_t from, const F8 (&gap2)[2],
                                 const F8& roots, unsigned keep) {
  // The tasks' own bounds, per frame: the sum of the frames' is a lower bound of the whole
  // obstacle part (each frame's term is >= 0, so each frame's bound is taken at least 0),
  // which the leaf's bound (boxes over its tasks) rarely matches when obstacles move from task
  // to task. First in float for the whole group, frame by frame (the goal frame only for a
  // group some lane of which passes with the init frame's); the double bounds, as the test
  // of keep_if_passes needs them, only for the lanes that pass that. Without the float test
  // (own_float_test false, or weights a float cannot hold) both frames' roots are computed
  // and the double test alone decides.
  if (!s.total_known && (s.frame[0] || s.frame[1])) {
    s.total = total_test(s.q, s.obstacles);
    s.total_known = true;
  }
  const TotalTest& total = s.total;
  const bool test = total.reject < std::numeric_limits<float>::infinity();
  F8 own[2] = {}, x = {};
  if (test && total.h1 > 0.0f) x = total.h1 * roots;
  for (std::size_t frame = 0; frame < 2; ++frame) {
    if (!s.frame[frame]) continue;
    const float* query = frame == 0 ? s.q.init_obstacles : s.q.goal_obstacles;
    const std::size_t num = frame == 0 ? s.q.num_init : s.q.num_goal;
    const float* xyz = (frame == 0 ? s.obstacles->xyz : s.obstacles->goal_xyz) + base;
    const std::uint8_t* count = (frame == 0 ? s.obstacles->count : s.obstacles->goal_count) + base;
    own_roots(query, num, xyz, count, s.stride, own[frame]);
    if (!test) continue;
    // A task with no obstacle there: the missing-obstacle cost of the query's obstacles, as
    // own_obstacle_bound; with more than the slots: 0 (the double bound is >= 0). A select,
    // not a branch per lane: the counts vary from task to task.
    F8 n;
    for (std::size_t i = 0; i < kGroup; ++i) n[i] = static_cast<float>(count[i]);
    const F8 zero = {}, missing = zero + total.missing[frame];
    const F8 term = n <= static_cast<float>(kLeafObstacleSlots) ? own[frame] : zero;
    x += total.h2 * (n >= 1.0f ? term : missing);
    keep &= lanes_at_most(x, total.reject, from);
    if (keep == 0) return;
  }
  for (; keep != 0; keep &= keep - 1) {
    const auto i = static_cast<std::size_t>(__builtin_ctz(keep));
    const double b = config_bound(s.q, gap2[0][i], gap2[1][i]);
    double mine = 0.0;
    if (s.frame[0])
      mine = std::max(
          0.0, own_obstacle_bound(s.q, s.q.num_init, s.obstacles->count[base + i], own[0][i]));
    if (s.frame[1])
      mine += std::max(
          0.0, own_obstacle_bound(s.q, s.q.num_goal, s.obstacles->goal_count[base + i], own[1][i]));
    keep_if_passes(s.q, base + i, b, std::max(s.q.obstacle_bound, mine), s.index, s.bound, s.count);
  }
}

// The rest of the group's sums, then, for the lanes that pass them, own_stage.
[[gnu::always_inline]] inline void last_stage(Scan& s, std::size_t base, std::size_t from,
                                              F8 (&gap2)[2]) {
  const std::uint16_t* p = s.block + base;
  if (s.q.balls == 0) {
    add_plain_gap2(s.q, p, s.stride, 1, gap2[1]);
  } else {
    add_ball_gap2_both(s.q, p, s.stride, gap2);
  }
  F8 roots;
  root_sum(gap2, roots);
  const unsigned keep = lanes_at_most(roots, s.reject, from);
  if (keep != 0) own_stage(s, base, from, gap2, roots, keep);
}

[[gnu::always_inline]] inline std::size_t candidates(const LeafQuery& q, const std::uint16_t* block,
                                                     const LeafObstacles* obstacles,
                                                     std::size_t stride, std::size_t len,
                                                     std::uint32_t* index, double* bound) {
  Scan s{q,
         block,
         obstacles,
         stride,
         reject_above(q),
         {own_frame(q, obstacles, 0), own_frame(q, obstacles, 1)},
         index,
         bound,
         0,
         false,
         {}};
  if (len >= kGroup) {
    // The first stage of every group of the chunk before any branch on its outcome: the
    // groups' chains of additions overlap, and a mispredicted branch no longer waits for them.
    constexpr std::size_t kMaxGroups = (kMaxLeafChunk + kGroup - 1) / kGroup;
    F8 gap2[kMaxGroups][2];
    unsigned pass[kMaxGroups];
    const std::size_t groups = (len + kGroup - 1) / kGroup;
    // Group g starts at 8 g, the last at len - 8 (less the lanes the one before took).
    const auto start = [&](std::size_t g) { return std::min(g * kGroup, len - kGroup); };
    const auto from = [&](std::size_t g) { return g * kGroup - start(g); };
    for (std::size_t g = 0; g < groups; ++g) pass[g] = first_stage(s, start(g), from(g), gap2[g]);
    for (std::size_t g = 0; g < groups; ++g)
      if (pass[g] != 0) last_stage(s, start(g), from(g), gap2[g]);
  } else {
    for (std::size_t t0 = 0; t0 < len; ++t0) {  // fewer than 8 in all: no own obstacle bounds
      float gap2[2];
      half_gap2(q, block + t0, stride, 0, gap2[0]);
      half_gap2(q, block + t0, stride, 1, gap2[1]);
      if (std::sqrt(gap2[0]) + std::sqrt(gap2[1]) <= s.reject)
        keep_if_passes(q, t0, config_bound(q, gap2[0], gap2[1]), q.obstacle_bound, index, bound,
                       s.count);
    }
  }
  return s.count;
}

// The node scan (task_database.hpp): the 8 lanes as one F8 (one AVX register, two SSE2 ones
// on the baseline), operations and order as the scalar formula's, lane by lane.
constexpr std::size_t kL = kNodeLanes;
static_assert(kL == kGroup, "a node's lanes are one F8");

[[gnu::always_inline]] inline void config_roots(const NodeQuery& q, const std::uint16_t* fields,
                                                float* root) {
  const std::size_t dim = 2 * q.m;
  const std::uint16_t* lo = fields;
  const std::uint16_t* hi = fields + dim * kL;
  // The two halves side by side (independent chains of additions), each in its own order.
  F8 a0 = {}, a1 = {}, g0, g1;
  const std::size_t m = q.m;
  for (std::size_t k = 0; k < q.plain; ++k) {
    box_gap2(lo + k * kL, hi + k * kL, q.z[k], g0);
    box_gap2(lo + (m + k) * kL, hi + (m + k) * kL, q.z[m + k], g1);
    a0 += g0;
    a1 += g1;
  }
  for (std::size_t ball = 0; ball < q.balls; ++ball) {  // either sign: the closer
    F8 pos0 = {}, neg0 = {}, pos1 = {}, neg1 = {};
    for (std::size_t k = q.plain + 4 * ball; k < q.plain + 4 * ball + 4; ++k) {
      box_gap2(lo + k * kL, hi + k * kL, q.z[k], g0);
      box_gap2(lo + (m + k) * kL, hi + (m + k) * kL, q.z[m + k], g1);
      pos0 += g0;
      pos1 += g1;
      box_gap2(lo + k * kL, hi + k * kL, -q.z[k], g0);
      box_gap2(lo + (m + k) * kL, hi + (m + k) * kL, -q.z[m + k], g1);
      neg0 += g0;
      neg1 += g1;
    }
    a0 += neg0 < pos0 ? neg0 : pos0;
    a1 += neg1 < pos1 ? neg1 : pos1;
  }
  F8 r[2] = {a0, a1};
  sqrt8(r[0]);
  sqrt8(r[1]);
  const F8 sum = r[0] + r[1];
  std::memcpy(root, &sum, sizeof(sum));
}

[[gnu::always_inline]] inline void obstacle_roots(const NodeQuery& q, const std::uint16_t* fields,
                                                  float (*out)[kL]) {
  constexpr std::size_t kFrame = 2 * 3 * kBoxes;  // fields per frame: lo[3][4], hi[3][4]
  const float* query = q.obstacles;
  for (std::size_t frame = 0; frame < 2; ++frame) {
    const std::uint16_t* lo = fields + 4 * q.m * kL + frame * kFrame * kL;
    F8 sum;
    closest_box_roots<false>(query, q.num_obstacles[frame], lo, lo + (kFrame / 2) * kL, kL, sum);
    std::memcpy(out[frame], &sum, sizeof(sum));
    query += 3 * q.num_obstacles[frame];
  }
}

// The entry points of this instruction set.
std::size_t candidates_entry(const LeafQuery& q, const std::uint16_t* block,
                             const LeafObstacles* obstacles, std::size_t stride, std::size_t len,
                             std::uint32_t* index, double* bound) {
  return candidates(q, block, obstacles, stride, len, index, bound);
}
void config_roots_entry(const NodeQuery& q, const std::uint16_t* fields, float* root) {
  config_roots(q, fields, root);
}
void obstacle_roots_entry(const NodeQuery& q, const std::uint16_t* fields, float (*out)[kL]) {
  obstacle_roots(q, fields, out);
}
