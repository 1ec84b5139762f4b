// format_error.h — the one error type of the file-format layer (clouds and layer files).
//
// what() is one line: "FILE: WHERE: WHAT", e.g.
//   "scan.ply: line 12: expected 3 numbers, found 2"
//   "part.cli: byte 4711: polyline claims 9000000 points, only 32 bytes remain"
// WHERE is optional. Thrown by every reader and writer; the app prints it and exits 1.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace cloudrp {

class FormatError : public std::runtime_error {
 public:
  enum class Where { none, line, byte };

  FormatError(const std::filesystem::path& file, const std::string& what)
      : std::runtime_error(compose(file, Where::none, 0, what)), file_(file), what_(what) {}
  FormatError(const std::filesystem::path& file, Where where, std::uint64_t at,
              const std::string& what)
      : std::runtime_error(compose(file, where, at, what)),
        file_(file), what_(what), where_(where), at_(at) {}

  const std::filesystem::path& file() const { return file_; }
  const std::string& problem() const { return what_; }
  Where where() const { return where_; }
  std::uint64_t at() const { return at_; }

  static FormatError at_line(const std::filesystem::path& f, std::uint64_t line,
                             const std::string& what) {
    return FormatError(f, Where::line, line, what);
  }
  static FormatError at_byte(const std::filesystem::path& f, std::uint64_t byte,
                             const std::string& what) {
    return FormatError(f, Where::byte, byte, what);
  }

 private:
  static std::string compose(const std::filesystem::path& f, Where w, std::uint64_t at,
                             const std::string& what);

  std::filesystem::path file_;
  std::string what_;
  Where where_ = Where::none;
  std::uint64_t at_ = 0;
};

}  // namespace cloudrp
