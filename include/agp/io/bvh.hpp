#pragma once
// Biovision Hierarchy (BVH) motion capture files: the HIERARCHY of joints (offsets and channels)
// and the MOTION table (one line of channel values per frame). Each joint's local transform is
// its OFFSET followed by its channels applied in the order written (positions translate,
// rotations in degrees rotate about the joint's own axes), so for the CMU root channels
// "Xposition Yposition Zposition Zrotation Yrotation Xrotation" the local transform is
// T(offset) T(x, y, z) Rz Ry Rx. BVH has no units: `unit_scale` (metres per file unit) converts.
// Errors name the file and the line.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "agp/core/types.hpp"
#include "agp/mocap/clip.hpp"

namespace agp {

enum class BvhChannel : std::uint8_t {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation
};

struct BvhJoint {
  std::string name;                  // End Sites are named "<parent>_end"
  int parent = -1;                   // index into BvhMotion::joints, -1 for a root
  Vec3 offset = Vec3::Zero();        // metres (after unit_scale)
  int first_channel = 0;             // column of its first channel in a frame
  std::vector<BvhChannel> channels;  // in the order written
  bool end_site = false;
};

struct BvhOptions {
  // Metres per file unit. Default 0.01: centimetres, the unit of the CMU database and of most
  // BVH exporters. Use 1 for files in metres, 0.0254 for inches.
  double unit_scale = 0.01;
  // Drop frame 0 (CMU files start with a reference T-pose that is not part of the motion).
  bool drop_first_frame = false;
  // Re-express the world Z up (BVH worlds are Y up): x stays, y becomes z, z becomes -y.
  bool z_up = false;
  void validate() const;
};

struct BvhMotion {
  std::string source;
  std::vector<BvhJoint> joints;  // parents before children, in file order
  int channel_count = 0;         // values per frame
  int frame_count = 0;
  double frame_time = 0.0;       // seconds
  std::vector<double> values;    // frame-major: values[frame * channel_count + channel];
                                 // positions in metres, rotations in degrees
  Iso3 X_WF = Iso3::Identity();  // the file's world in our world (identity, or Y-up to Z-up)

  // Index of the joint named `name`, or -1.
  int find_joint(std::string_view name) const;
  // Index of the joint named `name`; throws agp::Error listing the joint names otherwise.
  int joint_index(std::string_view name) const;
  // Transform from joint `joint` to its parent (or to the file's world for a root) at `frame`.
  Iso3 local_pose(int joint, int frame) const;
  // World pose X_WJ of `joint` at `frame` (includes X_WF).
  Iso3 world_pose(int joint, int frame) const;
};

BvhMotion load_bvh(const std::string& path, const BvhOptions& options = {});
// `source` names the text in error messages.
BvhMotion parse_bvh(std::string_view text, const std::string& source,
                    const BvhOptions& options = {});

// The clip of `joint`'s world pose over all frames, or of its pose relative to the joint
// `relative_to` (X_RJ = X_WR^-1 X_WJ) when that is not empty.
Clip bvh_clip(const BvhMotion& motion, std::string_view joint, std::string_view relative_to = {});

}  // namespace agp
