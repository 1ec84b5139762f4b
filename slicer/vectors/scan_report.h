// scan_report.h — the exposure sidecar of a scanned job: per layer and per block the
// laser power, speed and energy density, the lengths and the scan time (issue 13 item 3,
// docs/vectors.md "The output").
//
// Input: a ScanJob (scan_layers.h), its settings, the name of the CLI file it goes with.
// Output: JSON (nlohmann), written through AtomicFile by write_scan_report:
//   {"format": "cloudrp-exposure", "version": 1, "cli": NAME,
//    "model": "E = P / (v * h * t)",
//    "reference": {"thickness_mm", "hatch_spacing_mm", "spot_mm",
//                  "hatch": {"power_w", "speed_mm_s", "energy_j_mm3"}, "contour": {...}},
//    "limits": {"min_power_w", "max_power_w", "min_speed_mm_s", "max_speed_mm_s"},
//    "layers": [{"index", "z_top", "thickness_mm", "angle_deg",
//                "contour": {"blocks", "power_w", "speed_mm_s", "energy_j_mm3", "reached"},
//                "hatch":   {"blocks", ...the same},
//                "contour_mm", "hatch_mm", "jump_mm", "scan_s",
//                "thin_pieces", "lost_pieces", "lost_area_mm2", "zero_thickness"}],
//    "unreached": [{"index", "z_top", "thickness_mm", "hatch_energy_j_mm3",
//                   "contour_energy_j_mm3"}],
//    "totals": {"layers", "contour_mm", "hatch_mm", "jump_mm", "scan_s", "thin_pieces",
//               "lost_pieces", "unreached"}}
// Blocks: in the CLI file a layer's first `contour.blocks` $$POLYLINE commands (130 in
// binary) are its contour and centre passes and open polylines, scanned at the contour
// exposure; its `hatch.blocks` $$HATCHES commands (132) follow, at the hatch exposure.
// Throws FormatError naming the file when writing fails.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "slicer/vectors/scan_layers.h"

namespace cloudrp {

nlohmann::json scan_report_json(const ScanJob& job, const ScanSettings& settings,
                                const std::string& cli_name);

void write_scan_report(const std::filesystem::path& file, const ScanJob& job,
                       const ScanSettings& settings, const std::string& cli_name);

// Layers whose hatch or contour exposure could not reach the reference energy.
std::size_t unreached_layers(const ScanJob& job);

}  // namespace cloudrp
