// read_cli: the samples of two commercial writers, the tolerance the reader promises, and
// every kind of malformed input ending in a one-line FormatError that says where.
#include "slicer/layers/read_cli.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/format_error.h"

namespace cloudrp {
namespace {

const std::string kSamples = std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/";

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

LayerStack read_text(const std::string& s, CliReadReport* r = nullptr) {
  return read_cli_from_memory(bytes_of(s), "t.cli", r);
}

// The message of the FormatError that reading `s` throws; fails if it throws anything
// else or nothing.
std::string error_of(const std::string& s) {
  try {
    read_text(s);
  } catch (const FormatError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_EQ(m.rfind("t.cli: ", 0), 0u) << m;
    return m;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a FormatError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error for input of " << s.size() << " bytes";
  return "";
}

// Little-endian binary geometry builder.
struct Bin {
  std::string s;
  Bin& u16(std::uint16_t v) {
    s += static_cast<char>(v & 0xff);
    s += static_cast<char>(v >> 8);
    return *this;
  }
  Bin& i32(std::int32_t v) {
    std::uint32_t u = static_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) s += static_cast<char>((u >> (8 * i)) & 0xff);
    return *this;
  }
  Bin& f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return i32(static_cast<std::int32_t>(u));
  }
};

const std::string kBinHeader =
    "$$HEADERSTART\n$$BINARY\n$$UNITS/0.01\n$$VERSION/200\n$$LAYERS/1\n$$HEADEREND";

std::string square_polyline_long(float lo, float hi, int dir) {
  Bin b;
  b.u16(130).i32(1).i32(dir).i32(5);
  const float pts[] = {lo, lo, hi, lo, hi, hi, lo, hi, lo, lo};
  for (float f : pts) b.f32(f);
  return b.s;
}

struct SampleFacts {
  const char* file;
  bool binary;
  double units;
  std::size_t layers, contours, vertices;
  double z_top_last;
};

// Counts checked against an independent byte-level scan of each file.
const SampleFacts kFacts[] = {
    {"box_cli_ascii.cli", false, 0.001, 101, 101, 404, 5.0},
    {"box_cli_bin.cli", true, 1.0, 101, 101, 404, 5.0},
    {"VulcanFormsSamplePartB.cli", true, 0.005, 201, 320, 1523, 10.0},
    {"VulcanFormsSamplePartD.cli", true, 1.0, 100, 100, 600, 4.95},
    {"VulcanFormsSamplePartE.cli", true, 0.005, 100, 100, 600, 4.95},
    {"VulcanFormsSamplePartH.cli", true, 0.005, 100, 200, 10011, 4.95},
};

TEST(ReadCli, EverySampleReadsCleanlyWithItsLayerAndVertexCounts) {
  for (const SampleFacts& f : kFacts) {
    SCOPED_TRACE(f.file);
    CliReadReport r;
    const LayerStack s = read_cli(kSamples + f.file, &r);
    EXPECT_EQ(r.binary, f.binary);
    EXPECT_DOUBLE_EQ(r.units, f.units);
    EXPECT_EQ(r.version, 200);
    EXPECT_EQ(s.size(), f.layers);
    EXPECT_EQ(r.layers, f.layers);
    EXPECT_EQ(r.contours, f.contours);
    EXPECT_EQ(r.vertices, f.vertices);
    EXPECT_EQ(r.warning_count, 0u) << (r.warnings.empty() ? "" : r.warnings.front());
    ASSERT_TRUE(r.declared_layers.has_value());
    EXPECT_EQ(static_cast<std::size_t>(*r.declared_layers), f.layers);
    EXPECT_DOUBLE_EQ(s.z_platform, 0.0);
    EXPECT_DOUBLE_EQ(s.layers.front().z_top, 0.0);  // every sample starts at the platform
    EXPECT_NEAR(s.layers.back().z_top, f.z_top_last, 1e-6);
    std::size_t contours = 0, vertices = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i > 0) {
        EXPECT_GE(s.layers[i].z_top, s.layers[i - 1].z_top);
      }
      contours += s.layers[i].contours.size();
      for (const Contour& c : s.layers[i].contours) {
        vertices += c.points.size();
        EXPECT_NE(c.points.front(), c.points.back()) << "closing repeat not dropped";
      }
    }
    EXPECT_EQ(contours, f.contours);
    EXPECT_EQ(vertices, f.vertices);
    ASSERT_FALSE(s.labels.empty());
    EXPECT_EQ(s.labels.front().part, 1);
  }
}

TEST(ReadCli, VulcanFormsPlatformLayerWithoutContoursIsKept) {
  const LayerStack s = read_cli(kSamples + "VulcanFormsSamplePartB.cli");
  ASSERT_GE(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.layers[0].z_top, 0.0);
  EXPECT_TRUE(s.layers[0].contours.empty());
  EXPECT_DOUBLE_EQ(s.thickness(0), 0.0);
  EXPECT_NEAR(s.layers[1].z_top, 10 * 0.005, 1e-12);
}

TEST(ReadCli, BoxSampleCoordinatesAreScaledByUnits) {
  const LayerStack s = read_cli(kSamples + "box_cli_ascii.cli");
  const Path& p = s.layers[1].contours[0].points;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], to_point(5, 5));
  EXPECT_EQ(p[2], to_point(15, 15));
  EXPECT_FALSE(is_hole(p));
  EXPECT_NEAR(s.layers[1].z_top, 0.05, 1e-12);
}

TEST(ReadCli, SampleWithHolesKeepsThemClockwise) {
  const LayerStack s = read_cli(kSamples + "VulcanFormsSamplePartH.cli");
  for (const Layer& l : s.layers) {
    ASSERT_EQ(l.contours.size(), 2u);
    EXPECT_NE(is_hole(l.contours[0].points), is_hole(l.contours[1].points));
  }
}

TEST(ReadCli, ToleratesWhatOtherWritersProduce) {
  const std::string text =
      "\xEF\xBB\xBF// exported by someone //\r\n"
      "  // a second comment without its end\r\n"
      "$$headerstart\r\n"
      "$$ascii // inline comment //\r\n"
      "$$Units/00000000.010000\r\n"
      "$$LABEL/7,left part\r\n"
      "$$label/8,right part\r\n"
      "$$LAYERS/000005\r\n"  // wrong on purpose: 2 layers follow
      "$$HEADEREND\r\n"
      "$$GEOMETRYSTART\r\n"
      "$$LAYER/.5\r\n"
      "$$POLYLINE/7,1,5,0,0,100,0,\r\n   100,100 0,100\r\n 0,0\r\n"  // wrapped, blanks
      "// comment between commands //\r\n"
      "$$layer/+10.0\r\n"
      "$$POLYLINE/8,2,3,1,1,2,2,3,1\r\n"
      "$$HATCHES/8,2,0,0,10,0,0,5,10,5\r\n"
      "$$POWER/100\r\n"  // a CLI+ extension: skipped with a warning
      "$$GEOMETRYEND\r\n";
  CliReadReport r;
  const LayerStack s = read_text(text, &r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FALSE(r.binary);
  EXPECT_DOUBLE_EQ(r.units, 0.01);
  EXPECT_NEAR(s.layers[0].z_top, 0.005, 1e-15);
  EXPECT_NEAR(s.layers[1].z_top, 0.1, 1e-15);
  ASSERT_EQ(s.layers[0].contours.size(), 1u);
  const Contour& c = s.layers[0].contours[0];
  EXPECT_EQ(c.part, 7);
  EXPECT_EQ(c.points, (Path{to_point(0, 0), to_point(1, 0), to_point(1, 1), to_point(0, 1)}));
  ASSERT_EQ(s.layers[1].open_polylines.size(), 1u);
  EXPECT_EQ(s.layers[1].open_polylines[0].points.size(), 3u);  // open: nothing dropped
  EXPECT_EQ(s.layers[1].open_polylines[0].part, 8);
  ASSERT_EQ(s.layers[1].hatches.size(), 1u);
  EXPECT_EQ(s.layers[1].hatches[0].ends,
            (std::vector<Point2>{to_point(0, 0), to_point(0.1, 0), to_point(0, 0.05),
                                 to_point(0.1, 0.05)}));
  ASSERT_EQ(s.labels.size(), 2u);
  EXPECT_EQ(s.labels[0].part, 7);
  EXPECT_EQ(s.labels[0].name, "left part");
  EXPECT_EQ(s.labels[1].name, "right part");
  EXPECT_EQ(r.hatch_segments, 2u);
  EXPECT_EQ(r.open_polylines, 1u);
  // Two warnings: the unknown $$POWER and the $$LAYERS count that does not match.
  EXPECT_EQ(r.warning_count, 2u);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("$$POWER"), std::string::npos);
  EXPECT_EQ(r.warnings[0].rfind("line 19: ", 0), 0u) << r.warnings[0];
  EXPECT_NE(r.warnings[1].find("$$LAYERS says 5"), std::string::npos);
}

TEST(ReadCli, DirectionContradictingOrientationIsWarnedAndKeptAsWritten) {
  const std::string text =
      "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$HEADEREND\n$$GEOMETRYSTART\n$$LAYER/1\n"
      "$$POLYLINE/1,1,5,0,0,0,1,1,1,1,0,0,0\n"  // declared outer, runs clockwise
      "$$GEOMETRYEND\n";
  CliReadReport r;
  const LayerStack s = read_text(text, &r);
  ASSERT_EQ(s.layers[0].contours.size(), 1u);
  const Path& p = s.layers[0].contours[0].points;
  EXPECT_EQ(p, (Path{to_point(0, 0), to_point(0, 1), to_point(1, 1), to_point(1, 0)}));
  EXPECT_TRUE(is_hole(p));  // orientation wins
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("counter-clockwise"), std::string::npos);
  EXPECT_EQ(r.warnings[0].rfind("line 7: ", 0), 0u) << r.warnings[0];
}

TEST(ReadCli, ShortFormBinaryIsScaledByUnits) {
  Bin b;
  b.u16(128).u16(0);                          // platform layer, no contours
  b.u16(128).u16(20);                         // z = 20 units = 0.2 mm
  b.u16(129).u16(3).u16(0).u16(5);            // a clockwise square, part 3
  for (std::uint16_t v : {0, 0, 0, 100, 100, 100, 100, 0, 0, 0}) b.u16(v);
  b.u16(131).u16(3).u16(1).u16(0).u16(50).u16(100).u16(50);
  CliReadReport r;
  const LayerStack s = read_text(kBinHeader + b.s, &r);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(r.binary);
  EXPECT_DOUBLE_EQ(s.layers[0].z_top, 0.0);
  EXPECT_NEAR(s.layers[1].z_top, 0.2, 1e-15);
  ASSERT_EQ(s.layers[1].contours.size(), 1u);
  EXPECT_EQ(s.layers[1].contours[0].part, 3);
  EXPECT_EQ(s.layers[1].contours[0].points,
            (Path{to_point(0, 0), to_point(0, 1), to_point(1, 1), to_point(1, 0)}));
  EXPECT_TRUE(is_hole(s.layers[1].contours[0].points));
  ASSERT_EQ(s.layers[1].hatches.size(), 1u);
  EXPECT_EQ(s.layers[1].hatches[0].ends, (std::vector<Point2>{to_point(0, 0.5), to_point(1, 0.5)}));
  // $$LAYERS/1 does not match the two layers: recorded, not trusted.
  EXPECT_EQ(r.warning_count, 1u);
}

TEST(ReadCli, LongFormBinaryAfterANewlineAndWithAlign) {
  Bin b;
  b.u16(127).f32(5.0f);
  const std::string body = b.s + square_polyline_long(0, 100, 1);
  const LayerStack s1 = read_text(kBinHeader + "\r\n" + body);
  ASSERT_EQ(s1.size(), 1u);
  EXPECT_NEAR(s1.layers[0].z_top, 0.05, 1e-12);
  ASSERT_EQ(s1.layers[0].contours.size(), 1u);
  EXPECT_EQ(s1.layers[0].contours[0].points.size(), 4u);

  // $$ALIGN: each command word is padded to 32 bits.
  Bin a;
  a.u16(127).u16(0).f32(5.0f).u16(130).u16(0).i32(1).i32(1).i32(4);
  for (float f : {0.f, 0.f, 100.f, 0.f, 100.f, 100.f, 0.f, 100.f}) a.f32(f);
  const std::string aligned =
      "$$HEADERSTART\n$$BINARY\n$$ALIGN\n$$UNITS/0.01\n$$HEADEREND" + a.s;
  CliReadReport r;
  const LayerStack s2 = read_text(aligned, &r);
  EXPECT_TRUE(r.aligned);
  ASSERT_EQ(s2.size(), 1u);
  ASSERT_EQ(s2.layers[0].contours.size(), 1u);
  EXPECT_EQ(s2.layers[0].contours[0].points, s1.layers[0].contours[0].points);
}

TEST(ReadCli, FormatIsDetectedWhenTheHeaderDoesNotSay) {
  CliReadReport r;
  const LayerStack s = read_text(
      "$$HEADERSTART\n$$UNITS/1\n$$HEADEREND\n$$GEOMETRYSTART\n$$LAYER/2\n$$GEOMETRYEND\n", &r);
  EXPECT_FALSE(r.binary);
  EXPECT_EQ(s.size(), 1u);
  EXPECT_EQ(r.warning_count, 1u);
}

TEST(ReadCli, UserDataWithDollarsInsideIsSkippedByItsLength) {
  const std::string text =
      "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$USERDATA/acme,6,$$x$$y\n$$HEADEREND\n"
      "$$GEOMETRYSTART\n$$LAYER/1\n$$GEOMETRYEND\n";
  CliReadReport r;
  EXPECT_EQ(read_text(text, &r).size(), 1u);
  EXPECT_EQ(r.warning_count, 0u);
}

// ---- malformed input ---------------------------------------------------------------

TEST(ReadCliMalformed, EmptyAndCommentOnlyFiles) {
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("// only a comment //\n  \n").find("no $$HEADERSTART"), std::string::npos);
}

TEST(ReadCliMalformed, Garbage) {
  EXPECT_NE(error_of("solid cube\nfacet normal 0 0 1\n").find("line 1: not a CLI file"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("\x00\x01\x7f\x82\xff", 5)).find("not a CLI file"),
            std::string::npos);
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\nrubbish\n").find("line 3: unexpected text"),
            std::string::npos);
}

TEST(ReadCliMalformed, MissingHeaderEnd) {
  // ASCII: the geometry begins inside the header.
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$GEOMETRYSTART\n$$LAYER/1\n"
                     "$$GEOMETRYEND\n")
                .find("line 4: missing $$HEADEREND"),
            std::string::npos);
  // Binary: binary bytes where the header should go on.
  Bin b;
  b.u16(127).f32(1.0f);
  EXPECT_NE(error_of("$$HEADERSTART\n$$BINARY\n$$UNITS/1\n" + b.s).find("missing $$HEADEREND"),
            std::string::npos);
  // Nothing after the header lines at all.
  EXPECT_NE(error_of("$$HEADERSTART\n$$BINARY\n$$UNITS/1\n").find("line 1: no $$HEADEREND"),
            std::string::npos);
}

TEST(ReadCliMalformed, MissingOrBadUnits) {
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\n$$HEADEREND\n").find("no $$UNITS"),
            std::string::npos);
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\n$$UNITS/-1\n$$HEADEREND\n").find("positive"),
            std::string::npos);
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\n$$UNITS/mm\n$$HEADEREND\n")
                .find("line 3: $$UNITS: 'mm' is not a number"),
            std::string::npos);
}

const std::string kAsciiHead = "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$HEADEREND\n$$GEOMETRYSTART\n";

TEST(ReadCliMalformed, NonNumericAsciiFieldNamesItsLine) {
  const std::string m =
      error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,1,3,0,0,\n1,x1,\n0,0\n$$GEOMETRYEND\n");
  EXPECT_NE(m.find("line 8: $$POLYLINE y: 'x1' is not a number"), std::string::npos) << m;
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,1,,0,0\n$$GEOMETRYEND\n")
                .find("line 7: $$POLYLINE: empty field"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/one\n$$GEOMETRYEND\n").find("line 6: $$LAYER z"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,1.5,0\n$$GEOMETRYEND\n")
                .find("not an integer"),
            std::string::npos);
}

TEST(ReadCliMalformed, AsciiCountsThatDoNotMatchTheValues) {
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,1,4000000000,0,0,1,1\n$$GEOMETRYEND\n")
                .find("line 7: $$POLYLINE claims 4000000000 points, 4 coordinates follow"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$HATCHES/1,2,0,0,1,1\n$$GEOMETRYEND\n")
                .find("$$HATCHES claims 2"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,3,2,0,0,1,1\n$$GEOMETRYEND\n")
                .find("direction 3"),
            std::string::npos);
}

TEST(ReadCliMalformed, NanAndInfinityCoordinates) {
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,2,2,0,nan,1,1\n$$GEOMETRYEND\n")
                .find("line 7: $$POLYLINE y: 'nan' is not finite"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1e999\n$$GEOMETRYEND\n").find("not finite"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,2,2,0,0,1,2e6\n$$GEOMETRYEND\n")
                .find("out of range"),
            std::string::npos);
  Bin b;
  b.u16(127).f32(1.0f).u16(130).i32(1).i32(2).i32(2).f32(0).f32(0);
  b.f32(std::numeric_limits<float>::quiet_NaN()).f32(1);
  const std::size_t nan_at = kBinHeader.size() + 6 + 14 + 8;
  EXPECT_NE(error_of(kBinHeader + b.s).find("byte " + std::to_string(nan_at) + ": coordinate nan"),
            std::string::npos);
  Bin z;
  z.u16(127).f32(std::numeric_limits<float>::infinity());
  EXPECT_NE(error_of(kBinHeader + z.s).find("byte " + std::to_string(kBinHeader.size()) +
                                            ": layer 0: z is not finite"),
            std::string::npos);
}

TEST(ReadCliMalformed, DescendingLayersNameTheLayerAndWhere) {
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$LAYER/2\n$$LAYER/1.5\n$$GEOMETRYEND\n")
                .find("line 8: layer 2 at z 1.5 mm is below layer 1 at z 2 mm"),
            std::string::npos);
  Bin b;
  b.u16(127).f32(20).u16(127).f32(10);
  EXPECT_NE(error_of(kBinHeader + b.s)
                .find("byte " + std::to_string(kBinHeader.size() + 6) + ": layer 1 at z 0.1 mm"),
            std::string::npos);
}

TEST(ReadCliMalformed, TruncatedBinaryCommands) {
  Bin b;
  b.u16(127).f32(1);
  const std::size_t at = kBinHeader.size() + 6;
  // one byte of a command word
  EXPECT_NE(error_of(kBinHeader + b.s + "\x82").find("byte " + std::to_string(at) +
                                                     ": truncated command"),
            std::string::npos);
  // a layer command without its z
  EXPECT_NE(error_of(kBinHeader + b.s + std::string("\x7f\x00\x01", 3)).find("truncated layer command"),
            std::string::npos);
  // a polyline whose points stop half-way
  const std::string poly = square_polyline_long(0, 1, 1);
  EXPECT_NE(error_of(kBinHeader + b.s + poly.substr(0, poly.size() - 3))
                .find("byte " + std::to_string(at) + ": polyline point claims 5 (40 bytes), only 37"),
            std::string::npos);
  // a polyline header cut short
  EXPECT_NE(error_of(kBinHeader + b.s + poly.substr(0, 9)).find("truncated polyline command"),
            std::string::npos);
}

TEST(ReadCliMalformed, CountsLargerThanTheRemainingBytesAreNotAllocated) {
  Bin b;
  b.u16(127).f32(1).u16(130).i32(1).i32(1).i32(2'000'000'000).f32(0).f32(0);
  EXPECT_NE(error_of(kBinHeader + b.s).find("claims 2000000000 (16000000000 bytes), only 8"),
            std::string::npos);
  Bin h;
  h.u16(127).f32(1).u16(132).i32(1).i32(2'147'483'647);
  EXPECT_NE(error_of(kBinHeader + h.s).find("hatch claims 2147483647"), std::string::npos);
  Bin n;
  n.u16(127).f32(1).u16(130).i32(1).i32(1).i32(-5);
  EXPECT_NE(error_of(kBinHeader + n.s).find("is negative"), std::string::npos);
  Bin s;
  s.u16(128).u16(1).u16(129).u16(1).u16(1).u16(65535).u16(0);
  EXPECT_NE(error_of(kBinHeader + s.s).find("claims 65535"), std::string::npos);
}

TEST(ReadCliMalformed, UnknownCommandCodeAndGeometryBeforeALayer) {
  Bin b;
  b.u16(127).f32(1).u16(200);
  EXPECT_NE(error_of(kBinHeader + b.s)
                .find("byte " + std::to_string(kBinHeader.size() + 6) + ": unknown binary command 200"),
            std::string::npos);
  EXPECT_NE(error_of(kBinHeader + square_polyline_long(0, 1, 1)).find("polyline before the first layer"),
            std::string::npos);
  EXPECT_NE(error_of(kAsciiHead + "$$HATCHES/1,0\n$$GEOMETRYEND\n").find("line 6: hatches before"),
            std::string::npos);
}

TEST(ReadCliMalformed, TruncatedAsciiGeometry) {
  EXPECT_NE(error_of(kAsciiHead + "$$LAYER/1\n$$POLYLINE/1,2,2,0,0,1,1\n").find("no $$GEOMETRYEND"),
            std::string::npos);
  EXPECT_NE(error_of("$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$HEADEREND\n").find("no $$GEOMETRYSTART"),
            std::string::npos);
}

TEST(ReadCliMalformed, MissingFileIsAFormatErrorNamingIt) {
  try {
    read_cli("/nonexistent/dir/part.cli");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/part.cli: cannot open"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace cloudrp
