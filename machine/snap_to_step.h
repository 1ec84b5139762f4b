// snap_to_step.h — put a job's layers on a variable-thickness machine's thickness step.
//
// Input: a layer stack and the machine's step s (mm, > 0). Output: the same layers,
// index for index, with every z_top moved to the nearest z_platform + k·s.
//
// The z_tops are snapped, not the thicknesses: each top moves by at most s/2 from where
// the slicer put it, whatever its index, so rounding never accumulates into drift of
// the part's height (rounding each thickness instead would let the error grow with the
// layer count: 115 layers each rounded by up to s/2). Every snapped thickness is a
// whole multiple of s, the difference of two snapped tops. Rounding is monotone, so the
// order is kept; a layer thinner than s/2 may snap to zero thickness — it is kept (the
// index mapping stays one to one) and job_check reports it.
//
// A top already within 1 nm of a step is left exactly as it was. O(layers).
// Throws std::invalid_argument if s is not finite and > 0.
#pragma once

#include <cstddef>

#include "core/layer_stack.h"

namespace cloudrp::machine {

struct SnappedStack {
  LayerStack stack;             // the job with z_tops on the step
  double max_shift_mm = 0.0;    // largest |z_top' - z_top|, <= s/2
  std::size_t layers_moved = 0; // layers whose z_top changed by more than 1 nm
};

SnappedStack snap_to_step(const LayerStack& job, double step_mm);

}  // namespace cloudrp::machine
