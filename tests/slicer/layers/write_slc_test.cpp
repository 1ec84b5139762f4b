// write_slc: the file read back by an independent, strict SLC reader written here from
// the 3D Systems layout (header, reserved section, sampling table, contour layers,
// termination).
#include "slicer/layers/write_slc.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/format_error.h"
#include "slicer/layers/read_cli.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

struct SlcBoundary {
  std::uint32_t gaps = 0;
  std::vector<std::array<float, 2>> vertices;  // as written, closed
};
struct SlcLayer {
  float z = 0;
  std::vector<SlcBoundary> boundaries;
};
struct SlcFile {
  std::string header;
  std::vector<std::array<float, 4>> table;
  std::vector<SlcLayer> layers;
  float z_end = 0;
};

// Strict reader: throws std::runtime_error on anything out of place.
SlcFile read_slc(const std::string& b) {
  SlcFile f;
  std::size_t pos = b.find("\r\n\x1a");
  if (pos == std::string::npos || pos > 2048) throw std::runtime_error("no header end");
  f.header = b.substr(0, pos);
  pos += 3;
  if (b.size() < pos + 256) throw std::runtime_error("no reserved section");
  for (std::size_t i = 0; i < 256; ++i)
    if (b[pos + i] != 0) throw std::runtime_error("reserved section not zero");
  pos += 256;
  auto need = [&](std::size_t n) {
    if (b.size() - pos < n) throw std::runtime_error("truncated at " + std::to_string(pos));
  };
  auto u32 = [&] {
    need(4);
    std::uint32_t v;
    std::memcpy(&v, b.data() + pos, 4);  // the test machine is little-endian
    pos += 4;
    return v;
  };
  auto f32 = [&] {
    need(4);
    float v;
    std::memcpy(&v, b.data() + pos, 4);
    pos += 4;
    return v;
  };
  need(1);
  const auto entries = static_cast<unsigned char>(b[pos++]);
  for (unsigned i = 0; i < entries; ++i) f.table.push_back({f32(), f32(), f32(), f32()});
  for (;;) {
    const float z = f32();
    const std::uint32_t n = u32();
    if (n == 0xFFFFFFFFu) {
      f.z_end = z;
      break;
    }
    SlcLayer l;
    l.z = z;
    for (std::uint32_t k = 0; k < n; ++k) {
      SlcBoundary bd;
      const std::uint32_t nv = u32();
      bd.gaps = u32();
      need(8ull * nv);
      for (std::uint32_t v = 0; v < nv; ++v) bd.vertices.push_back({f32(), f32()});
      l.boundaries.push_back(std::move(bd));
    }
    f.layers.push_back(std::move(l));
  }
  if (pos != b.size()) throw std::runtime_error("bytes after the termination");
  return f;
}

std::string slc_bytes(const LayerStack& s, const SlcWriteOptions& o = {}) {
  std::ostringstream out(std::ios::binary);
  write_slc(s, out, o, "t.slc");
  return out.str();
}

LayerStack stack_with_hole() {
  LayerStack s;
  s.layers.push_back(Layer{});  // the CLI platform layer: z 0, no thickness
  for (double z : {0.2, 0.5, 0.6}) {
    Layer l;
    l.z_top = z;
    l.contours.push_back({{to_point(0, 0), to_point(20, 0), to_point(20, 10), to_point(0, 10)}, 1});
    l.contours.push_back({{to_point(5, 2), to_point(5, 8), to_point(15, 8), to_point(15, 2)}, 1});
    s.layers.push_back(l);
  }
  // An open polyline and a hatch: not SLC content.
  s.layers[1].open_polylines.push_back({{to_point(0, 0), to_point(1, 1)}, 1});
  return s;
}

TEST(WriteSlc, HeaderHasTheKeywordsAndExtents) {
  const SlcFile f = read_slc(slc_bytes(stack_with_hole()));
  EXPECT_EQ(f.header,
            "-SLCVER 2.0 -UNIT MM -TYPE PART -PACKAGE cloudrp -EXTENTS 0.000000,20.000000 "
            "0.000000,10.000000 0.000000,0.600000");
}

TEST(WriteSlc, SamplingTableHasOneEntryWithTheThinnestLayer) {
  SlcWriteOptions o;
  o.line_width_compensation = 0.05;
  const SlcFile f = read_slc(slc_bytes(stack_with_hole(), o));
  ASSERT_EQ(f.table.size(), 1u);
  EXPECT_EQ(f.table[0][0], 0.0f);                       // minimum z
  EXPECT_FLOAT_EQ(f.table[0][1], 0.1f);                 // 0.6 - 0.5 is the thinnest
  EXPECT_EQ(f.table[0][2], 0.05f);                      // line width compensation
  EXPECT_EQ(f.table[0][3], 0.0f);                       // reserved
}

TEST(WriteSlc, LayersCarryBottomsAndTheTerminationTheTop) {
  const LayerStack s = stack_with_hole();
  const SlcFile f = read_slc(slc_bytes(s));
  // The zero-thickness platform layer is not written.
  ASSERT_EQ(f.layers.size(), 3u);
  EXPECT_EQ(f.layers[0].z, 0.0f);
  EXPECT_EQ(f.layers[1].z, 0.2f);
  EXPECT_EQ(f.layers[2].z, 0.5f);
  EXPECT_EQ(f.z_end, 0.6f);
  // So each layer's top is the next z: thicknesses survive.
  EXPECT_FLOAT_EQ(f.layers[1].z - f.layers[0].z, static_cast<float>(s.thickness(1)));
  EXPECT_FLOAT_EQ(f.z_end - f.layers[2].z, static_cast<float>(s.thickness(3)));
}

TEST(WriteSlc, BoundariesAreClosedWithOrientationAsTheSolidSide) {
  const LayerStack s = stack_with_hole();
  const SlcFile f = read_slc(slc_bytes(s));
  for (std::size_t i = 0; i < f.layers.size(); ++i) {
    const SlcLayer& l = f.layers[i];
    ASSERT_EQ(l.boundaries.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const SlcBoundary& b = l.boundaries[k];
      const Path& src = s.layers[i + 1].contours[k].points;
      EXPECT_EQ(b.gaps, 0u);
      ASSERT_EQ(b.vertices.size(), src.size() + 1);
      EXPECT_EQ(b.vertices.front(), b.vertices.back());
      double area2 = 0;
      for (std::size_t v = 0; v + 1 < b.vertices.size(); ++v) {
        EXPECT_EQ(b.vertices[v][0], static_cast<float>(to_mm(src[v].x)));
        EXPECT_EQ(b.vertices[v][1], static_cast<float>(to_mm(src[v].y)));
        const double x0 = b.vertices[v][0], y0 = b.vertices[v][1];
        const double x1 = b.vertices[v + 1][0], y1 = b.vertices[v + 1][1];
        area2 += x0 * y1 - x1 * y0;
      }
      // exterior counter-clockwise (positive), interior clockwise (negative)
      EXPECT_EQ(area2 > 0, k == 0);
      EXPECT_NEAR(std::fabs(area2) / 2, k == 0 ? 200.0 : 60.0, 1e-4);
    }
  }
}

TEST(WriteSlc, DuplicateVerticesAreMergedAndDegenerateContoursDropped) {
  LayerStack s;
  Layer l;
  l.z_top = 1;
  l.contours.push_back({{to_point(0, 0), to_point(1, 0), to_point(1, 0), to_point(1, 1), to_point(0, 0)}, 1});
  l.contours.push_back({{to_point(5, 5), to_point(6, 6)}, 1});
  s.layers.push_back(l);
  const SlcFile f = read_slc(slc_bytes(s));
  ASSERT_EQ(f.layers.size(), 1u);
  ASSERT_EQ(f.layers[0].boundaries.size(), 1u);
  EXPECT_EQ(f.layers[0].boundaries[0].vertices.size(), 4u);  // 3 distinct + closing repeat
}

TEST(WriteSlc, EverySampleConvertsAndReadsBack) {
  for (const char* name : {"box_cli_ascii.cli", "VulcanFormsSamplePartB.cli",
                           "VulcanFormsSamplePartH.cli"}) {
    SCOPED_TRACE(name);
    const LayerStack s = read_cli(std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/" + name);
    const SlcFile f = read_slc(slc_bytes(s));
    std::size_t with_thickness = 0, contours = 0, boundaries = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.thickness(i) > 0) {
        ++with_thickness;
        contours += s.layers[i].contours.size();
      }
    for (const SlcLayer& l : f.layers) boundaries += l.boundaries.size();
    EXPECT_EQ(f.layers.size(), with_thickness);
    EXPECT_EQ(boundaries, contours);
    EXPECT_FLOAT_EQ(f.z_end, static_cast<float>(s.layers.back().z_top));
  }
}

TEST(WriteSlc, FileIsWrittenWholeOrNotAtAll) {
  const fs::path dir = fs::path(CLOUDRP_BINARY_DIR) / "write_slc_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_slc(stack_with_hole(), dir / "ok.slc");
  std::ifstream in(dir / "ok.slc", std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  EXPECT_EQ(read_slc(bytes).layers.size(), 3u);
  LayerStack bad = stack_with_hole();
  bad.layers[3].z_top = 0.1;
  EXPECT_THROW(write_slc(bad, dir / "bad.slc"), FormatError);
  SlcWriteOptions o;
  o.package = "two words";
  EXPECT_THROW(write_slc(stack_with_hole(), dir / "bad.slc", o), FormatError);
  EXPECT_FALSE(fs::exists(dir / "bad.slc"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace cloudrp
