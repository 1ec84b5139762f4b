// clean_contours.h — turn the raw loops of one layer into valid contours.
//
// Input: closed loops in mm (first vertex not repeated), in any orientation, possibly
// nested (holes inside outer loops, islands inside holes), possibly touching or
// overlapping each other or themselves.
// Output: contours in fixed point (coord.h) that are simple (no self-intersection),
// pairwise non-crossing, outer loops counter-clockwise and holes clockwise seen from +z,
// the region being what the nesting of the input describes.
//
// How: each loop is oriented by its nesting depth among the others (even depth:
// counter-clockwise, odd: clockwise), then the union is taken with the positive fill
// rule by Clipper (Angus Johnson's polyclipping, exact 64-bit integer arithmetic),
// asking for strictly simple output. Loops whose area is below min_area_mm2 are dropped.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

using Loop2d = std::vector<Eigen::Vector2d>;  // closed loop, mm, first vertex not repeated

// The loops in fixed-point nanometres (coord.h), vertex for vertex, as they are (no
// cleaning); throws std::range_error out of range.
Paths to_paths(const std::vector<Loop2d>& loops);

struct CleanContoursParams {
  double min_area_mm2 = 0.0;  // output polygons smaller than this are dropped
};

Paths clean_contours(const std::vector<Loop2d>& loops, const CleanContoursParams& params = {});

// Nesting depth of each loop: how many of the other loops contain its first vertex.
std::vector<int> nesting_depths(const Paths& loops);

}  // namespace cloudrp
