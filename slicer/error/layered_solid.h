// layered_solid.h — the solid a layer stack describes, and the true 3D distance of a
// point to its surface.
//
// Each layer k is the prism A_k × [z_bottom(k), z_top(k)], A_k the region inside its
// contours. The surface of the stack is made of
//   - walls: ∂A_k × [z_bottom(k), z_top(k)] for every layer, and
//   - caps: on every layer boundary plane z_i (the platform, between layers, the top),
//     the horizontal region A_{i-1} XOR A_i where the neighbouring layers differ
//     (A_{-1} = A_n = empty, so the bottom of the first and the top of the last layer
//     are caps).
// distance(p) is the Euclidean distance (mm) from p to that surface: the minimum over
// walls of sqrt(d2(p, ∂A_k)² + dz_k²) (dz_k the vertical gap from p to the slab) and over
// caps containing p's projection of |p_z - z_i|. (For a projection outside the cap
// region the nearest cap point lies on its rim, which is also on a wall, so walls cover
// it.) Layers and planes are visited outward from p's slab and the search stops when
// the vertical gap alone exceeds the best distance found.
//
// A Horizon limits which layers exist, for the thickness search that builds the stack
// from the bottom: only layers 0..last are present, and the plane above `last` is a cap
// (A_{last+1} = empty) only if top_cap is set. Without the top cap the measure is
// conservative for the layers still to come: adding layers above only adds walls and
// caps near p that were absent, never removes one that was used.
//
// Build: O(total contour edges); queries are thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "slicer/geometry/region_index.h"
#include "core/layer_stack.h"

namespace cloudrp {

// Which layers exist for a query (see above).
struct SolidHorizon {
  std::size_t last = std::numeric_limits<std::size_t>::max();  // highest layer present
  bool top_cap = true;  // is the plane above `last` a cap over A_last?
};

class LayeredSolid {
 public:
  using Horizon = SolidHorizon;

  LayeredSolid() = default;
  explicit LayeredSolid(const LayerStack& stack);

  // Incremental construction (thickness search): append a layer, or replace the last.
  void push_layer(double z_top, const Paths& contours);
  void set_last_layer(double z_top, const Paths& contours);
  void pop_layer();
  void set_platform(double z) { z_platform_ = z; }

  std::size_t size() const { return tops_.size(); }
  double z_bottom(std::size_t k) const { return k == 0 ? z_platform_ : tops_[k - 1]; }
  double z_top(std::size_t k) const { return tops_[k]; }
  const RegionIndex& region(std::size_t k) const { return regions_[k]; }

  // Slab holding z: [z_bottom, z_top), the top slab closed; size() if outside.
  std::size_t layer_of(double z) const;

  // True 3D distance (mm) from p to the surface within the horizon.
  // `stop_below`: the search may stop early once the distance is known to be <= it
  // (then some value <= stop_below is returned); 0 asks for the exact distance.
  double distance(const Eigen::Vector3d& p, const Horizon& h = {}, double stop_below = 0.0) const;

  // One more layer on top, not stored: a candidate being judged. Lets many candidates
  // be measured against the same solid at once, from any number of threads.
  struct ExtraLayer {
    double z_top = 0.0;
    const RegionIndex* region = nullptr;
  };
  // The same, for the solid with `extra` as layer size() (horizon indices count it).
  double distance(const Eigen::Vector3d& p, const Horizon& h, double stop_below,
                  const ExtraLayer* extra) const;

  // Whether distance(p, h, tol, extra) <= tol, sooner: the search ends at the first cap
  // or wall found within tol (the same answer: each part's distance is computed as
  // distance() computes it, and the least of them is within tol exactly when some is).
  // For a judge that asks "within ε?" of every point (the thickness search).
  bool within(const Eigen::Vector3d& p, const Horizon& h, double tol, const ExtraLayer* extra = nullptr) const;

  // Thesis 2D error: distance from p's projection to the contours of layer k.
  double distance_2d(const Eigen::Vector3d& p, std::size_t k) const;

 private:
  // The stack as one query sees it: the stored layers, `extra` as layer size(), cut to
  // the horizon; p's slab k (or the nearest one). Shared by distance() and within().
  struct View;
  double z_platform_ = 0.0;
  std::vector<double> tops_;
  std::vector<RegionIndex> regions_;
};

}  // namespace cloudrp
