// machine_spec.h — what the controller knows about one machine: the figures a job is
// checked against and planned with.
//
// Filled from the machine profile (config::MachineProfile, see spec_from_profile.h),
// then confirmed against what the machine itself reports when probed. Plain values,
// mm and seconds; nothing here talks to a machine.
//
// Thickness: a variable-thickness machine builds any layer thickness in
// [min_thickness_mm, max_thickness_mm] that is a whole multiple of thickness_step_mm
// (0: any thickness). A fixed-thickness machine builds only fixed_thickness_mm, and
// min/max are then that same figure.
//
// Build-time model (build_plan.h): one layer takes
//   layer_time_s + area_time_s_per_mm2 * net area + contour_time_s_per_mm * perimeter,
// independent of its thickness (recoating and scanning dominate; the thesis' time
// comparison, 115 vs 535 layers → 78.5 %, is this model with the last two terms zero).
// The figures come from the profile's `timing` section; without one they are an
// assumption (kAssumedLayerTimeS per layer, nothing else) and timing_assumed says so.
#pragma once

#include <optional>
#include <string>

#include "core/scan_settings.h"

namespace cloudrp::machine {

// The per-layer time assumed for a machine whose profile gives no timing, s.
inline constexpr double kAssumedLayerTimeS = 10.0;

struct MachineSpec {
  std::string name = "machine";      // for messages
  bool variable_thickness = true;    // false: every layer must be fixed_thickness_mm
  double min_thickness_mm = 0.05;    // thinnest layer the machine builds
  double max_thickness_mm = 0.5;     // thickest layer the machine builds
  double thickness_step_mm = 0.0;    // variable machines: thickness resolution (0: any)
  double fixed_thickness_mm = 0.0;   // fixed machines: the one layer thickness

  // Build envelope extents, mm. The part's x and y extent (its contours' bounding box)
  // must fit in envelope_x/y and its built height in envelope_z. Where on the platform
  // the part goes is the machine's business: coordinates are sent as sliced.
  double envelope_x_mm = 250.0;
  double envelope_y_mm = 250.0;
  double envelope_z_mm = 250.0;

  double layer_time_s = kAssumedLayerTimeS;  // per layer: recoat, platform move, settle
  double area_time_s_per_mm2 = 0.0;     // per mm² of net contour area (filling)
  double contour_time_s_per_mm = 0.0;   // per mm of contour (tracing the outline)
  bool timing_assumed = true;           // the three figures above are not the machine's own

  // A laser machine (the profile's scan section): its scan settings; whether `send`
  // makes the vectors itself (scan.in_send); whether the machine takes them on the wire
  // (payload format 2, capability bit 4 — from the profile: it has a scan section;
  // confirmed at the probe). With a scan section the plan's time of a layer is
  // layer_time_s (recoat) + its scan time from the vectors (build_plan.h).
  std::optional<ScanSettings> scan;
  bool scan_in_send = false;
  bool takes_vectors = false;

  // The thickness of uniform layers for this machine: its fixed thickness, or for a
  // variable machine its minimum (the finest uniform build it could do instead).
  double uniform_thickness_mm() const {
    return variable_thickness ? min_thickness_mm : fixed_thickness_mm;
  }
};

}  // namespace cloudrp::machine
