// make_payload.h — a slicer layer turned into what the machine receives (the job runner
// calls it for each layer it sends; drivers/ sees only the protocol payload).
//
// make_payload(layer, z_bottom) takes the layer's closed contours (int64 nm, already
// fixed-point) and its z range (mm) and produces the protocol payload: z_top and
// thickness rounded to the nearest nm, vertices copied. Open polylines are not carried
// (docs/protocol.md). Loops with fewer than 3 vertices are dropped: they enclose nothing.
// With an exposure (the layer's scan settings: hatch spacing mm, power W, speed mm/s
// for contours and hatches), the payload is format 2 and carries the layer's hatches,
// every Hatches block in order, power rounded to mW and speed to um/s; without one,
// format 1 and no hatches (wire_check refuses a job whose hatches would go so).
//
// Throws std::range_error naming the layer's z when a coordinate or z does not fit the
// wire's int32 nm (|v| > 2147.483647 mm) or the thickness is not positive.
#pragma once

#include "drivers/protocol/layer_payload.h"
#include "core/layer_stack.h"

namespace cloudrp::machine {

struct LayerExposureMm {
  double hatch_spacing_mm = 0.0;
  double contour_power_w = 0.0, contour_speed_mm_s = 0.0;
  double hatch_power_w = 0.0, hatch_speed_mm_s = 0.0;
};

protocol::LayerPayload make_payload(const cloudrp::Layer& layer, double z_bottom_mm,
                                    const LayerExposureMm* exposure = nullptr);

}  // namespace cloudrp::machine
