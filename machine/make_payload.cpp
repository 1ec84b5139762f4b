#include "machine/make_payload.h"

#include "core/units.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cloudrp::machine {
namespace {

constexpr std::int64_t kMax = std::numeric_limits<std::int32_t>::max();

std::int32_t wire(std::int64_t nm, double z_top_mm, const char* what) {
  if (nm > kMax || nm < -kMax)
    throw std::range_error(fmt::format(
        "layer at z = {:.6f} mm: {} {:.6f} mm is beyond the wire's +-2147.483647 mm", z_top_mm,
        what, units::nm_to_mm(static_cast<double>(nm))));
  return static_cast<std::int32_t>(nm);
}

std::int64_t mm_to_nm(double mm, double z_top_mm, const char* what) {
  if (!std::isfinite(mm) || std::fabs(mm) > 2147.0)
    throw std::range_error(
        fmt::format("layer at z = {} mm: {} {} mm does not fit the wire", z_top_mm, what, mm));
  return units::mm_to_nm(mm);
}

// A figure of the exposure as the wire carries it: v · scale, a whole u32 (W -> mW,
// mm/s -> µm/s, mm -> nm).
std::uint32_t scaled(double v, double scale, double z_top_mm, const char* what) {
  const double x = std::round(v * scale);
  if (!std::isfinite(x) || x < 0 || x > 4294967295.0)
    throw std::range_error(
        fmt::format("layer at z = {} mm: {} {} does not fit the wire", z_top_mm, what, v));
  return static_cast<std::uint32_t>(x);
}

}  // namespace

protocol::LayerPayload make_payload(const cloudrp::Layer& layer, double z_bottom_mm,
                                    const LayerExposureMm* exposure) {
  protocol::LayerPayload p;
  const std::int64_t top = mm_to_nm(layer.z_top, layer.z_top, "z_top");
  const std::int64_t bottom = mm_to_nm(z_bottom_mm, layer.z_top, "z_bottom");
  if (top <= bottom)
    throw std::range_error(fmt::format("layer at z = {} mm: thickness {} mm is not positive",
                                       layer.z_top, layer.z_top - z_bottom_mm));
  p.z_top_nm = wire(top, layer.z_top, "z_top");
  p.thickness_nm = static_cast<std::uint32_t>(top - bottom);
  p.loops.reserve(layer.contours.size());
  for (const auto& c : layer.contours) {
    if (c.points.size() < 3) continue;
    std::vector<protocol::Vertex> loop;
    loop.reserve(c.points.size());
    for (const auto& pt : c.points)
      loop.push_back({wire(pt.x, layer.z_top, "x"), wire(pt.y, layer.z_top, "y")});
    p.loops.push_back(std::move(loop));
  }
  if (exposure) {
    protocol::ScanVectors v;
    const double z = layer.z_top;
    v.hatch_spacing_nm = scaled(exposure->hatch_spacing_mm, units::kNmPerMm, z, "hatch spacing (mm)");
    v.contour = {scaled(exposure->contour_power_w, 1e3, z, "contour power (W)"),
                 scaled(exposure->contour_speed_mm_s, 1e3, z, "contour speed (mm/s)")};
    v.hatch = {scaled(exposure->hatch_power_w, 1e3, z, "hatch power (W)"),
               scaled(exposure->hatch_speed_mm_s, 1e3, z, "hatch speed (mm/s)")};
    for (const auto& h : layer.hatches)
      for (std::size_t k = 0; k + 1 < h.ends.size(); k += 2)
        v.hatches.push_back({{wire(h.ends[k].x, z, "x"), wire(h.ends[k].y, z, "y")},
                             {wire(h.ends[k + 1].x, z, "x"), wire(h.ends[k + 1].y, z, "y")}});
    p.vectors = std::move(v);
  }
  return p;
}

}  // namespace cloudrp::machine
