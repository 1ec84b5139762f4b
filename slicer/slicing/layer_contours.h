// layer_contours.h — the contours of one slab, from its half-slab analysis.
//
// WAS (thesis ch. 3): the medial points are sorted into loops (sort_loops.h, fixed
// neighbourhood tied to ε), each loop becomes a polygon by the coarse-to-fine B-spline
// wavelet extraction under ε against the slab's fit points nearest to it
// (wavelet_curve.h), and the loops are made into valid contours (clean_contours.h:
// simple, outer CCW, holes CW). ANSAS (ch. 2) builds the loops from
// the fit points directly. Both share everything before and after the loops.
//
// Cap demands (going past the thesis, for surfaces parallel to the slicing plane):
// points only a horizontal cap can hold, with the side of the layer's region they must
// end up on for that cap to exist (see thickness_search.cpp). add_cap_regions makes the
// region (wall loops ∪ raster_region(inside)) minus raster_region(outside).
//
// Units mm in, fixed point out.
#pragma once

#include <cstddef>
#include <vector>

#include "slicer/ansas/ansas_params.h"
#include "core/coord.h"
#include "slicer/slicing/contour_method.h"
#include "slicer/slicing/medial_points.h"

namespace cloudrp {

struct LayerContourParams {
  ContourMethod method = ContourMethod::was;
  double tol = 0.1;            // ε, mm
  double curve_tol = 0.0;      // 2D fit tolerance of the wavelet curve step, mm (0: ε); the
                               // slicer asks for less than ε, leaving the rest of ε to the
                               // wall's slope over the slab's height (part → scan)
  double sort_radius = 0.1;    // tangent walk neighbourhood, mm
  double spacing = 0.01;       // typical point spacing, mm (ANSAS auto parameters)
  double min_loop_area = 0.0;  // loops enclosing less are dropped, mm²
  double cap_cell = 0.05;      // raster cell for cap regions, mm
  int cap_close_cells = 1;     // their closing radius, in cells (a sparse scan needs more)
  double data_cells_per_tol = 4.0;  // the curve step fits one point per cell of ε/this
  double collinear_fraction = 1.0;  // wavelet polygon: drop vertices this close (× ε) to a chord, if the fit holds
  ansas::AnsasParams ansas;    // ANSAS parameters (all derived from ε and spacing by default)
};

struct CapDemands {
  std::vector<Eigen::Vector2d> inside, outside;  // mm
};

struct LayerContours {
  Paths contours;                // valid: simple, oriented, non-crossing
  std::size_t sort_points = 0;   // points given to the walk
  std::size_t raw_loops = 0;     // loops out of the walk / ANSAS
  bool fallback = false;         // ANSAS closed no loop on a slab with points: WAS's used
};

// The wall loops of the slab as a region.
LayerContours build_layer_contours(const HalfSlabs& slab, const LayerContourParams& params);

// The wall region adjusted for the cap demands.
Paths add_cap_regions(const Paths& walls, const CapDemands& caps, const LayerContourParams& params);

}  // namespace cloudrp
