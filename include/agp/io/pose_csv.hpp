#pragma once
// CSV pose streams: the output of a 6-DoF tracker such as the FASTRAK of thesis 3.5.1.
//
//   t,x,y,z,qw,qx,qy,qz
//   0.000000,0.1234,0.5,1.02,1,0,0,0
//
// t in seconds (strictly increasing, uniformly sampled: every interval within 50% of the median
// one, since the constraint detection of thesis 3.3.2 compares consecutive frames), position in
// metres, orientation a unit quaternion (norm within 1e-3 of one; it is renormalised). Blank
// lines and lines starting with '#' are ignored. Errors name the file and the line.

#include <string>
#include <string_view>

#include "agp/mocap/clip.hpp"

namespace agp {

Clip load_pose_csv(const std::string& path);
// `source` names the text in error messages.
Clip parse_pose_csv(std::string_view text, const std::string& source);

std::string format_pose_csv(const Clip& clip);
void save_pose_csv(const std::string& path, const Clip& clip);

}  // namespace agp
