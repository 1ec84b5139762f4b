#include "core/layer_stack.h"

#include <gtest/gtest.h>

namespace cloudrp {
namespace {

LayerStack three_layers() {
  LayerStack s;
  s.z_platform = 0.0;
  for (double z : {0.1, 0.3, 0.6}) {
    Layer l;
    l.z_top = z;
    s.layers.push_back(l);
  }
  return s;
}

TEST(LayerStack, BottomsAndThicknessesFollowFromTops) {
  const LayerStack s = three_layers();
  EXPECT_DOUBLE_EQ(s.z_bottom(0), 0.0);
  EXPECT_DOUBLE_EQ(s.z_bottom(2), 0.3);
  EXPECT_NEAR(s.thickness(1), 0.2, 1e-12);
  EXPECT_NEAR(s.height(), 0.6, 1e-12);
}

TEST(LayerStack, LayerAtFindsTheSlabHoldingZ) {
  const LayerStack s = three_layers();
  EXPECT_EQ(layer_at(s, 0.0), 0u);
  EXPECT_EQ(layer_at(s, 0.05), 0u);
  EXPECT_EQ(layer_at(s, 0.1), 1u);   // slabs are half-open [bottom, top)
  EXPECT_EQ(layer_at(s, 0.45), 2u);
  EXPECT_EQ(layer_at(s, 0.6), 2u);   // the top slab is closed above
  EXPECT_EQ(layer_at(s, 0.61), 3u);  // above the stack
  EXPECT_EQ(layer_at(s, -0.01), 3u);
}

TEST(Coord, RoundTripsMillimetresToNanometres) {
  EXPECT_EQ(to_coord(1.0), 1'000'000);
  EXPECT_EQ(to_coord(-0.0000004), 0);
  EXPECT_DOUBLE_EQ(to_mm(to_coord(12.345678)), 12.345678);
  EXPECT_THROW(to_coord(std::nan("")), std::range_error);
  EXPECT_THROW(to_coord(2e6), std::range_error);
}

TEST(Coord, OrientationIsTheOuterHoleFlag) {
  Path square = {to_point(0, 0), to_point(1, 0), to_point(1, 1), to_point(0, 1)};
  EXPECT_FALSE(is_hole(square));
  EXPECT_NEAR(signed_area_mm2(square), 1.0, 1e-12);
  std::reverse(square.begin(), square.end());
  EXPECT_TRUE(is_hole(square));
  EXPECT_EQ(orientation(to_point(0, 0), to_point(1, 0), to_point(1, 1)), 1);
  EXPECT_EQ(orientation(to_point(0, 0), to_point(1, 0), to_point(2, 0)), 0);
}

}  // namespace
}  // namespace cloudrp
