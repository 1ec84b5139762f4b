#include "slicer/cloud/read_ply.h"

#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <vector>

#include "slicer/cloud/binary_scalar.h"
#include "slicer/cloud/finite_point.h"
#include "core/parse_number.h"
#include "core/text_lines.h"
#include "core/format_error.h"

namespace cloudrp {

namespace {

enum class Encoding { ascii, little, big };

struct Property {
  std::string name;
  ScalarType type = ScalarType::float32;  // the item type for a list
  bool is_list = false;
  ScalarType count_type = ScalarType::uint8;
  int axis = -1;  // 0, 1, 2 for the vertex's x, y, z; -1 otherwise
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::uint64_t line = 0;  // header line that declared it
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t data_start = 0;
  std::uint64_t data_first_line = 0;
  int vertex = -1;  // index into elements
};

const char* encoding_name(Encoding e) {
  switch (e) {
    case Encoding::ascii: return "ascii";
    case Encoding::little: return "binary_little_endian";
    case Encoding::big: return "binary_big_endian";
  }
  return "?";
}

Header parse_header(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw FormatError(name, "empty file");
  TextLines lines(bytes, name);
  TextLine line;
  lines.next(line);
  if (trim_blank(line.text) != "ply")
    throw FormatError::at_line(name, 1, "not a PLY file: the first line is " +
                                            excerpt(line.text) + ", not 'ply'");
  Header h;
  bool have_format = false, ended = false;
  while (lines.next(line)) {
    std::string_view rest = line.text, kw;
    if (!next_token(rest, kw)) continue;
    auto fail = [&](const std::string& what) {
      return FormatError::at_line(name, line.number, what);
    };
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      ended = true;
      break;
    }
    std::vector<std::string_view> t;
    for (std::string_view tok; next_token(rest, tok);) t.push_back(tok);
    if (kw == "format") {
      if (have_format) throw fail("a second 'format' line");
      if (t.size() != 2) throw fail("expected 'format ENCODING 1.0'");
      if (t[0] == "ascii") h.encoding = Encoding::ascii;
      else if (t[0] == "binary_little_endian") h.encoding = Encoding::little;
      else if (t[0] == "binary_big_endian") h.encoding = Encoding::big;
      else throw fail("unknown PLY format " + excerpt(t[0]) +
                      " (expected ascii, binary_little_endian or binary_big_endian)");
      if (t[1] != "1.0" && t[1] != "1") throw fail("unsupported PLY version " + excerpt(t[1]));
      have_format = true;
    } else if (kw == "element") {
      if (t.size() != 2) throw fail("expected 'element NAME COUNT'");
      Element e;
      e.name = std::string(t[0]);
      e.line = line.number;
      const NumberStatus s = parse_uint64(t[1], e.count);
      if (s != NumberStatus::ok)
        throw fail("element '" + e.name + "' count " + excerpt(t[1]) +
                   " is not a non-negative integer");
      if (e.name == "vertex") {
        if (h.vertex >= 0) throw fail("a second 'vertex' element");
        h.vertex = static_cast<int>(h.elements.size());
      }
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) throw fail("'property' before any 'element'");
      Property p;
      if (!t.empty() && t[0] == "list") {
        if (t.size() != 4) throw fail("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        const auto ct = ply_scalar_type(t[1]);
        const auto it = ply_scalar_type(t[2]);
        if (!ct) throw fail("unknown property type " + excerpt(t[1]));
        if (!it) throw fail("unknown property type " + excerpt(t[2]));
        if (!is_integer(*ct)) throw fail("list count type " + excerpt(t[1]) + " is not an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(t[3]);
      } else {
        if (t.size() != 2) throw fail("expected 'property TYPE NAME'");
        const auto ty = ply_scalar_type(t[0]);
        if (!ty) throw fail("unknown property type " + excerpt(t[0]));
        p.type = *ty;
        p.name = std::string(t[1]);
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      throw fail("unknown PLY header keyword " + excerpt(kw));
    }
  }
  if (!ended) throw FormatError(name, "PLY header has no 'end_header' line (truncated header?)");
  if (!have_format) throw FormatError(name, "PLY header has no 'format' line");
  if (h.vertex < 0) throw FormatError(name, "PLY header declares no 'vertex' element");
  Element& v = h.elements[static_cast<std::size_t>(h.vertex)];
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Property* found = nullptr;
    for (Property& p : v.props)
      if (p.name == axes[a] && p.axis < 0) {
        found = &p;
        break;
      }
    if (!found)
      throw FormatError::at_line(name, v.line,
                                 std::string("'vertex' element has no '") + axes[a] + "' property");
    if (found->is_list)
      throw FormatError::at_line(name, v.line,
                                 std::string("vertex property '") + axes[a] + "' is a list");
    found->axis = a;
  }
  if (v.count == 0) throw FormatError::at_line(name, v.line, "the 'vertex' element count is 0: no points");
  h.data_start = lines.offset();
  h.data_first_line = lines.next_line_number();
  return h;
}

// Each instance needs at least this many bytes (lists: their count only).
std::uint64_t min_binary_bytes(const Element& e) {
  std::uint64_t b = 0;
  for (const Property& p : e.props) b += scalar_size(p.is_list ? p.count_type : p.type);
  return b;
}

void read_binary(std::string_view bytes, const std::string& name, const Header& h,
                 CloudPoints& pts) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  const bool be = h.encoding == Encoding::big;
  // Never trust the counts before the bytes are there.
  uint128_t need = 0;
  for (const Element& e : h.elements) {
    need += static_cast<uint128_t>(e.count) * min_binary_bytes(e);
    if (need > n - h.data_start)
      throw FormatError::at_byte(
          name, h.data_start,
          fmt::format("header declares {} '{}' elements, more than the {} bytes after the "
                      "header can hold (truncated file or a wrong count)",
                      e.count, e.name, n - h.data_start));
  }
  pts.resize(static_cast<Eigen::Index>(h.elements[static_cast<std::size_t>(h.vertex)].count), 3);

  std::size_t pos = h.data_start;
  for (std::size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const bool is_vertex = static_cast<int>(ei) == h.vertex;
    bool has_list = false;
    for (const Property& p : e.props) has_list |= p.is_list;
    if (!has_list) {
      const std::size_t stride = static_cast<std::size_t>(min_binary_bytes(e));
      // The up-front check counted lists at their minimum; an element after a list may
      // still run past the end.
      if (static_cast<uint128_t>(e.count) * stride > n - pos)
        throw FormatError::at_byte(name, pos,
                                   fmt::format("truncated: {} '{}' elements of {} bytes need "
                                               "more than the {} bytes left",
                                               e.count, e.name, stride, n - pos));
      if (is_vertex) {
        std::size_t off[3] = {0, 0, 0};
        ScalarType ty[3] = {};
        std::size_t o = 0;
        for (const Property& p : e.props) {
          if (p.axis >= 0) {
            off[p.axis] = o;
            ty[p.axis] = p.type;
          }
          o += scalar_size(p.type);
        }
        for (Eigen::Index i = 0; i < pts.rows(); ++i) {
          const unsigned char* row = data + pos + static_cast<std::size_t>(i) * stride;
          double xyz[3];
          for (int a = 0; a < 3; ++a) xyz[a] = read_scalar(row + off[a], ty[a], be);
          if (!all_finite(xyz))
            throw FormatError::at_byte(name, static_cast<std::uint64_t>(row - data), nonfinite_message("vertex", static_cast<std::uint64_t>(i), xyz));
          pts(i, 0) = xyz[0];
          pts(i, 1) = xyz[1];
          pts(i, 2) = xyz[2];
        }
      }
      pos += static_cast<std::size_t>(e.count) * stride;  // fits: checked above
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const std::size_t start = pos;
      double xyz[3] = {0, 0, 0};
      for (const Property& p : e.props) {
        const std::size_t sz = scalar_size(p.is_list ? p.count_type : p.type);
        if (n - pos < sz)
          throw FormatError::at_byte(name, pos,
                                     fmt::format("truncated: '{}' element {} of {} is cut short "
                                                 "at the end of the file", e.name, i, e.count));
        if (!p.is_list) {
          if (p.axis >= 0 && is_vertex) xyz[p.axis] = read_scalar(data + pos, p.type, be);
          pos += sz;
          continue;
        }
        const double c = read_scalar(data + pos, p.count_type, be);
        if (c < 0)
          throw FormatError::at_byte(name, pos,
                                     fmt::format("'{}' element {}: list '{}' has a negative count {}",
                                                 e.name, i, p.name, c));
        pos += sz;
        const auto items = static_cast<std::uint64_t>(c);
        const std::uint64_t isz = scalar_size(p.type);
        if (items > (n - pos) / isz)
          throw FormatError::at_byte(name, pos,
                                     fmt::format("truncated: '{}' element {} of {}: list '{}' "
                                                 "claims {} items, only {} bytes remain",
                                                 e.name, i, e.count, p.name, items, n - pos));
        pos += static_cast<std::size_t>(items * isz);
      }
      if (is_vertex) {
        if (!all_finite(xyz))
          throw FormatError::at_byte(name, start, nonfinite_message("vertex", i, xyz));
        pts.row(static_cast<Eigen::Index>(i)) << xyz[0], xyz[1], xyz[2];
      }
    }
  }
  if (pos != n)
    throw FormatError::at_byte(name, pos,
                               fmt::format("{} bytes after the last element: the header "
                                           "declares fewer elements than the file holds",
                                           n - pos));
}

void read_ascii(std::string_view bytes, const std::string& name, const Header& h,
                CloudPoints& pts) {
  const std::size_t avail = bytes.size() - h.data_start;
  uint128_t need = 0;
  for (const Element& e : h.elements) {
    if (e.props.empty()) continue;
    // Every value takes at least one character and a separator or line end.
    need += static_cast<uint128_t>(e.count) * (2 * e.props.size());
    if (need > static_cast<uint128_t>(avail) + 1)
      throw FormatError::at_line(
          name, h.data_first_line,
          fmt::format("header declares {} '{}' elements, more than the {} bytes after the "
                      "header can hold (truncated file or a wrong count)",
                      e.count, e.name, avail));
  }
  pts.resize(static_cast<Eigen::Index>(h.elements[static_cast<std::size_t>(h.vertex)].count), 3);

  TextLines lines(bytes, name, h.data_start, h.data_first_line);
  TextLine line;
  for (std::size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    if (e.props.empty()) continue;
    const bool is_vertex = static_cast<int>(ei) == h.vertex;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!lines.next_nonblank(line))
        throw FormatError::at_line(name, lines.next_line_number(),
                                   fmt::format("truncated: the file ends after {} of {} '{}' "
                                               "elements", i, e.count, e.name));
      auto fail = [&](const std::string& what) {
        return FormatError::at_line(name, line.number,
                                    fmt::format("'{}' element {}: {}", e.name, i, what));
      };
      std::string_view rest = line.text, tok;
      double xyz[3] = {0, 0, 0};
      for (const Property& p : e.props) {
        if (!next_token(rest, tok)) throw fail("missing value for property '" + p.name + "'");
        if (!p.is_list) {
          double v;
          if (parse_double(tok, v) == NumberStatus::not_a_number)
            throw fail("property '" + p.name + "': expected a number, found " + excerpt(tok));
          if (p.axis >= 0 && is_vertex) xyz[p.axis] = v;
          continue;
        }
        std::uint64_t count = 0;
        if (parse_uint64(tok, count) != NumberStatus::ok)
          throw fail("list '" + p.name + "': count " + excerpt(tok) +
                     " is not a non-negative integer");
        for (std::uint64_t k = 0; k < count; ++k) {
          if (!next_token(rest, tok))
            throw fail(fmt::format("list '{}' claims {} items, the line has {}", p.name, count, k));
          double v;
          if (parse_double(tok, v) == NumberStatus::not_a_number)
            throw fail("list '" + p.name + "': expected a number, found " + excerpt(tok));
        }
      }
      if (next_token(rest, tok))
        throw fail(fmt::format("more values than the {} properties the header declares "
                               "(next: {})", e.props.size(), excerpt(tok)));
      if (is_vertex) {
        if (!all_finite(xyz))
          throw FormatError::at_line(name, line.number, nonfinite_message("vertex", i, xyz));
        pts.row(static_cast<Eigen::Index>(i)) << xyz[0], xyz[1], xyz[2];
      }
    }
  }
  if (lines.next_nonblank(line))
    throw FormatError::at_line(name, line.number,
                               "data after the last element: the header declares fewer "
                               "elements than the file holds");
}

}  // namespace

PointCloud read_ply(std::string_view bytes, const std::string& name) {
  const Header h = parse_header(bytes, name);
  PointCloud cloud;
  if (h.encoding == Encoding::ascii) read_ascii(bytes, name, h, cloud.points);
  else read_binary(bytes, name, h, cloud.points);
  cloud.source = name;
  cloud.format = std::string("ply ") + encoding_name(h.encoding);
  return cloud;
}

}  // namespace cloudrp
