#pragma once
// agp's group configuration space (agp::ConfigSpace, thesis 2.3.1) as an OMPL state space.
//
// Layout: a group of bounded 1-DoF joints only becomes one ompl::base::RealVectorStateSpace
// (the joint limits are its bounds); any other group becomes an ompl::base::CompoundStateSpace
// whose components follow the configuration order: each run of consecutive bounded 1-DoF joints
// is one RealVectorStateSpace, each continuous joint one SO2StateSpace (an angle on the circle,
// as ConfigSpace treats it) and each ball joint one SO3StateSpace. SO3 has no bounds, so the
// swing-twist limits of a ball joint are enforced by the validity checker (validity.hpp).
//
// Metric: both spaces override distance() and getMaximumExtent() to give ConfigSpace's metric,
// sqrt(sum_j w_j d_j^2) with d_j = |a_j - b_j| for a bounded 1-DoF joint, the wrapped difference
// in [0, pi] for a continuous joint and 2 acos|<qa, qb>| for a ball joint. OMPL's own compound
// metric is a weighted SUM of component distances and its SO3 distance is acos|<qa, qb>| (half the
// rotation angle), so without the override an OMPL "range" would not mean what agp's range means.
// Interpolation is OMPL's (lerp, shortest slerp), the same as ConfigSpace::interpolate.
//
// The map converts between agp's flat arrays (quaternions w, x, y, z) and OMPL states (SO3
// x, y, z, w) without allocating; the round trip is exact (copies, no arithmetic), except that a
// continuous joint's angle is wrapped into [-pi, pi) on the way to OMPL (the same angle).

#include <ompl/base/StateSpace.h>

#include <cstdint>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/model/config_space.hpp"

namespace agp {

class OmplStateMap {
 public:
  struct Block {
    enum class Kind : std::uint8_t { kReal, kCircle, kBall };
    Kind kind = Kind::kReal;
    int offset = 0;     // first coordinate in the flat configuration
    int size = 0;       // coordinates: 1-DoF joints of a real run, 1 (circle) or 4 (ball)
    int component = 0;  // subspace index (compound layout only)
  };

  // Builds the OMPL space from the group's coordinates (limits and weights are copied: build the
  // map after ConfigSpace::set_weights). Throws agp::Error for a revolute or prismatic joint
  // without finite limits lower < upper (OMPL's RealVectorStateSpace needs finite bounds).
  explicit OmplStateMap(const ConfigSpace& space);
  // The same from the coordinates alone (ConfigSpace::coordinates(), in configuration order).
  OmplStateMap(const std::vector<ConfigSpace::Coordinate>& coordinates, int nq);

  const ompl::base::StateSpacePtr& space() const { return space_; }
  int nq() const { return nq_; }
  bool has_ball_joints() const { return has_ball_; }
  bool is_compound() const { return compound_; }
  const std::vector<Block>& blocks() const { return blocks_; }

  // q (nq doubles) -> state (allocated by space()). Ball quaternions are copied as they are
  // (callers pass unit quaternions; ConfigSpace::enforce_limits normalises).
  void to_ompl(ConfigView q, ompl::base::State* state) const;
  // state -> q (nq doubles).
  void from_ompl(const ompl::base::State* state, ConfigSpan q) const;

 private:
  ompl::base::StateSpacePtr space_;
  std::vector<Block> blocks_;
  int nq_ = 0;
  bool has_ball_ = false;
  bool compound_ = false;
};

}  // namespace agp
