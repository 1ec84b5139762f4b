// slice_report_json and measure_stack: the report of a slice carries what the run did
// and what the stack measures, the same figures `check` computes (measure_stack).
#include "slicer/report/slice_report.h"

#include <gtest/gtest.h>

#include "slicer/report/stack_measure.h"
#include "slicer/synth/synth_shape.h"

namespace cloudrp {
namespace {

TEST(SliceReport, CarriesTheRunTheStackAndBothHalvesOfItsMeasure) {
  PointCloud cloud;
  SynthRequest req;
  req.points = 20000;
  cloud.points = synth_shape("sphere", req);
  cloud.format = "synth";
  SliceParams p;
  p.tol = 0.08;
  p.min_layer = default_min_layer(p.tol);
  EXPECT_DOUBLE_EQ(p.min_layer, 0.02);  // ε/4
  const SliceResult r = slice_cloud(cloud, p);
  const ScanSurface scan(r.build_points, judge_scan_params(p.tol));
  const StackMeasure m = measure_stack(r.stack, r.build_points, r.outlier_points, scan, p.tol);
  ASSERT_EQ(m.stray.size(), r.stack.size());
  ASSERT_EQ(m.part.layers.size(), r.stack.size());
  EXPECT_EQ(m.outlier_dist.size(), static_cast<std::size_t>(r.outlier_points.rows()));

  const std::string file = "sphere.ply", method = "was", none;
  const nlohmann::json j = slice_report_json({file, cloud, p, method, none, none, r, r.stack, m, {0.5, 0.25, 0.125, 2.0}});
  EXPECT_EQ(j["tool"], "cloudrp slice");
  EXPECT_EQ(j["cloud"]["file"], file);
  EXPECT_EQ(j["cloud"]["points"], cloud.size());
  EXPECT_EQ(j["params"]["tol"], 0.08);
  EXPECT_EQ(j["params"]["min_layer"], 0.02);
  EXPECT_TRUE(j["params"]["max_layer"].is_null());  // no limit
  ASSERT_EQ(j["layers"].size(), r.stack.size());
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    EXPECT_EQ(j["layers"][k]["candidates"], r.candidates[k]);
    EXPECT_DOUBLE_EQ(j["layers"][k]["err_3d"].get<double>(), m.err.layers[k].err_3d);
    EXPECT_DOUBLE_EQ(j["layers"][k]["part_err"].get<double>(), m.part.layers[k].all().worst);
  }
  EXPECT_EQ(j["totals"]["layers"], r.stack.size());
  EXPECT_DOUBLE_EQ(j["totals"]["max_err_3d"].get<double>(), m.err.max_3d);
  EXPECT_DOUBLE_EQ(j["totals"]["part_err_max"].get<double>(), m.part.total.worst);
  EXPECT_EQ(j["times_s"]["load"], 0.5);
  EXPECT_EQ(j["times_s"]["total"], 2.0);
}

}  // namespace
}  // namespace cloudrp
