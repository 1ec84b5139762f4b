#include "slicer/layers/write_slc.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/atomic_file.h"
#include "core/format_error.h"
#include "slicer/layers/stack_bounds.h"

namespace cloudrp {

namespace {

void put_u32(std::ostream& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                     static_cast<char>((v >> 16) & 0xff), static_cast<char>(v >> 24)};
  out.write(b, 4);
}
void put_f32(std::ostream& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  put_u32(out, u);
}

// The contour without consecutive duplicates (also across the closing edge).
Path merged(const Path& p) {
  Path out;
  out.reserve(p.size());
  for (const Point2& q : p)
    if (out.empty() || !(out.back() == q)) out.push_back(q);
  while (out.size() > 1 && out.back() == out.front()) out.pop_back();
  return out;
}

}  // namespace

void write_slc(const LayerStack& stack, std::ostream& out, const SlcWriteOptions& options,
               const std::filesystem::path& name) {
  if (options.package.empty() || options.package.size() > 32)
    throw FormatError(name, "SLC -PACKAGE must be 1..32 characters");
  for (char c : options.package)
    if (c <= ' ' || c > '~') throw FormatError(name, "SLC -PACKAGE must be plain text without blanks");
  for (std::size_t i = 1; i < stack.layers.size(); ++i)
    if (!(stack.layers[i].z_top >= stack.layers[i - 1].z_top))
      throw FormatError(name, "layer " + std::to_string(i) +
                                  " is below the layer before it (layers must ascend)");

  const StackBounds b = stack_bounds(stack, true);
  char header[512];
  const int n = std::snprintf(header, sizeof header,
                              "-SLCVER 2.0 -UNIT MM -TYPE PART -PACKAGE %s -EXTENTS "
                              "%.6f,%.6f %.6f,%.6f %.6f,%.6f",
                              options.package.c_str(), b.x_min, b.x_max, b.y_min, b.y_max,
                              b.z_min, b.z_max);
  if (n < 0 || n + 3 > 2048) throw FormatError(name, "SLC header too long");
  out.write(header, n);
  out.write("\r\n\x1a", 3);
  const char reserved[256] = {};
  out.write(reserved, sizeof reserved);

  double thinnest = 0.0;
  for (std::size_t i = 0; i < stack.size(); ++i) {
    const double t = stack.thickness(i);
    if (t > 0 && (thinnest == 0.0 || t < thinnest)) thinnest = t;
  }
  out.put(static_cast<char>(1));
  put_f32(out, stack.z_platform);
  put_f32(out, thinnest);
  put_f32(out, options.line_width_compensation);
  put_f32(out, 0.0);

  std::vector<Path> boundaries;
  for (std::size_t i = 0; i < stack.size(); ++i) {
    if (!(stack.thickness(i) > 0)) continue;
    boundaries.clear();
    for (const Contour& c : stack.layers[i].contours) {
      Path p = merged(c.points);
      if (p.size() >= 3) boundaries.push_back(std::move(p));
    }
    if (boundaries.size() > std::numeric_limits<std::uint32_t>::max() - 1)
      throw FormatError(name, "layer " + std::to_string(i) + " has too many contours for SLC");
    put_f32(out, stack.z_bottom(i));
    put_u32(out, static_cast<std::uint32_t>(boundaries.size()));
    for (const Path& p : boundaries) {
      if (p.size() >= std::numeric_limits<std::uint32_t>::max())
        throw FormatError(name, "contour too long for SLC");
      put_u32(out, static_cast<std::uint32_t>(p.size() + 1));
      put_u32(out, 0);
      for (const Point2& q : p) {
        put_f32(out, to_mm(q.x));
        put_f32(out, to_mm(q.y));
      }
      put_f32(out, to_mm(p.front().x));
      put_f32(out, to_mm(p.front().y));
    }
  }
  put_f32(out, stack.layers.empty() ? stack.z_platform : stack.layers.back().z_top);
  put_u32(out, 0xFFFFFFFFu);
  if (!out) throw FormatError(name, "write failed");
}

void write_slc(const LayerStack& stack, const std::filesystem::path& file,
               const SlcWriteOptions& options) {
  AtomicFile f(file, true);
  write_slc(stack, f.stream(), options, file);
  f.commit();
}

}  // namespace cloudrp
