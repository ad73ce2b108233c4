#include "agp/experience/attractor_extraction.hpp"

#include <cmath>

#include "agp/model/kinematics.hpp"

namespace agp {

void AttractorExtractionSettings::validate() const {
  AGP_DEMAND(
      line_tracking.max_window <= 10,
      "attractor extraction: line_tracking.max_window must be at most 10 (thesis 2.3.2), got "
          << line_tracking.max_window);
  line_tracking.validate();
}

std::vector<double> AttractorExtraction::configurations(const Path& path) const {
  std::vector<double> out;
  out.reserve(indices.size() * path.nq());
  for (std::size_t i : indices) {
    AGP_DEMAND(i < path.size(),
               "attractor index " << i << " outside a path of " << path.size() << " waypoints");
    const ConfigView q = path[i];
    out.insert(out.end(), q.begin(), q.end());
  }
  return out;
}

std::vector<std::size_t> line_tracking_attractors(std::span<const Vec3> p_WE,
                                                  const AttractorExtractionSettings& settings) {
  settings.validate();
  for (std::size_t i = 0; i < p_WE.size(); ++i)
    AGP_DEMAND(p_WE[i].allFinite(), "attractor extraction: wrist point " << i << " is not finite");
  return line_tracking(p_WE, settings.line_tracking);
}

std::vector<Vec3> wrist_path(const Model& model, const Group& group, const Path& path, Data& data) {
  AGP_DEMAND(static_cast<int>(path.nq()) == group.nq || path.empty(),
             "wrist path: the path has " << path.nq() << " values per waypoint, group '"
                                         << group.name << "' has nq = " << group.nq);
  std::vector<Vec3> p_WE;
  p_WE.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i)
    p_WE.push_back(end_effector_pose(model, group, path[i], data).translation());
  return p_WE;
}

}  // namespace agp
