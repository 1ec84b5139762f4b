// region_ops.h — boolean operations on planar regions given by clean contours.
//
// Inputs are contours as produced by clean_contours (outer CCW, holes CW; the region is
// where the winding number is positive). Outputs are clean in the same sense: strictly
// simple, oriented, sorted deterministically. Exact (Clipper, 64-bit integers).
#pragma once

#include "core/coord.h"

namespace cloudrp {

Paths region_union(const Paths& a, const Paths& b);
Paths region_difference(const Paths& a, const Paths& b);  // a minus b

// Morphological opening then closing by delta with round joins: pieces (and holes) that
// touch at a point come apart, slivers thinner than 2·delta vanish; elsewhere the
// boundary moves by at most ~delta. Makes contours that pass contour_problems() out of
// boolean results that merely touch. Used only where contour_problems() finds any.
Paths separate_touching(const Paths& region, double delta_mm = 5e-4);

// Length of a closed loop, mm (closed back to its first vertex); of several, their sum.
double loop_length_mm(const Path& loop);
double loops_length_mm(const Paths& loops);

// A region's area, mm²: the loops' signed areas summed (holes, clockwise, subtract).
double region_area_mm2(const Paths& region);

// A loop's mean width, 2·|area| / perimeter (mm): its width for a long thin strip, its
// radius for a disc. 0 for a loop of no length.
double mean_width_mm(const Path& loop);

// The region without its slivers: loops (outer or hole) whose mean width
// 2·|area| / perimeter is under width_mm are dropped — an outer sliver is no material, a
// sliver hole no hole — and the rest cleaned again (a hole whose outer loop went goes too).
Paths drop_slivers(const Paths& region, double width_mm);

// The region grown (delta > 0) or shrunk (delta < 0) by |delta_mm|: outer loops move
// outward, holes inward; miter joins (limit 2), so corners stay corners.
Paths offset_region(const Paths& region, double delta_mm);

// Sort contours by their lowest-left vertex (the deterministic order used everywhere).
void sort_contours(Paths& contours);

}  // namespace cloudrp
