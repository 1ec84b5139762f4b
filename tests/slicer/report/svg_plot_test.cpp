// svg_plot: ticks are 1-2-5 steps covering the data, series land where their values
// say, reference lines and legends appear, and the per-layer report charts hold the stack.
#include "slicer/report/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "slicer/report/layer_plots.h"

namespace cloudrp {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

std::vector<std::string> texts_of(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  const std::regex re("class=\"" + cls + "\"[^>]*>([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

TEST(NiceTicks, StepsOfOneTwoOrFiveCoveringTheRange) {
  for (auto [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 1}, {0.013, 0.087}, {-3.2, 47}, {1000, 1003}, {0, 5e-4}, {-1, 1}}) {
    const auto t = nice_ticks(lo, hi);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LE(t.front(), lo);
    EXPECT_GE(t.back(), hi - 1e-12);
    const double step = t[1] - t[0];
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::fabs(mant - 1) < 1e-6 || std::fabs(mant - 2) < 1e-6 || std::fabs(mant - 5) < 1e-6)
        << step;
    EXPECT_GE(t.size(), 3u);
    EXPECT_LE(t.size(), 13u);
  }
}

TEST(SvgPlot, AxesTicksLabelsLegendAndReference) {
  PlotSeries a{"measured", {0, 1, 2, 3}, {0.01, 0.03, 0.02, 0.04}, PlotStyle::line, "#ff0000"};
  PlotSeries b{"", {0, 1, 2}, {0.0, 0.01, 0.0}, PlotStyle::dots, ""};
  PlotOptions o;
  o.title = "Error <per> layer";
  o.x_label = "z (mm)";
  o.y_label = "error (mm)";
  const std::string svg = svg_plot({a, b}, {PlotReference{0.05, "epsilon"}}, o);
  EXPECT_NE(svg.find(">Error &lt;per&gt; layer</text>"), std::string::npos);
  EXPECT_NE(svg.find(">z (mm)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">error (mm)</text>"), std::string::npos);
  EXPECT_EQ(texts_of(svg, "xtick"), (std::vector<std::string>{"0.0", "0.5", "1.0", "1.5", "2.0", "2.5", "3.0"}));
  const auto yt = texts_of(svg, "ytick");
  ASSERT_FALSE(yt.empty());
  EXPECT_EQ(yt.front(), "0.00");
  EXPECT_EQ(yt.back(), "0.06");  // the reference line at 0.05 is inside, with headroom
  EXPECT_EQ(count(svg, "class=\"reference\""), 1u);
  EXPECT_NE(svg.find(">epsilon</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "<circle"), 3u);
  // legend: only the named series
  EXPECT_NE(svg.find(">measured</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "<g class=\"legend\">"), 1u);
  EXPECT_NE(svg.find("stroke=\"#ff0000\""), std::string::npos);
}

TEST(SvgPlot, PointsLandWhereTheirValuesSay) {
  PlotOptions o;
  o.width_px = 400;
  o.height_px = 300;
  o.x_min = 0;
  o.x_max = 10;
  o.y_min = 0;
  o.y_max = 1;
  const std::string svg = svg_plot({PlotSeries{"s", {0, 10}, {0, 1}, PlotStyle::line, ""}}, {}, o);
  // plot area: left 70, right 20, top 20 (no title), bottom 50 -> 310 x 230 px
  EXPECT_NE(svg.find("d=\"M70.00 250.00L380.00 20.00\""), std::string::npos) << svg;
}

TEST(SvgPlot, StepsHoldEachValueToTheNextX) {
  PlotOptions o;
  o.x_min = 0;
  o.x_max = 2;
  o.y_min = 0;
  o.y_max = 2;
  o.width_px = 290;  // plot area 200 x 200
  o.height_px = 270;
  const std::string svg = svg_plot({PlotSeries{"t", {0, 1, 2}, {1, 2, 2}, PlotStyle::steps, ""}}, {}, o);
  EXPECT_NE(svg.find("d=\"M70.00 120.00L170.00 120.00L170.00 20.00L270.00 20.00L270.00 20.00\""),
            std::string::npos)
      << svg;
}

TEST(SvgPlot, NonFiniteValuesBreakTheLineAndBadInputThrows) {
  const double nan = std::nan("");
  const std::string svg = svg_plot({PlotSeries{"", {0, 1, 2, 3}, {1, nan, 2, 3}, PlotStyle::line, ""}}, {}, {});
  const std::regex d("class=\"series\"[^>]*d=\"([^\"]*)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, d));
  EXPECT_EQ(count(m[1], "M"), 2u);
  EXPECT_THROW(svg_plot({PlotSeries{"", {0, 1}, {1}, PlotStyle::line, ""}}, {}, {}), std::invalid_argument);
  PlotOptions bad;
  bad.y_min = 1;
  bad.y_max = 1;
  EXPECT_THROW(svg_plot({}, {}, bad), std::invalid_argument);
}

TEST(LayerPlots, ThicknessAndErrorPerLayerAgainstZ) {
  LayerStack s;
  for (double z : {0.2, 0.3, 0.6}) {
    Layer l;
    l.z_top = z;
    l.err_3d = z / 10;
    s.layers.push_back(l);
  }
  s.layers[1].err_3d = std::nan("");
  const PlotSeries t = slab_steps(s, "t", [&](std::size_t i) { return s.thickness(i); });
  EXPECT_EQ(t.x, (std::vector<double>{0.0, 0.2, 0.3, 0.6}));
  ASSERT_EQ(t.y.size(), 4u);
  EXPECT_NEAR(t.y[0], 0.2, 1e-12);
  EXPECT_NEAR(t.y[1], 0.1, 1e-12);
  EXPECT_NEAR(t.y[2], 0.3, 1e-12);
  EXPECT_NEAR(t.y[3], 0.3, 1e-12);
  const std::string th = thickness_per_layer_svg(s);
  EXPECT_NE(th.find(">thickness (mm)</text>"), std::string::npos);
  const std::string er = error_per_layer_svg(s, 0.05);
  EXPECT_NE(er.find(">epsilon = 0.05 mm</text>"), std::string::npos);
  EXPECT_EQ(count(er, "class=\"series\""), 2u);
  // With the part -> scan measure: its per-layer worst is the third series, both halves
  // of the tolerance on one chart.
  PartSurfaceError part;
  part.layers.resize(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) part.layers[k].walls.worst = 0.01 * static_cast<double>(k + 1);
  const std::string both = error_per_layer_svg(s, 0.05, nullptr, &part);
  EXPECT_EQ(count(both, "class=\"series\""), 3u);
  EXPECT_NE(both.find(">part -&gt; scan (layer's surface to the scan)</text>"), std::string::npos);
}

}  // namespace
}  // namespace cloudrp
