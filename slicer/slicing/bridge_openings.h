// bridge_openings.h — close the bites an opening of the scan leaves in a layer's region
// read from the cloud's columns (the shadow reading, column_extent.h).
//
// A shadow is the set of columns holding a point above (or below) the slab's mid-plane.
// Where the scan has an opening on the part's side (an occluded patch the scanner never
// saw), the columns through it hold no point, and the shadow bites into the part there:
// on the scan-like body, whose second occlusion hole (2.5 mm radius) lies on its side at
// mid-height, a shadow layer came out with a bite 1.1 mm deep against the true surface
// that no measure could see (its walls face no scan data; the wall reading bridges the
// gap with a chord instead). A real notch is different: its walls are scanned.
//
// Input: the region (clean contours), the reference it should fill up to (the layer
// below, for a dome's nested layer: the part above lies within it), the mid-plane's
// height z (mm), the scanned surface, the raster cell (mm) and closing (cells) of the
// caps, and min_width (mm). The candidate area is the reference minus the region, opened
// by min_width (a dome's ring of thin slabs, narrower than that, is no bite and costs
// nothing); each cell of it whose centre at height z faces an opening of the scan
// (ScanSurface::sample(...).unscanned: no data there to compare with) is filled, closed
// as the caps are (raster_region.h), and united with the region.
// Output: clean contours; the region unchanged where no cell faces an opening.
// Deterministic. What it adds is unmeasured by construction (no scan data there): it
// is the part's surface closed across the opening within the layer below.
#pragma once

#include "core/coord.h"
#include "slicer/error/scan_surface.h"

namespace cloudrp {

Paths bridge_openings(const Paths& region, const Paths& reference, double z, const ScanSurface& scan,
                      double cell_mm, int close_cells, double min_width_mm);

}  // namespace cloudrp
