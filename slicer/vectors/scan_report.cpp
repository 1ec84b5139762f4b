#include "slicer/vectors/scan_report.h"

#include "core/atomic_file.h"
#include "core/format_error.h"

namespace cloudrp {

namespace {

nlohmann::json block(std::size_t blocks, const LayerExposure& e) {
  return {{"blocks", blocks},
          {"power_w", e.power_w},
          {"speed_mm_s", e.speed_mm_s},
          {"energy_j_mm3", e.energy_j_mm3},
          {"reached", e.reached}};
}

nlohmann::json beam(const BeamExposure& b, const ScanSettings& s) {
  return {{"power_w", b.power_w},
          {"speed_mm_s", b.speed_mm_s},
          {"energy_j_mm3", energy_density(b.power_w, b.speed_mm_s, s.hatch_spacing_mm,
                                          s.reference_thickness_mm)}};
}

}  // namespace

std::size_t unreached_layers(const ScanJob& job) {
  std::size_t n = 0;
  for (const ScanLayerInfo& in : job.layers) n += !(in.hatch.reached && in.contour.reached);
  return n;
}

nlohmann::json scan_report_json(const ScanJob& job, const ScanSettings& s,
                                const std::string& cli_name) {
  nlohmann::json layers = nlohmann::json::array(), unreached = nlohmann::json::array();
  double contour = 0, hatch = 0, jump = 0, scan = 0;
  std::size_t thin = 0, lost = 0;
  for (std::size_t i = 0; i < job.layers.size(); ++i) {
    const ScanLayerInfo& in = job.layers[i];
    const Layer& l = job.stack.layers[i];
    layers.push_back({{"index", i},
                      {"z_top", l.z_top},
                      {"thickness_mm", in.thickness_mm},
                      {"angle_deg", in.angle_deg},
                      {"contour", block(l.contours.size() + l.open_polylines.size(), in.contour)},
                      {"hatch", block(l.hatches.size(), in.hatch)},
                      {"contour_mm", in.contour_mm},
                      {"hatch_mm", in.hatch_mm},
                      {"jump_mm", in.jump_mm},
                      {"scan_s", in.scan_s},
                      {"thin_pieces", in.thin_pieces},
                      {"lost_pieces", in.lost_pieces},
                      {"lost_area_mm2", in.lost_area_mm2},
                      {"zero_thickness", in.zero_thickness}});
    if (!(in.hatch.reached && in.contour.reached))
      unreached.push_back({{"index", i},
                           {"z_top", l.z_top},
                           {"thickness_mm", in.thickness_mm},
                           {"hatch_energy_j_mm3", in.hatch.energy_j_mm3},
                           {"contour_energy_j_mm3", in.contour.energy_j_mm3}});
    contour += in.contour_mm;
    hatch += in.hatch_mm;
    jump += in.jump_mm;
    scan += in.scan_s;
    thin += in.thin_pieces;
    lost += in.lost_pieces;
  }
  return {{"format", "cloudrp-exposure"},
          {"version", 1},
          {"cli", cli_name},
          {"model", "E = P / (v * h * t)"},
          {"reference",
           {{"thickness_mm", s.reference_thickness_mm},
            {"hatch_spacing_mm", s.hatch_spacing_mm},
            {"spot_mm", s.spot_mm},
            {"hatch", beam(s.hatch, s)},
            {"contour", beam(s.contour, s)}}},
          {"limits",
           {{"min_power_w", s.min_power_w},
            {"max_power_w", s.max_power_w},
            {"min_speed_mm_s", s.min_speed_mm_s},
            {"max_speed_mm_s", s.max_speed_mm_s}}},
          {"layers", std::move(layers)},
          {"unreached", unreached},
          {"totals",
           {{"layers", job.layers.size()},
            {"contour_mm", contour},
            {"hatch_mm", hatch},
            {"jump_mm", jump},
            {"scan_s", scan},
            {"thin_pieces", thin},
            {"lost_pieces", lost},
            {"unreached", unreached.size()}}}};
}

void write_scan_report(const std::filesystem::path& file, const ScanJob& job,
                       const ScanSettings& s, const std::string& cli_name) {
  AtomicFile f(file, false);
  f.stream() << scan_report_json(job, s, cli_name).dump(1) << '\n';
  if (!f.stream()) throw FormatError(file, "write failed");
  f.commit();
}

}  // namespace cloudrp
