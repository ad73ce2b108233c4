#include "agp/mocap/clip.hpp"

#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

Iso3 Clip::X_WE(std::size_t k) const {
  Iso3 X = Iso3::Identity();
  X.linear() = q_WE[k].toRotationMatrix();
  X.translation() = p_WE[k];
  return X;
}

Clip Clip::slice(std::size_t first, std::size_t last) const {
  AGP_DEMAND(first <= last && last < size(), (source.empty() ? std::string("clip") : source)
                                                 << ": frames " << first << ".." << last
                                                 << " are not inside 0.." << size() << "-1");
  Clip out;
  out.fps = fps;
  out.source = source;
  out.joint = joint;
  out.reference = reference;
  const auto b = static_cast<std::ptrdiff_t>(first), e = static_cast<std::ptrdiff_t>(last) + 1;
  out.time.assign(time.begin() + b, time.begin() + e);
  out.p_WE.assign(p_WE.begin() + b, p_WE.begin() + e);
  out.q_WE.assign(q_WE.begin() + b, q_WE.begin() + e);
  return out;
}

void Clip::push_back(double t, const Vec3& p, const Quat& q) {
  time.push_back(t);
  p_WE.push_back(p);
  q_WE.push_back(q);
}

void Clip::validate() const {
  // Named only when a check fails: validate() runs on every segmentation and must not allocate.
  const auto name = [this] { return source.empty() ? std::string("clip") : source; };
  AGP_DEMAND(std::isfinite(fps) && fps > 0.0, name() << ": fps must be positive, got " << fps);
  AGP_DEMAND(time.size() == p_WE.size() && q_WE.size() == p_WE.size(),
             name() << ": " << time.size() << " times, " << p_WE.size() << " positions and "
                    << q_WE.size() << " orientations");
  for (std::size_t k = 0; k < p_WE.size(); ++k) {
    AGP_DEMAND(std::isfinite(time[k]) && p_WE[k].allFinite() && q_WE[k].coeffs().allFinite(),
               name() << ": frame " << k << " is not finite");
    AGP_DEMAND(std::abs(q_WE[k].squaredNorm() - 1.0) < 2e-6,
               name() << ": frame " << k << " has a quaternion of norm " << q_WE[k].norm());
  }
}

}  // namespace agp
