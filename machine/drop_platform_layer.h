// drop_platform_layer.h — remove the empty zero-thickness layer some CLI files start with.
//
// Many CLI writers put a `$$LAYER/0` with no geometry at the platform; read_cli keeps it
// so round trips preserve the layer count. A machine cannot build a zero-thickness
// layer, so before a job is checked and planned that first layer goes: if layer 0 has
// thickness 0 (within 1 nm) and no contours, polylines or hatches, it is removed and
// z_platform stays where it was. Any other zero-thickness layer is left for job_check
// to refuse. Returns true if a layer was removed. O(layers).
#pragma once

#include "core/layer_stack.h"

namespace cloudrp::machine {

bool drop_platform_layer(LayerStack& job);

}  // namespace cloudrp::machine
