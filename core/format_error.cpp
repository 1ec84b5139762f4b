#include "core/format_error.h"

#include <algorithm>

namespace cloudrp {

std::string FormatError::compose(const std::filesystem::path& f, Where w, std::uint64_t at,
                                 const std::string& what) {
  std::string s = f.string();
  if (s.empty()) s = "<input>";
  s += ": ";
  if (w == Where::line) s += "line " + std::to_string(at) + ": ";
  if (w == Where::byte) s += "byte " + std::to_string(at) + ": ";
  s += what;
  // One line, always: a message never carries a raw newline from file content.
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

}  // namespace cloudrp
