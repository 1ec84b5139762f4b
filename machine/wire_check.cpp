#include "machine/wire_check.h"

#include "core/units.h"
#include "drivers/protocol/layer_payload.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace cloudrp::machine {

namespace {

constexpr std::int64_t kWireMax = std::numeric_limits<std::int32_t>::max();  // nm
constexpr std::int64_t kTolNm = protocol::kRoundingAllowance_nm;

std::int64_t nm_of(double mm) {
  if (!std::isfinite(mm) || std::fabs(mm) > 9e9) return std::numeric_limits<std::int64_t>::max();
  return units::mm_to_nm(mm);
}

bool off_wire(std::int64_t nm) { return nm > kWireMax || nm < -kWireMax; }

// Layers of one kind of problem, and the worst figure among them.
struct Hits {
  std::vector<std::size_t> layers;
  double worst = 0.0;
  void add(std::size_t i, double v, bool larger_is_worse = true) {
    if (layers.empty() || (larger_is_worse ? v > worst : v < worst)) worst = v;
    if (layers.empty() || layers.back() != i) layers.push_back(i);
  }
};

// "layers 3..5 of 40"; a resampled plan also names the job layers they come from.
std::string where(const BuildPlan& plan, const std::vector<std::size_t>& layers) {
  const char* noun = layers.size() == 1 ? "layer" : "layers";
  if (plan.mode != BuildPlan::Mode::resampled || plan.source.size() != plan.layers.size())
    return fmt::format("{} {} of {}", noun, layer_list(layers), plan.layers.size());
  std::vector<std::size_t> job;
  for (std::size_t i : layers)
    if (job.empty() || job.back() != plan.source[i]) job.push_back(plan.source[i]);
  return fmt::format("machine {} {} of {} (job {} {})", noun, layer_list(layers),
                     plan.layers.size(), job.size() == 1 ? "layer" : "layers", layer_list(job));
}

// The verb for the layers named: "layer 3 holds", "layers 3..5 hold".
const char* verb(const std::vector<std::size_t>& layers, const char* one, const char* many) {
  return layers.size() == 1 ? one : many;
}

}  // namespace

std::string layer_list(const std::vector<std::size_t>& idx, std::size_t shown) {
  std::vector<std::string> runs;
  std::size_t i = 0, total_runs = 0;
  while (i < idx.size()) {
    std::size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    ++total_runs;
    if (runs.size() < shown)
      runs.push_back(j == i ? fmt::format("{}", idx[i]) : fmt::format("{}..{}", idx[i], idx[j]));
    i = j + 1;
  }
  std::string s;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k > 0) s += (k + 1 == runs.size() && total_runs == runs.size()) ? " and " : ", ";
    s += runs[k];
  }
  if (total_runs > runs.size()) s += fmt::format(" and {} more", total_runs - runs.size());
  return s;
}

std::vector<JobProblem> wire_check(const BuildPlan& plan, const MachineSpec& m,
                                   std::uint32_t max_layer_words) {
  const LayerStack& s = plan.layers;
  const std::size_t n = s.size();
  Hits polylines, hatches, short_loops, range, below, above, big;
  const std::int64_t zmax = nm_of(m.envelope_z_mm);
  for (std::size_t i = 0; i < n; ++i) {
    const Layer& l = s.layers[i];
    if (!l.open_polylines.empty()) polylines.add(i, static_cast<double>(l.open_polylines.size()));
    const bool vectors = m.takes_vectors && !plan.exposure.empty();  // format 2
    if (!l.hatches.empty() && !vectors) hatches.add(i, static_cast<double>(l.hatches.size()));
    const std::int64_t top = nm_of(l.z_top), bottom = nm_of(s.z_bottom(i));
    double far = 0.0;
    bool off = off_wire(top) || off_wire(bottom);
    if (off) far = std::max(std::fabs(l.z_top), std::fabs(s.z_bottom(i)));
    std::uint64_t words = 7;
    for (const Contour& c : l.contours) {
      if (c.points.size() < 3) {
        short_loops.add(i, static_cast<double>(c.points.size()), false);
        continue;
      }
      words += 2 + 4 * std::uint64_t{c.points.size()};
      for (const Point2& p : c.points)
        if (off_wire(p.x) || off_wire(p.y)) {
          off = true;
          far = std::max({far, std::fabs(to_mm(p.x)), std::fabs(to_mm(p.y))});
        }
    }
    if (vectors) {
      words += 12;
      for (const Hatches& h : l.hatches) {
        words += 4 * std::uint64_t{h.ends.size()};
        for (const Point2& p : h.ends)
          if (off_wire(p.x) || off_wire(p.y)) {
            off = true;
            far = std::max({far, std::fabs(to_mm(p.x)), std::fabs(to_mm(p.y))});
          }
      }
    }
    if (off) range.add(i, far);
    if (bottom < -kTolNm) below.add(i, s.z_bottom(i), false);
    if (top > zmax + kTolNm) above.add(i, l.z_top);
    if (max_layer_words > 0 && words > max_layer_words) big.add(i, static_cast<double>(words));
  }
  std::vector<JobProblem> out;
  const std::string reslice = "re-slice the cloud, or write the job with closed loops only";
  if (!polylines.layers.empty())
    out.push_back({fmt::format("{} {} open polylines, which the machine's link cannot carry "
                               "(closed loops only, docs/protocol.md)", where(plan, polylines.layers), verb(polylines.layers, "holds", "hold")),
                   reslice});
  if (!hatches.layers.empty())
    out.push_back({m.scan ? fmt::format("{} {} hatches, which {} does not take (its identity "
                                        "has no scan-vector capability, docs/protocol.md 1.3)",
                                        where(plan, hatches.layers), verb(hatches.layers, "holds", "hold"), m.name)
                          : fmt::format("{} {} hatches, which the machine's link cannot carry (the "
                                        "machine fills the loops itself; a laser machine's profile "
                                        "has a scan section)", where(plan, hatches.layers), verb(hatches.layers, "holds", "hold")),
                   "write the job without hatches (contours only), or send it to a laser "
                   "machine that takes scan vectors"});
  if (!short_loops.layers.empty())
    out.push_back({fmt::format("{} {} loops of fewer than 3 vertices (as few as {}), which "
                               "enclose nothing and the link cannot carry",
                               where(plan, short_loops.layers), verb(short_loops.layers, "holds", "hold"), short_loops.worst),
                   "the job file is damaged or was not written for building: " + reslice});
  if (!range.layers.empty())
    out.push_back({fmt::format("{} {} {:.3f} mm from the origin, beyond the wire's "
                               "±2147.483647 mm", where(plan, range.layers), verb(range.layers, "reaches", "reach"), range.worst),
                   "move the part nearer the origin (its coordinates are sent as sliced)"});
  if (!below.layers.empty())
    out.push_back({fmt::format("{} {} below the platform (lowest z {:.6f} mm)",
                               where(plan, below.layers), verb(below.layers, "starts", "start"), below.worst),
                   "the part must start at z >= 0: slice it again with its base on the platform"});
  if (!above.layers.empty())
    out.push_back({fmt::format("{} {} above the machine's build height {} mm (highest top z "
                               "{:.6f} mm)", where(plan, above.layers), verb(above.layers, "reaches", "reach"), m.envelope_z_mm, above.worst),
                   "lower the part on the platform (its z is sent as sliced), split it, or "
                   "build it on a taller machine"});
  if (!big.layers.empty())
    out.push_back({fmt::format("{} {} more than the machine's {} words per layer (largest "
                               "{:.0f} words, 4 per vertex)", where(plan, big.layers), verb(big.layers, "takes", "take"), max_layer_words,
                               big.worst),
                   "slice with a coarser contour tolerance so that layers have fewer vertices"});
  return out;
}

}  // namespace cloudrp::machine
