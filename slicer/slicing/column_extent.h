// column_extent.h — for every column of a planar grid over a cloud, the lowest and the
// highest point in it: "is there scanned surface above / below this area?".
//
// Input: the cloud (z-sorted, mm) and a cell size (mm). encloses(area, z_bottom, z_top)
// says whether the cloud has points both below z_bottom and above z_top in the columns
// whose centres lie inside `area` (farther than `rim` from its boundary, when any do):
// a region the slab's own points leave empty but the surface closes over from below and
// above is inside the part, not a hole through it. shadow(z, close_cells) is the region
// of the columns with a point at or above z (below). Cell-level, so approximate to a
// cell. Build O(P); immutable; thread-safe queries.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slicer/geometry/clean_contours.h"
#include "core/coord.h"
#include "slicer/slicing/z_sorted_cloud.h"

namespace cloudrp {

class ColumnExtent {
 public:
  ColumnExtent() = default;
  ColumnExtent(const ZSortedCloud& cloud, double cell_mm);

  bool encloses(const Path& area, double z_bottom, double z_top, double rim) const;

  // The shadow of the cloud above z: the columns holding a point at or above z, closed by
  // a disc of `close_cells` cells (dilated, then eroded: exact Euclidean distances), with
  // the holes no wider than a disc of twice that radius filled (gaps of the sampling), and
  // traced, loops in mm. Where the part above z is nested (each cross-section above within
  // the one below it: a dome, a pyramid, the upper half of a body without overhangs), this
  // is the part's cross-section at z, to a cell and a point spacing: its boundary runs
  // along the outermost points above z, up to a spacing inside the surface's crossing.
  // A concave notch of the cross-section narrower than the disc is filled. O(cells).
  // Side::below: the columns holding a point at or below z, every hole filled — the
  // underside of a body open at the bottom (its bottom never scanned), whose lower
  // cross-sections lie within the upper ones: the projection of its surface below z is
  // the ring of its side, around the cross-section at z.
  enum class Side { above, below };
  std::vector<Loop2d> shadow(double z, int close_cells, Side side = Side::above) const;

 private:
  Eigen::Vector2d origin_{0, 0};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> lo_, hi_;  // per cell; lo > hi: no point
};

}  // namespace cloudrp
