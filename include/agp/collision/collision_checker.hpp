#pragma once
// The collision checker of a planning group (issue 2, item 4): forward kinematics fused with
// sphere-model collision checking, in single precision, with early exit; one configuration at
// a time (the scalar reference path) or eight at a time (one per SIMD lane) along edges.
//
// Model of the robot (docs/collision.md):
//  - every MOVING link (a descendant of a group joint) is a set of spheres: the spheres of a
//    spherized URDF as they are, boxes, cylinders and capsules by a conservative cover
//    (agp/collision/sphere_cover.hpp, excess at most settings.max_sphere_excess);
//  - every STATIC link (held at the group's fixed posture) keeps its exact primitives, posed once
//    by forward kinematics of the fixed posture, and acts as an obstacle for the moving links;
//  - obstacles are exact primitives (box, sphere, cylinder, capsule);
//  - self-collision pairs: every pair of links with geometry, one of them moving, minus adjacent
//    links (joined directly or through links without geometry), minus the SRDF's disabled pairs,
//    minus the pairs found never or always in collision over settings.self_collision_samples
//    random configurations (MoveIt setup assistant); `link_pairs()` says which rule removed
//    which pair;
//  - an attached object (agp/collision/environment.hpp) is a sphere cover fixed to its link; it
//    collides with the world, the static links and the moving links other than its link and
//    touch links.
// Because the sphere model contains the exact geometry and every robot sphere is grown by
// settings.numeric_margin, a configuration in collision on the exact primitives is always
// reported in collision (tested against FCL); the converse fails within the cover excess.
//
// A constant contact of a static link (or of an object attached to a static link) with an
// obstacle makes every configuration invalid; `static_contacts()` names it.
//
// Not thread-safe by design: one checker per thread (copies are cheap: the robot program is
// shared, immutable; environment, scratch and counters are per copy).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "agp/collision/collision_settings.hpp"
#include "agp/collision/environment.hpp"
#include "agp/collision/sphere_cover.hpp"
#include "agp/core/types.hpp"
#include "agp/model/config_space.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

// Work done, independent of the machine's speed. A planner's "collision checks" are
// config_checks + motion_configs (agp/planning/concepts.hpp, collision_checks()). An edge is
// checked a batch of configurations per kernel run and stops at the first run that finds a
// collision, so motion_configs (and the per-configuration test counts) depend on the batch's
// width, collision_batch_kernel().lanes: the same on every machine with the same width (16 lanes
// with AVX-512, 8 otherwise), different between the two. Paths, nodes and iterations never do.
struct CollisionCounters {
  std::uint64_t config_checks = 0;   // single configurations checked (is_valid, check_many)
  std::uint64_t motion_checks = 0;   // edges checked (is_motion_valid, last_valid)
  std::uint64_t motion_configs = 0;  // configurations checked along those edges
  std::uint64_t kernel_runs = 0;     // FK + collision kernel runs (1 configuration or a batch)
  std::uint64_t link_tests = 0;      // broad phase: link or chunk bounding sphere vs hierarchy
                                     // box, obstacle, link or chunk (docs/collision.md),
                                     // counted per configuration (x lanes for a full batch)
  std::uint64_t sphere_tests = 0;    // narrow phase: robot sphere vs primitive or sphere, ditto

  CollisionCounters& operator+=(const CollisionCounters& o);
  friend CollisionCounters operator-(CollisionCounters a, const CollisionCounters& b);
};

// Why a pair of links is (not) checked for self-collision.
enum class PairRule : std::uint8_t {
  kChecked,   // checked
  kAdjacent,  // joined by a joint, directly or through links without collision geometry
  kSrdf,      // disabled by the SRDF
  kNever,     // never in collision over the sampled configurations
  kAlways,    // always in collision over the sampled configurations
  kOff,       // settings.self_collision is false
};
std::string_view to_string(PairRule rule);

struct LinkPair {
  int link_a = -1;  // link indices, link_a < link_b; at least one of them moves
  int link_b = -1;
  PairRule rule = PairRule::kChecked;
  int samples_in_collision = -1;  // over the sampled configurations; -1 if not sampled
};

// The part of an edge that is known valid (RRT's extend step).
struct LastValid {
  bool valid = true;      // the whole edge, b included, is valid
  double fraction = 1.0;  // largest checked t with every checked configuration in (0, t] valid
};

// The batch kernel every checker of this process uses, picked once from what the CPU supports
// (docs/collision.md; AGP_COLLISION_SIMD=base or avx forces a narrower one): its name ("avx512",
// "avx", or the baseline's, e.g. "sse2") and its width. Benchmarks record it beside the machine,
// because the checks they count depend on the width (CollisionCounters).
struct CollisionKernelInfo {
  std::string name;
  int lanes = 0;
  // "collision kernel NAME (LANES lanes)", as agp --version and agp bench's machine print it.
  std::string description() const;
};
CollisionKernelInfo collision_batch_kernel();

// A contact of the sphere model, from the slow reference path (contacts()).
struct Contact {
  std::string a;  // robot link or attached object
  std::string b;  // obstacle, static link, robot link or attached object
};

class CollisionChecker {
 public:
  // `disabled_pairs`: link name pairs whose self-collision is disabled (the SRDF's
  // <disable_collisions>); unknown names throw agp::Error.
  CollisionChecker(const Model& model, const Group& group, const CollisionSettings& settings = {},
                   const std::vector<std::pair<std::string, std::string>>& disabled_pairs = {});
  // The same with the disabled pairs as link indices (Scenario::disabled_collisions,
  // agp::disabled_collision_pairs(model, srdf)).
  CollisionChecker(const Model& model, const Group& group, const CollisionSettings& settings,
                   const std::vector<std::pair<int, int>>& disabled_pairs);
  CollisionChecker(const CollisionChecker& other);
  CollisionChecker& operator=(const CollisionChecker& other);
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  ~CollisionChecker();

  // Replaces the obstacles: rebuilds the obstacle sets, not the held object's sphere cover
  // (set_attached computes it once); 30-110 us for the humanoid with 3-14 obstacles
  // (docs/collision.md). Validates the obstacles and the allowed contacts' names.
  void set_environment(const Environment& environment);
  // Attaches (or with nullopt removes) a held object; its link and touch links are link indices.
  void set_attached(std::optional<AttachedObject> object);

  // Configuration q (group.nq values) collision-free? Non-finite values are invalid.
  bool is_valid(ConfigView q);
  // Edge a-b valid? Checks the interior configurations t = i/n, i = 1..n-1, n = ceil(distance /
  // edge_resolution), in bisection (coarse to fine) order, eight per kernel run, with early
  // exit. The endpoints are NOT checked: the planners check them on their own.
  bool is_motion_valid(ConfigView a, ConfigView b);
  // Checks t = i/n for i = 1..n (b included) in order and says how far the edge is valid.
  LastValid last_valid(ConfigView a, ConfigView b);
  // Checks configs.size() / nq configurations (stored one after the other) eight at a time;
  // valid[i] = 1 when configuration i is collision-free.
  void check_many(std::span<const double> configs, std::span<std::uint8_t> valid);
  // Number of segments n of the edge a-b (>= 1).
  int motion_segments(ConfigView a, ConfigView b) const;

  // Forward kinematics of the sphere model only: every body frame and every sphere centre of
  // configs.size() / nq configurations, no collision test; eight per kernel run when `batch`.
  // Returns a checksum of the centres. For benchmarks (the kernel computes sphere centres only
  // when a broad-phase test asks for them).
  double sphere_kinematics(std::span<const double> configs, bool batch);

  // The slow reference: every contact of the sphere model at q, in double precision from the
  // model's forward kinematics, without broad phase or early exit. Empty iff q is valid (up to
  // float rounding within the numeric margin). For tests, diagnostics and `agp check`.
  std::vector<Contact> contacts(ConfigView q) const;

  const CollisionCounters& counters() const;
  void reset_counters();
  const CollisionSettings& settings() const;
  double edge_resolution() const;
  // The space used for edge distances and interpolation (ConfigSpace(model, group) unless
  // replaced, e.g. by one with joint weights).
  const ConfigSpace& space() const;
  void set_space(const ConfigSpace& space);

  // ---- introspection
  const Model& model() const;
  const Group& group() const;
  const std::vector<int>& moving_links() const;  // ascending
  bool is_moving(int link) const;
  // The sphere model of the moving link `link` in its own frame (radii without the numeric
  // margin); empty for a static link or one without geometry.
  const std::vector<Sphere>& link_spheres(int link) const;
  // The attached object's cover in its link's frame (empty if none attached).
  const std::vector<Sphere>& attached_spheres() const;
  const std::optional<AttachedObject>& attached() const;
  int num_robot_spheres() const;  // moving links' spheres (attached object excluded)
  int num_spheres() const;        // including the attached object's
  int num_obstacles() const;      // world obstacles
  const Environment& environment() const;
  int num_static_primitives() const;
  const std::vector<LinkPair>& link_pairs() const;
  std::vector<std::pair<int, int>> checked_pairs() const;  // (link_a, link_b) with kChecked
  int count_pairs(PairRule rule) const;
  // Constant contacts of static links (or an object attached to one) with obstacles, e.g.
  // "link 'Pelvis' - obstacle 'table'"; when not empty every configuration is invalid.
  const std::vector<std::string>& static_contacts() const;
  // Pose of the checker's frame K (the root link) in the world: all kernel data is in K.
  const Iso3& X_WK() const;

  // Implementation types (complete only in src/collision).
  struct Shared;
  struct State;

 private:
  void rebuild_program();

  std::shared_ptr<const Shared> shared_;
  std::unique_ptr<State> state_;
};

}  // namespace agp
