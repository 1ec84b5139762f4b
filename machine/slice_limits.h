// slice_limits.h — slicing thickness limits narrowed to what one machine builds, so that
// a cloud sliced for it fits (`cloudrp slice --profile`, the console's cloud jobs).
//
// Input: the slicing parameters with the operator's min/max layer (mm), the machine's
// profile. Output: the parameters changed in place: min_layer raised to the machine's
// minimum, max_layer lowered to its maximum, its thickness step; a fixed machine's one
// thickness for both. std::invalid_argument (one line naming the profile) when the
// operator's minimum lies above the machine's maximum.
#pragma once

#include "config/machine_profile.h"
#include "slicer/slicing/slice_cloud.h"

namespace cloudrp::machine {

void limit_to_machine(SliceParams& p, const config::MachineProfile& profile);

}  // namespace cloudrp::machine
