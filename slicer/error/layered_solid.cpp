#include "slicer/error/layered_solid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace cloudrp {

LayeredSolid::LayeredSolid(const LayerStack& stack) : z_platform_(stack.z_platform) {
  tops_.reserve(stack.size());
  regions_.resize(stack.size());
  for (std::size_t k = 0; k < stack.size(); ++k) tops_.push_back(stack.layers[k].z_top);
  tbb::parallel_for(std::size_t{0}, stack.size(), [&](std::size_t k) {
    regions_[k] = RegionIndex(contour_paths(stack.layers[k]));
  });
}

void LayeredSolid::push_layer(double z_top, const Paths& contours) {
  tops_.push_back(z_top);
  regions_.emplace_back(contours);
}

void LayeredSolid::set_last_layer(double z_top, const Paths& contours) {
  tops_.back() = z_top;
  regions_.back() = RegionIndex(contours);
}

void LayeredSolid::pop_layer() {
  tops_.pop_back();
  regions_.pop_back();
}

std::size_t LayeredSolid::layer_of(double z) const {
  if (tops_.empty() || z < z_platform_ || z > tops_.back()) return tops_.size();
  auto it = std::upper_bound(tops_.begin(), tops_.end(), z);
  if (it == tops_.end()) return tops_.size() - 1;
  return static_cast<std::size_t>(it - tops_.begin());
}

double LayeredSolid::distance_2d(const Eigen::Vector3d& p, std::size_t k) const {
  if (k >= regions_.size()) return RegionIndex::kInf;
  return regions_[k].boundary_distance(Eigen::Vector2d(p.x(), p.y()));
}

double LayeredSolid::distance(const Eigen::Vector3d& p, const Horizon& h, double stop_below) const {
  return distance(p, h, stop_below, nullptr);
}

double LayeredSolid::distance(const Eigen::Vector3d& p, const Horizon& h, double stop_below,
                              const ExtraLayer* extra) const {
  // Layers 0..size()-1 are stored; `extra`, if given, is layer size().
  const std::size_t stored = tops_.size();
  const std::size_t all = stored + (extra ? 1 : 0);
  auto top_of = [&](std::size_t j) { return j < stored ? tops_[j] : extra->z_top; };
  auto region_of = [&](std::size_t j) -> const RegionIndex& {
    return j < stored ? regions_[j] : *extra->region;
  };
  const std::size_t n =
      std::min(all, h.last == std::numeric_limits<std::size_t>::max() ? all : h.last + 1);
  if (n == 0) return RegionIndex::kInf;
  const std::size_t last = n - 1;
  const Eigen::Vector2d q(p.x(), p.y());
  const double z = p.z();
  auto bottom_of = [&](std::size_t j) { return j == 0 ? z_platform_ : top_of(j - 1); };

  // The slab of p, or the nearest one when p lies outside the stack's z range.
  std::size_t k;
  if (z <= z_platform_) {
    k = 0;
  } else if (z >= top_of(last)) {
    k = last;
  } else {
    const std::size_t m = std::min(n, stored);
    k = static_cast<std::size_t>(std::upper_bound(tops_.begin(), tops_.begin() + m, z) -
                                 tops_.begin());
    if (k > last) k = last;
  }

  auto gap = [&](std::size_t j) {  // vertical gap from p to slab j
    const double zb = bottom_of(j), zt = top_of(j);
    return z < zb ? zb - z : (z > zt ? z - zt : 0.0);
  };
  auto in_region = [&](std::size_t j) { return j <= last && region_of(j).contains(q); };

  // `best` starts at the early-stop bound (if any): everything below then only has to
  // look within it. If nothing is found that close, the exact search runs unbounded.
  const double bound = stop_below > 0 ? stop_below : RegionIndex::kInf;
  double best = bound;
  bool found = false;

  // Unbounded, the own wall gives a first finite bound; bounded, the caps come first
  // (cheap, and they tighten the wall searches). Plane i lies at z_bottom(i)
  // (i = 0..last) or, for i = last + 1, at the top of `last`; it is a cap where exactly
  // one of layers i-1 and i covers p's projection.
  const std::size_t top_plane = last + 1;
  auto try_plane = [&](std::size_t i) {
    const double dz = std::fabs(z - bottom_of(i));
    if (dz > best) return false;
    if (i == top_plane && !h.top_cap) return true;  // not a cap (yet): keep looking
    const bool below = i > 0 && in_region(i - 1);
    const bool above = i <= last && in_region(i);
    if (below != above) {
      best = dz;
      found = true;
    }
    return true;
  };
  // Walls: the own slab, then outward while the vertical gap alone can still beat best.
  auto try_wall = [&](std::size_t j) {
    const double dz = gap(j);
    if (dz > best) return false;
    const double d2 = best < RegionIndex::kInf
                          ? region_of(j).boundary_distance(q, std::sqrt(best * best - dz * dz))
                          : region_of(j).boundary_distance(q);
    if (d2 < RegionIndex::kInf) {
      const double d = std::sqrt(d2 * d2 + dz * dz);
      if (d <= best) {
        best = d;
        found = true;
      }
    }
    return true;
  };
  if (bound == RegionIndex::kInf) try_wall(k);
  // planes at or below p: from the bottom of slab k downward; above: from its top upward.
  for (std::size_t i = k + 1; i-- > 0;)
    if (!try_plane(i)) break;
  for (std::size_t i = k + 1; i <= top_plane; ++i)
    if (!try_plane(i)) break;
  if (bound < RegionIndex::kInf) try_wall(k);
  for (std::size_t j = k; j-- > 0;)
    if (!try_wall(j)) break;
  for (std::size_t j = k + 1; j <= last; ++j)
    if (!try_wall(j)) break;
  if (!found && bound < RegionIndex::kInf) return distance(p, h, 0.0, extra);
  return found ? best : RegionIndex::kInf;
}

bool LayeredSolid::within(const Eigen::Vector3d& p, const Horizon& h, double tol, const ExtraLayer* extra) const {
  if (!(tol > 0)) return distance(p, h, 0.0, extra) <= tol;
  // The setup of distance() (above), bounded by tol throughout.
  const std::size_t stored = tops_.size();
  const std::size_t all = stored + (extra ? 1 : 0);
  auto top_of = [&](std::size_t j) { return j < stored ? tops_[j] : extra->z_top; };
  auto region_of = [&](std::size_t j) -> const RegionIndex& {
    return j < stored ? regions_[j] : *extra->region;
  };
  const std::size_t n =
      std::min(all, h.last == std::numeric_limits<std::size_t>::max() ? all : h.last + 1);
  if (n == 0) return false;
  const std::size_t last = n - 1;
  const Eigen::Vector2d q(p.x(), p.y());
  const double z = p.z();
  auto bottom_of = [&](std::size_t j) { return j == 0 ? z_platform_ : top_of(j - 1); };
  std::size_t k;
  if (z <= z_platform_) {
    k = 0;
  } else if (z >= top_of(last)) {
    k = last;
  } else {
    const std::size_t m = std::min(n, stored);
    k = static_cast<std::size_t>(std::upper_bound(tops_.begin(), tops_.begin() + m, z) - tops_.begin());
    if (k > last) k = last;
  }
  auto gap = [&](std::size_t j) {
    const double zb = bottom_of(j), zt = top_of(j);
    return z < zb ? zb - z : (z > zt ? z - zt : 0.0);
  };
  auto in_region = [&](std::size_t j) { return j <= last && region_of(j).contains(q); };
  // Each part: -1 too far (and so is everything past it), 1 within tol, 0 not within.
  const std::size_t top_plane = last + 1;
  auto cap = [&](std::size_t i) {
    const double dz = std::fabs(z - bottom_of(i));
    if (dz > tol) return -1;
    if (i == top_plane && !h.top_cap) return 0;
    const bool below = i > 0 && in_region(i - 1);
    const bool above = i <= last && in_region(i);
    return below != above ? 1 : 0;
  };
  auto wall = [&](std::size_t j) {
    const double dz = gap(j);
    if (dz > tol) return -1;
    // distance()'s figure for an edge at squared distance e2: sqrt(d² + dz²), d = sqrt(e2).
    return region_of(j).any_within(q, std::sqrt(tol * tol - dz * dz), [&](double e2) {
             const double d = std::sqrt(e2);
             return std::sqrt(d * d + dz * dz) <= tol;
           })
               ? 1
               : 0;
  };
  for (std::size_t i = k + 1; i-- > 0;)
    if (const int r = cap(i); r != 0) {
      if (r > 0) return true;
      break;
    }
  for (std::size_t i = k + 1; i <= top_plane; ++i)
    if (const int r = cap(i); r != 0) {
      if (r > 0) return true;
      break;
    }
  if (wall(k) > 0) return true;
  for (std::size_t j = k; j-- > 0;)
    if (const int r = wall(j); r != 0) {
      if (r > 0) return true;
      break;
    }
  for (std::size_t j = k + 1; j <= last; ++j)
    if (const int r = wall(j); r != 0) {
      if (r > 0) return true;
      break;
    }
  return false;
}

}  // namespace cloudrp
