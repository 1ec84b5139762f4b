#include "slicer/vectors/scan_layers.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <optional>

#include "slicer/geometry/region_ops.h"
#include "slicer/vectors/contour_passes.h"
#include "slicer/vectors/hatch_lines.h"

namespace cloudrp {

namespace {

double distance_mm(const Point2& a, const Point2& b) {
  return std::hypot(to_mm(b.x - a.x), to_mm(b.y - a.y));
}

// Follows the beam: jumps from where it is to where the next vector starts.
struct BeamPath {
  std::optional<Point2> at;
  double jump_mm = 0.0;
  void go(const Point2& start, const Point2& end) {
    if (at) jump_mm += distance_mm(*at, start);
    at = end;
  }
};

void scan_one(const Layer& in, std::size_t index, double thickness, const ScanSettings& s,
              Layer& out, ScanLayerInfo& info) {
  out.z_top = in.z_top;
  out.open_polylines = in.open_polylines;
  out.err_3d = in.err_3d;
  out.err_2d = in.err_2d;
  out.points = in.points;

  std::map<int, Paths> parts;  // ascending part id: deterministic
  for (const Contour& c : in.contours) parts[c.part].push_back(c.points);
  const HatchPattern pattern{layer_hatch_angle(s, index), s.hatch_spacing_mm, s.strategy, s.stripe_width_mm};
  std::vector<Hatches> hatches;
  std::size_t thin = 0, lost = 0;
  double lost_area = 0.0;
  for (const auto& [part, loops] : parts) {
    const ContourPasses cp = contour_passes(region_union(loops, {}), s);
    for (const Paths& pass : cp.passes)
      for (const Path& p : pass) out.contours.push_back({p, part});
    for (const Path& p : cp.centre) out.contours.push_back({p, part});
    thin += cp.thin_pieces;
    lost += cp.lost_pieces;
    lost_area += cp.lost_area_mm2;
    Hatches h;
    h.part = part;
    h.ends = hatch_lines(cp.hatch_region, pattern);
    if (!h.ends.empty()) hatches.push_back(std::move(h));
  }
  out.hatches = std::move(hatches);

  info = describe_scan(out, index, thickness, s);
  info.thin_pieces = thin;
  info.lost_pieces = lost;
  info.lost_area_mm2 = lost_area;
}

}  // namespace

ScanLengths scan_lengths(const Layer& layer) {
  ScanLengths len;
  BeamPath beam;
  for (const Contour& c : layer.contours) {
    if (c.points.empty()) continue;
    for (std::size_t i = 0, n = c.points.size(); i < n; ++i)
      len.contour_mm += distance_mm(c.points[i], c.points[(i + 1) % n]);
    beam.go(c.points.front(), c.points.front());
  }
  for (const OpenPolyline& o : layer.open_polylines) {
    if (o.points.empty()) continue;
    for (std::size_t i = 1; i < o.points.size(); ++i)
      len.contour_mm += distance_mm(o.points[i - 1], o.points[i]);
    beam.go(o.points.front(), o.points.back());
  }
  for (const Hatches& h : layer.hatches)
    for (std::size_t k = 0; k + 1 < h.ends.size(); k += 2) {
      len.hatch_mm += distance_mm(h.ends[k], h.ends[k + 1]);
      beam.go(h.ends[k], h.ends[k + 1]);
    }
  len.jump_mm = beam.jump_mm;
  return len;
}

ScanLayerInfo describe_scan(const Layer& layer, std::size_t index, double thickness,
                            const ScanSettings& s) {
  ScanLayerInfo info;
  info.thickness_mm = thickness;
  info.angle_deg = layer_hatch_angle(s, index);
  const ScanLengths len = scan_lengths(layer);
  info.contour_mm = len.contour_mm;
  info.hatch_mm = len.hatch_mm;
  info.jump_mm = len.jump_mm;
  info.contour_loops = layer.contours.size();
  for (const Hatches& h : layer.hatches) info.hatch_segments += h.ends.size() / 2;
  info.zero_thickness = !(thickness > 0);
  const double t = info.zero_thickness ? s.reference_thickness_mm : thickness;
  info.hatch = layer_exposure(s.hatch, s, t);
  info.contour = layer_exposure(s.contour, s, t);
  info.scan_s = info.contour_mm / info.contour.speed_mm_s + info.hatch_mm / info.hatch.speed_mm_s +
                info.jump_mm / s.jump_speed_mm_s;
  return info;
}

ScanJob scan_layers(const LayerStack& stack, const ScanSettings& s) {
  ScanJob job;
  job.stack.z_platform = stack.z_platform;
  job.stack.labels = stack.labels;
  job.stack.layers.resize(stack.size());
  job.layers.resize(stack.size());
  tbb::parallel_for(std::size_t{0}, stack.size(), [&](std::size_t i) {
    scan_one(stack.layers[i], i, stack.thickness(i), s, job.stack.layers[i], job.layers[i]);
  });
  return job;
}

}  // namespace cloudrp
