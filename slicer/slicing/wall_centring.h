// wall_centring.h — move each wall of a layer to the middle of the scanned surface it
// stands for, over the slab's full height.
//
// A layer's wall is a vertical ruled surface: over the slab [z_bottom, z_top] its
// distance to a curved or sloping scanned surface varies with height (a sphere's slab
// below the equator: the wall is too far out at the bottom edge, too far in at the top).
// The contour methods place it where the surface crosses the slab's middle, which is not
// where the worst of those distances is least. Here each vertex v of the region, with
// its loop's normal n (perpendicular to the chord of its two neighbours), is moved along
// n by the shift s that minimises
//     max_k |d_k + s·a_k|,
// where, at K heights z_k spread over the slab, d_k is the signed distance from (v, z_k)
// to the local plane of the scanned surface (ScanSurface::sample) and a_k = n·n_k the
// part of the plane's normal n_k along n — the Chebyshev (minimax) position of the wall
// column against the surface's planes, which is what the part → scan measure judges.
// Heights where the surface is near-horizontal (|a_k| < min_slope, under about 14° from
// level: caps hold it, not the wall), where no plane measures (an edge, an opening of the
// scan) or where the plane is farther than reach (another surface) are left out; a vertex
// with fewer than two heights left stays where it is. |s| <= max_move / min_k |a_k|: the
// move changes the wall's distance to the planes by at most max_move, so on a gentle
// slope (α from level, a_k = sin α) the wall may travel further sideways — on the
// scan-like body's crown (25–35°) a sparse slab's wall read 0.1–0.25 mm sideways of the
// surface, which a cap of ε/2 sideways and a limit of 30° (0.5) had left in place: three
// layers 0.19 mm from the scan at ε 0.15, and thin layers all over the crown.
//
// The loop is densified to edges of at most `spacing` first (an edge's middle is wall too)
// and simplified to simplify_tol after.
//
// Inputs: region (clean contours, coord.h), the slab's planes (mm), the scanned surface.
// Output: clean contours (clean_contours.h) of the moved region; loops that the moves
// would fold are cleaned by the union. Deterministic (the vertices are centred in
// parallel, each from the dense loop alone, into its own slot); an approximation (the planes are
// least-squares fits of the cloud's neighbourhoods, not the surface itself): the search
// judges the result, the move only proposes it.
#pragma once

#include "slicer/error/scan_surface.h"
#include "core/coord.h"

namespace cloudrp {

struct WallCentringParams {
  double max_move = 0.05;   // mm, largest change of a vertex's distance to the planes (usually ε/2)
  double reach = 0.3;       // mm, planes farther from the wall than this are another surface's
  double height_step = 0.05;  // mm, spacing of the heights z_k (at least 3 heights)
  int max_heights = 9;        // at most this many heights (a thick slab: spaced wider)
  double min_slope = 0.25;  // |a_k| below this: the surface is too flat there for a wall
  double spacing = 0.05;    // mm, longest edge before centring (the loop is densified)
  double simplify_tol = 0.005;  // mm, Douglas–Peucker tolerance after centring (0: none)
};

Paths centre_walls(const Paths& region, double z_bottom, double z_top, const ScanSurface& scan,
                   const WallCentringParams& params);

}  // namespace cloudrp
