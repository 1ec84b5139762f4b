// make_payload (machine/make_payload.h): a slicer layer carried to the wire exactly in
// nanometres, degenerate loops dropped, what the wire cannot carry refused; with an
// exposure, every hatch in order and power rounded to mW, speed to um/s.
#include "machine/make_payload.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/drivers/job_fixture.h"

namespace cloudrp::machine {
namespace {

using protocol::LayerPayload;
using protocol::Vertex;

TEST(MakePayload, CarriesTheLayerExactlyInNanometres) {
  const auto s = testing::ring_stack(3, 0.05);
  const LayerPayload p = make_payload(s.layers[2], s.z_bottom(2));
  EXPECT_EQ(p.z_top_nm, 150'000);
  EXPECT_EQ(p.thickness_nm, 50'000u);
  ASSERT_EQ(p.loops.size(), 2u);
  ASSERT_EQ(p.loops[1].size(), s.layers[2].contours[1].points.size());
  for (std::size_t i = 0; i < p.loops[1].size(); ++i) {
    EXPECT_EQ(p.loops[1][i].x_nm, s.layers[2].contours[1].points[i].x);
    EXPECT_EQ(p.loops[1][i].y_nm, s.layers[2].contours[1].points[i].y);
  }
  EXPECT_EQ(p.vertex_count(), 9u);
}

TEST(MakePayload, DropsDegenerateLoopsAndRefusesWhatTheWireCannotCarry) {
  cloudrp::Layer l;
  l.z_top = 1.0;
  cloudrp::Contour two;
  two.points = {to_point(0, 0), to_point(1, 1)};
  l.contours = {two};
  EXPECT_TRUE(make_payload(l, 0.9).loops.empty());
  EXPECT_THROW(make_payload(l, 1.0), std::range_error);  // zero thickness
  cloudrp::Contour far;
  far.points = {to_point(0, 0), to_point(3000, 0), to_point(0, 1)};
  l.contours = {far};
  EXPECT_THROW(make_payload(l, 0.9), std::range_error);
  l.contours.clear();
  l.z_top = 5000;
  EXPECT_THROW(make_payload(l, 4999), std::range_error);
}

TEST(MakePayload, CarriesHatchesAndRoundsTheExposure) {
  Layer l;
  l.z_top = 0.08;
  l.contours.push_back({{{0, 0}, {10'000'000, 0}, {10'000'000, 10'000'000}}, 1});
  l.hatches.push_back({{{1, 2}, {3, 4}, {5, 6}, {7, 8}}, 1});
  l.hatches.push_back({{{9, 10}, {11, 12}}, 2});
  const LayerExposureMm e{0.1, 150.0004, 800.0006, 200.0, 1000.0};
  const LayerPayload p = make_payload(l, 0.04, &e);
  ASSERT_TRUE(p.vectors);
  EXPECT_EQ(p.vectors->hatch_spacing_nm, 100'000u);
  EXPECT_EQ(p.vectors->contour.power_mw, 150'000u);
  EXPECT_EQ(p.vectors->contour.speed_um_s, 800'001u);
  ASSERT_EQ(p.vectors->hatches.size(), 3u);
  EXPECT_EQ(p.vectors->hatches[1].a, (Vertex{5, 6}));
  EXPECT_EQ(p.vectors->hatches[2].b, (Vertex{11, 12}));
  EXPECT_FALSE(make_payload(l, 0.04).vectors.has_value());  // no exposure: format 1
}

}  // namespace
}  // namespace cloudrp::machine
