#include "agp/collision/collision_checker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "agp/collision/geometry.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/model/data.hpp"
#include "agp/model/kinematics.hpp"
#include "kernel.hpp"
#include "kernel_batch.hpp"

namespace agp {

using collision_detail::BatchKernel;
using collision_detail::BatchScratch;
using collision_detail::BodyProgram;
using collision_detail::ChunkProgram;
using collision_detail::KernelCounts;
using collision_detail::KernelInput;
using collision_detail::kMaxBatchLanes;
using collision_detail::LinkProgram;
using collision_detail::Motion;
using collision_detail::ObstacleSet;
using collision_detail::SphereArrays;
using collision_detail::Workspace;

// ---------------------------------------------------------------------------- small pieces

CollisionCounters& CollisionCounters::operator+=(const CollisionCounters& o) {
  config_checks += o.config_checks;
  motion_checks += o.motion_checks;
  motion_configs += o.motion_configs;
  kernel_runs += o.kernel_runs;
  link_tests += o.link_tests;
  sphere_tests += o.sphere_tests;
  return *this;
}

CollisionCounters operator-(CollisionCounters a, const CollisionCounters& b) {
  a.config_checks -= b.config_checks;
  a.motion_checks -= b.motion_checks;
  a.motion_configs -= b.motion_configs;
  a.kernel_runs -= b.kernel_runs;
  a.link_tests -= b.link_tests;
  a.sphere_tests -= b.sphere_tests;
  return a;
}

std::string_view to_string(PairRule rule) {
  switch (rule) {
    case PairRule::kChecked:
      return "checked";
    case PairRule::kAdjacent:
      return "adjacent";
    case PairRule::kSrdf:
      return "srdf";
    case PairRule::kNever:
      return "never";
    case PairRule::kAlways:
      return "always";
    case PairRule::kOff:
      return "off";
  }
  return "unknown";
}

namespace {

void to_float12(const Iso3& X, float C[12]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) C[3 * i + j] = static_cast<float>(X.linear()(i, j));
    C[9 + i] = static_cast<float>(X.translation()(i));
  }
}

// Rotation taking z onto the unit axis a (so a revolute joint becomes a rotation about z).
Mat3 align_z_to(const Vec3& a) {
  return Quat::FromTwoVectors(Vec3::UnitZ(), a.normalized()).toRotationMatrix();
}

// Bounding sphere of a sphere set: centre of the extents' box, radius to the farthest surface.
Sphere bounding_sphere(const std::vector<Sphere>& spheres) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (const Sphere& s : spheres) {
    lo = lo.cwiseMin(s.center - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.center + Vec3::Constant(s.radius));
  }
  Sphere b;
  b.center = 0.5 * (lo + hi);
  for (const Sphere& s : spheres)
    b.radius = std::max(b.radius, (s.center - b.center).norm() + s.radius);
  return b;
}

// Slack added to the bounding spheres of sphere sets (links, chunks) in the kernel: the float
// centres of a bounding sphere and of its spheres round differently (about 1e-7 m), and a
// broad-phase test must never reject what one of its spheres would hit.
constexpr double kBoundSlack = 1e-5;

// Orders spheres (body frame, radii with the margin) chunk by chunk, chunks of at most kChunk
// spheres close together (median splits along the longest extent), and appends the chunks
// (sphere indices offset by s0) with their bounding spheres. One chunk gets `link_bound`.
void make_chunks(std::vector<Sphere>& spheres, int s0, const float link_bound[4],
                 std::vector<ChunkProgram>& out) {
  std::vector<std::pair<int, int>> ranges;
  auto split = [&](auto&& self, int b, int e) -> void {
    if (e - b <= collision_detail::kChunk) {
      ranges.emplace_back(b, e);
      return;
    }
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (int i = b; i < e; ++i) {
      lo = lo.cwiseMin(spheres[static_cast<std::size_t>(i)].center);
      hi = hi.cwiseMax(spheres[static_cast<std::size_t>(i)].center);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const auto first = spheres.begin() + b;
    std::sort(first, spheres.begin() + e,
              [&](const Sphere& x, const Sphere& y) { return x.center(axis) < y.center(axis); });
    const int m = b + (e - b) / 2;
    self(self, b, m);
    self(self, m, e);
  };
  split(split, 0, static_cast<int>(spheres.size()));
  for (const auto& [b, e] : ranges) {
    ChunkProgram c;
    c.s0 = s0 + b;
    c.s1 = s0 + e;
    if (ranges.size() == 1) {
      std::copy(link_bound, link_bound + 4, c.bs);
    } else {
      const Sphere bs =
          e - b == 1
              ? spheres[static_cast<std::size_t>(b)]
              : bounding_sphere(std::vector<Sphere>(spheres.begin() + b, spheres.begin() + e));
      c.bs[0] = static_cast<float>(bs.center.x());
      c.bs[1] = static_cast<float>(bs.center.y());
      c.bs[2] = static_cast<float>(bs.center.z());
      c.bs[3] = static_cast<float>(bs.radius + (e - b == 1 ? 0.0 : kBoundSlack));
    }
    out.push_back(c);
  }
}

bool finite(ConfigView q) {
  for (double x : q)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------- shared program

struct CollisionChecker::Shared {
  Model model;
  Group group;
  CollisionSettings settings;
  int nq = 0;
  Iso3 X_WK = Iso3::Identity();
  Iso3 X_KW = Iso3::Identity();
  std::vector<char> moving;  // per link
  std::vector<int> moving_links;
  std::vector<char> geometric;  // per link: has collision geometry
  std::vector<Iso3> X_KL;       // per link, at the fixed posture (exact for static links)
  std::vector<int> body_of;     // per link: body index, -1 if static
  std::vector<Iso3> X_BL;       // per moving link: pose of the link in its body's frame
  std::vector<BodyProgram> bodies;
  std::vector<Vec3> body_root_origin;  // per body: origin of its chain's first joint, in K
  std::vector<double> body_reach;      // per body: bound on |frame origin - root origin|
  std::vector<LinkProgram> links;      // robot links with geometry, ascending link index
  std::vector<ChunkProgram> chunks;    // of the robot links, link by link
  std::vector<int> program_of;         // per link: index into links, or -1
  SphereArrays spheres;                // robot spheres in body frames, radii + margin
  std::vector<std::vector<Sphere>> link_spheres;  // per link, link frame, no margin
  std::vector<Sphere> link_bound;                 // per link, link frame, no margin
  std::vector<LinkPair> pairs;
  std::vector<std::vector<int>> moving_partners;  // per program link: earlier program links
  std::vector<std::vector<int>> static_partners;  // per program link: static links
  std::vector<double> link_reach;                 // per program link
  std::vector<char> reduce_angle;                 // per group coordinate: continuous joint
};

namespace {

void classify_pairs(CollisionChecker::Shared& s,
                    const std::vector<std::pair<std::string, std::string>>& disabled,
                    const ConfigSpace& space);

}  // namespace

// ---------------------------------------------------------------------------- state

namespace {

// The batch kernel's scratch, copied with the checker.
struct ScratchPtr {
  std::unique_ptr<BatchScratch> p;
  ScratchPtr() : p(collision_detail::batch_kernel().make_scratch()) {}
  ScratchPtr(const ScratchPtr& o) : p(o.p->clone()) {}
  ScratchPtr& operator=(const ScratchPtr& o) {
    if (this != &o) p = o.p->clone();
    return *this;
  }
  ScratchPtr(ScratchPtr&&) noexcept = default;
  ScratchPtr& operator=(ScratchPtr&&) noexcept = default;
  ~ScratchPtr() = default;
};

}  // namespace

struct CollisionChecker::State {
  explicit State(const ConfigSpace& s) : space(s), batch(&collision_detail::batch_kernel()) {}
  ConfigSpace space;
  Environment environment;
  std::optional<AttachedObject> attached;
  std::vector<Sphere> attached_spheres;  // link frame, no margin
  // Kernel data: robot program plus the attached object, sets per program link.
  std::vector<LinkProgram> links;
  std::vector<ChunkProgram> chunks;
  SphereArrays spheres;
  std::vector<int> pair_begin, pair_other;
  std::vector<ObstacleSet> sets;
  std::vector<std::string> static_contacts;
  int num_static_primitives = 0;
  // Allowed contacts resolved: per obstacle, links (and -2 for the attached object).
  std::vector<std::vector<int>> allowed;
  Workspace<float> ws1;
  const BatchKernel* batch;
  ScratchPtr ws8;
  CollisionCounters counters;
  // Edge scratch (grown, never shrunk).
  std::vector<int> order;
  std::vector<std::pair<int, int>> queue;
  std::vector<double> qbuf;
  std::vector<float> lanes;  // nq x batch->lanes
};

namespace {

constexpr int kAttachedId = -2;

bool allowed_for(const std::vector<std::vector<int>>& allowed, int obstacle, int id) {
  const auto& v = allowed[static_cast<std::size_t>(obstacle)];
  return std::find(v.begin(), v.end(), id) != v.end();
}

}  // namespace

// ---------------------------------------------------------------------------- construction

CollisionChecker::CollisionChecker(
    const Model& model, const Group& group, const CollisionSettings& settings,
    const std::vector<std::pair<std::string, std::string>>& disabled) {
  settings.validate();
  auto sh = std::make_shared<Shared>();
  Shared& s = *sh;
  s.model = model;
  s.group = group;
  s.settings = settings;
  s.nq = group.nq;
  const int nl = model.num_links();
  AGP_DEMAND(group.fixed_posture.size() == model.nq(),
             "collision checker: group '" << group.name << "' fixed posture has "
                                          << group.fixed_posture.size() << " values, model '"
                                          << model.name() << "' has nq = " << model.nq());
  AGP_DEMAND(group.joints.size() == group.q_offsets.size(),
             "collision checker: group '" << group.name << "' has " << group.joints.size()
                                          << " joints but " << group.q_offsets.size()
                                          << " offsets");

  // Static poses: forward kinematics of the held posture, expressed in K = the root link frame.
  Data data(model);
  forward_kinematics(
      model, ConfigView(group.fixed_posture.data(), static_cast<std::size_t>(model.nq())), data);
  s.X_WK = data.X_WL[0];
  s.X_KW = s.X_WK.inverse();
  s.X_KL.resize(static_cast<std::size_t>(nl));
  for (int k = 0; k < nl; ++k)
    s.X_KL[static_cast<std::size_t>(k)] = s.X_KW * data.X_WL[static_cast<std::size_t>(k)];

  std::vector<int> group_index(static_cast<std::size_t>(nl), -1);
  for (std::size_t i = 0; i < group.joints.size(); ++i) {
    const int k = group.joints[i];
    AGP_DEMAND(k > 0 && k < nl, "collision checker: group '" << group.name << "' joint index " << k
                                                             << " out of range");
    group_index[static_cast<std::size_t>(k)] = static_cast<int>(i);
  }
  s.moving.assign(static_cast<std::size_t>(nl), 0);
  s.geometric.assign(static_cast<std::size_t>(nl), 0);
  s.body_of.assign(static_cast<std::size_t>(nl), -1);
  s.X_BL.assign(static_cast<std::size_t>(nl), Iso3::Identity());
  s.program_of.assign(static_cast<std::size_t>(nl), -1);
  s.link_spheres.assign(static_cast<std::size_t>(nl), {});
  s.link_bound.assign(static_cast<std::size_t>(nl), {});
  s.reduce_angle.assign(static_cast<std::size_t>(group.nq), 0);

  const VecX& qf = group.fixed_posture;
  const ConfigView q_fixed(qf.data(), static_cast<std::size_t>(qf.size()));
  for (int k = 0; k < nl; ++k) {
    const std::size_t ku = static_cast<std::size_t>(k);
    s.geometric[ku] = model.link(k).collision.empty() ? 0 : 1;
    if (k == 0) continue;
    const int p = model.parent_link(k);
    const std::size_t pu = static_cast<std::size_t>(p);
    const bool in_group = group_index[ku] >= 0 && model.joint(k).type != JointType::kFixed;
    s.moving[ku] = (in_group || s.moving[pu]) ? 1 : 0;
    if (!s.moving[ku]) continue;
    s.moving_links.push_back(k);
    const Joint& J = model.joint(k);
    if (in_group) {
      BodyProgram b;
      b.parent = s.moving[pu] ? s.body_of[pu] : -1;
      b.q = group.q_offsets[static_cast<std::size_t>(group_index[ku])];
      const Iso3 X_parent =
          s.moving[pu] ? s.X_BL[pu] : s.X_KL[pu];  // parent link in parent body (or K)
      Iso3 C = X_parent * J.X_PJ;
      Iso3 X_BL = Iso3::Identity();
      double travel = 0.0;
      switch (J.type) {
        case JointType::kRevolute:
        case JointType::kContinuous:
        case JointType::kPrismatic: {
          const Mat3 Ra = align_z_to(J.axis);
          C.linear() = C.linear() * Ra;
          X_BL.linear() = Ra.transpose();
          if (J.type == JointType::kPrismatic) {
            b.motion = Motion::kPrismatic;
            travel = std::max(std::abs(J.lower), std::abs(J.upper));
          } else {
            b.motion = Motion::kRevolute;
            if (J.type == JointType::kContinuous || J.lower < -2.0 * std::numbers::pi ||
                J.upper > 2.0 * std::numbers::pi)
              s.reduce_angle[static_cast<std::size_t>(b.q)] = 1;
          }
          break;
        }
        case JointType::kBall:
          b.motion = Motion::kBall;
          break;
        case JointType::kFixed:
          break;
      }
      to_float12(C, b.C);
      const int bi = static_cast<int>(s.bodies.size());
      if (b.parent < 0) {
        s.body_root_origin.push_back(C.translation());
        s.body_reach.push_back(travel);
      } else {
        const std::size_t bp = static_cast<std::size_t>(b.parent);
        s.body_root_origin.push_back(s.body_root_origin[bp]);
        s.body_reach.push_back(s.body_reach[bp] + C.translation().norm() + travel);
      }
      s.bodies.push_back(b);
      s.body_of[ku] = bi;
      s.X_BL[ku] = X_BL;
    } else {
      // Rigidly attached (fixed joint, or a joint outside the group held at its posture).
      s.body_of[ku] = s.body_of[pu];
      s.X_BL[ku] = s.X_BL[pu] * J.X_PJ * joint_transform(J, q_fixed);
    }
  }

  // Sphere model of the moving links.
  for (int k : s.moving_links) {
    const std::size_t ku = static_cast<std::size_t>(k);
    if (!s.geometric[ku]) continue;
    std::vector<Sphere>& cover = s.link_spheres[ku];
    for (const Geometry& g : model.link(k).collision) {
      validate_geometry(g, "link '" + model.link(k).name + "' collision geometry");
      const auto c = sphere_cover(g, settings.max_sphere_excess);
      cover.insert(cover.end(), c.begin(), c.end());
    }
    s.link_bound[ku] = bounding_sphere(cover);
    LinkProgram lp;
    lp.link = k;
    lp.body = s.body_of[ku];
    lp.s0 = s.spheres.size();
    const Iso3& X_BL = s.X_BL[ku];
    Sphere b = bounding_sphere(cover);
    if (cover.size() == 1) b = cover[0];
    const Vec3 bc = X_BL * b.center;
    lp.bs[0] = static_cast<float>(bc.x());
    lp.bs[1] = static_cast<float>(bc.y());
    lp.bs[2] = static_cast<float>(bc.z());
    lp.bs[3] = static_cast<float>(b.radius + settings.numeric_margin +
                                  (cover.size() == 1 ? 0.0 : kBoundSlack));
    std::vector<Sphere> body_spheres;
    for (const Sphere& sp : cover)
      body_spheres.push_back({X_BL * sp.center, sp.radius + settings.numeric_margin});
    lp.c0 = static_cast<int>(s.chunks.size());
    make_chunks(body_spheres, lp.s0, lp.bs, s.chunks);
    lp.c1 = static_cast<int>(s.chunks.size());
    for (const Sphere& sp : body_spheres) s.spheres.push(sp.center, sp.radius);
    lp.s1 = s.spheres.size();
    s.program_of[ku] = static_cast<int>(s.links.size());
    s.links.push_back(lp);
    double reach = 0.0;
    for (const Sphere& sp : cover) reach = std::max(reach, (X_BL * sp.center).norm() + sp.radius);
    s.link_reach.push_back(s.body_reach[static_cast<std::size_t>(lp.body)] + reach);
  }

  ConfigSpace space(model, group);
  classify_pairs(s, disabled, space);

  shared_ = std::move(sh);
  state_ = std::make_unique<State>(space);
  set_environment(Environment{});
}

namespace {

std::vector<std::pair<std::string, std::string>> pair_names(
    const Model& model, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : pairs) {
    AGP_DEMAND(a >= 0 && a < model.num_links() && b >= 0 && b < model.num_links(),
               "collision checker: disabled collision pair ("
                   << a << ", " << b << "): link index out of range (model '" << model.name()
                   << "' has " << model.num_links() << " links)");
    out.emplace_back(model.link(a).name, model.link(b).name);
  }
  return out;
}

}  // namespace

CollisionChecker::CollisionChecker(const Model& model, const Group& group,
                                   const CollisionSettings& settings,
                                   const std::vector<std::pair<int, int>>& disabled_pairs)
    : CollisionChecker(model, group, settings, pair_names(model, disabled_pairs)) {}

CollisionChecker::CollisionChecker(const CollisionChecker& o)
    : shared_(o.shared_), state_(std::make_unique<State>(*o.state_)) {}

CollisionChecker& CollisionChecker::operator=(const CollisionChecker& o) {
  if (this != &o) {
    shared_ = o.shared_;
    state_ = std::make_unique<State>(*o.state_);
  }
  return *this;
}

CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;
CollisionChecker::~CollisionChecker() = default;

// ---------------------------------------------------------------------------- pair rules

namespace {

// Links whose tree path to k crosses only links without geometry (MoveIt's adjacency, with
// geometry-less links contracted).
std::vector<int> adjacent_links(const CollisionChecker::Shared& s, int k) {
  const Model& m = s.model;
  std::vector<int> out;
  std::vector<int> stack;
  std::vector<char> seen(static_cast<std::size_t>(m.num_links()), 0);
  seen[static_cast<std::size_t>(k)] = 1;
  stack.push_back(k);
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    std::vector<int> nbrs = m.link(u).children;
    if (u > 0) nbrs.push_back(m.parent_link(u));
    for (int v : nbrs) {
      const std::size_t vu = static_cast<std::size_t>(v);
      if (v < 0 || seen[vu]) continue;
      seen[vu] = 1;
      if (s.geometric[vu]) {
        out.push_back(v);
      } else {
        stack.push_back(v);
      }
    }
  }
  return out;
}

void classify_pairs(CollisionChecker::Shared& s,
                    const std::vector<std::pair<std::string, std::string>>& disabled,
                    const ConfigSpace& space) {
  const Model& m = s.model;
  const int nl = m.num_links();
  auto index = [&](int a, int b) {
    return static_cast<std::size_t>(a) * static_cast<std::size_t>(nl) + static_cast<std::size_t>(b);
  };
  std::vector<char> adjacent(static_cast<std::size_t>(nl) * static_cast<std::size_t>(nl), 0);
  std::vector<char> srdf(adjacent.size(), 0);
  for (int k = 0; k < nl; ++k) {
    if (!s.geometric[static_cast<std::size_t>(k)]) continue;
    for (int v : adjacent_links(s, k)) adjacent[index(k, v)] = adjacent[index(v, k)] = 1;
  }
  for (const auto& [na, nb] : disabled) {
    const auto a = m.find_link(na);
    const auto b = m.find_link(nb);
    AGP_DEMAND(a.has_value(), "collision checker: disabled collision pair ('"
                                  << na << "', '" << nb << "'): no link '" << na << "' in model '"
                                  << m.name() << "'");
    AGP_DEMAND(b.has_value(), "collision checker: disabled collision pair ('"
                                  << na << "', '" << nb << "'): no link '" << nb << "' in model '"
                                  << m.name() << "'");
    srdf[index(*a, *b)] = srdf[index(*b, *a)] = 1;
  }
  std::vector<std::size_t> sampled;
  for (int a = 0; a < nl; ++a) {
    for (int b = a + 1; b < nl; ++b) {
      const std::size_t au = static_cast<std::size_t>(a), bu = static_cast<std::size_t>(b);
      if (!s.geometric[au] || !s.geometric[bu]) continue;
      if (!s.moving[au] && !s.moving[bu]) continue;
      LinkPair p;
      p.link_a = a;
      p.link_b = b;
      if (adjacent[index(a, b)]) {
        p.rule = PairRule::kAdjacent;
      } else if (srdf[index(a, b)]) {
        p.rule = PairRule::kSrdf;
      } else if (!s.settings.self_collision) {
        p.rule = PairRule::kOff;
      } else if (s.settings.self_collision_samples > 0) {
        p.samples_in_collision = 0;
        sampled.push_back(s.pairs.size());
      }
      s.pairs.push_back(p);
    }
  }

  // Sampling (MoveIt setup assistant): pairs never or always in collision over N random
  // configurations are disabled. The sphere model is sampled, i.e. what is actually checked: a
  // pair whose covers always overlap (e.g. a shoulder cylinder inside the chest box) would
  // otherwise report every configuration in collision.
  const int n = s.settings.self_collision_samples;
  if (!sampled.empty() && n > 0) {
    Rng rng(s.settings.seed);
    Data data(m);
    VecX q_full = s.group.fixed_posture;
    std::vector<double> q(static_cast<std::size_t>(s.group.nq));
    std::vector<std::vector<Vec3>> centers(static_cast<std::size_t>(nl));
    std::vector<Vec3> bound_center(static_cast<std::size_t>(nl));
    std::vector<std::size_t> open = sampled;  // pairs still possibly never or always
    const double margin = s.settings.numeric_margin;
    for (int it = 0; it < n && !open.empty(); ++it) {
      space.sample_uniform(rng, q);
      s.group.to_full(m, q, q_full);
      forward_kinematics(m, ConfigView(q_full.data(), static_cast<std::size_t>(q_full.size())),
                         data);
      for (int k : s.moving_links) {
        const std::size_t ku = static_cast<std::size_t>(k);
        if (!s.geometric[ku]) continue;
        const Iso3& X = data.X_WL[ku];
        centers[ku].resize(s.link_spheres[ku].size());
        for (std::size_t i = 0; i < s.link_spheres[ku].size(); ++i)
          centers[ku][i] = X * s.link_spheres[ku][i].center;
        bound_center[ku] = X * s.link_bound[ku].center;
      }
      std::size_t w = 0;
      for (std::size_t oi = 0; oi < open.size(); ++oi) {
        LinkPair& p = s.pairs[open[oi]];
        const std::size_t au = static_cast<std::size_t>(p.link_a),
                          bu = static_cast<std::size_t>(p.link_b);
        bool hit = false;
        if (s.moving[au] && s.moving[bu]) {
          const double rr = s.link_bound[au].radius + s.link_bound[bu].radius + 2.0 * margin;
          if ((bound_center[au] - bound_center[bu]).squaredNorm() <= rr * rr) {
            for (std::size_t i = 0; i < centers[au].size() && !hit; ++i)
              for (std::size_t j = 0; j < centers[bu].size() && !hit; ++j) {
                const double r =
                    s.link_spheres[au][i].radius + s.link_spheres[bu][j].radius + 2.0 * margin;
                hit = (centers[au][i] - centers[bu][j]).squaredNorm() <= r * r;
              }
          }
        } else {
          const std::size_t mv = s.moving[au] ? au : bu;
          const std::size_t st = s.moving[au] ? bu : au;
          for (const Geometry& g : m.link(static_cast<int>(st)).collision) {
            if (hit) break;
            if (!sphere_meets_primitive(g, data.X_WL[st], bound_center[mv],
                                        s.link_bound[mv].radius + margin))
              continue;
            for (std::size_t i = 0; i < centers[mv].size() && !hit; ++i)
              hit = sphere_meets_primitive(g, data.X_WL[st], centers[mv][i],
                                           s.link_spheres[mv][i].radius + margin);
          }
        }
        if (hit) ++p.samples_in_collision;
        const bool mixed = p.samples_in_collision > 0 && p.samples_in_collision < it + 1;
        if (!mixed) open[w++] = open[oi];
      }
      open.resize(w);
    }
    // A pair seen both in and out of collision stops being sampled, so its count is the
    // number of collisions until then; never/always pairs were sampled n times.
    for (std::size_t pi : sampled) {
      LinkPair& p = s.pairs[pi];
      if (p.samples_in_collision == 0) {
        p.rule = PairRule::kNever;
      } else if (p.samples_in_collision == n) {
        p.rule = PairRule::kAlways;
      }
    }
  }

  // Checked pairs into per-link partner lists.
  s.moving_partners.assign(s.links.size(), {});
  s.static_partners.assign(s.links.size(), {});
  for (const LinkPair& p : s.pairs) {
    if (p.rule != PairRule::kChecked) continue;
    const std::size_t au = static_cast<std::size_t>(p.link_a),
                      bu = static_cast<std::size_t>(p.link_b);
    if (s.moving[au] && s.moving[bu]) {
      // Later program link lists the earlier one.
      const int pa = s.program_of[au], pb = s.program_of[bu];
      s.moving_partners[static_cast<std::size_t>(std::max(pa, pb))].push_back(std::min(pa, pb));
    } else {
      const std::size_t mv = s.moving[au] ? au : bu;
      const int st = s.moving[au] ? p.link_b : p.link_a;
      s.static_partners[static_cast<std::size_t>(s.program_of[mv])].push_back(st);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------- environment

namespace {

void add_to_set(ObstacleSet& set, const Geometry& g, const Iso3& X_KO) {
  set.add(g, X_KO * g.X_LG);
}

}  // namespace

void CollisionChecker::set_environment(const Environment& environment) {
  const Shared& s = *shared_;
  State& st = *state_;
  for (const Obstacle& o : environment.obstacles)
    validate_geometry(o.geometry, "obstacle '" + o.name + "'");
  std::vector<std::vector<int>> allowed(environment.obstacles.size());
  for (const AllowedContact& c : environment.allowed) {
    bool found = false;
    int id = 0;
    if (const auto k = s.model.find_link(c.link)) {
      id = *k;
    } else {
      AGP_DEMAND(st.attached.has_value() && st.attached->name == c.link,
                 "allowed contact ('" << c.obstacle << "', '" << c.link << "'): '" << c.link
                                      << "' is neither a link of model '" << s.model.name()
                                      << "' nor the attached object (attach it first)");
      id = kAttachedId;
    }
    for (std::size_t i = 0; i < environment.obstacles.size(); ++i) {
      if (environment.obstacles[i].name == c.obstacle) {
        allowed[i].push_back(id);
        found = true;
      }
    }
    AGP_DEMAND(found, "allowed contact ('" << c.obstacle << "', '" << c.link
                                           << "'): no obstacle named '" << c.obstacle << "'");
  }
  st.environment = environment;
  st.allowed = std::move(allowed);
  rebuild_program();  // the held object's sphere cover is kept: it depends on the object only
}

void CollisionChecker::set_attached(std::optional<AttachedObject> object) {
  const Shared& s = *shared_;
  State& st = *state_;
  const Model& m = s.model;
  const double e = s.settings.max_sphere_excess;
  st.attached_spheres.clear();
  if (object) {
    AGP_DEMAND(object->link >= 0 && object->link < m.num_links(),
               "attached object '" << object->name << "': link index " << object->link
                                   << " out of range (model '" << m.name() << "' has "
                                   << m.num_links() << " links)");
    for (int t : object->touch_links)
      AGP_DEMAND(t >= 0 && t < m.num_links(), "attached object '" << object->name
                                                                  << "': touch link index " << t
                                                                  << " out of range");
    validate_geometry(object->geometry, "attached object '" + object->name + "'");
    st.attached_spheres = sphere_cover(object->geometry, e);
  }
  st.attached = std::move(object);
  rebuild_program();
}

// The kernel's program (links, chunks, spheres, link pairs, obstacle sets, static contacts)
// from the model, the environment and the held object with its sphere cover (set_attached).
void CollisionChecker::rebuild_program() {
  const Shared& s = *shared_;
  State& st = *state_;
  const Model& m = s.model;
  const double margin = s.settings.numeric_margin;
  const bool has_obj = st.attached.has_value();
  const int obj_link = has_obj ? st.attached->link : -1;
  const bool obj_moving = has_obj && s.moving[static_cast<std::size_t>(obj_link)];
  auto obj_touches = [&](int link) {
    if (!has_obj) return false;
    if (link == obj_link) return true;
    const auto& t = st.attached->touch_links;
    return std::find(t.begin(), t.end(), link) != t.end();
  };

  // Program: robot links plus the attached object as a last pseudo-link.
  st.links = s.links;
  st.chunks = s.chunks;
  st.spheres = s.spheres;
  const int n_robot = static_cast<int>(s.links.size());
  st.pair_begin.assign(1, 0);
  st.pair_other.clear();
  for (int i = 0; i < n_robot; ++i) {
    for (int o : s.moving_partners[static_cast<std::size_t>(i)]) st.pair_other.push_back(o);
    st.pair_begin.push_back(static_cast<int>(st.pair_other.size()));
  }
  double attached_reach = 0.0;
  if (obj_moving) {
    const std::size_t lu = static_cast<std::size_t>(obj_link);
    LinkProgram lp;
    lp.link = -1;
    lp.body = s.body_of[lu];
    lp.s0 = st.spheres.size();
    std::vector<Sphere> body_frame, body_spheres;
    for (const Sphere& sp : st.attached_spheres) {
      const Vec3 c = s.X_BL[lu] * sp.center;
      body_frame.push_back({c, sp.radius});
      body_spheres.push_back({c, sp.radius + margin});
      attached_reach = std::max(attached_reach, c.norm() + sp.radius);
    }
    Sphere b = body_frame.size() == 1 ? body_frame[0] : bounding_sphere(body_frame);
    lp.bs[0] = static_cast<float>(b.center.x());
    lp.bs[1] = static_cast<float>(b.center.y());
    lp.bs[2] = static_cast<float>(b.center.z());
    lp.bs[3] = static_cast<float>(b.radius + margin + (body_frame.size() == 1 ? 0.0 : kBoundSlack));
    lp.c0 = static_cast<int>(st.chunks.size());
    make_chunks(body_spheres, lp.s0, lp.bs, st.chunks);
    lp.c1 = static_cast<int>(st.chunks.size());
    for (const Sphere& sp : body_spheres) st.spheres.push(sp.center, sp.radius);
    lp.s1 = st.spheres.size();
    attached_reach += s.body_reach[static_cast<std::size_t>(lp.body)];
    // The object's body must be computed before it: it is (it is the last link).
    st.links.push_back(lp);
    for (int i = 0; i < n_robot; ++i)
      if (!obj_touches(s.links[static_cast<std::size_t>(i)].link)) st.pair_other.push_back(i);
    st.pair_begin.push_back(static_cast<int>(st.pair_other.size()));
  }

  // Obstacle sets per program link: the world obstacles within reach and not allowed, plus the
  // exact primitives of the checked static links (and of an object attached to a static link).
  const auto& obstacles = st.environment.obstacles;
  st.sets.assign(st.links.size(), ObstacleSet{});
  st.num_static_primitives = 0;
  for (int k = 0; k < m.num_links(); ++k)
    if (!s.moving[static_cast<std::size_t>(k)])
      st.num_static_primitives += static_cast<int>(m.link(k).collision.size());
  for (std::size_t li = 0; li < st.links.size(); ++li) {
    const LinkProgram& lp = st.links[li];
    const bool is_obj = lp.link < 0;
    const int id = is_obj ? kAttachedId : lp.link;
    const Vec3& origin = s.body_root_origin[static_cast<std::size_t>(lp.body)];
    const double reach = (is_obj ? attached_reach : s.link_reach[li]) + 1e-6;
    ObstacleSet& set = st.sets[li];
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      if (allowed_for(st.allowed, static_cast<int>(o), id)) continue;
      const Geometry& g = obstacles[o].geometry;
      if (distance_to_primitive(g, s.X_KW, origin) > reach) continue;  // out of reach
      add_to_set(set, g, s.X_KW);
    }
    if (is_obj) {
      for (int k = 0; k < m.num_links(); ++k) {
        if (s.moving[static_cast<std::size_t>(k)] || obj_touches(k)) continue;
        for (const Geometry& g : m.link(k).collision)
          add_to_set(set, g, s.X_KL[static_cast<std::size_t>(k)]);
      }
    } else {
      for (int k : s.static_partners[li])
        for (const Geometry& g : m.link(k).collision)
          add_to_set(set, g, s.X_KL[static_cast<std::size_t>(k)]);
      if (has_obj && !obj_moving && !obj_touches(lp.link))
        add_to_set(set, st.attached->geometry, s.X_KL[static_cast<std::size_t>(obj_link)]);
    }
    set.finish();
  }

  // Constant contacts of the static body with the world.
  st.static_contacts.clear();
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const Geometry& go = obstacles[o].geometry;
    for (int k = 0; k < m.num_links(); ++k) {
      if (s.moving[static_cast<std::size_t>(k)] || allowed_for(st.allowed, static_cast<int>(o), k))
        continue;
      for (const Geometry& g : m.link(k).collision) {
        if (primitives_intersect(g, s.X_KL[static_cast<std::size_t>(k)], go, s.X_KW)) {
          st.static_contacts.push_back("link '" + m.link(k).name + "' - obstacle '" +
                                       obstacles[o].name + "'");
          break;
        }
      }
    }
    if (has_obj && !obj_moving && !allowed_for(st.allowed, static_cast<int>(o), kAttachedId) &&
        primitives_intersect(st.attached->geometry, s.X_KL[static_cast<std::size_t>(obj_link)], go,
                             s.X_KW))
      st.static_contacts.push_back("attached object '" + st.attached->name + "' - obstacle '" +
                                   obstacles[o].name + "'");
  }

  st.ws1.resize(static_cast<int>(s.bodies.size()), st.spheres.size(),
                static_cast<int>(st.links.size()), static_cast<int>(st.chunks.size()), s.nq);
  st.ws8.p->resize(static_cast<int>(s.bodies.size()), st.spheres.size(),
                   static_cast<int>(st.links.size()), static_cast<int>(st.chunks.size()), s.nq);
  st.lanes.assign(static_cast<std::size_t>(s.nq * kMaxBatchLanes), 0.0f);
  st.qbuf.assign(static_cast<std::size_t>(s.nq), 0.0);
}

// ---------------------------------------------------------------------------- queries

namespace {

KernelInput make_input(const CollisionChecker::Shared& s, const CollisionChecker::State& st) {
  KernelInput in;
  in.bodies = s.bodies.data();
  in.num_bodies = static_cast<int>(s.bodies.size());
  in.links = st.links.data();
  in.num_links = static_cast<int>(st.links.size());
  in.chunks = st.chunks.data();
  in.num_chunks = static_cast<int>(st.chunks.size());
  in.sx = st.spheres.x.data();
  in.sy = st.spheres.y.data();
  in.sz = st.spheres.z.data();
  in.sr = st.spheres.r.data();
  in.sets = st.sets.data();
  in.pair_begin = st.pair_begin.data();
  in.pair_other = st.pair_other.data();
  in.num_spheres = st.spheres.size();
  in.nq = s.nq;
  return in;
}

// A configuration of the wrong size is a programming error, but reading past it would be worse.
inline void demand_size(const CollisionChecker::Shared& s, ConfigView q, const char* what) {
  AGP_DEMAND(static_cast<int>(q.size()) == s.nq, what << ": configuration has " << q.size()
                                                      << " values, group '" << s.group.name
                                                      << "' has nq = " << s.nq);
}

inline float coordinate(const CollisionChecker::Shared& s, int c, double v) {
  if (s.reduce_angle[static_cast<std::size_t>(c)]) v = std::remainder(v, 2.0 * std::numbers::pi);
  return static_cast<float>(v);
}

void add_counts(CollisionCounters& c, const KernelCounts& k, int lanes) {
  ++c.kernel_runs;
  c.link_tests += k.link_tests * static_cast<std::uint64_t>(lanes);
  c.sphere_tests += k.sphere_tests * static_cast<std::uint64_t>(lanes);
}

// Interior indices 1..n-1 in bisection order: n/2, then n/4 and 3n/4, ... (each once).
void bisection_order(int n, std::vector<int>& order, std::vector<std::pair<int, int>>& queue) {
  order.clear();
  queue.clear();
  queue.emplace_back(0, n);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    if (hi - lo < 2) continue;
    const int mid = lo + (hi - lo) / 2;
    order.push_back(mid);
    queue.emplace_back(lo, mid);
    queue.emplace_back(mid, hi);
  }
}

}  // namespace

CollisionKernelInfo collision_batch_kernel() {
  const collision_detail::BatchKernel& k = collision_detail::batch_kernel();
  return {k.name, k.lanes};
}

std::string CollisionKernelInfo::description() const {
  return "collision kernel " + name + " (" + std::to_string(lanes) + " lanes)";
}

int CollisionChecker::motion_segments(ConfigView a, ConfigView b) const {
  demand_size(*shared_, a, "motion_segments");
  demand_size(*shared_, b, "motion_segments");
  const double d = state_->space.distance(a, b);
  if (!(d > 0.0)) return 1;
  const double n = std::ceil(d / shared_->settings.edge_resolution);
  return static_cast<int>(std::clamp(n, 1.0, 1e7));
}

bool CollisionChecker::is_valid(ConfigView q) {
  const Shared& s = *shared_;
  State& st = *state_;
  ++st.counters.config_checks;
  demand_size(s, q, "is_valid");
  if (!finite(q) || !st.static_contacts.empty()) return false;
  for (int c = 0; c < s.nq; ++c)
    st.ws1.q[static_cast<std::size_t>(c)] = coordinate(s, c, q[static_cast<std::size_t>(c)]);
  KernelCounts k;
  const bool hit = collision_detail::run_kernel<float, true>(make_input(s, st), st.ws1, true, k);
  add_counts(st.counters, k, 1);
  return !hit;
}

namespace {

// Fills lane `l` of the batch with configuration q.
inline void put_lane(const CollisionChecker::Shared& s, std::vector<float>& lanes, int width, int l,
                     const double* q) {
  for (int c = 0; c < s.nq; ++c)
    lanes[static_cast<std::size_t>(c * width + l)] = coordinate(s, c, q[c]);
}

}  // namespace

bool CollisionChecker::is_motion_valid(ConfigView a, ConfigView b) {
  const Shared& s = *shared_;
  State& st = *state_;
  ++st.counters.motion_checks;
  demand_size(s, a, "is_motion_valid");
  demand_size(s, b, "is_motion_valid");
  if (!finite(a) || !finite(b) || !st.static_contacts.empty()) return false;
  const int n = motion_segments(a, b);
  if (n <= 1) return true;
  bisection_order(n, st.order, st.queue);
  const KernelInput in = make_input(s, st);
  const double inv_n = 1.0 / n;
  const ConfigSpan qbuf(st.qbuf.data(), st.qbuf.size());
  const int width = st.batch->lanes;
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t start = 0; start < st.order.size(); start += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, st.order.size() - start));
    for (int l = 0; l < count; ++l) {
      st.space.interpolate(a, b, st.order[start + static_cast<std::size_t>(l)] * inv_n, qbuf);
      put_lane(s, st.lanes, width, l, st.qbuf.data());
    }
    KernelCounts k;
    const unsigned hit = st.batch->check(in, *st.ws8.p, st.lanes.data(), count, true, k);
    add_counts(st.counters, k, count);
    st.counters.motion_configs += static_cast<std::uint64_t>(count);
    if (hit != 0) return false;
  }
  return true;
}

LastValid CollisionChecker::last_valid(ConfigView a, ConfigView b) {
  const Shared& s = *shared_;
  State& st = *state_;
  ++st.counters.motion_checks;
  demand_size(s, a, "last_valid");
  demand_size(s, b, "last_valid");
  if (!finite(a) || !finite(b) || !st.static_contacts.empty()) return {false, 0.0};
  const int n = motion_segments(a, b);
  const KernelInput in = make_input(s, st);
  const double inv_n = 1.0 / n;
  const ConfigSpan qbuf(st.qbuf.data(), st.qbuf.size());
  const int width = st.batch->lanes;
  for (int start = 1; start <= n; start += width) {
    const int count = std::min(width, n - start + 1);
    for (int l = 0; l < count; ++l) {
      const int i = start + l;
      if (i == n) {
        put_lane(s, st.lanes, width, l, b.data());
      } else {
        st.space.interpolate(a, b, i * inv_n, qbuf);
        put_lane(s, st.lanes, width, l, st.qbuf.data());
      }
    }
    KernelCounts k;
    const unsigned bits = st.batch->check(in, *st.ws8.p, st.lanes.data(), count, false, k);
    add_counts(st.counters, k, count);
    st.counters.motion_configs += static_cast<std::uint64_t>(count);
    if (bits != 0) {
      const int first = start + std::countr_zero(bits);
      return {false, (first - 1) * inv_n};
    }
  }
  return {true, 1.0};
}

void CollisionChecker::check_many(std::span<const double> configs, std::span<std::uint8_t> valid) {
  const Shared& s = *shared_;
  State& st = *state_;
  AGP_DEMAND(s.nq > 0 && configs.size() % static_cast<std::size_t>(s.nq) == 0,
             "check_many: " << configs.size() << " values is not a multiple of nq = " << s.nq);
  const std::size_t count_total = configs.size() / static_cast<std::size_t>(s.nq);
  AGP_DEMAND(valid.size() == count_total, "check_many: " << count_total << " configurations but "
                                                         << valid.size() << " result slots");
  st.counters.config_checks += count_total;
  const KernelInput in = make_input(s, st);
  std::fill(st.qbuf.begin(), st.qbuf.end(), 0.0);  // stands in for non-finite configurations
  const double* zero = st.qbuf.data();
  const int width = st.batch->lanes;
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t start = 0; start < count_total; start += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, count_total - start));
    unsigned bad = 0;
    for (int l = 0; l < count; ++l) {
      const ConfigView q =
          configs.subspan((start + static_cast<std::size_t>(l)) * static_cast<std::size_t>(s.nq),
                          static_cast<std::size_t>(s.nq));
      if (!finite(q)) {
        bad |= 1u << l;
        put_lane(s, st.lanes, width, l, zero);
      } else {
        put_lane(s, st.lanes, width, l, q.data());
      }
    }
    unsigned hit_bits = 0;
    if (st.static_contacts.empty()) {
      KernelCounts k;
      hit_bits = st.batch->check(in, *st.ws8.p, st.lanes.data(), count, false, k);
      add_counts(st.counters, k, count);
    } else {
      hit_bits = (1u << count) - 1u;
    }
    hit_bits |= bad;
    for (int l = 0; l < count; ++l)
      valid[start + static_cast<std::size_t>(l)] = ((hit_bits >> l) & 1u) != 0 ? 0 : 1;
  }
}

double CollisionChecker::sphere_kinematics(std::span<const double> configs, bool batch) {
  const Shared& s = *shared_;
  State& st = *state_;
  AGP_DEMAND(
      s.nq > 0 && configs.size() % static_cast<std::size_t>(s.nq) == 0,
      "sphere_kinematics: " << configs.size() << " values is not a multiple of nq = " << s.nq);
  const std::size_t count_total = configs.size() / static_cast<std::size_t>(s.nq);
  const KernelInput in = make_input(s, st);
  const int last = st.spheres.size() - 1;
  double sum = 0.0;
  if (last < 0) return sum;
  if (!batch) {
    for (std::size_t i = 0; i < count_total; ++i) {
      const double* q = configs.data() + i * static_cast<std::size_t>(s.nq);
      for (int c = 0; c < s.nq; ++c) st.ws1.q[static_cast<std::size_t>(c)] = coordinate(s, c, q[c]);
      collision_detail::sphere_kinematics(in, st.ws1);
      sum += static_cast<double>(st.ws1.wx[static_cast<std::size_t>(last)]);
    }
    return sum;
  }
  const int width = st.batch->lanes;
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t start = 0; start < count_total; start += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, count_total - start));
    for (int l = 0; l < count; ++l)
      put_lane(
          s, st.lanes, width, l,
          configs.data() + (start + static_cast<std::size_t>(l)) * static_cast<std::size_t>(s.nq));
    sum += static_cast<double>(st.batch->kinematics(in, *st.ws8.p, st.lanes.data(), count, last));
  }
  return sum;
}

// ---------------------------------------------------------------------------- reference path

std::vector<Contact> CollisionChecker::contacts(ConfigView q) const {
  const Shared& s = *shared_;
  const State& st = *state_;
  const Model& m = s.model;
  std::vector<Contact> out;
  for (const std::string& c : st.static_contacts) out.push_back({"static", c});
  Data data(m);
  VecX q_full = s.group.fixed_posture;
  s.group.to_full(m, q, q_full);
  forward_kinematics(m, ConfigView(q_full.data(), static_cast<std::size_t>(q_full.size())), data);
  const double margin = s.settings.numeric_margin;
  const auto& obstacles = st.environment.obstacles;
  // World spheres of every moving link with geometry, and of the attached object (id -2).
  struct Body {
    int id;
    std::string name;
    std::vector<Vec3> c;
    std::vector<double> r;
  };
  std::vector<Body> bodies;
  for (int k : s.moving_links) {
    const std::size_t ku = static_cast<std::size_t>(k);
    if (!s.geometric[ku]) continue;
    Body b{k, m.link(k).name, {}, {}};
    for (const Sphere& sp : s.link_spheres[ku]) {
      b.c.push_back(data.X_WL[ku] * sp.center);
      b.r.push_back(sp.radius + margin);
    }
    bodies.push_back(std::move(b));
  }
  const bool has_obj = st.attached.has_value();
  const int obj_link = has_obj ? st.attached->link : -1;
  const bool obj_moving = has_obj && s.moving[static_cast<std::size_t>(obj_link)];
  auto obj_touches = [&](int link) {
    if (!has_obj) return false;
    if (link == obj_link) return true;
    const auto& t = st.attached->touch_links;
    return std::find(t.begin(), t.end(), link) != t.end();
  };
  if (obj_moving) {
    Body b{kAttachedId, st.attached->name, {}, {}};
    for (const Sphere& sp : st.attached_spheres) {
      b.c.push_back(data.X_WL[static_cast<std::size_t>(obj_link)] * sp.center);
      b.r.push_back(sp.radius + margin);
    }
    bodies.push_back(std::move(b));
  }
  auto meets = [&](const Body& b, const Geometry& g, const Iso3& X_WO) {
    for (std::size_t i = 0; i < b.c.size(); ++i)
      if (sphere_meets_primitive(g, X_WO, b.c[i], b.r[i])) return true;
    return false;
  };
  for (const Body& b : bodies) {
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      if (allowed_for(st.allowed, static_cast<int>(o), b.id)) continue;
      if (meets(b, obstacles[o].geometry, Iso3::Identity()))
        out.push_back({b.name, "obstacle '" + obstacles[o].name + "'"});
    }
  }
  // Robot-static and robot-robot pairs.
  std::vector<std::size_t> body_index(static_cast<std::size_t>(m.num_links()), 0);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].id >= 0) body_index[static_cast<std::size_t>(bodies[i].id)] = i;
  for (const LinkPair& p : s.pairs) {
    if (p.rule != PairRule::kChecked) continue;
    const bool ma = s.moving[static_cast<std::size_t>(p.link_a)] != 0;
    const bool mb = s.moving[static_cast<std::size_t>(p.link_b)] != 0;
    if (ma && mb) {
      const Body& A = bodies[body_index[static_cast<std::size_t>(p.link_a)]];
      const Body& B = bodies[body_index[static_cast<std::size_t>(p.link_b)]];
      bool hit = false;
      for (std::size_t i = 0; i < A.c.size() && !hit; ++i)
        for (std::size_t j = 0; j < B.c.size() && !hit; ++j)
          hit = (A.c[i] - B.c[j]).norm() <= A.r[i] + B.r[j];
      if (hit) out.push_back({A.name, "link '" + B.name + "'"});
    } else {
      const Body& A = bodies[body_index[static_cast<std::size_t>(ma ? p.link_a : p.link_b)]];
      const int stl = ma ? p.link_b : p.link_a;
      for (const Geometry& g : m.link(stl).collision)
        if (meets(A, g, data.X_WL[static_cast<std::size_t>(stl)])) {
          out.push_back({A.name, "link '" + m.link(stl).name + "'"});
          break;
        }
    }
  }
  if (has_obj) {
    if (obj_moving) {
      const Body& O = bodies.back();
      for (const Body& b : bodies) {
        if (b.id == kAttachedId || obj_touches(b.id)) continue;
        bool hit = false;
        for (std::size_t i = 0; i < O.c.size() && !hit; ++i)
          for (std::size_t j = 0; j < b.c.size() && !hit; ++j)
            hit = (O.c[i] - b.c[j]).norm() <= O.r[i] + b.r[j];
        if (hit) out.push_back({O.name, "link '" + b.name + "'"});
      }
      for (int k = 0; k < m.num_links(); ++k) {
        if (s.moving[static_cast<std::size_t>(k)] || obj_touches(k)) continue;
        for (const Geometry& g : m.link(k).collision)
          if (meets(O, g, data.X_WL[static_cast<std::size_t>(k)])) {
            out.push_back({O.name, "link '" + m.link(k).name + "'"});
            break;
          }
      }
    } else {
      const Iso3& X_WO = data.X_WL[static_cast<std::size_t>(obj_link)];
      for (const Body& b : bodies) {
        if (b.id == kAttachedId || obj_touches(b.id)) continue;
        if (meets(b, st.attached->geometry, X_WO))
          out.push_back({b.name, "attached object '" + st.attached->name + "'"});
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------- accessors

const CollisionCounters& CollisionChecker::counters() const {
  return state_->counters;
}
void CollisionChecker::reset_counters() {
  state_->counters = {};
}
const CollisionSettings& CollisionChecker::settings() const {
  return shared_->settings;
}
double CollisionChecker::edge_resolution() const {
  return shared_->settings.edge_resolution;
}
const ConfigSpace& CollisionChecker::space() const {
  return state_->space;
}
void CollisionChecker::set_space(const ConfigSpace& space) {
  AGP_DEMAND(space.nq() == shared_->nq, "collision checker: space has nq = "
                                            << space.nq() << ", group '" << shared_->group.name
                                            << "' has " << shared_->nq);
  state_->space = space;
}
const Model& CollisionChecker::model() const {
  return shared_->model;
}
const Group& CollisionChecker::group() const {
  return shared_->group;
}
const std::vector<int>& CollisionChecker::moving_links() const {
  return shared_->moving_links;
}
bool CollisionChecker::is_moving(int link) const {
  return link >= 0 && link < shared_->model.num_links() &&
         shared_->moving[static_cast<std::size_t>(link)];
}
const std::vector<Sphere>& CollisionChecker::link_spheres(int link) const {
  AGP_DEMAND(link >= 0 && link < shared_->model.num_links(),
             "link_spheres: link index " << link << " out of range");
  return shared_->link_spheres[static_cast<std::size_t>(link)];
}
const std::vector<Sphere>& CollisionChecker::attached_spheres() const {
  return state_->attached_spheres;
}
const std::optional<AttachedObject>& CollisionChecker::attached() const {
  return state_->attached;
}
int CollisionChecker::num_robot_spheres() const {
  return shared_->spheres.size();
}
int CollisionChecker::num_spheres() const {
  return shared_->spheres.size() + static_cast<int>(state_->attached_spheres.size());
}
int CollisionChecker::num_obstacles() const {
  return static_cast<int>(state_->environment.obstacles.size());
}
const Environment& CollisionChecker::environment() const {
  return state_->environment;
}
int CollisionChecker::num_static_primitives() const {
  return state_->num_static_primitives;
}
const std::vector<LinkPair>& CollisionChecker::link_pairs() const {
  return shared_->pairs;
}
std::vector<std::pair<int, int>> CollisionChecker::checked_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (const LinkPair& p : shared_->pairs)
    if (p.rule == PairRule::kChecked) out.emplace_back(p.link_a, p.link_b);
  return out;
}
int CollisionChecker::count_pairs(PairRule rule) const {
  int n = 0;
  for (const LinkPair& p : shared_->pairs) n += p.rule == rule ? 1 : 0;
  return n;
}
const std::vector<std::string>& CollisionChecker::static_contacts() const {
  return state_->static_contacts;
}
const Iso3& CollisionChecker::X_WK() const {
  return shared_->X_WK;
}

}  // namespace agp
