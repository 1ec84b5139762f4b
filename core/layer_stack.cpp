#include "core/layer_stack.h"

#include <algorithm>

namespace cloudrp {

Paths contour_paths(const Layer& layer) {
  Paths p;
  p.reserve(layer.contours.size());
  for (const Contour& c : layer.contours) p.push_back(c.points);
  return p;
}

std::size_t layer_at(const LayerStack& stack, double z_mm) {
  const auto& L = stack.layers;
  if (L.empty() || z_mm < stack.z_platform || z_mm > L.back().z_top) return L.size();
  // first layer whose top is strictly above z; the top layer is closed above.
  auto it = std::upper_bound(L.begin(), L.end(), z_mm,
                             [](double z, const Layer& l) { return z < l.z_top; });
  if (it == L.end()) return L.size() - 1;
  return static_cast<std::size_t>(it - L.begin());
}

}  // namespace cloudrp
