// part_surface_error.h — the second half of the tolerance: how far the part's own
// surface lies from the scanned surface (part → scan), as an inspector finds it when the
// built part is compared with the scan.
//
// The part is the layered solid of layered_solid.h. Its surface is, per layer k,
//   - the walls ∂A_k × [z_bottom(k), z_top(k)], over the slab's full height, and
//   - the cap on its bottom plane, the region A_{k-1} XOR A_k (A_{-1} = empty: the
//     platform cap of layer 0 is A_0), and for the top layer the cap A_top on its top.
// Every point of that surface must lie within ε of the scanned surface (scan_surface.h).
//
// Sampling: the distance to the scanned surface is 1-Lipschitz, so a patch of surface
// within radius r of a sample at distance d lies within d + r. Walls are cut into cells
// (arc length along each loop × height), caps into squares; a cell whose bound d + r
// exceeds `refine_above` is split until its cells are `finest` wide, where the sample
// itself decides. So where the surface can be beyond ε it is sampled at `finest` (ε/4 by
// default, as an inspector's sampling), and everywhere else it is certified within
// `refine_above` (≤ ε) by the bound. A finest wall cell on the slab's top or bottom
// edge is sampled on that edge too: a sloping wall lies farthest from the surface at its
// rim. Cap cells are sampled at their centres inside the cap region (found from coarse
// cells of 8 start cells, which are not sampled); the rim of a cap is the end of a wall
// and is measured there. Cap cells lie on one grid per plane, anchored at the origin (not
// at a cap's bounding box), so the caps of several candidate regions on one plane share
// their samples (PartSurfaceParams::cap_cache). Surface that
// faces an opening of the scan (scan_surface.h: beyond a boundary point's neighbourhood)
// has nothing to be compared with: it is counted apart (area_unscanned) and reported, not
// judged. So does the platform face where the scan holds no level face at the platform
// (ScanSurface::level_data_at): a part scanned standing on a table never shows its
// bottom, and its nearest data may be its own top, a plate's thickness away; where the
// bottom was scanned, it is judged like any cap. Approximate:
// the scanned surface is a model (see scan_surface.h), and a feature narrower than
// `finest` between two samples can be missed.
//
// Inputs: regions as clean contours (fixed point), heights in mm. Outputs in mm, mm².
// Deterministic (results do not depend on thread count); parallel (TBB).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "slicer/error/scan_surface.h"
#include "core/coord.h"
#include "core/layer_stack.h"

namespace cloudrp {

class SampleCache;

struct PartSurfaceParams {
  double tol = 0.1;            // ε, mm
  double finest = 0.0;         // finest cell, mm (0: ε/4)
  double refine_above = 0.0;   // refine cells whose bound exceeds this, mm (0: ε)
  bool stop_at_first = false;  // stop at the first sample beyond ε (a judge, not a report)
  // Where cap samples are kept (sample_cache.h), for a judge that measures several caps on
  // one plane; null: none kept. The figures are the same either way.
  SampleCache* cap_cache = nullptr;
  // The platform's height, mm: the cap on it is the platform face, judged only where the
  // scan holds a level face there (see above). NaN: none given (measure_part_surface_error
  // takes its stack's platform).
  double platform_z = std::numeric_limits<double>::quiet_NaN();
};

struct SurfacePatchError {
  double worst = 0.0;  // largest sampled distance, mm (exact to sampling where > refine_above)
  Eigen::Vector3d where{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};  // of the worst
  double area = 0.0;       // surface sampled, mm²
  double area_over = 0.0;  // of which sampled beyond ε, mm²
  double area_unscanned = 0.0;  // surface facing an opening of the scan (not in `area`), mm²
  std::size_t samples = 0;

  void merge(const SurfacePatchError& o);
  bool holds(double tol) const { return worst <= tol; }
};

// The walls of `region` over [z_bottom, z_top].
SurfacePatchError wall_error(const Paths& region, double z_bottom, double z_top,
                             const ScanSurface& scan, const PartSurfaceParams& params);
// The cap on plane z between the region below and the region above (their XOR).
SurfacePatchError cap_error(const Paths& below, const Paths& above, double z,
                            const ScanSurface& scan, const PartSurfaceParams& params);

struct LayerSurfaceError {
  SurfacePatchError walls, bottom_cap, top_cap;  // top_cap: the top layer only
  SurfacePatchError all() const;
};

struct PartSurfaceError {
  std::vector<LayerSurfaceError> layers;
  SurfacePatchError total;
  std::size_t worst_layer = 0;
  std::size_t layers_over = 0;  // layers with some sampled surface beyond ε
};

// The sampling `check`, `slice` and the thickness search all use: finest ε/4, and every
// cell that can be beyond ε sampled at the finest. So a worst figure above ε is measured
// at the finest spacing; on a surface that holds, the figure is the largest sample taken
// and every cell is certified within ε by the bound (the figure is then a lower bound of
// the true worst, which is at most ε). The same sampling everywhere: `check` on the
// written file judges each layer as the search did.
PartSurfaceParams report_surface_params(double tol);

PartSurfaceError measure_part_surface_error(const LayerStack& stack, const ScanSurface& scan,
                                            const PartSurfaceParams& params);

// The surface of layer k of `stack` (walls, bottom cap, and top cap if it is the last).
LayerSurfaceError layer_surface_error(const Paths& below, const Paths& region, double z_bottom,
                                      double z_top, bool top, const ScanSurface& scan,
                                      const PartSurfaceParams& params);

}  // namespace cloudrp
