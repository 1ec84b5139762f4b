// machine_profile.h — a machine profile: who the machine is and how to reach it.
//
// A profile is a YAML file (config/profiles/*.yaml); every key is listed below, unknown
// keys are rejected, and each value is validated with a one-line ConfigError naming the
// file, the key path and the value ("sim.yaml: layers.step: 0.003 does not divide
// max_thickness - min_thickness = 0.98 mm"). Lengths are millimetres.
//
//   name: sim-variable                     # required, 1..64 printable characters
//   connection: tcp://127.0.0.1:1502       # required, a machine URI (machine_uri.h)
//   timeouts: {response_ms: 1000, retries: 3}   # optional, these are the defaults
//   layers:                                # required
//     variable: true                       # required: builds variable thickness?
//     min_thickness: 0.02                  # required, mm, > 0, whole micrometres
//     max_thickness: 1.0                   # required, mm, >= min; == min if not variable
//     step: 0.001                          # optional, mm, 0 = any thickness in range
//   build_envelope: [250, 250, 300]        # required, mm: x, y, z, each in (0, 2000]
//   timing:                                # optional: the build-time model's figures
//     layer_s: 9                           # required in the section, s per layer, (0, 3600]
//     area_s_per_mm2: 0.004                # optional, s per mm² of net area, [0, 10], default 0
//     contour_s_per_mm: 0.002              # optional, s per mm of contour, [0, 10], default 0
//   scan:                                  # optional: a laser machine's scan vectors
//     spot: 0.1                            # required, mm, beam diameter, (0, 5]
//     hatch_spacing: 0.1                   # required, mm, (0, 5]
//     reference_thickness: 0.04            # required, mm, (0, 10]: where hatch/contour hold
//     hatch: {power: 200, speed: 1000}     # required, W and mm/s at the reference thickness
//     contour: {power: 150, speed: 800}    # optional, default = hatch
//     laser: {min_power: 20, max_power: 400, min_speed: 100, max_speed: 4000}  # required
//     contours: 1                          # optional, passes per loop, 1..20
//     contour_spacing: 0.1                 # optional, mm, (0, 5], default = spot
//     hatch_contour_gap: 0                 # optional, mm, [0, 5]
//     start_angle: 0                       # optional, degrees, [-360, 360]
//     rotation: 67                         # optional, degrees per layer, [0, 180)
//     strategy: meander                    # optional, meander | stripes
//     stripe_width: 5                      # required with stripes, mm, (0, 1000]
//     jump_speed: 5000                     # optional, mm/s, (0, 100000]
//     adjust: speed                        # optional, speed | power: which moves first
//     in_send: true                        # optional: `send` makes the vectors itself
//   The reference powers and speeds must lie within the laser's limits. docs/vectors.md.
//
// Without a timing section the profile says nothing about build time and `timing` is
// empty; the planner then assumes a figure and says so (machine/spec_from_profile.h).
// The machine's registers carry thicknesses and the envelope in whole micrometres, so
// every length here must be a whole number of micrometres (to 1 nm).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "config/config_error.h"
#include "drivers/protocol/machine_uri.h"
#include "core/scan_settings.h"  // plain figures, header only

namespace cloudrp::config {

struct Timeouts {
  int response_ms = 1000;  // wait for one answer, ms (1..600000)
  int retries = 3;         // resends of one request before giving up (0..100)
};

struct LayerLimits {
  bool variable = true;           // the machine builds layers of varying thickness
  double min_thickness_mm = 0.0;  // thinnest layer it builds
  double max_thickness_mm = 0.0;  // thickest layer it builds (== min when !variable)
  double step_mm = 0.0;           // thickness granularity above min; 0 = continuous
};

// The build-time model of docs/sending.md: one layer takes
// layer_s + area_s_per_mm2 · net contour area + contour_s_per_mm · contour length.
struct MachineTiming {
  double layer_s = 0.0;           // per layer, whatever its content: recoat, platform, settle
  double area_s_per_mm2 = 0.0;    // per mm² of net contour area (filling, hatching)
  double contour_s_per_mm = 0.0;  // per mm of contour (tracing outlines)
};

struct MachineProfile {
  std::string name;                        // machine name, for messages and identity
  std::string connection;                  // URI as written (validated)
  protocol::MachineUri uri;                          // the same, parsed
  Timeouts timeouts;                       // link timing
  LayerLimits layers;                      // thickness range the machine builds
  std::array<double, 3> build_envelope_mm{};  // x, y, z extents
  std::optional<MachineTiming> timing;     // build-time figures, if the profile gives them
  std::optional<ScanSettings> scan;        // scan vectors, if the machine is a laser one
  bool scan_in_send = false;               // scan.in_send: send makes the vectors
  std::string source;                      // file the profile came from (for messages)
};

// Read and validate a profile. Throws ConfigError (unreadable file, YAML syntax, any
// invalid or unknown key).
MachineProfile load_profile(const std::filesystem::path& path);

// The same from text already in memory; `source` names it in messages.
MachineProfile parse_profile(std::string_view yaml_text, const std::string& source);

// mm -> whole µm as the registers carry them (values were validated to be whole µm).
std::uint32_t to_um(double mm);

}  // namespace cloudrp::config
