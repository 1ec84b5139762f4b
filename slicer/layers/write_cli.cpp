#include "slicer/layers/write_cli.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/format_error.h"
#include "slicer/layers/stack_bounds.h"

namespace cloudrp {

namespace {

// Shortest fixed-point text that reads back to the same float32.
std::string float_text(float f) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::fixed);
  if (ec != std::errc()) return "0";
  std::string s(buf, end);
  if (s == "-0") s = "0";
  return s;
}

std::string double_text(double v) {
  char buf[400];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (ec != std::errc()) return "0";
  return std::string(buf, end);
}

std::string sanitized_label(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  for (std::size_t i = 1; i < s.size(); ++i)
    if ((s[i] == '$' && s[i - 1] == '$') || (s[i] == '/' && s[i - 1] == '/')) s[i] = '_';
  return s;
}

std::string today_ddmmyy() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02d%02d%02d", tm.tm_mday % 100, (tm.tm_mon + 1) % 100,
                tm.tm_year % 100);
  return buf;
}

class CliWriter {
 public:
  CliWriter(const LayerStack& s, std::ostream& out, const CliWriteOptions& o,
            const std::filesystem::path& name)
      : s_(s), out_(out), o_(o), name_(name) {}

  void write() {
    validate();
    header();
    if (o_.binary)
      binary_geometry();
    else
      ascii_geometry();
    if (!out_) throw FormatError(name_, "write failed");
  }

 private:
  void validate() const {
    if (!std::isfinite(o_.units) || !(o_.units > 0))
      throw FormatError(name_, "CLI units must be positive and finite");
    if (!o_.date.empty()) {
      bool ok = o_.date.size() == 6;
      for (char c : o_.date) ok = ok && c >= '0' && c <= '9';
      if (!ok) throw FormatError(name_, "CLI date '" + o_.date + "' is not ddmmyy");
    }
    for (std::size_t i = 1; i < s_.layers.size(); ++i)
      if (!(s_.layers[i].z_top >= s_.layers[i - 1].z_top))
        throw FormatError(name_, "layer " + std::to_string(i) +
                                     " is below the layer before it (layers must ascend)");
  }

  // A value in mm as the float32 written in file units.
  float unit_value(double mm) const {
    const double v = mm / o_.units;
    if (!std::isfinite(v) || std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max()))
      throw FormatError(name_, "value " + std::to_string(mm) +
                                   " mm does not fit a float32 in units of " +
                                   double_text(o_.units) + " mm");
    return static_cast<float>(v);
  }
  float coord_value(coord_t c) const { return unit_value(to_mm(c)); }

  void header() {
    out_ << "$$HEADERSTART\n" << (o_.binary ? "$$BINARY\n" : "$$ASCII\n");
    out_ << "$$UNITS/" << double_text(o_.units) << "\n$$VERSION/200\n";
    if (s_.labels.empty()) {
      out_ << "$$LABEL/1," << sanitized_label(o_.label.empty() ? "cloudrp" : o_.label) << "\n";
    }
    for (const LayerLabel& l : s_.labels)
      out_ << "$$LABEL/" << l.part << "," << sanitized_label(l.name) << "\n";
    out_ << "$$DATE/" << (o_.date.empty() ? today_ddmmyy() : o_.date) << "\n";
    const StackBounds b = stack_bounds(s_);
    char buf[512];
    std::snprintf(buf, sizeof buf, "$$DIMENSION/%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", b.x_min,
                  b.y_min, b.z_min, b.x_max, b.y_max, b.z_max);
    out_ << buf << "$$LAYERS/" << s_.layers.size() << "\n$$HEADEREND";
    if (!o_.binary) out_ << "\n";
  }

  // ---- ASCII
  void ascii_points(const std::vector<Point2>& pts, std::size_t n, bool close) {
    for (std::size_t i = 0; i < n; ++i)
      out_ << ',' << float_text(coord_value(pts[i].x)) << ',' << float_text(coord_value(pts[i].y));
    if (close && !pts.empty())
      out_ << ',' << float_text(coord_value(pts.front().x)) << ','
           << float_text(coord_value(pts.front().y));
  }

  void ascii_geometry() {
    out_ << "$$GEOMETRYSTART\n";
    for (const Layer& l : s_.layers) {
      out_ << "$$LAYER/" << float_text(unit_value(l.z_top)) << "\n";
      for (const Contour& c : l.contours) {
        if (c.points.empty()) continue;
        out_ << "$$POLYLINE/" << c.part << ',' << (is_hole(c.points) ? 0 : 1) << ','
             << c.points.size() + 1;
        ascii_points(c.points, c.points.size(), true);
        out_ << "\n";
      }
      for (const OpenPolyline& o : l.open_polylines) {
        if (o.points.empty()) continue;
        out_ << "$$POLYLINE/" << o.part << ",2," << o.points.size();
        ascii_points(o.points, o.points.size(), false);
        out_ << "\n";
      }
      for (const Hatches& h : l.hatches) {
        const std::size_t n = h.ends.size() / 2;
        if (n == 0) continue;
        out_ << "$$HATCHES/" << h.part << ',' << n;
        ascii_points(h.ends, 2 * n, false);
        out_ << "\n";
      }
    }
    out_ << "$$GEOMETRYEND\n";
  }

  // ---- binary (little-endian, long form)
  void put_u16(std::uint16_t v) {
    const char b[2] = {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)};
    out_.write(b, 2);
  }
  void put_u32(std::uint32_t v) {
    const char b[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                       static_cast<char>((v >> 16) & 0xff), static_cast<char>(v >> 24)};
    out_.write(b, 4);
  }
  void put_i32(std::int64_t v) {
    if (v < std::numeric_limits<std::int32_t>::min() ||
        v > std::numeric_limits<std::int32_t>::max())
      throw FormatError(name_, "count or id " + std::to_string(v) + " does not fit int32");
    put_u32(static_cast<std::uint32_t>(static_cast<std::int32_t>(v)));
  }
  void put_f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    put_u32(u);
  }
  void binary_points(const std::vector<Point2>& pts, std::size_t n, bool close) {
    for (std::size_t i = 0; i < n; ++i) {
      put_f32(coord_value(pts[i].x));
      put_f32(coord_value(pts[i].y));
    }
    if (close) {
      put_f32(coord_value(pts.front().x));
      put_f32(coord_value(pts.front().y));
    }
  }

  void binary_geometry() {
    for (const Layer& l : s_.layers) {
      put_u16(127);
      put_f32(unit_value(l.z_top));
      for (const Contour& c : l.contours) {
        if (c.points.empty()) continue;
        put_u16(130);
        put_i32(c.part);
        put_i32(is_hole(c.points) ? 0 : 1);
        put_i32(static_cast<std::int64_t>(c.points.size()) + 1);
        binary_points(c.points, c.points.size(), true);
      }
      for (const OpenPolyline& o : l.open_polylines) {
        if (o.points.empty()) continue;
        put_u16(130);
        put_i32(o.part);
        put_i32(2);
        put_i32(static_cast<std::int64_t>(o.points.size()));
        binary_points(o.points, o.points.size(), false);
      }
      for (const Hatches& h : l.hatches) {
        const std::size_t n = h.ends.size() / 2;
        if (n == 0) continue;
        put_u16(132);
        put_i32(h.part);
        put_i32(static_cast<std::int64_t>(n));
        binary_points(h.ends, 2 * n, false);
      }
    }
  }

  const LayerStack& s_;
  std::ostream& out_;
  const CliWriteOptions& o_;
  const std::filesystem::path& name_;
};

}  // namespace

void write_cli(const LayerStack& stack, std::ostream& out, const CliWriteOptions& options,
               const std::filesystem::path& name) {
  CliWriter(stack, out, options, name).write();
}

void write_cli(const LayerStack& stack, const std::filesystem::path& file,
               const CliWriteOptions& options) {
  AtomicFile f(file, true);
  write_cli(stack, f.stream(), options, file);
  f.commit();
}

std::string write_cli_to_string(const LayerStack& stack, const CliWriteOptions& options) {
  std::ostringstream out(std::ios::binary);
  write_cli(stack, out, options, "<memory>");
  return out.str();
}

}  // namespace cloudrp
