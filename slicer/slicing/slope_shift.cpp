#include "slicer/slicing/slope_shift.h"

#include <cmath>

namespace cloudrp {

std::vector<Eigen::Vector2f> slope_shift(const std::vector<Eigen::Vector3f>& normals,
                                         const std::vector<float>& variation, double max_variation,
                                         double min_horizontal, double max_shift,
                                         const std::vector<float>& tilt_sd, double noise_factor) {
  std::vector<Eigen::Vector2f> out(normals.size(), Eigen::Vector2f::Zero());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (i < variation.size() && !(static_cast<double>(variation[i]) <= max_variation)) continue;
    const Eigen::Vector3d n = normals[i].cast<double>();
    const Eigen::Vector2d h(n.x(), n.y());
    const double nh = h.norm();
    if (!(nh >= min_horizontal)) continue;
    Eigen::Vector2d s = -n.z() * h / (nh * nh);
    const double len = s.norm();
    // d(tan θ) = dθ / cos² θ, and cos θ = |n_h|.
    if (i < tilt_sd.size() && !(len > noise_factor * static_cast<double>(tilt_sd[i]) / (nh * nh))) continue;
    if (len > max_shift) s *= max_shift / len;
    out[i] = s.cast<float>();
  }
  return out;
}

}  // namespace cloudrp
