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

struct LayeredSolid::View {
  const LayeredSolid& s;
  const ExtraLayer* extra;
  std::size_t stored, n, last, k;
  Eigen::Vector2d q;
  double z;

  View(const LayeredSolid& solid, const Eigen::Vector3d& p, const Horizon& h, const ExtraLayer* x)
      : s(solid), extra(x), stored(solid.tops_.size()), q(p.x(), p.y()), z(p.z()) {
    // Layers 0..size()-1 are stored; `extra`, if given, is layer size().
    const std::size_t all = stored + (extra ? 1 : 0);
    n = std::min(all, h.last == std::numeric_limits<std::size_t>::max() ? all : h.last + 1);
    last = n == 0 ? 0 : n - 1;
    // The slab of p, or the nearest one when p lies outside the stack's z range.
    if (n == 0 || z <= s.z_platform_) {
      k = 0;
    } else if (z >= top_of(last)) {
      k = last;
    } else {
      const std::size_t m = std::min(n, stored);
      k = static_cast<std::size_t>(std::upper_bound(s.tops_.begin(), s.tops_.begin() + m, z) - s.tops_.begin());
      if (k > last) k = last;
    }
  }
  double top_of(std::size_t j) const { return j < stored ? s.tops_[j] : extra->z_top; }
  double bottom_of(std::size_t j) const { return j == 0 ? s.z_platform_ : top_of(j - 1); }
  const RegionIndex& region_of(std::size_t j) const { return j < stored ? s.regions_[j] : *extra->region; }
  double gap(std::size_t j) const {  // vertical gap from p to slab j
    const double zb = bottom_of(j), zt = top_of(j);
    return z < zb ? zb - z : (z > zt ? z - zt : 0.0);
  }
  bool in_region(std::size_t j) const { return j <= last && region_of(j).contains(q); }
};

double LayeredSolid::distance(const Eigen::Vector3d& p, const Horizon& h, double stop_below,
                              const ExtraLayer* extra) const {
  const View v(*this, p, h, extra);
  if (v.n == 0) return RegionIndex::kInf;
  const std::size_t last = v.last, k = v.k;
  const Eigen::Vector2d& q = v.q;
  const double z = v.z;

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
    const double dz = std::fabs(z - v.bottom_of(i));
    if (dz > best) return false;
    if (i == top_plane && !h.top_cap) return true;  // not a cap (yet): keep looking
    const bool below = i > 0 && v.in_region(i - 1);
    const bool above = i <= last && v.in_region(i);
    if (below != above) {
      best = dz;
      found = true;
    }
    return true;
  };
  // Walls: the own slab, then outward while the vertical gap alone can still beat best.
  auto try_wall = [&](std::size_t j) {
    const double dz = v.gap(j);
    if (dz > best) return false;
    const double d2 = best < RegionIndex::kInf
                          ? v.region_of(j).boundary_distance(q, std::sqrt(best * best - dz * dz))
                          : v.region_of(j).boundary_distance(q);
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
  const View v(*this, p, h, extra);
  if (v.n == 0) return false;
  const std::size_t last = v.last, k = v.k;
  const double z = v.z;
  // Each part: -1 too far (and so is everything past it), 1 within tol, 0 not within.
  const std::size_t top_plane = last + 1;
  auto cap = [&](std::size_t i) {
    const double dz = std::fabs(z - v.bottom_of(i));
    if (dz > tol) return -1;
    if (i == top_plane && !h.top_cap) return 0;
    const bool below = i > 0 && v.in_region(i - 1);
    const bool above = i <= last && v.in_region(i);
    return below != above ? 1 : 0;
  };
  auto wall = [&](std::size_t j) {
    const double dz = v.gap(j);
    if (dz > tol) return -1;
    // distance()'s figure for an edge at squared distance e2: sqrt(d² + dz²), d = sqrt(e2).
    return v.region_of(j).any_within(v.q, std::sqrt(tol * tol - dz * dz), [&](double e2) {
             const double d = std::sqrt(e2);
             return std::sqrt(d * d + dz * dz) <= tol;
           })
               ? 1
               : 0;
  };
  // Outward from p's slab: parts from..0 (down) or from..to (up), until one is within tol
  // (true) or too far, and so is every part past it (false).
  auto down = [](std::size_t from, auto&& part) {
    for (std::size_t i = from + 1; i-- > 0;)
      if (const int r = part(i); r != 0) return r > 0;
    return false;
  };
  auto up = [](std::size_t from, std::size_t to, auto&& part) {
    for (std::size_t i = from; i <= to; ++i)
      if (const int r = part(i); r != 0) return r > 0;
    return false;
  };
  return down(k, cap) || up(k + 1, top_plane, cap) || wall(k) > 0 || (k > 0 && down(k - 1, wall)) ||
         up(k + 1, last, wall);
}

}  // namespace cloudrp
