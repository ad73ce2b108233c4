#include "agp/collision/collision_settings.hpp"

#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

void CollisionSettings::validate() const {
  AGP_DEMAND(
      std::isfinite(max_sphere_excess) && max_sphere_excess > 0.0 && max_sphere_excess <= 1.0,
      "collision settings: max_sphere_excess must be in (0, 1] m, got " << max_sphere_excess);
  AGP_DEMAND(
      std::isfinite(edge_resolution) && edge_resolution > 0.0,
      "collision settings: edge_resolution must be positive and finite, got " << edge_resolution);
  AGP_DEMAND(self_collision_samples >= 0 && self_collision_samples <= 10000000,
             "collision settings: self_collision_samples must be in [0, 1e7], got "
                 << self_collision_samples);
  AGP_DEMAND(std::isfinite(numeric_margin) && numeric_margin >= 0.0 && numeric_margin <= 0.01,
             "collision settings: numeric_margin must be in [0, 0.01] m, got " << numeric_margin);
}

}  // namespace agp
