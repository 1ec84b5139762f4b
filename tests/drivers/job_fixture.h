// job_fixture.h — small real jobs for driver and sim tests: square-ring layers (an outer
// square and a square hole) of a given thickness, stacked from z = 0.
#pragma once

#include <cstdint>
#include <vector>

#include "machine/make_payload.h"
#include "core/layer_stack.h"

namespace cloudrp::testing {

// Layer i of a stack of `n` layers, each `thickness_mm` thick; the ring shrinks with
// i so that every layer has a different payload (and CRC).
inline cloudrp::LayerStack ring_stack(int n, double thickness_mm) {
  cloudrp::LayerStack s;
  for (int i = 0; i < n; ++i) {
    cloudrp::Layer l;
    l.z_top = (i + 1) * thickness_mm;
    const double r = 40.0 - 0.01 * i, h = 10.0 + 0.005 * i, c = 50.0;
    cloudrp::Contour outer, hole;
    outer.points = {to_point(c - r, c - r), to_point(c + r, c - r), to_point(c + r, c + r),
                    to_point(c - r, c + r)};
    hole.points = {to_point(c - h, c - h), to_point(c - h, c + h), to_point(c + h, c + h),
                   to_point(c + h, c - h), to_point(c, c - h - 1.0)};
    l.contours = {outer, hole};
    s.layers.push_back(l);
  }
  return s;
}

inline std::vector<protocol::LayerPayload> ring_payloads(int n, double thickness_mm) {
  const auto s = ring_stack(n, thickness_mm);
  std::vector<protocol::LayerPayload> out;
  for (std::size_t i = 0; i < s.size(); ++i) out.push_back(machine::make_payload(s.layers[i], s.z_bottom(i)));
  return out;
}

}  // namespace cloudrp::testing
