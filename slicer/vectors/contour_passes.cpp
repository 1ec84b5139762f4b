#include "slicer/vectors/contour_passes.h"

#include <cmath>

#include "slicer/geometry/region_ops.h"

namespace cloudrp {

namespace {

constexpr double kSliverMm = 1e-3;  // thinner residue is rounding of two offsets

// A thin piece's centre pass: the piece shrunk to a thin loop along its middle.
Paths centre_pass(const Paths& piece) {
  const double area = region_area_mm2(piece);
  const double perimeter = loops_length_mm(piece);
  if (!(area > 0.0) || !(perimeter > 0.0)) return {};
  const double width = 2.0 * area / perimeter;
  for (const double f : {0.45, 0.35, 0.25, 0.15}) {
    Paths c = offset_region(piece, -f * width);
    if (!c.empty()) return c;
  }
  return {};
}

}  // namespace

ContourPasses contour_passes(const Paths& region, const ScanSettings& s) {
  ContourPasses out;
  if (region.empty()) return out;
  const double comp = 0.5 * s.spot_mm;
  for (int i = 0; i < s.contour_passes; ++i) {
    Paths pass = offset_region(region, -(comp + i * s.contour_spacing_mm));
    if (pass.empty()) break;
    out.passes.push_back(std::move(pass));
  }
  const Paths first = out.passes.empty() ? Paths{} : out.passes.front();
  const Paths covered = offset_region(first, comp);
  const Paths residue = drop_slivers(region_difference(region, covered), kSliverMm);

  // Each outer loop of the residue with the holes inside it is one thin piece: an outer
  // loop minus every hole is exactly that piece (an island in a hole is its own loop).
  Paths holes;
  for (const Path& p : residue)
    if (is_hole(p)) holes.push_back(p);
  for (const Path& p : residue) {
    if (is_hole(p)) continue;
    const Paths piece = region_difference(Paths{p}, holes);
    Paths c = centre_pass(piece);
    if (c.empty()) {
      ++out.lost_pieces;
      out.lost_area_mm2 += region_area_mm2(piece);
      continue;
    }
    ++out.thin_pieces;
    for (Path& q : c) out.centre.push_back(std::move(q));
  }
  if (!out.passes.empty()) {
    const double depth = comp + static_cast<double>(out.passes.size() - 1) * s.contour_spacing_mm +
                         s.hatch_contour_gap_mm;
    out.hatch_region = offset_region(region, -depth);
  }
  return out;
}

}  // namespace cloudrp
