// text_lines.h — the line cursor every text reader (PLY/PCD headers, ASCII data, XYZ,
// CSV) walks a file with.
//
// TextLines walks a byte buffer line by line: a line ends at '\n'; a trailing '\r' is
// dropped (CRLF files); the last line need not end in '\n'. Lines are numbered from 1 and
// a line longer than max_line_bytes (default 1 MiB) throws FormatError naming the file and
// line ("line 3: longer than 1048576 bytes: not a text file?"), so a binary blob fed to a
// text reader fails at once instead of being scanned as one huge line. O(bytes), memchr.
//
// next_token(rest, tok) cuts the next run of non-blank characters (blank: ' ', '\t',
// '\v', '\f', '\r') off the front of rest. excerpt(s) renders bytes for an error
// message: quoted, at most ~24 characters, non-printable bytes as \xNN.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cloudrp {

inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

struct TextLine {
  std::string_view text;     // the line without its '\n' / "\r\n"
  std::uint64_t number = 0;  // 1-based line number in the file
  std::size_t offset = 0;    // byte offset of the line's first character
};

class TextLines {
 public:
  // bytes: the whole file; start: byte offset to begin at, which is the first character of
  // line first_line. The buffer must outlive the cursor (lines are views into it).
  TextLines(std::string_view bytes, std::string name, std::size_t start = 0,
            std::uint64_t first_line = 1, std::size_t max_line_bytes = kMaxLineBytes);

  // Next line; false at the end of the buffer. Throws FormatError for an over-long line.
  bool next(TextLine& line);
  // Next line that is not blank (only whitespace); false at the end.
  bool next_nonblank(TextLine& line);

  std::size_t offset() const { return pos_; }             // first byte not yet read
  std::uint64_t next_line_number() const { return line_; }  // number of the next line
  const std::string& name() const { return name_; }

 private:
  std::string_view bytes_;
  std::string name_;
  std::size_t pos_;
  std::uint64_t line_;
  std::size_t max_line_;
};

inline bool is_blank_char(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline bool next_token(std::string_view& rest, std::string_view& tok) {
  std::size_t i = 0;
  while (i < rest.size() && is_blank_char(rest[i])) ++i;
  if (i == rest.size()) {
    rest = {};
    return false;
  }
  std::size_t j = i;
  while (j < rest.size() && !is_blank_char(rest[j])) ++j;
  tok = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return true;
}

inline std::string_view trim_blank(std::string_view s) {
  while (!s.empty() && is_blank_char(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank_char(s.back())) s.remove_suffix(1);
  return s;
}

inline bool is_blank_line(std::string_view s) { return trim_blank(s).empty(); }

std::string excerpt(std::string_view s, std::size_t max_chars = 24);

}  // namespace cloudrp
