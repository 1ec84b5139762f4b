#include "slicer/layers/write_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "core/atomic_file.h"
#include "core/format_error.h"
#include "slicer/layers/stack_bounds.h"

namespace cloudrp {

namespace {

// Fixed-point text with at most 4 decimals (0.1 um), trailing zeros trimmed.
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// Appends the pieces to s (one allocation pattern, and no "literal" + string temporaries,
// which GCC 12 misreports under -Wrestrict).
template <class... A>
void put(std::string& s, const A&... a) {
  (s.append(std::string_view(a)), ...);
}

struct Frame {
  double x0, y0, x1, y1;  // mm, with the margin
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  double diag() const { return std::hypot(w(), h()); }
};

Frame frame_of(const LayerStack& s, const SvgOptions& o) {
  const StackBounds b = stack_bounds(s);
  double x0 = b.x_min, y0 = b.y_min, x1 = b.x_max, y1 = b.y_max;
  bool any = b.has_xy;
  for (const auto* lists : {&o.points, &o.outliers})
    for (const auto& layer : *lists)
      for (const Eigen::Vector2d& p : layer) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        if (!any) {
          x0 = x1 = p.x();
          y0 = y1 = p.y();
          any = true;
        }
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
  if (!any) x0 = y0 = 0, x1 = y1 = 1;
  if (x1 - x0 <= 0) x1 = x0 + 1;
  if (y1 - y0 <= 0) y1 = y0 + 1;
  const double m = std::max(0.0, o.margin_mm);
  return {x0 - m, y0 - m, x1 + m, y1 + m};
}

void append_ring(std::string& d, const std::vector<Point2>& pts, bool close) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    put(d, i == 0 ? "M" : "L", num(to_mm(pts[i].x)), " ", num(-to_mm(pts[i].y)));
  }
  if (close && !pts.empty()) d += "Z";
}

// The drawing of one layer, in frame coordinates (x, -y), no <svg> wrapper.
std::string layer_body(const LayerStack& s, std::size_t i, const SvgOptions& o, const Frame& f) {
  const Layer& l = s.layers[i];
  const double stroke = o.stroke_mm > 0 ? o.stroke_mm : 0.002 * f.diag();
  std::string all, outer, holes, open;
  for (const Contour& c : l.contours) {
    if (c.points.size() < 2) continue;
    append_ring(all, c.points, true);
    append_ring(is_hole(c.points) ? holes : outer, c.points, true);
  }
  for (const OpenPolyline& p : l.open_polylines) append_ring(open, p.points, false);
  for (const Hatches& h : l.hatches)
    for (std::size_t k = 0; k + 1 < h.ends.size(); k += 2)
      append_ring(open, {h.ends[k], h.ends[k + 1]}, false);
  std::string out;
  if (!all.empty())
    put(out, "<path class=\"solid\" fill=\"", o.fill,
        "\" fill-rule=\"evenodd\" stroke=\"none\" d=\"", all, "\"/>\n");
  const std::string sw = num(stroke);
  if (!outer.empty())
    put(out, "<path class=\"outer\" fill=\"none\" stroke=\"", o.outer_stroke,
        "\" stroke-width=\"", sw, "\" d=\"", outer, "\"/>\n");
  if (!holes.empty())
    put(out, "<path class=\"hole\" fill=\"none\" stroke=\"", o.hole_stroke,
        "\" stroke-width=\"", sw, "\" d=\"", holes, "\"/>\n");
  if (!open.empty())
    put(out, "<path class=\"open\" fill=\"none\" stroke=\"#808080\" stroke-width=\"",
        num(stroke / 2), "\" d=\"", open, "\"/>\n");
  if (!o.points.empty()) {
    const auto& pts = o.points[i];
    const std::size_t max = std::max<std::size_t>(1, o.max_dots);
    const std::size_t step = pts.size() <= max ? 1 : (pts.size() + max - 1) / max;
    std::string d;
    for (std::size_t k = 0; k < pts.size(); k += step) {
      if (!std::isfinite(pts[k].x()) || !std::isfinite(pts[k].y())) continue;
      put(d, "M", num(pts[k].x()), " ", num(-pts[k].y()), "h0");
    }
    if (!d.empty())
      put(out, "<path class=\"points\" fill=\"none\" stroke=\"", o.dot_color,
          "\" stroke-linecap=\"round\" stroke-width=\"",
          num(o.dot_mm > 0 ? o.dot_mm : 0.003 * f.diag()), "\" d=\"", d, "\"/>\n");
  }
  if (!o.outliers.empty() && !o.outliers[i].empty()) {
    const double r = 2.0 * (o.dot_mm > 0 ? o.dot_mm : 0.003 * f.diag());
    std::string d;
    for (const Eigen::Vector2d& p : o.outliers[i]) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      // a ring: two half arcs of radius r around the point
      put(d, "M", num(p.x() - r), " ", num(-p.y()), "a", num(r), " ", num(r), " 0 1 0 ", num(2 * r),
          " 0a", num(r), " ", num(r), " 0 1 0 ", num(-2 * r), " 0");
    }
    if (!d.empty())
      put(out, "<path class=\"outliers\" fill=\"none\" stroke=\"", o.outlier_color,
          "\" stroke-width=\"", num(0.5 * r), "\" d=\"", d, "\"/>\n");
  }
  return out;
}

std::string svg_open(double x, double y, double w, double h) {
  std::string s;
  put(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"",
      num(w), "mm\" height=\"", num(h), "mm\" viewBox=\"", num(x), " ", num(y), " ", num(w), " ",
      num(h), "\">\n");
  return s;
}

std::string caption(const LayerStack& s, std::size_t i) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "#%zu  z %.3f  t %.3f", i, s.layers[i].z_top, s.thickness(i));
  return buf;
}

void check(const LayerStack& s, const SvgOptions& o) {
  if (!o.points.empty() && o.points.size() != s.size())
    throw std::invalid_argument("SvgOptions::points has " + std::to_string(o.points.size()) +
                                " lists for " + std::to_string(s.size()) + " layers");
  if (!o.outliers.empty() && o.outliers.size() != s.size())
    throw std::invalid_argument("SvgOptions::outliers has " + std::to_string(o.outliers.size()) +
                                " lists for " + std::to_string(s.size()) + " layers");
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  AtomicFile f(file, false);
  f.stream() << text;
  f.commit();
}

}  // namespace

std::string layer_svg(const LayerStack& s, std::size_t layer, const SvgOptions& o) {
  check(s, o);
  if (layer >= s.size()) throw std::invalid_argument("layer index out of range");
  const Frame f = frame_of(s, o);
  std::string out = svg_open(f.x0, -f.y1, f.w(), f.h());
  put(out, "<title>layer ", std::to_string(layer), ": z ", num(s.layers[layer].z_top),
      " mm, thickness ", num(s.thickness(layer)), " mm</title>\n");
  out += layer_body(s, layer, o, f);
  out += "</svg>\n";
  return out;
}

std::vector<std::size_t> contact_sheet_layers(std::size_t layers, std::size_t max) {
  std::vector<std::size_t> idx;
  if (layers == 0 || max == 0) return idx;
  if (layers <= max) {
    for (std::size_t i = 0; i < layers; ++i) idx.push_back(i);
    return idx;
  }
  if (max == 1) return {0};
  for (std::size_t k = 0; k < max; ++k)
    idx.push_back(static_cast<std::size_t>(
        std::llround(static_cast<double>(k) * static_cast<double>(layers - 1) /
                     static_cast<double>(max - 1))));
  return idx;
}

std::string contact_sheet_svg(const LayerStack& s, const SvgOptions& o) {
  check(s, o);
  const Frame f = frame_of(s, o);
  const std::vector<std::size_t> shown = contact_sheet_layers(s.size(), o.max_sheet_layers);
  const std::size_t n = std::max<std::size_t>(1, shown.size());
  const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const std::size_t rows = (n + cols - 1) / cols;
  const double label_h = 0.15 * std::max(f.w(), f.h());
  const double cell_w = f.w(), cell_h = f.h() + label_h;
  std::string out = svg_open(0, 0, cell_w * static_cast<double>(cols), cell_h * static_cast<double>(rows));
  put(out, "<title>", std::to_string(s.size()), " layers, ", std::to_string(shown.size()),
      " shown</title>\n");
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const std::size_t i = shown[k];
    const double cx = static_cast<double>(k % cols) * cell_w;
    const double cy = static_cast<double>(k / cols) * cell_h;
    put(out, "<g class=\"layer\" id=\"layer-", std::to_string(i), "\">\n<rect x=\"", num(cx),
        "\" y=\"", num(cy), "\" width=\"", num(cell_w), "\" height=\"", num(cell_h),
        "\" fill=\"none\" stroke=\"#cccccc\" stroke-width=\"", num(0.002 * f.diag()), "\"/>\n");
    // the corner (x0, -y1) of the layer drawing goes to the cell's top-left corner
    put(out, "<g transform=\"translate(", num(cx - f.x0), " ", num(cy + f.y1), ")\">\n",
        layer_body(s, i, o, f));
    put(out, "</g>\n<text x=\"", num(cx + 0.5 * cell_w), "\" y=\"", num(cy + f.h() + 0.7 * label_h),
        "\" font-family=\"sans-serif\" font-size=\"", num(0.5 * label_h),
        "\" text-anchor=\"middle\">", caption(s, i), "</text>\n</g>\n");
  }
  out += "</svg>\n";
  return out;
}

std::size_t write_layer_svgs(const LayerStack& s, const std::filesystem::path& dir,
                             const SvgOptions& o) {
  check(s, o);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FormatError(dir, "cannot create directory: " + ec.message());
  const std::size_t digits = std::max<std::size_t>(4, std::to_string(s.size() ? s.size() - 1 : 0).size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::string index = std::to_string(i);
    index.insert(0, digits - std::min(digits, index.size()), '0');
    write_text(dir / ("layer-" + index + ".svg"), layer_svg(s, i, o));
  }
  write_text(dir / "contact-sheet.svg", contact_sheet_svg(s, o));
  return s.size() + 1;
}

void write_contact_sheet(const LayerStack& s, const std::filesystem::path& file,
                         const SvgOptions& o) {
  write_text(file, contact_sheet_svg(s, o));
}

}  // namespace cloudrp
