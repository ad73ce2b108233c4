#pragma once
// Settings of the collision checker, with defaults (an aggregate; validate() names bad values).

#include <cstdint>

namespace agp {

struct CollisionSettings {
  // Conservative sphere cover of box and cylinder links: the union contains the primitive and
  // no point of it is farther than this from the primitive (metres).
  double max_sphere_excess = 0.01;
  // Motion validation: largest joint-space distance between two checked configurations of an
  // edge (the distance of ConfigSpace).
  double edge_resolution = 0.05;
  bool self_collision = true;
  // Self-collision pairs found never or always in collision over this many random
  // configurations are disabled (MoveIt setup assistant); 0 keeps every non-adjacent pair.
  int self_collision_samples = 10000;
  std::uint64_t seed = 0;  // for that sampling
  // Every robot sphere is grown by this much (metres) so that single-precision forward
  // kinematics can never turn a true contact into a miss against a double-precision oracle
  // (float FK error is about 1e-6 m over a 2 m chain).
  double numeric_margin = 1e-5;

  void validate() const;  // throws agp::Error naming the offending field and value
};

}  // namespace agp
