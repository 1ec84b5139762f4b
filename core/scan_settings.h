// scan_settings.h — how a laser machine scans one layer: beam, contour passes, hatching,
// and the exposure at a reference layer thickness (issue 13, docs/vectors.md).
//
// Plain figures, validated where they come from (config/machine_profile.cpp reads them
// from a profile's `scan:` section; machine/scan_from_profile.h maps them here), so the
// slicer needs nothing of config/. Lengths mm, angles degrees, power W, speed mm/s.
#pragma once

namespace cloudrp {

enum class HatchStrategy {
  meander,  // one family of parallel lines over the whole region, alternate directions
  stripes,  // the same lines cut into stripes of stripe_width_mm, scanned stripe by stripe
};

// Which figure moves first to keep the energy density at its reference value.
enum class ExposureAdjust {
  speed,  // speed first; power only once the speed is at a machine limit
  power,  // power first; speed only once the power is at a machine limit
};

// One kind of vector (hatch or contour) at the reference thickness.
struct BeamExposure {
  double power_w = 0.0;
  double speed_mm_s = 0.0;
};

struct ScanSettings {
  double spot_mm = 0.1;              // beam diameter; loops are offset by half of it
  int contour_passes = 1;            // closed passes per loop, >= 1
  double contour_spacing_mm = 0.1;   // between consecutive contour passes
  double hatch_spacing_mm = 0.1;     // between hatch lines (at every thickness)
  double hatch_contour_gap_mm = 0.0; // hatches stop this far inside the innermost pass
  double start_angle_deg = 0.0;      // hatch direction of layer 0 (from +x, CCW)
  double rotation_deg = 67.0;        // added per layer
  HatchStrategy strategy = HatchStrategy::meander;
  double stripe_width_mm = 5.0;      // stripes only
  double jump_speed_mm_s = 5000.0;   // beam moves with the laser off

  // Exposure: E = P / (v · h · t) held at its value at reference_thickness_mm.
  double reference_thickness_mm = 0.04;
  BeamExposure hatch{200.0, 1000.0};
  BeamExposure contour{150.0, 800.0};
  ExposureAdjust adjust = ExposureAdjust::speed;
  double min_power_w = 20.0, max_power_w = 400.0;        // the machine's laser
  double min_speed_mm_s = 100.0, max_speed_mm_s = 4000.0;  // the machine's scanner
};

}  // namespace cloudrp
