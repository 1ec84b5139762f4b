#include "machine/job_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "machine/resample_uniform.h"
#include "core/units.h"
#include "machine/snap_to_step.h"

namespace cloudrp::machine {

namespace {

constexpr double kTol_mm = units::kSameHeight_mm;

struct Extreme {
  std::size_t count = 0;    // layers beyond the limit
  std::size_t index = 0;    // the worst one
  double value = 0.0;       // its (snapped) thickness
  double original = 0.0;    // its thickness as sliced
};

std::string reslice_advice(const JobCheckOptions& o) {
  const std::string p = o.profile_path.empty() ? "PROFILE" : o.profile_path;
  return fmt::format("re-slice the cloud for this machine (cloudrp slice ... --profile {})", p);
}

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  bool empty() const { return x0 > x1; }
  void add(const Point2& p) {
    const double x = to_mm(p.x), y = to_mm(p.y);
    x0 = std::min(x0, x); x1 = std::max(x1, x);
    y0 = std::min(y0, y); y1 = std::max(y1, y);
  }
};

Box bounding_box(const LayerStack& job) {
  Box b;
  for (const Layer& l : job.layers) {
    for (const Contour& c : l.contours) for (const Point2& p : c.points) b.add(p);
    for (const OpenPolyline& c : l.open_polylines) for (const Point2& p : c.points) b.add(p);
    for (const Hatches& h : l.hatches) for (const Point2& p : h.ends) b.add(p);
  }
  return b;
}

void check_thickness(const LayerStack& job, const MachineSpec& m, const JobCheckOptions& o,
                     std::vector<JobProblem>& out) {
  // A fixed-thickness machine builds the job resampled into uniform layers of its
  // thickness (resample_uniform.h, the thesis's HTLMS case): any variable job fits it.
  // Layers thinner than its thickness lose their detail in the resampling; the plan says
  // how many, and `cloudrp resample --cloud` measures what that costs.
  if (!m.variable_thickness) return;
  LayerStack snapped_storage;
  const LayerStack* on_step = &job;
  if (m.thickness_step_mm > 0.0) {
    if (!units::on_step(m.min_thickness_mm, m.thickness_step_mm)) {
      out.push_back({fmt::format("the machine's minimum {} mm is not a whole number of its {} mm "
                                 "steps, so layer tops on the step cannot give its thicknesses",
                                 m.min_thickness_mm, m.thickness_step_mm),
                     "check the machine profile's layers.min_thickness and layers.step"});
      return;
    }
    snapped_storage = snap_to_step(job, m.thickness_step_mm).stack;
    on_step = &snapped_storage;
  }
  Extreme thin, thick;
  for (std::size_t i = 0; i < job.size(); ++i) {
    const double th = on_step->thickness(i), orig = job.thickness(i);
    if (th < m.min_thickness_mm - kTol_mm) {
      if (thin.count++ == 0 || th < thin.value) thin = {thin.count, i, th, orig};
    } else if (th > m.max_thickness_mm + kTol_mm) {
      if (thick.count++ == 0 || th > thick.value) thick = {thick.count, i, th, orig};
    }
  }
  const std::string step_note =
      m.thickness_step_mm > 0.0 ? fmt::format(" on its {} mm step", m.thickness_step_mm) : "";
  auto as_sent = [&](const Extreme& e) {
    return m.thickness_step_mm > 0.0 && std::abs(e.value - e.original) > kTol_mm
               ? fmt::format("{:.4g} mm as sliced, {:.4g} mm on the step", e.original, e.value)
               : fmt::format("{:.4g} mm", e.value);
  };
  if (thin.count > 0)
    out.push_back({fmt::format("{} of {} layers are thinner than the machine's minimum {} mm{} "
                               "(thinnest: layer {}, {})",
                               thin.count, job.size(), m.min_thickness_mm, step_note, thin.index,
                               as_sent(thin)),
                   reslice_advice(o) + fmt::format(" so that no layer is thinner than {} mm",
                                                   m.min_thickness_mm)});
  if (thick.count > 0)
    out.push_back({fmt::format("{} of {} layers are thicker than the machine's maximum {} mm{} "
                               "(thickest: layer {}, {})",
                               thick.count, job.size(), m.max_thickness_mm, step_note,
                               thick.index, as_sent(thick)),
                   reslice_advice(o) + fmt::format(" so that no layer is thicker than {} mm",
                                                   m.max_thickness_mm)});
}

void check_envelope(const LayerStack& job, const MachineSpec& m, std::vector<JobProblem>& out) {
  const Box b = bounding_box(job);
  if (!b.empty() && (b.x1 - b.x0 > m.envelope_x_mm + kTol_mm || b.y1 - b.y0 > m.envelope_y_mm + kTol_mm))
    out.push_back({fmt::format("the part is {:.3f} x {:.3f} mm (x {:.3f}..{:.3f}, y {:.3f}..{:.3f}), "
                               "larger than the machine's envelope {} x {} mm",
                               b.x1 - b.x0, b.y1 - b.y0, b.x0, b.x1, b.y0, b.y1, m.envelope_x_mm,
                               m.envelope_y_mm),
                   "scale the part down or build it on a larger machine"});
  double built = job.height();
  if (!m.variable_thickness && m.fixed_thickness_mm > 0.0)
    built = static_cast<double>(uniform_layer_count(job.height(), m.fixed_thickness_mm)) *
            m.fixed_thickness_mm;
  if (built > m.envelope_z_mm + kTol_mm)
    out.push_back({fmt::format("the part is {:.3f} mm tall as built, taller than the machine's "
                               "build height {} mm",
                               built, m.envelope_z_mm),
                   "split the part or build it on a taller machine"});
}

}  // namespace

std::vector<JobProblem> job_check(const LayerStack& job, const MachineSpec& machine,
                                  const JobCheckOptions& options) {
  std::vector<JobProblem> out;
  if (job.empty()) {
    out.push_back({"the job has no layers", "slice the cloud again; an empty stack builds nothing"});
    return out;
  }
  // The first layer not above the one below it; layer 0 only if every later one is in
  // order (a file starting at the platform is read by layer_reading.h when it can be:
  // what is left wrong is further up, and that is what to name).
  std::size_t bad = job.size();
  for (std::size_t i = 1; i < job.size() && bad == job.size(); ++i)
    if (!(job.thickness(i) > 0.0)) bad = i;
  if (bad == job.size() && !(job.thickness(0) > 0.0)) bad = 0;
  if (bad < job.size()) {
    out.push_back({fmt::format("layer {} (z {} mm) is not above {} (z {} mm); layers must be "
                               "in strictly ascending z, the first above the platform",
                               bad, job.layers[bad].z_top, bad == 0 ? "the platform" : "the layer below it",
                               job.z_bottom(bad)),
                   "the job file is damaged or was not written by a slicer: slice the cloud again"});
    return out;
  }
  if (!machine.variable_thickness && !(machine.fixed_thickness_mm > 0.0)) {
    out.push_back({"the machine's fixed layer thickness is not set",
                   "fix the machine profile (a fixed-thickness machine needs its thickness)"});
    return out;
  }
  check_thickness(job, machine, options, out);
  check_envelope(job, machine, out);
  return out;
}

std::string describe_problems(const std::vector<JobProblem>& problems,
                              const MachineSpec& machine) {
  std::string s = fmt::format("the job does not fit the machine '{}':", machine.name);
  for (std::size_t i = 0; i < problems.size(); ++i)
    s += fmt::format("{} {}; {}.", i == 0 ? "" : "", problems[i].reason, problems[i].todo);
  return s;
}

}  // namespace cloudrp::machine
