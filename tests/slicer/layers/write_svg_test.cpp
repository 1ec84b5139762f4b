// write_svg: the drawings are well-formed, in mm with y up, outer loops and holes apart,
// dots decimated to the cap, and the contact sheet shows an even spread of labelled layers.
#include "slicer/layers/write_svg.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slicer/layers/read_cli.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

// Tags open and close in order (no XML library here: a stack of names is enough).
bool well_formed(const std::string& s) {
  std::vector<std::string> stack;
  for (std::size_t at = s.find('<'); at != std::string::npos; at = s.find('<', at + 1)) {
    const std::size_t end = s.find('>', at);
    if (end == std::string::npos) return false;
    if (s[at + 1] == '?') continue;
    const bool closing = s[at + 1] == '/';
    const bool empty = s[end - 1] == '/';
    std::size_t n = at + (closing ? 2 : 1), e = n;
    while (e < end && std::isalnum(static_cast<unsigned char>(s[e]))) ++e;
    const std::string name = s.substr(n, e - n);
    if (name.empty()) return false;
    if (closing) {
      if (stack.empty() || stack.back() != name) return false;
      stack.pop_back();
    } else if (!empty) {
      stack.push_back(name);
    }
  }
  return stack.empty();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

std::string attr_of(const std::string& s, const std::string& cls, const std::string& attr) {
  const auto at = s.find("class=\"" + cls + "\"");
  if (at == std::string::npos) return "";
  const auto a = s.find(attr + "=\"", at);
  const auto b = s.find('"', a + attr.size() + 2);
  return s.substr(a + attr.size() + 2, b - a - attr.size() - 2);
}

LayerStack frame_stack(std::size_t layers) {
  LayerStack s;
  for (std::size_t i = 0; i < layers; ++i) {
    Layer l;
    l.z_top = 0.1 * static_cast<double>(i + 1);
    l.contours.push_back({{to_point(0, 0), to_point(20, 0), to_point(20, 10), to_point(0, 10)}, 1});
    l.contours.push_back({{to_point(5, 2), to_point(5, 8), to_point(15, 8), to_point(15, 2)}, 1});
    s.layers.push_back(l);
  }
  return s;
}

TEST(LayerSvg, MillimetreViewBoxWithYUp) {
  const std::string svg = layer_svg(frame_stack(3), 1);
  EXPECT_TRUE(well_formed(svg)) << svg;
  // box 0..20 x 0..10 with the 1 mm margin; y flipped: the top edge is -(10 + 1)
  EXPECT_NE(svg.find("width=\"22mm\" height=\"12mm\" viewBox=\"-1 -11 22 12\""), std::string::npos) << svg;
  EXPECT_EQ(attr_of(svg, "outer", "d"), "M0 0L20 0L20 -10L0 -10Z");
  EXPECT_EQ(attr_of(svg, "hole", "d"), "M5 -2L5 -8L15 -8L15 -2Z");
  EXPECT_NE(svg.find("<title>layer 1: z 0.2 mm, thickness 0.1 mm</title>"), std::string::npos);
}

TEST(LayerSvg, EvenOddFillAndDistinctColoursForOuterAndHoles) {
  SvgOptions o;
  o.outer_stroke = "#0000aa";
  o.hole_stroke = "#aa0000";
  const std::string svg = layer_svg(frame_stack(1), 0, o);
  EXPECT_EQ(attr_of(svg, "solid", "fill-rule"), "evenodd");
  EXPECT_EQ(attr_of(svg, "solid", "d"), "M0 0L20 0L20 -10L0 -10ZM5 -2L5 -8L15 -8L15 -2Z");
  EXPECT_EQ(attr_of(svg, "outer", "stroke"), "#0000aa");
  EXPECT_EQ(attr_of(svg, "hole", "stroke"), "#aa0000");
}

TEST(LayerSvg, CloudPointsAreDotsDecimatedToTheCap) {
  LayerStack s = frame_stack(2);
  SvgOptions o;
  o.points.resize(2);
  for (int k = 0; k < 50'000; ++k) o.points[0].push_back({k % 20, (k / 20) % 10});
  o.points[1] = {{1.5, 2.5}, {30, 40}};  // this one widens the box
  const std::string a = layer_svg(s, 0, o);
  EXPECT_TRUE(well_formed(a));
  const std::size_t dots = count(attr_of(a, "points", "d"), "h0");
  EXPECT_LE(dots, 20'000u);
  EXPECT_GE(dots, 16'000u);  // decimated evenly, not truncated to a handful
  const std::string b = layer_svg(s, 1, o);
  EXPECT_EQ(attr_of(b, "points", "d"), "M1.5 -2.5h0M30 -40h0");
  EXPECT_NE(b.find("viewBox=\"-1 -41 32 42\""), std::string::npos);  // all layers share it
  EXPECT_NE(a.find("viewBox=\"-1 -41 32 42\""), std::string::npos);
  o.points.resize(1);
  EXPECT_THROW(layer_svg(s, 0, o), std::invalid_argument);
  EXPECT_THROW(layer_svg(s, 5), std::invalid_argument);
}

TEST(ContactSheet, EvenlySpacedSubsetIncludesFirstAndLast) {
  EXPECT_EQ(contact_sheet_layers(5, 64), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  const auto idx = contact_sheet_layers(1000, 64);
  ASSERT_EQ(idx.size(), 64u);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), 999u);
  for (std::size_t k = 1; k < idx.size(); ++k) {
    const std::size_t gap = idx[k] - idx[k - 1];
    EXPECT_TRUE(gap == 15 || gap == 16) << gap;  // 999 / 63 = 15.86
  }
  EXPECT_TRUE(contact_sheet_layers(0, 64).empty());
}

TEST(ContactSheet, ShowsAtMost64LabelledLayers) {
  const LayerStack s = frame_stack(100);
  const std::string svg = contact_sheet_svg(s);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_EQ(count(svg, "<g class=\"layer\""), 64u);
  EXPECT_NE(svg.find(">#0  z 0.100  t 0.100</text>"), std::string::npos);
  EXPECT_NE(svg.find(">#99  z 10.000  t 0.100</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"hole\""), 64u);
  const std::string small = contact_sheet_svg(frame_stack(3));
  EXPECT_EQ(count(small, "<g class=\"layer\""), 3u);
}

TEST(WriteLayerSvgs, OneFilePerLayerAndTheSheet) {
  const fs::path dir = fs::path(CLOUDRP_BINARY_DIR) / "write_svg_test";
  fs::remove_all(dir);
  const LayerStack s = read_cli(std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/VulcanFormsSamplePartH.cli");
  EXPECT_EQ(write_layer_svgs(s, dir), s.size() + 1);
  EXPECT_TRUE(fs::exists(dir / "layer-0000.svg"));
  EXPECT_TRUE(fs::exists(dir / "layer-0099.svg"));
  std::ifstream in(dir / "contact-sheet.svg");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(well_formed(text.str()));
  EXPECT_EQ(count(text.str(), "<g class=\"layer\""), 64u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
            static_cast<long>(s.size() + 1));
}

}  // namespace
}  // namespace cloudrp
