#pragma once
// A clip: the end-effector frames W_k = X_WE(t_k) of one demonstration, sampled uniformly (thesis
// 3.3.2 works on "a sequence of frames f_1..f_n", each the position and orientation of the end
// effector in the world). Flat arrays, metres and unit quaternions; file formats (BVH, CSV pose
// streams) are read by agp/io/bvh.hpp and agp/io/pose_csv.hpp.

#include <cstddef>
#include <string>
#include <vector>

#include "agp/core/types.hpp"

namespace agp {

struct Clip {
  double fps = 0.0;          // frames per second (uniform sampling)
  std::vector<double> time;  // seconds, time[k] of frame k (time[0] may be nonzero)
  std::vector<Vec3> p_WE;    // end-effector origin in the world, metres
  std::vector<Quat> q_WE;    // end-effector orientation in the world, unit quaternions
  std::string source;        // file the clip came from, for messages
  std::string joint;         // end-effector name (BVH joint) or empty
  std::string reference;     // joint the poses are relative to ("" = world)

  std::size_t size() const { return p_WE.size(); }
  Iso3 X_WE(std::size_t k) const;
  // Frames [first, last] (inclusive) as a clip of their own; throws unless first <= last < size().
  Clip slice(std::size_t first, std::size_t last) const;
  // Appends one frame.
  void push_back(double t, const Vec3& p, const Quat& q);
  // Throws agp::Error naming the clip unless the arrays agree in length, fps > 0 and every value
  // is finite with unit quaternions (to 1e-6).
  void validate() const;
};

}  // namespace agp
