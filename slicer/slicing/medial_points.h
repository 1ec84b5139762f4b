// medial_points.h — the two half-slabs of a slab: band widths (thesis eqs. 3.2, 3.3),
// medial points (eq. 3.4), and the points the contour has to fit.
//
// A slab [z_bottom, z_top] is cut at its mid-plane into a lower half D11 and an upper
// half D12, both projected on the plane. For every point its nearest neighbour in the
// other half gives
//   R1 = max_{P in D11} min_{Q in D12} |P - Q|,  R2 = max_{Q in D12} min_{P in D11} |Q - P|
// and the medial points B = { the P in D11 nearest to some Q in D12 } (eq. 3.4 read as
// in the thesis's figures: the points where the two half-bands meet, i.e. the middle of
// the projected band).
//
// Going past the thesis (its "will not work" case, surfaces parallel to the slicing
// plane): points on near-horizontal surfaces (flagged by the caller, surface_slope.h)
// are not wall points: a horizontal cap of the layered solid, not a wall, can hold them.
// They are left out of R1, R2, the medial points and the fit set and returned apart
// (`flat`), for the caller to shape the layer's region around them. So are orphans —
// points of one half with no neighbour in the other half within the band tolerance —
// lying within cap_tol of the bottom plane (or of the top plane for the top layer).
// The true 3D error measure decides afterwards whether everything really holds.
//
// For the contours of a thin slab the wall points may be taken from a window reaching
// beyond the slab (reach_below/above): a thin slab of a sparse scan holds too few points
// to trace its walls, and the points just above and below lie on the same walls. The
// halves are still split at the slab's mid-plane; flat points and cap candidates come
// from the slab only.
// R1 and R2 are exact up to band_tol; larger values read as +inf.
// Units mm. Cost O(n) grid queries (n = slab points), parallel, deterministic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "slicer/slicing/z_sorted_cloud.h"

namespace cloudrp {

struct HalfSlabParams {
  double band_tol = 0.1;    // ε of eqs. 3.2/3.3, mm
  double cap_tol = 0.1;     // a cap candidate lies within this of a cap plane, mm
  bool top_is_cap = false;  // may points near the top plane be held by a cap?
  double reach_below = 0.0; // wall points are taken from this far below the slab too, mm
  double reach_above = 0.0; // ... and this far above it (flat points only from the slab)
  std::size_t max_wall_points = 0;  // trace walls from at most ~this many points (0: all)
  std::span<const std::uint8_t> flat;  // per sorted-cloud index: near-horizontal surface
  // Per sorted-cloud index (may be empty): the horizontal move, mm per mm of height, that
  // takes a wall point along its tangent plane to the slab's mid-plane. With it the wall
  // points project to where the surface crosses the mid-plane, not where it is at their
  // own height: the band of a sloped wall shrinks to its noise (see slope_shift.h).
  std::span<const Eigen::Vector2f> slope_shift;
  double max_move = 0.0;    // cap on a point's slope move, mm (0: none)
};

struct HalfSlabs {
  double r1 = 0.0, r2 = 0.0;           // eqs. 3.2, 3.3 over wall points; inf: empty half
  std::vector<Eigen::Vector2d> medial;  // B, eq. 3.4
  std::vector<Eigen::Vector2d> fit;     // projections of the wall points
  std::vector<std::size_t> flat;        // sorted-cloud indices of flat points (any height)
  std::vector<std::size_t> bottom_caps; // orphans near the bottom plane
  std::vector<std::size_t> top_caps;    // orphans near the top plane (top_is_cap only)
  std::size_t points = 0;               // slab points
  std::size_t flat_inside = 0;          // flat points farther than cap_tol from both planes
  double band() const { return r1 > r2 ? r1 : r2; }
};

HalfSlabs analyse_half_slabs(const ZSortedCloud& cloud, double z_bottom, double z_top,
                             bool closed_top, const HalfSlabParams& params);

// The band-width conditions alone: R1 <= band_tol and R2 <= band_tol (cap candidates
// excepted), or, with orphan_fraction > 0, for all but that fraction of the wall points
// (a quantile, not the maximum: on a randomly sampled scan a few points of a half-slab
// have no partner in the other by chance however steep the wall). Stops once they are
// broken; cheaper than the analysis.
bool half_slab_bands_hold(const ZSortedCloud& cloud, double z_bottom, double z_top,
                          bool closed_top, const HalfSlabParams& params, double orphan_fraction = 0.0);

}  // namespace cloudrp
