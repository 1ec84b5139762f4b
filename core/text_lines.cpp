#include "core/text_lines.h"

#include <cstring>
#include <utility>

#include "core/format_error.h"

namespace cloudrp {

TextLines::TextLines(std::string_view bytes, std::string name, std::size_t start,
                     std::uint64_t first_line, std::size_t max_line_bytes)
    : bytes_(bytes), name_(std::move(name)), pos_(start < bytes.size() ? start : bytes.size()),
      line_(first_line), max_line_(max_line_bytes) {}

bool TextLines::next(TextLine& line) {
  if (pos_ >= bytes_.size()) return false;
  const std::size_t remaining = bytes_.size() - pos_;
  const std::size_t scan = remaining < max_line_ + 2 ? remaining : max_line_ + 2;
  const char* begin = bytes_.data() + pos_;
  const void* nl = std::memchr(begin, '\n', scan);
  std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin)
                       : remaining;
  if (!nl && remaining > scan) len = scan;  // no newline within the cap
  std::size_t text_len = len;
  if (text_len > 0 && begin[text_len - 1] == '\r') --text_len;
  if (text_len > max_line_)
    throw FormatError::at_line(name_, line_,
                               "longer than " + std::to_string(max_line_) +
                                   " bytes: not a text file?");
  line.text = std::string_view(begin, text_len);
  line.number = line_++;
  line.offset = pos_;
  pos_ += nl ? len + 1 : len;
  return true;
}

bool TextLines::next_nonblank(TextLine& line) {
  while (next(line))
    if (!is_blank_line(line.text)) return true;
  return false;
}

std::string excerpt(std::string_view s, std::size_t max_chars) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  std::size_t shown = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (shown >= max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
    ++shown;
  }
  out += "'";
  return out;
}

}  // namespace cloudrp
