// empty_columns.h — where no vertical line meets the scan: the through-holes of a part.
//
// A point of a layer's region is material; a vertical line through material meets the
// part's surface below it and above it. Where a vertical line passes farther than
// `reach` from every cloud point's projection, the scan saw no surface anywhere along
// it: material there would have a top and a bottom nobody scanned. That is a hole
// through the part (a torus's, a through-hole's), and the thickness search cuts a
// layer's region back from it (a ring's lowest slab, whose walls close around the
// whole ring, would otherwise fill the hole).
//
// Input: the cloud (z-sorted, mm), a cell size (mm) and the reach (mm; a few point
// spacings, so that the gaps of random sampling on a face are not holes). Output: the
// empty areas that the cloud surrounds (not the outside of its footprint), as valid
// contours (coord.h), each grown back by `reach` less 1.5 cells so that its boundary lies
// about a cell inside the nearest points; areas narrower than 2·reach are not found.
// Approximate to a cell. The grid is capped at ~4M cells by coarsening the cell.
// Assumes the scan is not open both above and below over an area of material (a scan
// open at the bottom, as on a turntable, is fine: its top closes every column).
// Deterministic. O(points + cells).
#pragma once

#include "core/coord.h"
#include "slicer/slicing/z_sorted_cloud.h"

namespace cloudrp {

Paths empty_columns(const ZSortedCloud& cloud, double cell_mm, double reach_mm);

}  // namespace cloudrp
