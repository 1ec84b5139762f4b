// write_cli: what the writer puts in the header and geometry, and round trips through
// the reader — the samples of other writers, ASCII -> binary -> ASCII.
#include "slicer/layers/write_cli.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/format_error.h"
#include "slicer/layers/read_cli.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;
const std::string kSamples = std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/";

LayerStack read_string(const std::string& s, CliReadReport* r = nullptr) {
  return read_cli_from_memory({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()},
                              "w.cli", r);
}

// A square outer loop (CCW) with a square hole (CW), on two layers.
LayerStack square_with_hole() {
  LayerStack s;
  s.labels = {LayerLabel{1, "bracket"}, LayerLabel{2, "pin"}};
  for (double z : {0.1, 0.25}) {
    Layer l;
    l.z_top = z;
    l.contours.push_back({{to_point(0, 0), to_point(10, 0), to_point(10, 10), to_point(0, 10)}, 1});
    l.contours.push_back({{to_point(3, 3), to_point(3, 7), to_point(7, 7), to_point(7, 3)}, 2});
    s.layers.push_back(l);
  }
  return s;
}

// Distance allowed between a value and its float32 twin, nm: half an ulp (2^-24
// relative) in file units, plus the nm rounding on each side.
double f32_tol_nm(coord_t v) { return 2.0 + 1.2e-7 * std::fabs(static_cast<double>(v)); }

void expect_same_stack(const LayerStack& a, const LayerStack& b, bool exact) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("layer " + std::to_string(i));
    const Layer& la = a.layers[i];
    const Layer& lb = b.layers[i];
    if (exact)
      EXPECT_EQ(la.z_top, lb.z_top);
    else
      EXPECT_NEAR(la.z_top, lb.z_top, 1.2e-7 * std::fabs(la.z_top) + 1e-12);
    ASSERT_EQ(la.contours.size(), lb.contours.size());
    for (std::size_t k = 0; k < la.contours.size(); ++k) {
      const Path& pa = la.contours[k].points;
      const Path& pb = lb.contours[k].points;
      EXPECT_EQ(la.contours[k].part, lb.contours[k].part);
      ASSERT_EQ(pa.size(), pb.size());
      for (std::size_t j = 0; j < pa.size(); ++j) {
        if (exact) {
          ASSERT_EQ(pa[j], pb[j]);
        } else {
          ASSERT_NEAR(static_cast<double>(pa[j].x), static_cast<double>(pb[j].x), f32_tol_nm(pa[j].x));
          ASSERT_NEAR(static_cast<double>(pa[j].y), static_cast<double>(pb[j].y), f32_tol_nm(pa[j].y));
        }
      }
    }
    EXPECT_EQ(la.open_polylines.size(), lb.open_polylines.size());
    EXPECT_EQ(la.hatches.size(), lb.hatches.size());
  }
}

TEST(WriteCli, HeaderCarriesUnitsLabelsDateDimensionAndLayerCount) {
  CliWriteOptions o;
  o.units = 0.001;
  o.date = "240513";
  const std::string text = write_cli_to_string(square_with_hole(), o);
  EXPECT_EQ(text.rfind("$$HEADERSTART\n$$ASCII\n$$UNITS/0.001\n$$VERSION/200\n", 0), 0u) << text;
  EXPECT_NE(text.find("\n$$LABEL/1,bracket\n$$LABEL/2,pin\n"), std::string::npos);
  EXPECT_NE(text.find("\n$$DATE/240513\n"), std::string::npos);
  EXPECT_NE(text.find("\n$$DIMENSION/0.000000,0.000000,0.000000,10.000000,10.000000,0.250000\n"),
            std::string::npos);
  EXPECT_NE(text.find("\n$$LAYERS/2\n$$HEADEREND\n$$GEOMETRYSTART\n$$LAYER/100\n"),
            std::string::npos);
  EXPECT_NE(text.find("\n$$LAYER/250\n"), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 14), "$$GEOMETRYEND\n");
}

TEST(WriteCli, DirectionFollowsOrientationAndClosedLoopsRepeatTheirFirstPoint) {
  CliWriteOptions o;
  o.units = 1.0;
  o.date = "010124";
  const std::string text = write_cli_to_string(square_with_hole(), o);
  EXPECT_NE(text.find("$$POLYLINE/1,1,5,0,0,10,0,10,10,0,10,0,0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("$$POLYLINE/2,0,5,3,3,3,7,7,7,7,3,3,3\n"), std::string::npos) << text;
}

TEST(WriteCli, DefaultDateIsTodayAsSixDigits) {
  const std::string text = write_cli_to_string(square_with_hole());
  const auto at = text.find("$$DATE/");
  ASSERT_NE(at, std::string::npos);
  const std::string date = text.substr(at + 7, 7);
  EXPECT_EQ(date.size(), 7u);
  EXPECT_EQ(date[6], '\n');
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(date[i])));
}

TEST(WriteCli, AsciiNumbersReadBackToTheSameFloat32) {
  // Awkward values: nm-precision coordinates in mm units, tiny and large magnitudes.
  LayerStack s;
  Layer l;
  l.z_top = 0.123456789;
  l.open_polylines.push_back({{to_point(0.000049, 123.456789), to_point(-987.654321, 0.1),
                               to_point(1e-6, -3e-6), to_point(99999.999999, 0.3333333)}, 1});
  s.layers.push_back(l);
  for (double units : {1.0, 0.001, 0.005, 1e-6}) {
    SCOPED_TRACE(units);
    CliWriteOptions o;
    o.units = units;
    o.date = "010124";
    const std::string text = write_cli_to_string(s, o);
    // Parse every number after the polyline header as float32 and compare with what the
    // binary writer stores for the same value.
    const auto at = text.find("$$POLYLINE/1,2,4,");
    ASSERT_NE(at, std::string::npos);
    std::string rest = text.substr(at + 17, text.find('\n', at) - at - 17);
    EXPECT_EQ(rest.find_first_of("eE"), std::string::npos) << rest;  // no exponents
    std::vector<float> printed;
    std::stringstream ss(rest);
    for (std::string tok; std::getline(ss, tok, ',');) {
      float f = 0;
      auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), f);
      ASSERT_EQ(ec, std::errc()) << tok;
      ASSERT_EQ(end, tok.data() + tok.size()) << tok;
      printed.push_back(f);
    }
    ASSERT_EQ(printed.size(), 8u);
    for (std::size_t j = 0; j < 4; ++j) {
      const Point2 p = l.open_polylines[0].points[j];
      EXPECT_EQ(printed[2 * j], static_cast<float>(to_mm(p.x) / units));
      EXPECT_EQ(printed[2 * j + 1], static_cast<float>(to_mm(p.y) / units));
    }
  }
}

TEST(WriteCli, SamplesRoundTripThroughBothForms) {
  for (const char* name : {"box_cli_ascii.cli", "box_cli_bin.cli", "VulcanFormsSamplePartB.cli",
                           "VulcanFormsSamplePartD.cli", "VulcanFormsSamplePartE.cli",
                           "VulcanFormsSamplePartH.cli"}) {
    SCOPED_TRACE(name);
    CliReadReport r;
    const LayerStack original = read_cli(kSamples + name, &r);
    for (bool binary : {false, true}) {
      CliWriteOptions o;
      o.binary = binary;
      o.units = r.units;
      o.date = "010124";
      CliReadReport back_report;
      const LayerStack back = read_string(write_cli_to_string(original, o), &back_report);
      EXPECT_EQ(back_report.binary, binary);
      EXPECT_EQ(back_report.warning_count, 0u);
      EXPECT_EQ(back_report.vertices, r.vertices);
      expect_same_stack(original, back, binary);  // binary in the source units is exact
      EXPECT_EQ(back.labels.size(), original.labels.size());
    }
  }
}

TEST(WriteCli, ForeignAsciiConvertsToBinaryAndBackUnchanged) {
  // nTopology's ASCII box -> our binary -> our ASCII, in the source's units.
  CliReadReport r;
  const LayerStack s1 = read_cli(kSamples + "box_cli_ascii.cli", &r);
  const fs::path dir = fs::path(CLOUDRP_BINARY_DIR) / "write_cli_test";
  fs::create_directories(dir);
  CliWriteOptions o;
  o.units = r.units;
  o.date = "190221";
  o.binary = true;
  write_cli(s1, dir / "box.bin.cli", o);
  CliReadReport rb;
  const LayerStack s2 = read_cli(dir / "box.bin.cli", &rb);
  EXPECT_TRUE(rb.binary);
  o.binary = false;
  write_cli(s2, dir / "box.ascii.cli", o);
  CliReadReport ra;
  const LayerStack s3 = read_cli(dir / "box.ascii.cli", &ra);
  EXPECT_FALSE(ra.binary);
  EXPECT_EQ(s3.size(), 101u);
  expect_same_stack(s1, s2, true);  // integers in um: exact in float32
  expect_same_stack(s2, s3, true);
  EXPECT_EQ(s3.labels.at(0).name, "box_cli_ascii");
  // The geometry lines are the source's, number for number.
  std::ifstream a(kSamples + "box_cli_ascii.cli"), b(dir / "box.ascii.cli");
  auto geometry = [](std::istream& in) {
    std::string all, line;
    bool on = false;
    while (std::getline(in, line)) {
      if (line == "$$GEOMETRYSTART") on = true;
      if (on) all += line + "\n";
    }
    return all;
  };
  EXPECT_EQ(geometry(a), geometry(b));
}

TEST(WriteCli, OpenPolylinesAndHatchesRoundTrip) {
  LayerStack s;
  Layer l;
  l.z_top = 0.2;
  l.open_polylines.push_back({{to_point(0, 0), to_point(1, 1), to_point(2, 0)}, 3});
  l.hatches.push_back({{to_point(0, 0), to_point(5, 0), to_point(0, 1), to_point(5, 1)}, 3});
  s.layers.push_back(l);
  for (bool binary : {false, true}) {
    CliWriteOptions o;
    o.binary = binary;
    o.date = "010124";
    const LayerStack b = read_string(write_cli_to_string(s, o));
    ASSERT_EQ(b.size(), 1u);
    ASSERT_EQ(b.layers[0].open_polylines.size(), 1u);
    EXPECT_EQ(b.layers[0].open_polylines[0].points, l.open_polylines[0].points);
    EXPECT_EQ(b.layers[0].open_polylines[0].part, 3);
    ASSERT_EQ(b.layers[0].hatches.size(), 1u);
    EXPECT_EQ(b.layers[0].hatches[0].ends, l.hatches[0].ends);
    EXPECT_TRUE(b.layers[0].contours.empty());
  }
}

TEST(WriteCli, EmptyStackAndPlatformLayerKeepTheirLayerCount) {
  LayerStack s;
  s.labels.clear();
  CliWriteOptions o;
  o.date = "010124";
  o.label = "nothing";
  const std::string text = write_cli_to_string(s, o);
  EXPECT_NE(text.find("$$LABEL/1,nothing\n"), std::string::npos);
  EXPECT_EQ(read_string(text).size(), 0u);
  s.layers.push_back(Layer{});  // z = 0, no contours
  s.layers.push_back(square_with_hole().layers[0]);
  o.binary = true;
  const LayerStack back = read_string(write_cli_to_string(s, o));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back.layers[0].z_top, 0.0);
  EXPECT_TRUE(back.layers[0].contours.empty());
}

TEST(WriteCli, RefusesWhatCliCannotHoldAndLeavesNoFile) {
  const fs::path dir = fs::path(CLOUDRP_BINARY_DIR) / "write_cli_test_refuse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  LayerStack s = square_with_hole();
  std::swap(s.layers[0].z_top, s.layers[1].z_top);  // descending
  try {
    write_cli(s, dir / "bad.cli");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.cli: layer 1 is below"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));  // neither the file nor a temporary
  CliWriteOptions o;
  o.units = 0;
  EXPECT_THROW(write_cli(square_with_hole(), dir / "u.cli", o), FormatError);
  o.units = 1e-40;  // 10 mm / 1e-40 overflows float32
  EXPECT_THROW(write_cli(square_with_hole(), dir / "u.cli", o), FormatError);
  o.units = 1;
  o.date = "2024-05-13";
  EXPECT_THROW(write_cli(square_with_hole(), dir / "u.cli", o), FormatError);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(WriteCli, LabelsCannotBreakTheHeader) {
  LayerStack s = square_with_hole();
  s.labels = {LayerLabel{1, "evil\n$$HEADEREND//x"}};
  CliWriteOptions o;
  o.date = "010124";
  const LayerStack back = read_string(write_cli_to_string(s, o));
  ASSERT_EQ(back.labels.size(), 1u);
  EXPECT_EQ(back.labels[0].name, "evil $_HEADEREND/_x");
  EXPECT_EQ(back.size(), 2u);
}

}  // namespace
}  // namespace cloudrp
