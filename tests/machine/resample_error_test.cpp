// `cloudrp resample --cloud --tol`: the shape error it reports, for the job and for the
// uniform stack it wrote, is what measure_shape_error gives on those files read back,
// against the cloud put in build coordinates the same way (build_frame + apply).
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>

#include "machine/drop_platform_layer.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/error/shape_error.h"
#include "slicer/slicing/build_frame.h"
#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;
using nlohmann::json;

namespace {

// The thesis sphere (radius 2 mm, centre at the origin) sliced by hand in build
// coordinates (+z, platform at its south pole): n layers, thin near the poles and thick
// at the equator, each a 64-gon of the sphere's radius at the layer's mid-height.
LayerStack sphere_job(std::size_t n) {
  const double R = 2.0, H = 2.0 * R;
  std::vector<double> w;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w.push_back(0.3 + std::sin(std::numbers::pi * (static_cast<double>(i) + 0.5) / static_cast<double>(n)));
    sum += w.back();
  }
  LayerStack s;
  double z = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double bottom = z;
    z = i + 1 == n ? H : std::round((z + H * w[i] / sum) * 1000.0) / 1000.0;
    const double mid = 0.5 * (bottom + z) - R;
    Layer l;
    l.z_top = z;
    l.contours.push_back({circle(0.0, 0.0, std::max(0.05, std::sqrt(R * R - mid * mid)), 64), 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

LayerStack read_back(const fs::path& file) {
  LayerStack s = read_cli(file);
  machine::drop_platform_layer(s);
  return s;
}

// Points of `pts` in layer k's slab [z_bottom, z_top) (the top slab closed).
CloudPoints slab_points(const LayerStack& s, const CloudPoints& pts, std::size_t k) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    const double z = pts(i, 2);
    const bool top = k + 1 == s.size();
    if (z >= s.z_bottom(k) && (z < s.layers[k].z_top || (top && z <= s.layers[k].z_top)))
      rows.push_back(i);
  }
  CloudPoints out(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = pts.row(rows[r]);
  return out;
}

// The report of one stack equals measure_shape_error on it, overall and per layer; each
// layer's count over ε equals the measure's count on the points of its slab alone.
void expect_report_is_the_measure(const json& rep, const LayerStack& s, const CloudPoints& pts,
                                  double tol, const std::string& what) {
  SCOPED_TRACE(what);
  const ShapeError e = measure_shape_error(s, pts, tol);
  EXPECT_EQ(rep.at("layer_count").get<std::size_t>(), s.size());
  EXPECT_EQ(rep.at("max_3d").get<double>(), e.max_3d);
  EXPECT_EQ(rep.at("max_2d").get<double>(), e.max_2d);
  EXPECT_EQ(rep.at("over_tol").get<std::size_t>(), e.over_tol);
  EXPECT_EQ(rep.at("outside").get<std::size_t>(), e.outside);
  EXPECT_EQ(rep.at("max_3d_outside").get<double>(), e.max_3d_outside);
  const json& layers = rep.at("layers");
  ASSERT_EQ(layers.size(), s.size());
  std::size_t over_in_slabs = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const json& L = layers[k];
    EXPECT_EQ(L.at("index").get<std::size_t>(), k);
    EXPECT_EQ(L.at("z_top").get<double>(), s.layers[k].z_top);
    EXPECT_EQ(L.at("points").get<std::size_t>(), e.layers[k].points) << "layer " << k;
    EXPECT_EQ(L.at("max_3d").get<double>(), e.layers[k].err_3d) << "layer " << k;
    EXPECT_EQ(L.at("max_2d").get<double>(), e.layers[k].err_2d) << "layer " << k;
    const CloudPoints slab = slab_points(s, pts, k);
    const ShapeError se = measure_shape_error(s, slab, tol);
    ASSERT_EQ(se.layers[k].points, static_cast<std::size_t>(slab.rows())) << "layer " << k;
    EXPECT_EQ(L.at("over_tol").get<std::size_t>(), se.over_tol) << "layer " << k;
    over_in_slabs += se.over_tol;
  }
  EXPECT_LE(over_in_slabs, e.over_tol);
  if (e.max_3d_outside <= tol) {
    EXPECT_EQ(over_in_slabs, e.over_tol);
  }
}

struct Case {
  TempDir d{"resample-error"};
  fs::path cloud = d.path / "sphere.ply";
  fs::path job = d.path / "job.cli";
  fs::path out = d.path / "uniform.cli";

  Case() {
    const auto r = run_cloudrp({"synth", "sphere", "-o", cloud.string(), "--points", "20000"}, d.path);
    EXPECT_EQ(r.code, 0) << r.err;
    write_job(sphere_job(30), job);
  }
};

}  // namespace

TEST(ResampleError, ReportedFiguresAreTheMeasureOfTheFilesAsWritten) {
  Case c;
  const double tol = 0.05;
  const auto r = run_cloudrp({"resample", c.job.string(), "--thickness", "0.2", "-o", c.out.string(),
                              "--cloud", c.cloud.string(), "--tol", "0.05", "--json"}, c.d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json j = json::parse(r.out);  // stdout is the JSON object alone

  const PointCloud cloud = read_cloud(c.cloud);
  const CloudPoints pts = build_frame(cloud.points, {0, 0, 1}).apply(cloud.points);
  EXPECT_EQ(j.at("points").get<Eigen::Index>(), cloud.size());
  EXPECT_EQ(j.at("tol").get<double>(), tol);
  const LayerStack job = read_back(c.job);
  const LayerStack uniform = read_back(c.out);
  EXPECT_EQ(uniform.size(), 20u);  // 4 mm in 0.2 mm layers
  expect_report_is_the_measure(j.at("input"), job, pts, tol, "input");
  expect_report_is_the_measure(j.at("resampled"), uniform, pts, tol, "resampled");
  // A real cost to report: the uniform layers miss the thin polar layers' shape.
  EXPECT_GT(j.at("resampled").at("over_tol").get<std::size_t>(), 0u);
  EXPECT_NE(j.at("resampled").at("max_3d").get<double>(), j.at("input").at("max_3d").get<double>());
}

TEST(ResampleError, BuildDirectionIsAppliedAsBuildFrameDoes) {
  Case c;
  const auto r = run_cloudrp({"resample", c.job.string(), "--thickness", "0.25", "-o", c.out.string(),
                              "--cloud", c.cloud.string(), "--tol", "0.04", "--build-dir", "0,0,-1",
                              "--json"}, c.d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  const PointCloud cloud = read_cloud(c.cloud);
  const CloudPoints pts = build_frame(cloud.points, {0, 0, -1}).apply(cloud.points);
  expect_report_is_the_measure(j.at("input"), read_back(c.job), pts, 0.04, "input, -z");
  expect_report_is_the_measure(j.at("resampled"), read_back(c.out), pts, 0.04, "resampled, -z");
}

TEST(ResampleError, TextReportShowsBothStacksPerLayer) {
  Case c;
  const auto r = run_cloudrp({"resample", c.job.string(), "--thickness", "0.2", "-o", c.out.string(),
                              "--cloud", c.cloud.string(), "--tol", "0.05"}, c.d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const ShapeError in = measure_shape_error(
      read_back(c.job), build_frame(read_cloud(c.cloud).points, {0, 0, 1}).apply(read_cloud(c.cloud).points),
      0.05);
  EXPECT_NE(r.out.find("resampled 30 layers"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ε = 0.05 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(fmt::format("{:9.5f}  {:>7}", in.max_3d, in.over_tol)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("input (" + c.job.string() + "), per layer:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resampled (" + c.out.string() + "), per layer:"), std::string::npos) << r.out;
}

TEST(ResampleError, UnusableOptionsAreUsageErrors) {
  Case c;
  const std::vector<std::string> base{"resample", c.job.string(), "--thickness", "0.2", "-o",
                                      c.out.string()};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return run_cloudrp(a, c.d.path);
  };
  EXPECT_EQ(with({"--cloud", c.cloud.string()}).code, 2);  // no ε
  EXPECT_EQ(with({"--tol", "0.05"}).code, 2);              // no cloud
  EXPECT_EQ(with({"--cloud", c.cloud.string(), "--tol", "0.05", "--build-dir", "0,0,0"}).code, 2);
  EXPECT_EQ(with({"--cloud", c.cloud.string(), "--tol", "0.05", "--build-dir", "up"}).code, 2);
  EXPECT_EQ(with({"--cloud", c.cloud.string(), "--tol", "-1"}).code, 2);
  EXPECT_FALSE(fs::exists(c.out));  // nothing written by a refused command
}
