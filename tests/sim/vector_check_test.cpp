// check_vectors (sim/vector_check.h), what the simulated machine checks of a laser layer:
// the slicer's own vectors for a square with a hole have no hatch outside and cover the
// raster fully (with three contour passes, all but their corner gaps); a hatch moved off the part is found (its index); every other line taken
// away leaves raster points uncovered; E and the scan time follow from the payload's
// figures; nested contour passes make one region (their union), not an even-odd ring.
#include "sim/vector_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "machine/make_payload.h"
#include "slicer/vectors/scan_layers.h"

namespace cloudrp::sim {
namespace {

Path rect(double x0, double y0, double x1, double y1, bool ccw = true) {
  Path p{to_point(x0, y0), to_point(x1, y0), to_point(x1, y1), to_point(x0, y1)};
  if (!ccw) std::reverse(p.begin(), p.end());
  return p;
}

protocol::LayerPayload laser_layer(int passes = 1) {
  LayerStack s;
  Layer l;
  l.z_top = 0.04;
  l.contours.push_back({rect(0, 0, 10, 10), 1});
  l.contours.push_back({rect(4, 4, 6, 6, false), 1});
  s.layers.push_back(l);
  ScanSettings set;
  set.contour_passes = passes;
  const ScanJob job = scan_layers(s, set);
  const ScanLayerInfo& in = job.layers[0];
  const machine::LayerExposureMm e{set.hatch_spacing_mm, in.contour.power_w, in.contour.speed_mm_s,
                                   in.hatch.power_w, in.hatch.speed_mm_s};
  return machine::make_payload(job.stack.layers[0], 0.0, &e);
}

TEST(VectorCheck, SlicerVectorsAreInsideAndCoverTheRaster) {
  for (const int passes : {1, 3}) {
    const protocol::LayerPayload p = laser_layer(passes);
    const VectorFigures f = check_vectors(p, 5000.0);
    EXPECT_EQ(f.hatches, p.vectors->hatches.size());
    EXPECT_EQ(f.hatches_outside, 0u) << passes;
    EXPECT_GT(f.raster_points, 5000u);
    if (passes == 1) {
      EXPECT_EQ(f.uncovered, 0u);
      EXPECT_DOUBLE_EQ(f.coverage, 1.0);
    } else {
      // Concentric passes 0.1 mm apart are s/√2 = 0.071 mm apart across a corner: the
      // raster finds those corner gaps (8 corners: the square's and the hole's) and
      // nothing else.
      EXPECT_LE(f.uncovered, 8u);
      EXPECT_GT(f.coverage, 0.999);
    }
    EXPECT_NEAR(f.energy_j_mm3, 50.0, 1e-9);  // 200 W / (1000 mm/s · 0.1 · 0.04)
    EXPECT_NEAR(f.scan_s, f.contour_mm / 0.8e3 + f.hatch_mm / 1e3 + f.jump_mm / 5000.0, 1e-9);
    EXPECT_NEAR(f.vector_mm, f.contour_mm + f.hatch_mm, 1e-9);
  }
}

TEST(VectorCheck, AHatchOffThePartIsFound) {
  protocol::LayerPayload p = laser_layer();
  protocol::Hatch& h = p.vectors->hatches[7];
  h.b.x_nm += 2'000'000;  // 2 mm past the edge (or into the hole)
  h.a.x_nm += 2'000'000;
  const VectorFigures f = check_vectors(p, 5000.0);
  EXPECT_GE(f.hatches_outside, 1u);
  EXPECT_EQ(f.first_outside, 7u);
}

TEST(VectorCheck, MissingLinesLeaveTheRasterUncovered) {
  protocol::LayerPayload p = laser_layer();
  std::vector<protocol::Hatch> half;
  for (std::size_t k = 0; k < p.vectors->hatches.size(); k += 2) half.push_back(p.vectors->hatches[k]);
  p.vectors->hatches = half;  // some lines gone: gaps of 2h in places
  const VectorFigures f = check_vectors(p, 5000.0);
  EXPECT_EQ(f.hatches_outside, 0u);
  EXPECT_GT(f.uncovered, f.raster_points / 20);
  EXPECT_LT(f.coverage, 0.95);
}

}  // namespace
}  // namespace cloudrp::sim
