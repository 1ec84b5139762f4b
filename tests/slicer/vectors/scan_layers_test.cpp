// scan_layers (slicer/vectors/scan_layers.h): a stack of squares of three thicknesses
// gets passes and hatches on every layer, hatch direction turning by the rotation, the
// same E on every layer with the speed following the thickness, lengths and scan time
// that add up; parts stay apart; the vendors' samples (tests/data/cli-samples) are read,
// hatched again, written as ASCII and binary CLI and read back with the same hatches,
// every hatch inside its layer's part.
#include "slicer/vectors/scan_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "slicer/geometry/region_ops.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_contains;
using test::mm_of;
using test::rect_path;

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

LayerStack squares() {
  LayerStack s;
  for (const double z : {0.02, 0.06, 0.14}) {  // thicknesses 0.02, 0.04, 0.08
    Layer l;
    l.z_top = z;
    l.contours.push_back({rect_path(0, 0, 10, 10), 1});
    l.contours.push_back({rect_path(4, 4, 6, 6, false), 1});
    s.layers.push_back(l);
  }
  return s;
}

TEST(ScanLayers, EveryLayerGetsPassesHatchesAndTheSameEnergy) {
  const ScanSettings set;  // spot 0.1, spacing 0.1, 67°, 200 W 1000 mm/s at 0.04 mm
  const ScanJob job = scan_layers(squares(), set);
  ASSERT_EQ(job.stack.size(), 3u);
  ASSERT_EQ(job.layers.size(), 3u);
  const double speeds[3] = {2000.0, 1000.0, 500.0};
  for (std::size_t i = 0; i < 3; ++i) {
    const ScanLayerInfo& in = job.layers[i];
    const Layer& l = job.stack.layers[i];
    EXPECT_DOUBLE_EQ(l.z_top, squares().layers[i].z_top);
    EXPECT_EQ(l.contours.size(), 2u) << i;  // the outer pass and the hole's pass
    ASSERT_EQ(l.hatches.size(), 1u) << i;
    EXPECT_NEAR(in.angle_deg, std::fmod(67.0 * static_cast<double>(i), 180.0), 1e-12);
    EXPECT_NEAR(in.hatch.speed_mm_s, speeds[i], 1e-9) << i;
    EXPECT_NEAR(in.hatch.energy_j_mm3, 50.0, 1e-9) << i;
    EXPECT_NEAR(in.contour.energy_j_mm3, in.contour.reference_j_mm3, 1e-9) << i;
    EXPECT_TRUE(in.hatch.reached && in.contour.reached) << i;
    // Net area 9.9² − 2.1² = 93.6 mm² at 0.1 mm spacing: about 936 mm of hatch.
    EXPECT_NEAR(in.hatch_mm, 93.6 / 0.1, 20.0) << i;
    EXPECT_NEAR(in.contour_mm, 4 * 9.9 + 4 * 2.1, 1e-9) << i;
    EXPECT_GT(in.jump_mm, 0.0);
    EXPECT_NEAR(in.scan_s,
                in.contour_mm / in.contour.speed_mm_s + in.hatch_mm / in.hatch.speed_mm_s +
                    in.jump_mm / set.jump_speed_mm_s,
                1e-12);
    // The hatches run along the layer's direction.
    const double th = in.angle_deg * std::numbers::pi / 180.0;
    const std::vector<Point2>& e = l.hatches[0].ends;
    for (std::size_t k = 0; k + 1 < e.size(); k += 2) {
      const double ddx = to_mm(e[k + 1].x - e[k].x), ddy = to_mm(e[k + 1].y - e[k].y);
      EXPECT_LE(std::fabs(ddx * std::sin(th) - ddy * std::cos(th)), 1e-5) << i;
    }
  }
  EXPECT_GT(job.layers[0].hatch_segments, 0u);
}

TEST(ScanLayers, PartsAreHatchedApart) {
  LayerStack s;
  Layer l;
  l.z_top = 0.04;
  l.contours.push_back({rect_path(0, 0, 5, 5), 1});
  l.contours.push_back({rect_path(4, 0, 9, 5), 2});  // overlaps part 1: a separate part
  s.layers.push_back(l);
  const ScanJob job = scan_layers(s, ScanSettings{});
  ASSERT_EQ(job.stack.layers[0].hatches.size(), 2u);
  EXPECT_EQ(job.stack.layers[0].hatches[0].part, 1);
  EXPECT_EQ(job.stack.layers[0].hatches[1].part, 2);
  EXPECT_EQ(job.stack.layers[0].contours.size(), 2u);
}

TEST(ScanLayers, ZeroThicknessLayerIsMarked) {
  LayerStack s;
  Layer l;
  l.z_top = 0.0;
  s.layers.push_back(l);
  const ScanJob job = scan_layers(s, ScanSettings{});
  EXPECT_TRUE(job.layers[0].zero_thickness);
  EXPECT_EQ(job.layers[0].hatch_segments, 0u);
  EXPECT_DOUBLE_EQ(job.layers[0].scan_s, 0.0);
}

class VendorSample : public ::testing::TestWithParam<const char*> {};

TEST_P(VendorSample, ReadHatchedAgainWrittenAndReadBack) {
  const std::string file = std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/" + GetParam();
  const LayerStack in = read_cli(file);
  ASSERT_FALSE(in.empty());
  const ScanJob job = scan_layers(in, ScanSettings{});
  ASSERT_EQ(job.stack.size(), in.size());
  std::size_t segments = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    for (const Hatches& h : job.stack.layers[i].hatches) segments += h.ends.size() / 2;
    EXPECT_EQ(job.layers[i].lost_pieces, 0u) << GetParam() << " layer " << i;
  }
  EXPECT_GT(segments, 0u) << GetParam();
  // Every hatch end of a few layers inside (or within 1 nm of) its part's region.
  for (std::size_t i = 0; i < in.size(); i += std::max<std::size_t>(1, in.size() / 7)) {
    const Layer& l = job.stack.layers[i];
    for (const Hatches& h : l.hatches) {
      Paths part;
      for (const Contour& c : in.layers[i].contours)
        if (c.part == h.part) part.push_back(c.points);
      part = region_union(part, {});
      for (const Point2& p : h.ends) {
        if (!bf_contains(part, mm_of(p))) {
          EXPECT_LE(bf_boundary_distance(part, mm_of(p)), 1e-6) << GetParam() << " layer " << i;
        }
      }
    }
  }
  for (const bool binary : {false, true}) {
    CliWriteOptions w;
    w.binary = binary;
    w.date = "191226";
    const std::string bytes = write_cli_to_string(job.stack, w);
    CliReadReport rep;
    const LayerStack back = read_cli_from_memory(bytes_of(bytes), "back.cli", &rep);
    ASSERT_EQ(back.size(), job.stack.size());
    EXPECT_EQ(rep.hatch_segments, segments) << GetParam() << (binary ? " binary" : " ascii");
    EXPECT_EQ(rep.binary, binary);
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, VendorSample,
                         ::testing::Values("VulcanFormsSamplePartB.cli", "VulcanFormsSamplePartD.cli",
                                           "VulcanFormsSamplePartE.cli", "VulcanFormsSamplePartH.cli",
                                           "box_cli_ascii.cli", "box_cli_bin.cli"));

}  // namespace
}  // namespace cloudrp
