// contour_passes.h — the closed scan passes of one part's region in one layer, and the
// region left inside them for the hatches (issue 13 item 1, docs/vectors.md).
//
// Input: the region (clean contours, nm: outer loops CCW, holes CW, as region_ops.h
// takes them) and the scan settings: spot diameter, number of passes, their spacing,
// the hatch-to-contour gap.
// Output, all nm and clean:
//   passes[i]   the beam-centre paths of pass i: the region offset inward by
//               spot/2 + i · contour_spacing (outer loops move in, holes move out); a pass
//               that vanishes ends the list (a narrow part gets fewer passes)
//   centre      one pass for each piece too thin for the first offset (narrower than the
//               spot): the piece offset inward by 0.45 of its mean width 2·area/perimeter
//               (0.35, 0.25, 0.15 if that vanishes), a thin loop along its middle
//   hatch_region the region inside the innermost pass: offset inward by
//               spot/2 + (passes - 1) · contour_spacing + hatch_contour_gap
//   lost_pieces, lost_area_mm2  thin pieces too small even for a centre pass (reported,
//               never dropped silently)
// A thin piece is what the first pass leaves uncovered: region − (pass 0 grown by
// spot/2), less slivers under 1 µm wide (grid rounding of the two offsets).
// Deterministic (Clipper on integers). Cost: a few Clipper offsets of the region.
#pragma once

#include <cstddef>
#include <vector>

#include "core/coord.h"
#include "core/scan_settings.h"

namespace cloudrp {

struct ContourPasses {
  std::vector<Paths> passes;   // outermost first
  Paths centre;                // single passes along thin pieces
  std::size_t thin_pieces = 0; // pieces that got a centre pass
  Paths hatch_region;
  std::size_t lost_pieces = 0;
  double lost_area_mm2 = 0.0;
};

ContourPasses contour_passes(const Paths& region, const ScanSettings& settings);


}  // namespace cloudrp
