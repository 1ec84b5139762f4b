// layer_exposure.h — the laser power and speed for one layer so that the volumetric
// energy density stays at its reference value (docs/vectors.md, "The energy model").
//
//   E = P / (v · h · t)        J/mm³: P W, v mm/s, h hatch spacing mm, t layer thickness mm
//
// Input: a reference (P_ref, v_ref) at thickness t_ref with spacing h (kept at every
// thickness: the hatch geometry does not change with t), the machine's power and speed
// limits, which figure moves first, and the layer's thickness t > 0.
// Output: P and v for the layer and the E they give. With `adjust = speed` the speed
// becomes v_ref · t_ref / t; if that is outside [v_min, v_max] it is clamped and the
// power is set to E_ref · v · h · t, clamped to [P_min, P_max] (with `power`, the other
// way round). `reached` is false when both were clamped and E differs from E_ref by
// more than 1e-9 relative: such a layer gets the E reported, never a silent one.
#pragma once

#include "core/scan_settings.h"

namespace cloudrp {

struct LayerExposure {
  double power_w = 0.0;
  double speed_mm_s = 0.0;
  double energy_j_mm3 = 0.0;     // E this layer gets
  double reference_j_mm3 = 0.0;  // E at the reference thickness
  bool reached = true;           // energy == reference (within 1e-9 relative)
};

// E = P / (v · h · t), J/mm³.
double energy_density(double power_w, double speed_mm_s, double spacing_mm, double thickness_mm);

// The exposure of one kind of vector for a layer of thickness_mm.
LayerExposure layer_exposure(const BeamExposure& reference, const ScanSettings& s,
                             double thickness_mm);

}  // namespace cloudrp
