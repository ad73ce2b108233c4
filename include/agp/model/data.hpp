#pragma once
// Preallocated per-query workspace for the algorithms over a Model (Pinocchio's Data): sized
// once from the model, reused for every configuration, never reallocated in a loop.

#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/model.hpp"

namespace agp {

struct Data {
  explicit Data(const Model& model)
      : X_WL(static_cast<std::size_t>(model.num_links()), Iso3::Identity()),
        X_PL(static_cast<std::size_t>(model.num_links()), Iso3::Identity()),
        q_full(model.neutral()) {}
  std::vector<Iso3> X_WL;  // pose of each link in the world
  std::vector<Iso3> X_PL;  // pose of each link in its parent link (joint origin * joint motion)
  // Scratch full configuration used by the group-level functions (end_effector_pose, IK), so
  // that they need not allocate one per call.
  VecX q_full;
};

}  // namespace agp
