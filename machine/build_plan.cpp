#include "machine/build_plan.h"

#include "core/units.h"

#include <cmath>
#include <numeric>

#include "machine/resample_uniform.h"
#include "machine/snap_to_step.h"
#include "slicer/vectors/scan_layers.h"

namespace cloudrp::machine {

namespace {

double path_length_mm(const Path& p, bool closed) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i)
    len += std::hypot(to_mm(p[i].x - p[i - 1].x), to_mm(p[i].y - p[i - 1].y));
  if (closed && p.size() > 2)
    len += std::hypot(to_mm(p.front().x - p.back().x), to_mm(p.front().y - p.back().y));
  return len;
}

double stack_time_s(const LayerStack& s, const MachineSpec& m) {
  double t = 0.0;
  for (const Layer& l : s.layers) t += estimate_layer_time_s(l, m);
  return t;
}

// A laser machine's stack: its vectors (made, or the job's own) and each layer's figures.
struct ScannedStack {
  LayerStack stack;
  std::vector<ScanLayerInfo> info;
  double time_s = 0.0;  // recoat + scan, all layers
};

ScannedStack scanned(LayerStack s, const MachineSpec& m) {
  ScannedStack out;
  if (m.scan_in_send) {
    ScanJob j = scan_layers(s, *m.scan);
    out.stack = std::move(j.stack);
    out.info = std::move(j.layers);
  } else {
    out.stack = std::move(s);
    for (std::size_t i = 0; i < out.stack.size(); ++i)
      out.info.push_back(describe_scan(out.stack.layers[i], i, out.stack.thickness(i), *m.scan));
  }
  for (const ScanLayerInfo& in : out.info) out.time_s += m.layer_time_s + in.scan_s;
  return out;
}

}  // namespace

double estimate_layer_time_s(const Layer& layer, const MachineSpec& m) {
  double area = 0.0, length = 0.0;
  for (const Contour& c : layer.contours) {
    area += signed_area_mm2(c.points);  // holes are clockwise: they subtract
    length += path_length_mm(c.points, true);
  }
  for (const OpenPolyline& p : layer.open_polylines) length += path_length_mm(p.points, false);
  return m.layer_time_s + m.area_time_s_per_mm2 * std::max(0.0, area) +
         m.contour_time_s_per_mm * length;
}

double BuildPlan::remaining_time_s(std::size_t done) const {
  if (done >= layer_time_s.size()) return 0.0;
  return std::accumulate(layer_time_s.begin() + static_cast<std::ptrdiff_t>(done),
                         layer_time_s.end(), 0.0);
}

BuildPlan build_plan(const LayerStack& job, const MachineSpec& m) {
  BuildPlan plan;
  LayerStack variable = job;  // the job as a variable machine would build it
  if (m.variable_thickness && m.thickness_step_mm > 0.0) {
    SnappedStack s = snap_to_step(job, m.thickness_step_mm);
    plan.max_snap_shift_mm = s.max_shift_mm;
    variable = std::move(s.stack);
  }
  plan.uniform_thickness_mm = m.uniform_thickness_mm();
  UniformStack uniform = resample_uniform(job, plan.uniform_thickness_mm);
  std::vector<ScanLayerInfo> info;  // of the planned layers, laser machines only
  if (m.scan) {
    ScannedStack v = scanned(std::move(variable), m);
    ScannedStack u = scanned(std::move(uniform.stack), m);
    variable = std::move(v.stack);
    uniform.stack = std::move(u.stack);
    plan.variable_time_s = v.time_s;
    plan.uniform_time_s = u.time_s;
    info = m.variable_thickness ? std::move(v.info) : std::move(u.info);
    plan.vectors_made = m.scan_in_send;
  } else {
    plan.variable_time_s = stack_time_s(variable, m);
    plan.uniform_time_s = stack_time_s(uniform.stack, m);
  }
  plan.variable_layers = variable.size();
  plan.uniform_layers = uniform.stack.size();

  if (m.variable_thickness) {
    plan.mode = m.thickness_step_mm > 0.0 ? BuildPlan::Mode::snapped : BuildPlan::Mode::as_sliced;
    plan.layers = std::move(variable);
    plan.source.resize(plan.layers.size());
    std::iota(plan.source.begin(), plan.source.end(), std::size_t{0});
  } else {
    plan.mode = BuildPlan::Mode::resampled;
    plan.layers = std::move(uniform.stack);
    plan.source = std::move(uniform.source);
    for (std::size_t i = 0; i < job.size(); ++i)
      plan.thinner_layers += job.thickness(i) < m.fixed_thickness_mm - units::kSameHeight_mm;
  }
  plan.layer_time_s.reserve(plan.layers.size());
  for (std::size_t i = 0; i < info.size(); ++i) {
    const ScanLayerInfo& in = info[i];
    plan.exposure.push_back({m.scan->hatch_spacing_mm, in.contour.power_w, in.contour.speed_mm_s,
                             in.hatch.power_w, in.hatch.speed_mm_s});
    if (!(in.hatch.reached && in.contour.reached)) plan.unreached.push_back(i);
    plan.scan_time_s += in.scan_s;
  }
  for (std::size_t i = 0; i < plan.layers.size(); ++i) {
    const Layer& l = plan.layers.layers[i];
    plan.layer_time_s.push_back(info.empty() ? estimate_layer_time_s(l, m)
                                             : m.layer_time_s + info[i].scan_s);
    for (const Contour& c : l.contours) plan.vertices += c.points.size();
    for (const OpenPolyline& p : l.open_polylines) plan.vertices += p.points.size();
  }
  plan.build_time_s = std::accumulate(plan.layer_time_s.begin(), plan.layer_time_s.end(), 0.0);
  return plan;
}

const char* to_string(BuildPlan::Mode mode) {
  switch (mode) {
    case BuildPlan::Mode::as_sliced: return "variable layers as sliced";
    case BuildPlan::Mode::snapped: return "variable layers on the machine's step";
    case BuildPlan::Mode::resampled: return "resampled into uniform layers";
  }
  return "?";
}

}  // namespace cloudrp::machine
