// job_id.h — the identity of one job on one machine: a 64-bit hash of what is sent.
//
// Input: the planned layer stack (build_plan.h: the job's layers as the machine will
// receive them, which already depends on the profile — snapped to its step or resampled
// to its thickness) and the profile's machine name. Output: FNV-1a 64 over the machine
// name, z_platform and every layer's z_top and geometry (as integer nanometres, part ids
// included), so the same job for the same machine always gets the same id and any change
// of content or target gives another. Never 0 (0 means "no job" on the wire).
// O(vertices).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/layer_stack.h"

namespace cloudrp::machine {

std::uint64_t job_id(const LayerStack& planned, std::string_view machine_name);

// 16 lowercase hex digits, as in journals and messages.
std::string to_hex(std::uint64_t v);
// Parses 1..16 hex digits; throws std::invalid_argument otherwise.
std::uint64_t from_hex(std::string_view s);

}  // namespace cloudrp::machine
