// resample_uniform.h — a variable-thickness job as uniform layers, for a machine that
// builds one thickness only (the thesis' HTLMS case: 115 variable layers became 535
// uniform 0.2 mm ones).
//
// Input: a job stack of height H and the uniform thickness T (mm, > 0). Output:
// n = ceil(H / T) layers (H within 1 nm of a multiple of T counts as that multiple);
// layer k spans [z_platform + k·T, z_platform + (k+1)·T] — each top computed from k,
// never by adding T repeatedly, so there is no drift — and carries the contours (and
// any open polylines and hatches) of the job layer holding its mid-height
// z_platform + (k + ½)·T, found with layer_at(). The last layer may reach above the
// job's top by less than T; when its mid-height does too, it takes the top job layer,
// whose slab it overlaps. Measured errors of the result are unknown (NaN): the caller
// measures them against the cloud if it has one.
//
// source[k] is the job layer index layer k was taken from. O(n log layers + copied
// vertices). An empty job gives an empty stack. Throws std::invalid_argument if T is
// not finite and > 0, or if T is so small that n would exceed 10^8 layers.
#pragma once

#include <cstddef>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp::machine {

struct UniformStack {
  LayerStack stack;                  // the uniform layers
  std::vector<std::size_t> source;   // source[k]: job layer giving layer k its contours
};

UniformStack resample_uniform(const LayerStack& job, double thickness_mm);

// The layer count resample_uniform gives: ceil(height / T) with 1 nm tolerance.
std::size_t uniform_layer_count(double height_mm, double thickness_mm);

}  // namespace cloudrp::machine
