#include "slicer/cloud/read_pcd.h"

#include <fmt/format.h>
#include <limits>
#include <optional>
#include <vector>

#include "slicer/cloud/binary_scalar.h"
#include "slicer/cloud/finite_point.h"
#include "core/parse_number.h"
#include "core/text_lines.h"
#include "core/format_error.h"

namespace cloudrp {

namespace {

struct Field {
  std::string name;
  ScalarType type = ScalarType::float32;
  std::uint64_t count = 1;
  std::size_t offset = 0;  // within a binary record
  int axis = -1;
};

constexpr std::uint64_t kMaxFieldCount = 1u << 16;

std::vector<std::string_view> tokens_of(std::string_view rest) {
  std::vector<std::string_view> t;
  for (std::string_view tok; next_token(rest, tok);) t.push_back(tok);
  return t;
}

// The header's lines as written, up to and including DATA.
struct Header {
  std::vector<std::string_view> fields, sizes, types, counts;
  std::uint64_t fields_line = 0, data_line = 0;
  std::uint64_t points = 0;  // POINTS, checked against WIDTH × HEIGHT
  bool binary = false;
};

// The fields' layout: each field's type, count and offset in a binary record, x y z
// found.
struct Layout {
  std::vector<Field> fields;
  std::size_t record = 0;            // bytes per point (binary)
  std::size_t values_per_point = 0;  // values per line (ascii)
};

Header parse_header(TextLines& lines, TextLine& line, const std::string& name) {
  Header h;
  std::uint64_t width = 0, height = 1;
  bool have_width = false, have_points = false, have_data = false;
  auto header_uint = [&](const std::vector<std::string_view>& t, std::string_view key) {
    std::uint64_t v = 0;
    if (t.size() != 1 || parse_uint64(t[0], v) != NumberStatus::ok)
      throw FormatError::at_line(name, line.number,
                                 fmt::format("{} must be one non-negative integer", key));
    return v;
  };
  while (lines.next(line)) {
    std::string_view rest = line.text, kw;
    if (!next_token(rest, kw) || kw.front() == '#') continue;
    const std::vector<std::string_view> t = tokens_of(rest);
    if (kw == "VERSION" || kw == "VIEWPOINT") continue;
    if (kw == "FIELDS") {
      h.fields = t;
      h.fields_line = line.number;
    } else if (kw == "SIZE") h.sizes = t;
    else if (kw == "TYPE") h.types = t;
    else if (kw == "COUNT") h.counts = t;
    else if (kw == "WIDTH") {
      width = header_uint(t, "WIDTH");
      have_width = true;
    } else if (kw == "HEIGHT") height = header_uint(t, "HEIGHT");
    else if (kw == "POINTS") {
      h.points = header_uint(t, "POINTS");
      have_points = true;
    } else if (kw == "DATA") {
      if (t.size() != 1) throw FormatError::at_line(name, line.number, "expected 'DATA ascii' or 'DATA binary'");
      if (t[0] == "binary_compressed")
        throw FormatError::at_line(name, line.number,
                                   "DATA binary_compressed is not supported: convert the file "
                                   "to binary or ascii (e.g. pcl_convert_pcd_ascii_binary IN OUT 1)");
      if (t[0] == "binary") h.binary = true;
      else if (t[0] != "ascii")
        throw FormatError::at_line(name, line.number, "unknown DATA encoding " + excerpt(t[0]));
      have_data = true;
      break;
    } else {
      throw FormatError::at_line(name, line.number, "unknown PCD header keyword " + excerpt(kw));
    }
  }
  if (!have_data) throw FormatError(name, "PCD header has no DATA line (not a PCD file, or truncated)");
  h.data_line = line.number;
  if (h.fields.empty()) throw FormatError(name, "PCD header has no FIELDS line");
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      (!h.counts.empty() && h.counts.size() != h.fields.size()))
    throw FormatError::at_line(name, h.fields_line,
                               fmt::format("FIELDS names {} fields but SIZE has {}, TYPE {}, "
                                           "COUNT {}", h.fields.size(), h.sizes.size(),
                                           h.types.size(), h.counts.size()));
  if (!have_width) throw FormatError(name, "PCD header has no WIDTH line");
  const uint128_t wh = static_cast<uint128_t>(width) * height;
  if (!have_points) {
    if (wh > UINT64_MAX) throw FormatError(name, "WIDTH * HEIGHT overflows");
    h.points = static_cast<std::uint64_t>(wh);
  } else if (wh != h.points) {
    throw FormatError(name, fmt::format("POINTS {} disagrees with WIDTH {} x HEIGHT {}",
                                        h.points, width, height));
  }
  return h;
}

Layout field_layout(const Header& h, const std::string& name) {
  Layout out;
  std::vector<Field>& f = out.fields;
  f.resize(h.fields.size());
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    f[i].name = std::string(h.fields[i]);
    std::uint64_t size = 0;
    if (parse_uint64(h.sizes[i], size) != NumberStatus::ok || h.types[i].size() != 1)
      throw FormatError::at_line(name, h.fields_line,
                                 fmt::format("field '{}': bad SIZE {} or TYPE {}", f[i].name,
                                             excerpt(h.sizes[i]), excerpt(h.types[i])));
    const auto ty = pcd_scalar_type(h.types[i][0], size);
    if (!ty)
      throw FormatError::at_line(name, h.fields_line,
                                 fmt::format("field '{}': TYPE {} with SIZE {} is not a PCD type "
                                             "(F4 F8 I1 I2 I4 I8 U1 U2 U4 U8)",
                                             f[i].name, excerpt(h.types[i]), size));
    f[i].type = *ty;
    if (!h.counts.empty() &&
        (parse_uint64(h.counts[i], f[i].count) != NumberStatus::ok || f[i].count == 0 ||
         f[i].count > kMaxFieldCount))
      throw FormatError::at_line(name, h.fields_line,
                                 fmt::format("field '{}': COUNT {} is not an integer in 1..{}",
                                             f[i].name, excerpt(h.counts[i]), kMaxFieldCount));
    f[i].offset = out.record;
    out.record += scalar_size(f[i].type) * f[i].count;
    out.values_per_point += f[i].count;
  }
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Field* found = nullptr;
    for (Field& fi : f)
      if (fi.name == axes[a] && fi.axis < 0) {
        found = &fi;
        break;
      }
    if (!found)
      throw FormatError::at_line(name, h.fields_line,
                                 std::string("FIELDS has no '") + axes[a] + "' field");
    if (found->count != 1)
      throw FormatError::at_line(name, h.fields_line,
                                 fmt::format("field '{}' has COUNT {}, expected 1", axes[a],
                                             found->count));
    found->axis = a;
  }
  return out;
}

// The points of a binary body: `points` records of `layout.record` bytes from `start`.
void read_binary_body(std::string_view bytes, std::size_t start, std::uint64_t points, const Layout& layout,
                      const std::string& name, PointCloud& cloud) {
  const std::size_t avail = bytes.size() - start;
  const std::size_t record = layout.record;
  const uint128_t need = static_cast<uint128_t>(points) * record;
  if (need > avail)
    throw FormatError::at_byte(name, start,
                               fmt::format("header declares {} points of {} bytes, but only "
                                           "{} bytes follow the header (truncated file or a "
                                           "wrong count)", points, record, avail));
  if (need < avail)
    throw FormatError::at_byte(name, start + static_cast<std::size_t>(need),
                               fmt::format("{} bytes after the last of {} points: the header "
                                           "declares fewer points than the file holds",
                                           avail - static_cast<std::size_t>(need), points));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + start;
  std::size_t off[3];
  ScalarType ty[3];
  for (const Field& fi : layout.fields)
    if (fi.axis >= 0) {
      off[fi.axis] = fi.offset;
      ty[fi.axis] = fi.type;
    }
  cloud.points.resize(static_cast<Eigen::Index>(points), 3);
  for (Eigen::Index i = 0; i < cloud.points.rows(); ++i) {
    const unsigned char* r = data + static_cast<std::size_t>(i) * record;
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = read_scalar(r + off[a], ty[a], false);
    if (!all_finite(p))
      throw FormatError::at_byte(name, static_cast<std::uint64_t>(start + static_cast<std::size_t>(i) * record),
                                 nonfinite_message("point", static_cast<std::uint64_t>(i), p));
    cloud.points.row(i) << p[0], p[1], p[2];
  }
  cloud.format = "pcd binary";
}

// The points of an ascii body: one line of layout.values_per_point values per point,
// after the DATA line (data_line).
void read_ascii_body(TextLines& lines, std::size_t avail, std::uint64_t data_line, std::uint64_t points,
                     const Layout& layout, const std::string& name, PointCloud& cloud) {
  const std::size_t values_per_point = layout.values_per_point;
  if (static_cast<uint128_t>(points) * (2 * values_per_point) >
      static_cast<uint128_t>(avail) + 1)
    throw FormatError::at_line(name, data_line + 1,
                               fmt::format("header declares {} points of {} values, more than "
                                           "the {} bytes after the header can hold (truncated "
                                           "file or a wrong count)", points, values_per_point,
                                           avail));
  TextLine line;
  cloud.points.resize(static_cast<Eigen::Index>(points), 3);
  for (Eigen::Index i = 0; i < cloud.points.rows(); ++i) {
    if (!lines.next_nonblank(line))
      throw FormatError::at_line(name, lines.next_line_number(),
                                 fmt::format("truncated: the file ends after {} of {} points", i,
                                             points));
    std::string_view rest = line.text, tok;
    double p[3] = {0, 0, 0};
    for (const Field& fi : layout.fields)
      for (std::uint64_t k = 0; k < fi.count; ++k) {
        if (!next_token(rest, tok))
          throw FormatError::at_line(name, line.number,
                                     fmt::format("point index {}: missing value for field '{}' "
                                                 "({} values expected)", i, fi.name,
                                                 values_per_point));
        double v;
        const NumberStatus s = parse_double(tok, v);
        if (s == NumberStatus::not_a_number)
          throw FormatError::at_line(name, line.number,
                                     fmt::format("point index {}: field '{}': expected a number, "
                                                 "found {}", i, fi.name, excerpt(tok)));
        if (fi.axis >= 0) p[fi.axis] = s == NumberStatus::ok ? v : std::numeric_limits<double>::infinity();
      }
    if (next_token(rest, tok))
      throw FormatError::at_line(name, line.number,
                                 fmt::format("point index {}: more than the {} values FIELDS and "
                                             "COUNT declare (next: {})", i, values_per_point,
                                             excerpt(tok)));
    if (!all_finite(p))
      throw FormatError::at_line(name, line.number, nonfinite_message("point", static_cast<std::uint64_t>(i), p));
    cloud.points.row(i) << p[0], p[1], p[2];
  }
  if (lines.next_nonblank(line))
    throw FormatError::at_line(name, line.number,
                               fmt::format("data after the last of {} points: the header "
                                           "declares fewer points than the file holds", points));
  cloud.format = "pcd ascii";
}

}  // namespace

PointCloud read_pcd(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw FormatError(name, "empty file");
  TextLines lines(bytes, name);
  TextLine line;
  const Header h = parse_header(lines, line, name);
  const Layout layout = field_layout(h, name);
  if (h.points == 0) throw FormatError(name, "POINTS is 0: no points");
  const std::size_t start = lines.offset();
  PointCloud cloud;
  cloud.source = name;
  if (h.binary)
    read_binary_body(bytes, start, h.points, layout, name, cloud);
  else
    read_ascii_body(lines, bytes.size() - start, h.data_line, h.points, layout, name, cloud);
  return cloud;
}

}  // namespace cloudrp
