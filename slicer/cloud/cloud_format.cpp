#include "slicer/cloud/cloud_format.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/parse_number.h"
#include "core/text_lines.h"

namespace cloudrp {

std::string_view to_string(CloudFormat f) {
  switch (f) {
    case CloudFormat::automatic: return "auto";
    case CloudFormat::ply: return "ply";
    case CloudFormat::xyz: return "xyz";
    case CloudFormat::csv: return "csv";
    case CloudFormat::pcd: return "pcd";
  }
  return "?";
}

std::optional<CloudFormat> cloud_format_from_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return CloudFormat::ply;
  if (ext == ".pcd") return CloudFormat::pcd;
  if (ext == ".csv") return CloudFormat::csv;
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".asc") return CloudFormat::xyz;
  return std::nullopt;
}

namespace {

bool starts_with_word(std::string_view line, std::string_view word) {
  if (line.substr(0, word.size()) != word) return false;
  return line.size() == word.size() || is_blank_char(line[word.size()]);
}

// The first line that is neither blank nor a '#' comment, within the first 64 KiB;
// false if there is none or the bytes are not text (a NUL or other control byte).
bool first_data_line(std::string_view bytes, std::string_view& out) {
  const std::size_t limit = std::min<std::size_t>(bytes.size(), 64 * 1024);
  std::size_t pos = 0;
  while (pos < limit) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end > limit) end = limit;
    std::string_view line = trim_blank(bytes.substr(pos, end - pos));
    for (char c : line) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t') return false;
    }
    if (!line.empty() && line.front() != '#') {
      out = line;
      return true;
    }
    pos = end + 1;
  }
  return false;
}

}  // namespace

std::optional<CloudFormat> detect_cloud_format(std::string_view bytes) {
  if (bytes.size() >= 4 && bytes.substr(0, 3) == "ply" && (bytes[3] == '\n' || bytes[3] == '\r'))
    return CloudFormat::ply;
  if (bytes.substr(0, 6) == "# .PCD") return CloudFormat::pcd;
  std::string_view line;
  if (!first_data_line(bytes, line)) return std::nullopt;
  if (starts_with_word(line, "VERSION") || starts_with_word(line, "FIELDS"))
    return CloudFormat::pcd;
  if (line.find(',') != std::string_view::npos || line.find(';') != std::string_view::npos)
    return CloudFormat::csv;
  std::string_view rest = line, tok;
  double v = 0;
  if (next_token(rest, tok) && parse_double(tok, v) != NumberStatus::not_a_number)
    return CloudFormat::xyz;
  return std::nullopt;
}

}  // namespace cloudrp
