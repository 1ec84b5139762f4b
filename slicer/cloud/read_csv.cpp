#include "slicer/cloud/read_csv.h"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <vector>

#include "slicer/cloud/finite_point.h"
#include "core/parse_number.h"
#include "core/text_lines.h"
#include "core/format_error.h"

namespace cloudrp {

namespace {

// Cuts the next field off the front of rest (RFC 4180 quoting: a field in double quotes
// may hold the separator; "" inside it is a literal quote, left as is). `more` says
// whether a separator followed. Blanks around a field are dropped.
std::string_view next_field(std::string_view& rest, char sep, bool& more) {
  std::size_t i = 0;
  while (i < rest.size() && is_blank_char(rest[i])) ++i;
  std::string_view field;
  std::size_t end;  // index of the separator, or npos
  if (i < rest.size() && rest[i] == '"') {
    std::size_t j = i + 1;
    while (j < rest.size() && !(rest[j] == '"' && (j + 1 >= rest.size() || rest[j + 1] != '"')))
      j += rest[j] == '"' ? 2 : 1;
    field = rest.substr(i + 1, std::min(j, rest.size()) - (i + 1));
    end = j < rest.size() ? rest.find(sep, j + 1) : std::string_view::npos;
  } else {
    end = rest.find(sep, i);
    field = trim_blank(rest.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i));
  }
  more = end != std::string_view::npos;
  rest = more ? rest.substr(end + 1) : std::string_view{};
  return trim_blank(field);
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  bool more = true;
  while (more) out.push_back(next_field(line, sep, more));
  return out;
}

bool is_comment(std::string_view line) {
  line = trim_blank(line);
  return line.empty() || line.front() == '#';
}

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

}  // namespace

PointCloud read_csv(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw FormatError(name, "empty file");
  TextLines lines(bytes, name);
  TextLine line;
  bool found = false;
  while (lines.next(line))
    if (!is_comment(line.text)) {
      found = true;
      break;
    }
  if (!found) throw FormatError(name, "no points: only blank or comment lines");

  const char sep = line.text.find(';') != std::string_view::npos ? ';' : ',';
  if (line.text.find(sep) == std::string_view::npos)
    throw FormatError::at_line(name, line.number,
                               "no ',' or ';' separator: not a CSV file? " + excerpt(line.text));
  const bool decimal_comma = sep == ';';
  std::size_t col[3] = {0, 1, 2};
  std::vector<double> xyz;
  xyz.reserve(3 * (bytes.size() / 24 + 1));

  const std::vector<std::string_view> first = split(line.text, sep);
  double probe;
  bool have_line = true;
  if (parse_double(first[0], probe, decimal_comma) == NumberStatus::not_a_number) {
    // A header: find the columns by name.
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      std::size_t k = 0;
      for (; k < first.size(); ++k) {
        std::string n = lower(first[k]);
        if (n.rfind("//", 0) == 0) n = lower(trim_blank(std::string_view(n).substr(2)));
        if (n == axes[a]) break;
      }
      if (k == first.size()) {
        std::string names;
        for (std::size_t j = 0; j < first.size() && j < 12; ++j)
          names += (j ? ", " : "") + excerpt(first[j], 16);
        throw FormatError::at_line(name, line.number,
                                   fmt::format("header has no '{}' column (columns: {})",
                                               axes[a], names));
      }
      col[a] = k;
    }
    have_line = false;
  }
  const std::size_t need = std::max({col[0], col[1], col[2]}) + 1;

  std::vector<std::string_view> fields;
  fields.reserve(need);
  for (;;) {
    if (!have_line) {
      if (!lines.next(line)) break;
      if (is_comment(line.text)) continue;
    }
    have_line = false;
    // Cut only the fields that are needed.
    fields.clear();
    std::string_view rest = line.text;
    for (bool more = true; more && fields.size() < need;)
      fields.push_back(next_field(rest, sep, more));
    if (fields.size() < need)
      throw FormatError::at_line(name, line.number,
                                 fmt::format("expected at least {} fields separated by '{}', "
                                             "found {}", need, sep, fields.size()));
    double p[3];
    for (int a = 0; a < 3; ++a) {
      const std::string_view f = fields[col[a]];
      const NumberStatus s = parse_double(f, p[a], decimal_comma);
      if (s != NumberStatus::ok)
        throw FormatError::at_line(name, line.number,
                                   fmt::format("column {} ({}): {} {}", col[a] + 1,
                                               "xyz"[a],
                                               s == NumberStatus::out_of_range
                                                   ? "number out of range:"
                                                   : "expected a number, found",
                                               excerpt(f)));
    }
    if (!all_finite(p))
      throw FormatError::at_line(name, line.number, nonfinite_message("point", xyz.size() / 3, p));
    xyz.insert(xyz.end(), p, p + 3);
  }
  if (xyz.empty()) throw FormatError(name, "no points: a header but no data lines");
  PointCloud cloud;
  cloud.points = Eigen::Map<const CloudPoints>(xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
  cloud.source = name;
  cloud.format = "csv";
  return cloud;
}

}  // namespace cloudrp
