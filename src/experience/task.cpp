#include "agp/experience/task.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "agp/core/error.hpp"

namespace agp {

std::string_view to_string(ObstacleFrame frame) {
  switch (frame) {
    case ObstacleFrame::kToolPosition:
      return "tool_position";
    case ObstacleFrame::kToolPose:
      return "tool_pose";
  }
  return "unknown";
}

ObstacleFrame obstacle_frame_from_string(std::string_view text) {
  if (text == "tool_position") return ObstacleFrame::kToolPosition;
  if (text == "tool_pose") return ObstacleFrame::kToolPose;
  AGP_THROW("unknown obstacle frame '" << text << "' (expected tool_position or tool_pose)");
}

std::string_view to_string(TaskSource source) {
  switch (source) {
    case TaskSource::kScratch:
      return "scratch";
    case TaskSource::kGuided:
      return "guided";
  }
  return "unknown";
}

TaskSource task_source_from_string(std::string_view text) {
  if (text == "scratch") return TaskSource::kScratch;
  if (text == "guided") return TaskSource::kGuided;
  AGP_THROW("unknown task source '" << text << "' (expected scratch or guided)");
}

void ObstacleFrameSettings::validate() const {
  AGP_DEMAND(std::isfinite(range) && range > 0.0,
             "ObstacleFrameSettings.range must be positive and finite, got " << range);
  AGP_DEMAND(max_per_frame >= 0,
             "ObstacleFrameSettings.max_per_frame must be >= 0 (0: no cap), got " << max_per_frame);
  AGP_DEMAND(frame == ObstacleFrame::kToolPosition || frame == ObstacleFrame::kToolPose,
             "ObstacleFrameSettings.frame has an unknown value "
                 << static_cast<int>(static_cast<std::uint8_t>(frame)));
}

namespace {

bool all_finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

void validate_obstacles(const std::vector<LocalObstacle>& list, const char* frame,
                        const std::string& what) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const LocalObstacle& o = list[i];
    AGP_DEMAND(o.p_FO.allFinite(), what << ": " << frame << " obstacle " << i << " ('" << o.name
                                        << "') has a non-finite position");
    AGP_DEMAND(std::isfinite(o.radius) && o.radius >= 0.0,
               what << ": " << frame << " obstacle " << i << " ('" << o.name
                    << "') has an invalid radius " << o.radius);
  }
}

}  // namespace

void TaskRecord::validate(int expected_nq, const std::string& what) const {
  AGP_DEMAND(c_init.size() == expected_nq, what << ": c_init has " << c_init.size()
                                                << " values, the group has nq = " << expected_nq);
  AGP_DEMAND(c_goal.size() == expected_nq, what << ": c_goal has " << c_goal.size()
                                                << " values, the group has nq = " << expected_nq);
  AGP_DEMAND(all_finite(c_init.data(), static_cast<std::size_t>(c_init.size())),
             what << ": c_init is not finite");
  AGP_DEMAND(all_finite(c_goal.data(), static_cast<std::size_t>(c_goal.size())),
             what << ": c_goal is not finite");
  AGP_DEMAND(expected_nq > 0 && attractors.size() % static_cast<std::size_t>(expected_nq) == 0,
             what << ": attractors hold " << attractors.size()
                  << " values, not a multiple of nq = " << expected_nq);
  AGP_DEMAND(all_finite(attractors.data(), attractors.size()),
             what << ": an attractor is not finite");
  AGP_DEMAND(validation_insertions >= 0,
             what << ": validation_insertions is negative (" << validation_insertions << ")");
  validate_obstacles(obstacles.init, "init", what);
  validate_obstacles(obstacles.goal, "goal", what);
}

std::string ModelSignature::hash_hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

namespace {

// FNV-1a 64: stable across platforms and library versions, unlike std::hash.
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;
    }
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);  // length prefix: "ab"+"c" differs from "a"+"bc"
    bytes(s.data(), s.size());
  }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
  // Doubles by value rounded to 1e-12 relative, printed, so that a limit read as 2.8973 from two
  // URDF parsers hashes alike; infinities print as "inf".
  void real(double v) {
    if (v == 0.0) v = 0.0;  // -0 and +0 hash alike
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    text(buf);
  }
  void vec(const Vec3& v) {
    for (int i = 0; i < 3; ++i) real(v[i]);
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace

ModelSignature model_signature(const Model& model, const Group& group) {
  Fnv1a h;
  h.text("agp-model-signature-v1");
  h.text(model.name());
  h.integer(model.num_links());
  for (const Joint& j : model.joints()) {
    h.text(j.name);
    h.integer(static_cast<int>(j.type));
    h.integer(j.nq);
    if (j.type == JointType::kBall) {
      const BallLimits& b = j.ball;
      h.vec(b.twist_axis);
      h.vec(b.swing_axis1);
      h.vec(b.swing_axis2);
      for (double v : {b.swing1_lower, b.swing1_upper, b.swing2_lower, b.swing2_upper,
                       b.twist_lower, b.twist_upper})
        h.real(v);
    } else if (j.type != JointType::kFixed) {
      h.real(j.lower);
      h.real(j.upper);
    }
  }
  h.text(group.name);
  h.integer(group.nq);
  for (int k : group.joints) h.text(model.joint(k).name);
  const EndEffector& ee = group.end_effector;
  h.text(ee.link >= 0 && ee.link < model.num_links() ? model.link(ee.link).name : std::string());
  h.vec(ee.X_LT.translation());
  const Quat q(ee.X_LT.rotation());
  for (double v : {q.w(), q.x(), q.y(), q.z()}) h.real(v);

  ModelSignature s;
  s.model_name = model.name();
  s.group_name = group.name;
  s.nq = group.nq;
  s.hash = h.value();
  return s;
}

}  // namespace agp
