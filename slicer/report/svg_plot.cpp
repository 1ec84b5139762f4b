#include "slicer/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "core/atomic_file.h"

namespace cloudrp {

namespace {

const char* const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#17becf"};

template <class... A>
void put(std::string& s, const A&... a) {
  (s.append(std::string_view(a)), ...);
}

std::string px(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// A constant as written (16, 2.5): attributes that are not computed positions.
std::string shortest(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string escaped(std::string_view t) {
  std::string out;
  for (char c : t) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

double tick_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * mag;
}

std::string tick_text(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return buf;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void settle(const std::optional<double>& fix_lo, const std::optional<double>& fix_hi) {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (fix_lo) lo = *fix_lo;
    if (fix_hi) hi = *fix_hi;
    if (fix_lo && fix_hi && !(lo < hi)) throw std::invalid_argument("empty plot axis range");
    if (!(lo < hi)) {
      const double d = lo == 0 ? 1.0 : 0.1 * std::fabs(lo);
      if (!fix_lo) lo -= d;
      if (!fix_hi) hi += d;
    }
  }
};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> t;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double step = tick_step(lo, hi, target);
  const double first = std::floor(lo / step + 1e-9) * step;
  for (int k = 0;; ++k) {
    const double v = first + k * step;
    t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
    if (v >= hi - step * 1e-9 || k > 1000) break;
  }
  return t;
}

namespace {

// The page's layout, px: the plot area's margins, the smallest page, the legend's rows.
constexpr double kMinWidth_px = 200, kMinHeight_px = 150;
constexpr double kMarginLeft_px = 70, kMarginRight_px = 20, kMarginBottom_px = 50;
constexpr double kMarginTop_px = 20, kMarginTopTitled_px = 40;  // without / with a title
constexpr double kTitleBaseline_px = 24;
constexpr double kXTickBelow_px = 16, kYTickLeft_px = 6, kYTickDrop_px = 4;  // tick labels from the axis
constexpr double kXLabelAboveBottom_px = 12, kYLabelX_px = 16;
constexpr double kDotRadius_px = 2.5;
constexpr double kLegendInset_px = 8, kLegendRow_px = 18, kLegendSwatch_px = 46;
constexpr double kLegendCharWidth_px = 6.8;  // of the 12 px sans-serif, for the box's width

// The data's ranges and ticks, and where they land on the page.
struct Frame {
  Range xr, yr;
  std::vector<double> xt, yt;
  double xstep = 1, ystep = 1;
  double W = 0, H = 0, left = 0, top = 0, pw = 0, ph = 0;  // px
  double X(double v) const { return left + (v - xr.lo) / (xr.hi - xr.lo) * pw; }
  double Y(double v) const { return top + (yr.hi - v) / (yr.hi - yr.lo) * ph; }
  bool x_inside(double v) const { return v >= xr.lo - 1e-12 && v <= xr.hi + 1e-12; }
  bool y_inside(double v) const { return v >= yr.lo - 1e-12 && v <= yr.hi + 1e-12; }
};

Frame plot_frame(const std::vector<PlotSeries>& series, const std::vector<PlotReference>& references,
                 const PlotOptions& o) {
  Frame f;
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("plot series '" + s.name + "': x and y differ in length");
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        f.xr.add(s.x[i]);
        f.yr.add(s.y[i]);
      }
  }
  for (const PlotReference& r : references) f.yr.add(r.y);
  f.xr.settle(o.x_min, o.x_max);
  f.yr.settle(o.y_min, o.y_max);
  // Headroom above the data, so a reference line at the maximum stays inside the frame.
  if (!o.y_max) f.yr.hi += 0.05 * (f.yr.hi - f.yr.lo);
  f.xt = nice_ticks(f.xr.lo, f.xr.hi);
  f.yt = nice_ticks(f.yr.lo, f.yr.hi);
  // Unfixed ends widen to the outer ticks.
  if (!o.x_min) f.xr.lo = f.xt.front();
  if (!o.x_max) f.xr.hi = f.xt.back();
  if (!o.y_min) f.yr.lo = f.yt.front();
  if (!o.y_max) f.yr.hi = f.yt.back();
  f.xstep = f.xt.size() > 1 ? f.xt[1] - f.xt[0] : 1;
  f.ystep = f.yt.size() > 1 ? f.yt[1] - f.yt[0] : 1;
  f.W = std::max(kMinWidth_px, static_cast<double>(o.width_px));
  f.H = std::max(kMinHeight_px, static_cast<double>(o.height_px));
  f.left = kMarginLeft_px;
  f.top = o.title.empty() ? kMarginTop_px : kMarginTopTitled_px;
  f.pw = f.W - f.left - kMarginRight_px;
  f.ph = f.H - f.top - kMarginBottom_px;
  return f;
}

// The grid, the ticks and their labels, the frame and the axis labels.
void draw_axes(std::string& out, const Frame& f, const PlotOptions& o) {
  out += "<g class=\"grid\" stroke=\"#e0e0e0\" stroke-width=\"1\">\n";
  for (double v : f.xt)
    if (f.x_inside(v))
      put(out, "<line x1=\"", px(f.X(v)), "\" y1=\"", px(f.top), "\" x2=\"", px(f.X(v)), "\" y2=\"",
          px(f.top + f.ph), "\"/>\n");
  for (double v : f.yt)
    if (f.y_inside(v))
      put(out, "<line x1=\"", px(f.left), "\" y1=\"", px(f.Y(v)), "\" x2=\"", px(f.left + f.pw), "\" y2=\"",
          px(f.Y(v)), "\"/>\n");
  out += "</g>\n<g class=\"ticks\">\n";
  for (double v : f.xt)
    if (f.x_inside(v))
      put(out, "<text class=\"xtick\" x=\"", px(f.X(v)), "\" y=\"", px(f.top + f.ph + kXTickBelow_px),
          "\" text-anchor=\"middle\">", tick_text(v, f.xstep), "</text>\n");
  for (double v : f.yt)
    if (f.y_inside(v))
      put(out, "<text class=\"ytick\" x=\"", px(f.left - kYTickLeft_px), "\" y=\"", px(f.Y(v) + kYTickDrop_px),
          "\" text-anchor=\"end\">", tick_text(v, f.ystep), "</text>\n");
  out += "</g>\n";
  put(out, "<rect class=\"frame\" x=\"", px(f.left), "\" y=\"", px(f.top), "\" width=\"", px(f.pw),
      "\" height=\"", px(f.ph), "\" fill=\"none\" stroke=\"#333333\"/>\n");
  if (!o.x_label.empty())
    put(out, "<text class=\"xlabel\" x=\"", px(f.left + f.pw / 2), "\" y=\"", px(f.H - kXLabelAboveBottom_px),
        "\" text-anchor=\"middle\">", escaped(o.x_label), "</text>\n");
  if (!o.y_label.empty())
    put(out, "<text class=\"ylabel\" transform=\"translate(", shortest(kYLabelX_px), " ",
        px(f.top + f.ph / 2), ") rotate(-90)\" text-anchor=\"middle\">", escaped(o.y_label), "</text>\n");
}

void draw_references(std::string& out, const Frame& f, const std::vector<PlotReference>& references) {
  for (const PlotReference& r : references) {
    if (!std::isfinite(r.y)) continue;
    put(out, "<line class=\"reference\" x1=\"", px(f.left), "\" y1=\"", px(f.Y(r.y)), "\" x2=\"",
        px(f.left + f.pw), "\" y2=\"", px(f.Y(r.y)), "\" stroke=\"", r.color,
        "\" stroke-dasharray=\"6 4\" stroke-width=\"1.5\"/>\n");
    if (!r.label.empty())
      put(out, "<text class=\"reference-label\" x=\"", px(f.left + 6), "\" y=\"", px(f.Y(r.y) - 4),
          "\" fill=\"", r.color, "\">", escaped(r.label), "</text>\n");
  }
}

// The series (dots, lines or steps); returns each one's colour, for the legend.
std::vector<std::string> draw_series(std::string& out, const Frame& f, const std::vector<PlotSeries>& series) {
  std::vector<std::string> colors;
  std::size_t palette = 0;
  for (const PlotSeries& s : series) {
    const std::string color = s.color.empty() ? kPalette[palette++ % std::size(kPalette)] : s.color;
    colors.push_back(color);
    if (s.style == PlotStyle::dots) {
      put(out, "<g class=\"series\" fill=\"", color, "\">\n");
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          put(out, "<circle cx=\"", px(f.X(s.x[i])), "\" cy=\"", px(f.Y(s.y[i])), "\" r=\"", shortest(kDotRadius_px),
              "\"/>\n");
      out += "</g>\n";
      continue;
    }
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      put(d, pen ? "L" : "M", px(f.X(s.x[i])), " ", px(f.Y(s.y[i])));
      pen = true;
      if (s.style == PlotStyle::steps && i + 1 < s.x.size() && std::isfinite(s.x[i + 1]))
        put(d, "L", px(f.X(s.x[i + 1])), " ", px(f.Y(s.y[i])));
    }
    put(out, "<path class=\"series\" fill=\"none\" stroke=\"", color, "\" stroke-width=\"1.8\" d=\"", d,
        "\"/>\n");
  }
  return colors;
}

// A box in the plot's top right corner: each named series' swatch and name.
void draw_legend(std::string& out, const Frame& f, const std::vector<PlotSeries>& series,
                 const std::vector<std::string>& colors) {
  std::size_t named = 0, longest = 0;
  for (const PlotSeries& s : series) {
    named += !s.name.empty();
    longest = std::max(longest, s.name.size());
  }
  if (named == 0) return;
  const double lw = kLegendSwatch_px + kLegendCharWidth_px * static_cast<double>(longest);
  const double lh = kLegendInset_px + kLegendRow_px * static_cast<double>(named);
  const double lx = f.left + f.pw - lw - kLegendInset_px, ly = f.top + kLegendInset_px;
  put(out, "<g class=\"legend\">\n<rect x=\"", px(lx), "\" y=\"", px(ly), "\" width=\"", px(lw), "\" height=\"",
      px(lh), "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n");
  double y = ly + 16;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series[k].name.empty()) continue;
    put(out, "<line x1=\"", px(lx + 8), "\" y1=\"", px(y - 4), "\" x2=\"", px(lx + 30), "\" y2=\"", px(y - 4),
        "\" stroke=\"", colors[k], "\" stroke-width=\"3\"/>\n<text x=\"", px(lx + 36), "\" y=\"", px(y), "\">",
        escaped(series[k].name), "</text>\n");
    y += kLegendRow_px;
  }
  out += "</g>\n";
}

}  // namespace

std::string svg_plot(const std::vector<PlotSeries>& series,
                     const std::vector<PlotReference>& references, const PlotOptions& o) {
  const Frame f = plot_frame(series, references, o);
  std::string out;
  put(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"",
      px(f.W), "\" height=\"", px(f.H), "\" viewBox=\"0 0 ", px(f.W), " ", px(f.H),
      "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
  if (!o.title.empty())
    put(out, "<text class=\"title\" x=\"", px(f.W / 2), "\" y=\"", shortest(kTitleBaseline_px),
        "\" text-anchor=\"middle\" font-size=\"15\">", escaped(o.title), "</text>\n");
  draw_axes(out, f, o);
  // The data, clipped to the plot area.
  put(out, "<clipPath id=\"plot-area\"><rect x=\"", px(f.left), "\" y=\"", px(f.top), "\" width=\"", px(f.pw),
      "\" height=\"", px(f.ph), "\"/></clipPath>\n<g clip-path=\"url(#plot-area)\">\n");
  draw_references(out, f, references);
  const std::vector<std::string> colors = draw_series(out, f, series);
  out += "</g>\n";
  if (o.legend) draw_legend(out, f, series, colors);
  out += "</svg>\n";
  return out;
}

void write_svg_plot(const std::filesystem::path& file, const std::vector<PlotSeries>& series,
                    const std::vector<PlotReference>& references, const PlotOptions& options) {
  const std::string text = svg_plot(series, references, options);
  AtomicFile f(file, false);
  f.stream() << text;
  f.commit();
}

}  // namespace cloudrp
