#include "slicer/vectors/layer_exposure.h"

#include <algorithm>
#include <cmath>

namespace cloudrp {

double energy_density(double power_w, double speed_mm_s, double spacing_mm, double thickness_mm) {
  return power_w / (speed_mm_s * spacing_mm * thickness_mm);
}

LayerExposure layer_exposure(const BeamExposure& reference, const ScanSettings& s,
                             double thickness_mm) {
  const double h = s.hatch_spacing_mm;
  LayerExposure e;
  e.reference_j_mm3 =
      energy_density(reference.power_w, reference.speed_mm_s, h, s.reference_thickness_mm);
  const double ratio = s.reference_thickness_mm / thickness_mm;  // thicker layer: slower
  double p = reference.power_w, v = reference.speed_mm_s;
  if (s.adjust == ExposureAdjust::speed) {
    v = std::clamp(v * ratio, s.min_speed_mm_s, s.max_speed_mm_s);
    p = std::clamp(e.reference_j_mm3 * v * h * thickness_mm, s.min_power_w, s.max_power_w);
  } else {
    p = std::clamp(p / ratio, s.min_power_w, s.max_power_w);
    v = std::clamp(p / (e.reference_j_mm3 * h * thickness_mm), s.min_speed_mm_s, s.max_speed_mm_s);
  }
  e.power_w = p;
  e.speed_mm_s = v;
  e.energy_j_mm3 = energy_density(p, v, h, thickness_mm);
  e.reached = std::fabs(e.energy_j_mm3 - e.reference_j_mm3) <= 1e-9 * e.reference_j_mm3;
  return e;
}

}  // namespace cloudrp
