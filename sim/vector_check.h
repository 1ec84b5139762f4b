// vector_check.h — what the simulated machine checks and measures of a layer's scan
// vectors (payload format 2, docs/protocol.md 1.3; issue 13 item 5).
//
// Input: a decoded payload with vectors: its loops (the beam's contour passes; the
// region is their union, positive winding — nested passes of one loop add up, they do
// not cancel), the hatches in scan order, the hatch spacing h, the exposure.
// Output:
//   hatches_outside  hatches with a point outside the region by more than 1 µm; a hatch
//                    is tested at its ends and at 7 points between (1/8 .. 7/8);
//                    first_outside is the index of the first (the machine refuses such a
//                    layer: it would melt powder outside the part)
//   coverage         of a raster of the region (step max(h/2, extent/150), at most
//                    ~22500 points), the fraction of points within h/2 + 1 µm of a vector
//                    (hatch or contour pass): lines at the spacing leave no point
//                    farther than h/2 from the nearest one; raster_points, uncovered
//   vector_mm        hatch + contour length; jump_mm from each vector's end to the
//                    next one's start (contours first, each loop from its first vertex
//                    round to it, then the hatches)
//   energy_j_mm3     E = P / (v · h · t) of the hatches (P, v from the payload, t its
//                    thickness)
//   scan_s           contours at the contour speed, hatches at the hatch speed, jumps at
//                    jump_speed_mm_s
// Deterministic. Cost: O(edges + hatches + raster points · nearby vectors).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/protocol/layer_payload.h"

namespace cloudrp::sim {

struct VectorFigures {
  std::size_t hatches = 0;
  std::size_t hatches_outside = 0;
  std::size_t first_outside = 0;
  std::size_t raster_points = 0;
  std::size_t uncovered = 0;
  double coverage = 1.0;
  double contour_mm = 0.0, hatch_mm = 0.0, jump_mm = 0.0;
  double vector_mm = 0.0;
  double energy_j_mm3 = 0.0;
  double scan_s = 0.0;
};

// p.vectors must be set.
VectorFigures check_vectors(const protocol::LayerPayload& p, double jump_speed_mm_s);

}  // namespace cloudrp::sim
