// band_walls.h — a slab's walls from the band its wall points make, by area, not by order.
//
// The contour methods (WAS's sorted medial points, ANSAS's walk) order the projected wall
// points into loops. On a sparse, randomly sampled scan (a few points per millimetre of
// wall in a thin slab) the order breaks: a loop bridges the narrow gap between a hole and
// the outer wall, specks split off, corners are cut. This is a second reading of the
// same points, which the thickness search tries when the first one fails
// (thickness_search.cpp): the region their band encloses.
//
// Input: the slab's projected wall points (mm; HalfSlabs::fit) and ε (mm).
// Output: the region as valid contours (coord.h); empty where no band closes.
// How:
//  1. the band: the cells (ε/4) within a radius r of a point (a disc dilation: a square's
//     closing does not join the points of a diagonal band at all). r starts at 2.7 of the
//     points' typical spacings (sort_loops.h) and is doubled until material comes out (at
//     most 8ε), then once more: if that gives more loops (a hole's band closing too), it
//     is kept;
//  2. material by nesting: the empty parts of the grid and the band's pieces form a tree
//     (outside – band – material – band – void – …, by breadth-first search from the
//     outside); empty parts smaller than the band is wide (pockets between rows of points)
//     count as band; the material is the empty parts at level 2 (mod 4) with the band
//     pieces that border them (a fragment of an unclosed band borders none);
//  3. that region eroded by the same disc: the material closed over the points (every
//     point's cell stays in it, and so does a sampled corner); pieces narrower than ε/2
//     are dropped.
// Approximate: the boundary lies at the points' outer spread (about two noise σ outside
// the surface) and to half a cell (ε/8); between points further apart than the disc it
// sags. The search's wall centring (wall_centring.h) then moves each vertex to its best
// place against the scanned surface, and the search's judge decides.
// Distances by an exact Euclidean distance transform (Felzenszwalb & Huttenlocher).
// Deterministic. O(points + cells) per radius, the grid capped at ~4M cells.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

struct BandWallsParams {
  double tol = 0.1;  // ε, mm
  int attempts = 4;  // dilation radii tried: 2.7 spacings, then doubled each time
};

Paths band_walls(const std::vector<Eigen::Vector2d>& fit, const BandWallsParams& params);

}  // namespace cloudrp
