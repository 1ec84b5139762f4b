// build_plan.h — what will be sent to the machine, and how long it should take.
//
// Input: a job that job_check() accepted for this machine (build_plan does not check
// again). Output: the planned layers, index for index what the machine receives:
//   - variable-thickness machine: the job's layers as they are, snapped to the
//     machine's thickness step when it has one (snap_to_step.h);
//   - fixed-thickness machine: the job resampled into ceil(H / T) uniform layers of
//     its thickness T, each with the contours of the job layer holding its mid-height
//     (resample_uniform.h).
//
// Build-time model (documented in docs/sending.md): one layer takes
//   t = layer_time_s + area_time_s_per_mm2 · A + contour_time_s_per_mm · P
// with A the layer's net contour area (outer loops minus holes, mm²) and P the length
// of its contours and open polylines (mm); thickness does not enter — recoating and
// scanning one layer cost the same whatever its thickness. The plan's time is the
// sum over the planned layers.
//
// The saving a variable-thickness machine gives is measured against the same job as
// uniform layers of uniform_thickness_mm (the machine's fixed thickness, or a variable
// machine's minimum — the finest uniform build): saving = 1 - t_variable / t_uniform,
// both on this machine's figures. With the per-layer term alone this is 1 - n_var/n_uni:
// the thesis' HTLMS case, 115 layers against 535, gives 78.5 %.
//
// A laser machine (MachineSpec::scan, issue 13, docs/vectors.md): with scan_in_send the
// planned layers (and the uniform alternative's) are first given their scan vectors
// (slicer/vectors/scan_layers.h: contour passes, hatches); without it the job's own
// vectors are kept. Every planned layer then gets its exposure (power and speed that
// keep E = P/(v·h·t) at the reference, for its thickness) in `exposure`, and its time is
//   t = layer_time_s + contour length / contour speed + hatch length / hatch speed
//       + jump length / jump speed
// (recoat plus the vectors at their speeds, as PySLM's build-time analysis does); the
// area and contour rates are not used. The uniform alternative is scanned the same way
// at its own thickness, so both sides of the saving hold the same E.
// O(planned layers · vertices).
#pragma once

#include <cstddef>
#include <vector>

#include "machine/machine_spec.h"
#include "machine/make_payload.h"
#include "core/layer_stack.h"

namespace cloudrp::machine {

struct BuildPlan {
  enum class Mode { as_sliced, snapped, resampled };
  Mode mode = Mode::as_sliced;
  LayerStack layers;                  // what is sent; layers[i] is machine layer i
  std::vector<std::size_t> source;    // source[i]: the job layer machine layer i comes from
  std::vector<double> layer_time_s;   // estimated time of each planned layer
  double build_time_s = 0.0;          // sum of layer_time_s
  double max_snap_shift_mm = 0.0;     // snapped: largest move of a z_top (<= step / 2)
  // resampled: job layers thinner than the uniform thickness (by more than the one
  // same-height tolerance, core/units.h), whose detail the resampling loses.
  std::size_t thinner_layers = 0;
  std::size_t vertices = 0;           // contour + polyline vertices over all planned layers
  // A laser machine: the exposure of each planned layer (empty otherwise), what goes
  // with its vectors on the wire (payload format 2); layers whose E differs from the
  // reference (the laser's limits), and the plan's total scan time, s.
  std::vector<LayerExposureMm> exposure;
  std::vector<std::size_t> unreached;
  double scan_time_s = 0.0;
  bool vectors_made = false;          // send made the vectors (scan.in_send)

  // The comparison the plan reports.
  std::size_t variable_layers = 0;    // the job as variable layers
  double variable_time_s = 0.0;
  double uniform_thickness_mm = 0.0;  // the uniform alternative's thickness
  std::size_t uniform_layers = 0;
  double uniform_time_s = 0.0;
  // 1 - variable_time_s / uniform_time_s: what variable layers save (negative if they cost more).
  double saving() const { return uniform_time_s > 0.0 ? 1.0 - variable_time_s / uniform_time_s : 0.0; }

  // Estimated time still to go once layers [0, done) are built.
  double remaining_time_s(std::size_t done) const;
};

// The model's time for one layer, s.
double estimate_layer_time_s(const Layer& layer, const MachineSpec& machine);

BuildPlan build_plan(const LayerStack& job, const MachineSpec& machine);

const char* to_string(BuildPlan::Mode mode);

}  // namespace cloudrp::machine
