// write_stl: each layer is a closed, consistently oriented prism (every edge in exactly
// two triangles, once each way), its volume is area x thickness, and the files hold what
// extrude_layers made.
#include "slicer/layers/write_stl.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/format_error.h"
#include "slicer/layers/read_cli.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

using Key = std::array<double, 3>;
Key key(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

// Every undirected edge in exactly two triangles, traversed once in each direction.
void expect_watertight(const std::vector<Triangle3>& tris) {
  std::map<std::pair<Key, Key>, int> directed;
  for (const Triangle3& t : tris)
    for (int k = 0; k < 3; ++k) ++directed[{key(t[k]), key(t[(k + 1) % 3])}];
  ASSERT_FALSE(directed.empty());
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1) << "edge used twice in the same direction";
    const auto rev = directed.find({e.second, e.first});
    EXPECT_TRUE(rev != directed.end() && rev->second == 1) << "edge without its twin";
  }
}

// Signed volume by the divergence theorem: positive when the normals face out.
double volume(const std::vector<Triangle3>& tris) {
  double v = 0;
  for (const Triangle3& t : tris) v += t[0].dot(t[1].cross(t[2])) / 6.0;
  return v;
}

double contour_area(const Layer& l) {
  double a = 0;
  for (const Contour& c : l.contours) a += signed_area_mm2(c.points);
  return a;
}

LayerStack one_layer(const LayerStack& s, std::size_t i) {
  LayerStack one;
  one.z_platform = s.z_bottom(i);
  one.layers.push_back(s.layers[i]);
  return one;
}

LayerStack plate_with_holes() {
  LayerStack s;
  s.z_platform = 0;
  Layer l;
  l.z_top = 0.3;
  l.contours.push_back({{to_point(0, 0), to_point(40, 0), to_point(40, 20), to_point(0, 20)}, 1});
  l.contours.push_back({{to_point(5, 5), to_point(5, 15), to_point(15, 15), to_point(15, 5)}, 1});
  Path circle;
  for (int k = 0; k < 64; ++k)
    circle.push_back(to_point(30 + 4 * std::cos(-2 * std::numbers::pi * k / 64), 10 + 4 * std::sin(-2 * std::numbers::pi * k / 64)));
  l.contours.push_back({circle, 1});
  // collinear and duplicate vertices on a second island
  l.contours.push_back({{to_point(50, 0), to_point(52, 0), to_point(52, 0), to_point(54, 0),
                         to_point(54, 4), to_point(50, 4), to_point(50, 2)}, 1});
  s.layers.push_back(l);
  Layer top = l;
  top.z_top = 0.5;
  s.layers.push_back(top);
  return s;
}

TEST(ExtrudeLayers, EachLayerIsAWatertightPrismWithItsVolume) {
  const LayerStack s = plate_with_holes();
  for (std::size_t i = 0; i < s.size(); ++i) {
    SCOPED_TRACE(i);
    const auto tris = extrude_layers(one_layer(s, i));
    expect_watertight(tris);
    EXPECT_NEAR(volume(tris), contour_area(s.layers[i]) * s.thickness(i), 1e-9);
  }
  EXPECT_NEAR(volume(extrude_layers(s)), contour_area(s.layers[0]) * 0.5, 1e-9);
}

TEST(ExtrudeLayers, WallsFaceAwayFromTheSolid) {
  const auto tris = extrude_layers(one_layer(plate_with_holes(), 0));
  for (const Triangle3& t : tris) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    if (std::fabs(n.z()) > 0.5) continue;  // caps
    const Eigen::Vector3d c = (t[0] + t[1] + t[2]) / 3;
    // Step a little along the normal: that point must not be inside the solid.
    const Eigen::Vector3d out = c + 1e-3 * n;
    const bool in_plate = out.x() > 0 && out.x() < 40 && out.y() > 0 && out.y() < 20;
    const bool in_square_hole = out.x() > 5 && out.x() < 15 && out.y() > 5 && out.y() < 15;
    const bool in_circle = std::hypot(out.x() - 30, out.y() - 10) < 4 * std::cos(std::numbers::pi / 64);
    const bool in_island = out.x() > 50 && out.x() < 54 && out.y() > 0 && out.y() < 4;
    EXPECT_FALSE((in_plate && !in_square_hole && !in_circle) || in_island)
        << "wall normal points into the solid at " << c.transpose();
  }
}

TEST(ExtrudeLayers, CapsFaceUpAndDown) {
  const LayerStack s = plate_with_holes();
  double up = 0, down = 0;
  for (const Triangle3& t : extrude_layers(one_layer(s, 0))) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]) / 2;
    if (n.z() > 0) up += n.z();
    if (n.z() < 0) down -= n.z();
    if (std::fabs(n.z()) > 0) {
      EXPECT_DOUBLE_EQ(t[0].z(), n.z() > 0 ? 0.3 : 0.0);
    }
  }
  EXPECT_NEAR(up, contour_area(s.layers[0]), 1e-9);
  EXPECT_NEAR(down, contour_area(s.layers[0]), 1e-9);
}

TEST(ExtrudeLayers, SamplesGiveWatertightLayersAndTheirVolume) {
  for (const char* name : {"box_cli_ascii.cli", "VulcanFormsSamplePartH.cli", "VulcanFormsSamplePartB.cli"}) {
    SCOPED_TRACE(name);
    const LayerStack s = read_cli(std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/" + name);
    double want = 0;
    for (std::size_t i = 0; i < s.size(); i += 7) {  // every 7th layer: quick
      if (!(s.thickness(i) > 0)) continue;
      expect_watertight(extrude_layers(one_layer(s, i)));
    }
    for (std::size_t i = 0; i < s.size(); ++i) want += contour_area(s.layers[i]) * s.thickness(i);
    EXPECT_NEAR(volume(extrude_layers(s)), want, 1e-6 * want);
    if (std::string(name) == "box_cli_ascii.cli") {
      EXPECT_NEAR(want, 10 * 10 * 5, 1e-9);
    }
  }
}

TEST(ExtrudeLayers, ZeroThicknessLayersAndOpenLinesMakeNoTriangles) {
  LayerStack s;
  Layer l;
  l.z_top = 0;
  l.contours.push_back({{to_point(0, 0), to_point(1, 0), to_point(1, 1)}, 1});
  l.open_polylines.push_back({{to_point(0, 0), to_point(5, 5)}, 1});
  s.layers.push_back(l);
  EXPECT_TRUE(extrude_layers(s).empty());
}

TEST(WriteStl, BinaryFileHoldsTheTrianglesAndNormals) {
  const LayerStack s = plate_with_holes();
  const auto tris = extrude_layers(s);
  std::ostringstream out(std::ios::binary);
  write_stl(s, out, {}, "t.stl");
  const std::string b = out.str();
  ASSERT_EQ(b.size(), 84 + 50 * tris.size());
  EXPECT_NE(b.rfind("solid", 0), 0u);  // would read as ASCII
  std::uint32_t n;
  std::memcpy(&n, b.data() + 80, 4);
  EXPECT_EQ(n, tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    float f[12];
    std::memcpy(f, b.data() + 84 + 50 * i, sizeof f);
    const Eigen::Vector3d nrm = (tris[i][1] - tris[i][0]).cross(tris[i][2] - tris[i][0]).normalized();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], nrm[k], 1e-6);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(f[3 + 3 * v + k], static_cast<float>(tris[i][v][k]));
  }
}

TEST(WriteStl, AsciiOnRequest) {
  const LayerStack s = plate_with_holes();
  StlWriteOptions o;
  o.binary = false;
  o.solid_name = "plate";
  std::ostringstream out;
  write_stl(s, out, o, "t.stl");
  const std::string t = out.str();
  EXPECT_EQ(t.rfind("solid plate\n", 0), 0u);
  EXPECT_EQ(t.substr(t.size() - 15), "endsolid plate\n");
  std::size_t facets = 0;
  for (std::size_t at = t.find("facet normal"); at != std::string::npos; at = t.find("facet normal", at + 1))
    ++facets;
  EXPECT_EQ(facets, extrude_layers(s).size());
}

TEST(WriteStl, ThroughAnAtomicFile) {
  const fs::path dir = fs::path(CLOUDRP_BINARY_DIR) / "write_stl_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_stl(plate_with_holes(), dir / "plate.stl");
  EXPECT_EQ(fs::file_size(dir / "plate.stl"), 84 + 50 * extrude_layers(plate_with_holes()).size());
  EXPECT_THROW(write_stl(plate_with_holes(), dir / "missing" / "x.stl"), FormatError);
}

}  // namespace
}  // namespace cloudrp
