// Which z a job file's layers give: the top of each layer (the CLI standard), or, for a
// file whose first layer lies at the platform with geometry (vendors' samples), the
// height of the slice each layer starts at. Out-of-order files are left for job_check.
#include "machine/layer_reading.h"

#include <gtest/gtest.h>

#include "machine/job_check.h"
#include "tests/machine/test_stacks.h"

using namespace cloudrp;
using namespace cloudrp::machine;
using cloudrp::machine::testing::circle;

namespace {

// Layers at the given z values (as a CLI file lists them), layer i a circle of 8 + i
// vertices so that a test can follow its contours; z_platform 0 as read_cli sets it.
LayerStack file_with(const std::vector<double>& z, bool first_empty = false) {
  LayerStack s;
  for (std::size_t i = 0; i < z.size(); ++i) {
    Layer l;
    l.z_top = z[i];
    if (!(first_empty && i == 0)) l.contours.push_back({circle(10, 10, 3, 8 + i), 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

}  // namespace

TEST(LayerReading, FirstLayerAtThePlatformWithGeometryReadsZAsSliceHeights) {
  LayerStack s = file_with({0.0, 0.05, 0.10, 0.15});
  const LayerReading r = apply_layer_reading(s);
  EXPECT_EQ(r.kind, LayerReading::Kind::slice_heights);
  ASSERT_EQ(s.size(), 4u);  // no layer dropped: each carries its geometry
  EXPECT_DOUBLE_EQ(s.z_platform, 0.0);
  const double tops[] = {0.05, 0.10, 0.15, 0.20};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.layers[i].z_top, tops[i], 1e-9) << i;
    EXPECT_EQ(s.layers[i].contours[0].points.size(), 8 + i) << "layer " << i << " kept its contours";
    EXPECT_GT(s.thickness(i), 0.0);
  }
  EXPECT_NEAR(r.spacing_mm, 0.05, 1e-9);
  EXPECT_TRUE(job_check(s, MachineSpec{}).empty());
  // The plan says which reading and why, with the figures.
  const std::string d = r.describe();
  EXPECT_NE(d.find("height of the slice a layer starts at"), std::string::npos) << d;
  EXPECT_NE(d.find("first layer lies at the platform"), std::string::npos) << d;
  EXPECT_NE(d.find("0.05 mm"), std::string::npos) << d;
  EXPECT_NE(d.find("0.2 mm"), std::string::npos) << d;  // the part's top
}

TEST(LayerReading, LastLayerTakesTheCommonSpacingNotTheLastOne) {
  // spacings 0.05, 0.05, 0.2, 0.05, 0.1: the common one is 0.05
  LayerStack s = file_with({0.0, 0.05, 0.10, 0.30, 0.35, 0.45});
  const LayerReading r = apply_layer_reading(s);
  ASSERT_EQ(r.kind, LayerReading::Kind::slice_heights);
  EXPECT_NEAR(r.spacing_mm, 0.05, 1e-9);
  EXPECT_NEAR(s.layers[2].z_top, 0.30, 1e-9);  // from its z up to the next
  EXPECT_NEAR(s.thickness(2), 0.20, 1e-9);
  EXPECT_NEAR(s.layers.back().z_top, 0.50, 1e-9);
}

TEST(LayerReading, StandardFilesKeepTheirTops) {
  LayerStack s = file_with({0.05, 0.10, 0.15});
  EXPECT_EQ(apply_layer_reading(s).kind, LayerReading::Kind::tops);
  EXPECT_NEAR(s.layers[0].z_top, 0.05, 1e-12);
  EXPECT_NEAR(s.layers[2].z_top, 0.15, 1e-12);
  // An empty platform layer first: dropped, z still the tops.
  LayerStack p = file_with({0.0, 0.05, 0.10}, true);
  const LayerReading r = apply_layer_reading(p);
  EXPECT_EQ(r.kind, LayerReading::Kind::tops);
  EXPECT_TRUE(r.platform_layer_dropped);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p.layers[0].z_top, 0.05, 1e-12);
  EXPECT_NE(r.describe().find("dropped"), std::string::npos);
}

TEST(LayerReading, OutOfOrderFilesAreLeftForJobCheckToRefuse) {
  // At the platform with geometry, but a later layer goes down: no reading makes sense.
  LayerStack a = file_with({0.0, 0.10, 0.05});
  EXPECT_EQ(apply_layer_reading(a).kind, LayerReading::Kind::tops);
  EXPECT_NEAR(a.layers[1].z_top, 0.10, 1e-12);  // untouched
  const auto pa = job_check(a, MachineSpec{});
  ASSERT_FALSE(pa.empty());
  EXPECT_NE(pa[0].reason.find("strictly ascending"), std::string::npos) << pa[0].reason;
  // Two layers at one height.
  LayerStack b = file_with({0.0, 0.05, 0.05, 0.10});
  EXPECT_EQ(apply_layer_reading(b).kind, LayerReading::Kind::tops);
  EXPECT_FALSE(job_check(b, MachineSpec{}).empty());
  // Tops out of order from the start.
  LayerStack c = file_with({0.10, 0.05});
  EXPECT_EQ(apply_layer_reading(c).kind, LayerReading::Kind::tops);
  EXPECT_FALSE(job_check(c, MachineSpec{}).empty());
  // A single layer at the platform has no spacing to build it by.
  LayerStack d = file_with({0.0});
  EXPECT_EQ(apply_layer_reading(d).kind, LayerReading::Kind::tops);
  EXPECT_FALSE(job_check(d, MachineSpec{}).empty());
}
