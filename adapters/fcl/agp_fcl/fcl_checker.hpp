#pragma once
// The FCL oracle (static library agp_fcl; the core library never depends on FCL): the same
// collision question as agp::CollisionChecker asked of FCL 0.7 on the ORIGINAL primitives:
// link boxes, cylinders, spheres and capsules (no sphere cover), the obstacles, the same
// self-collision pairs (CollisionChecker::checked_pairs()), the same attached-object rules
// (collides with the world, the static links and the moving links other than its link and
// touch links) and the same allowed contacts. Forward kinematics in double precision from the
// model (agp::forward_kinematics). It is slow (FCL's narrow phase on every pair, no broad
// phase) and meant for tests and `agp check --compare-fcl`.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agp/collision/environment.hpp"
#include "agp/core/types.hpp"
#include "agp/model/group.hpp"
#include "agp/model/model.hpp"

namespace agp {

class CollisionChecker;

class FclChecker {
 public:
  // `checked_pairs`: link pairs (link indices, at least one moving) tested for self-collision.
  FclChecker(const Model& model, const Group& group,
             std::vector<std::pair<int, int>> checked_pairs);
  // Same model, group, pairs and (at construction) environment and attached object as `checker`.
  explicit FclChecker(const CollisionChecker& checker);
  ~FclChecker();
  FclChecker(FclChecker&&) noexcept;
  FclChecker& operator=(FclChecker&&) noexcept;

  void set_environment(const Environment& environment);
  void set_attached(std::optional<AttachedObject> object);

  // Group configuration q (group.nq values) in collision on the exact primitives?
  bool in_collision(ConfigView q);
  // Every colliding pair at q as (robot link or object, obstacle or link) names.
  std::vector<std::pair<std::string, std::string>> contacts(ConfigView q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agp
