// scan_layers.h — scan vectors for every layer of a stack: contour passes, hatches and
// the exposure that keeps the energy density constant (issue 13, docs/vectors.md).
//
// Input: a layer stack (contours = the part's boundary, any number of parts by CLI
// label id) and the scan settings.
// Output: a ScanJob —
//   stack   the same layers (z, labels), each with the beam paths in place of the
//           boundary: contour passes and centre passes as closed contours (outer passes
//           first, then the centre passes of thin pieces), hatches as one Hatches block
//           per part; open polylines of the input are kept as they are, its hatches
//           replaced;
//   layers  per layer: hatch angle, thickness, the exposure of hatches and contours
//           (layer_exposure.h), the lengths scanned (contours, hatches) and jumped, mm,
//           the scan time (lengths at their speeds, jumps at the jump speed), s, and
//           what the thin-piece rule did (centre passes, pieces lost, their area).
// Jumps: the vectors are taken in output order — each loop from its first vertex round
// to it, then the hatch segments — and a jump joins the end of one to the start of the
// next (none before the first). A layer of zero thickness (a CLI file's platform layer)
// keeps its vectors but its exposure is the reference one, marked zero_thickness.
// Parts are processed separately (a part's region: the union of its loops, positive
// winding). Layers run in parallel; the result is the same on any number of threads.
#pragma once

#include <cstddef>
#include <vector>

#include "core/layer_stack.h"
#include "slicer/vectors/layer_exposure.h"
#include "core/scan_settings.h"

namespace cloudrp {

struct ScanLayerInfo {
  double thickness_mm = 0.0;
  double angle_deg = 0.0;
  bool zero_thickness = false;
  LayerExposure hatch, contour;
  double contour_mm = 0.0;  // contour and centre passes
  double hatch_mm = 0.0;
  double jump_mm = 0.0;
  double scan_s = 0.0;
  std::size_t hatch_segments = 0;
  std::size_t contour_loops = 0;
  std::size_t thin_pieces = 0;  // got a centre pass
  std::size_t lost_pieces = 0;  // too small even for that (reported)
  double lost_area_mm2 = 0.0;
};

struct ScanJob {
  LayerStack stack;
  std::vector<ScanLayerInfo> layers;
};

ScanJob scan_layers(const LayerStack& stack, const ScanSettings& settings);

// The figures of a layer that already holds its vectors (scanned here, or a vendor's):
// angle, lengths, jumps, exposure for its thickness, scan time; thin/lost counts 0.
ScanLayerInfo describe_scan(const Layer& layer, std::size_t index, double thickness,
                            const ScanSettings& settings);

// The layer's vectors in output order: (contour mm, hatch mm, jump mm).
struct ScanLengths {
  double contour_mm = 0.0, hatch_mm = 0.0, jump_mm = 0.0;
};
ScanLengths scan_lengths(const Layer& layer);

}  // namespace cloudrp
