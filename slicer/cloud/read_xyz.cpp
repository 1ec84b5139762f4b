#include "slicer/cloud/read_xyz.h"

#include <fmt/format.h>
#include <vector>

#include "slicer/cloud/finite_point.h"
#include "core/parse_number.h"
#include "core/text_lines.h"
#include "core/format_error.h"

namespace cloudrp {

PointCloud read_xyz(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw FormatError(name, "empty file");
  std::vector<double> xyz;
  xyz.reserve(3 * (bytes.size() / 24 + 1));
  TextLines lines(bytes, name);
  TextLine line;
  while (lines.next(line)) {
    std::string_view text = line.text;
    if (const auto hash = text.find('#'); hash != std::string_view::npos)
      text = text.substr(0, hash);
    std::string_view tok;
    double p[3];
    int k = 0;
    for (; k < 3 && next_token(text, tok); ++k) {
      const NumberStatus s = parse_double(tok, p[k]);
      if (s == NumberStatus::not_a_number)
        throw FormatError::at_line(name, line.number,
                                   fmt::format("column {}: expected a number, found {}", k + 1,
                                               excerpt(tok)));
      if (s == NumberStatus::out_of_range)
        throw FormatError::at_line(name, line.number,
                                   fmt::format("column {}: number out of range: {}", k + 1,
                                               excerpt(tok)));
    }
    if (k == 0) continue;  // blank or comment
    if (k < 3)
      throw FormatError::at_line(name, line.number,
                                 fmt::format("expected 3 numbers (x y z), found {}", k));
    if (!all_finite(p))
      throw FormatError::at_line(name, line.number,
                                 nonfinite_message("point", xyz.size() / 3, p));
    xyz.insert(xyz.end(), p, p + 3);
  }
  if (xyz.empty()) throw FormatError(name, "no points: only blank or comment lines");
  PointCloud cloud;
  cloud.points = Eigen::Map<const CloudPoints>(xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
  cloud.source = name;
  cloud.format = "xyz";
  return cloud;
}

}  // namespace cloudrp
