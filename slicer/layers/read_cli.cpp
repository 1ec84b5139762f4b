#include "slicer/layers/read_cli.h"

#include "core/parse_number.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>

#include "core/format_error.h"

namespace cloudrp {

namespace {

constexpr std::size_t kMaxStoredWarnings = 100;

bool is_blank(std::uint8_t c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
bool is_key_char(std::uint8_t c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// A short, printable excerpt of file text for a message.
std::string excerpt(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 24)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (s.size() > 24) out += "...";
  return out;
}

std::string fmt_num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Where something is: a line of ASCII text or a byte of binary geometry.
struct Where {
  bool byte = false;
  std::size_t at = 0;
};

struct Field {
  std::string_view text;
  std::size_t line;
};

struct Command {
  std::string key;     // upper-cased, without "$$"
  std::string params;  // text after '/', comments blanked
  std::size_t line = 0;
};

class CliParser {
 public:
  CliParser(std::span<const std::uint8_t> bytes, const std::filesystem::path& name,
            CliReadReport& report, LayerStack& stack)
      : b_(bytes), name_(name), rep_(report), stack_(stack) {}

  void parse() {
    if (b_.empty()) throw FormatError(name_, "empty file");
    if (b_.size() >= 3 && b_[0] == 0xEF && b_[1] == 0xBB && b_[2] == 0xBF) pos_ = 3;
    stack_.labels.clear();
    parse_header();
    if (rep_.binary)
      parse_binary_geometry();
    else
      parse_ascii_geometry();
    finish();
  }

 private:
  // ---- messages -------------------------------------------------------------------
  [[noreturn]] void fail(Where w, const std::string& what) const {
    if (w.byte) throw FormatError::at_byte(name_, w.at, what);
    throw FormatError::at_line(name_, w.at, what);
  }
  [[noreturn]] void fail_line(std::size_t line, const std::string& what) const {
    fail(Where{false, line}, what);
  }
  void warn(Where w, const std::string& what) {
    ++rep_.warning_count;
    if (rep_.warnings.size() < kMaxStoredWarnings)
      rep_.warnings.push_back((w.byte ? "byte " : "line ") + std::to_string(w.at) + ": " + what);
  }

  // ---- ASCII lexing ---------------------------------------------------------------
  bool eof() const { return pos_ >= b_.size(); }
  bool at_pair(char c) const {
    return pos_ + 1 < b_.size() && b_[pos_] == c && b_[pos_ + 1] == c;
  }
  void skip_comment() {  // at "//": up to the closing "//" or the end of the line
    pos_ += 2;
    while (pos_ < b_.size() && b_[pos_] != '\n') {
      if (at_pair('/')) {
        pos_ += 2;
        return;
      }
      ++pos_;
    }
  }
  void skip_blanks_and_comments() {
    while (!eof()) {
      const std::uint8_t c = b_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_blank(c)) {
        ++pos_;
      } else if (at_pair('/')) {
        skip_comment();
      } else {
        break;
      }
    }
  }
  std::string_view rest_excerpt() const {
    return {reinterpret_cast<const char*>(b_.data()) + pos_,
            std::min<std::size_t>(b_.size() - pos_, 32)};
  }

  // At "$$": reads the key and, after '/', the parameters up to the next "$$" (and, in
  // the header, where every command has a line of its own, up to the end of the line).
  Command read_command(bool multiline) {
    Command cmd;
    cmd.line = line_;
    pos_ += 2;
    while (!eof() && is_key_char(b_[pos_])) {
      cmd.key += static_cast<char>(std::toupper(b_[pos_]));
      ++pos_;
    }
    if (cmd.key.empty()) fail_line(line_, "'$$' not followed by a command name");
    if (cmd.key == "HEADEREND") return cmd;  // binary data may follow at once
    if (eof() || b_[pos_] != '/') return cmd;
    ++pos_;
    if (cmd.key == "USERDATA" && skip_user_data(cmd)) return cmd;
    while (!eof() && !at_pair('$')) {
      if (!multiline && b_[pos_] == '\n') break;
      if (at_pair('/')) {
        skip_comment();
        cmd.params += ' ';
        continue;
      }
      if (b_[pos_] == '\n') ++line_;
      cmd.params += static_cast<char>(b_[pos_]);
      ++pos_;
    }
    return cmd;
  }

  // $$USERDATA/uid,len,data: data is `len` raw bytes. Returns false (nothing consumed)
  // when the parameters do not have that shape; the caller then reads up to the next $$.
  bool skip_user_data(Command& cmd) {
    std::size_t p = pos_, commas = 0, len_start = 0;
    while (p < b_.size() && b_[p] != '\n' && commas < 2) {
      if (b_[p] == ',') {
        if (++commas == 1) len_start = p + 1;
      }
      ++p;
    }
    if (commas < 2) return false;
    std::string_view len_text(reinterpret_cast<const char*>(b_.data()) + len_start,
                              p - 1 - len_start);
    while (!len_text.empty() && is_blank(static_cast<std::uint8_t>(len_text.front())))
      len_text.remove_prefix(1);
    while (!len_text.empty() && is_blank(static_cast<std::uint8_t>(len_text.back())))
      len_text.remove_suffix(1);
    std::uint64_t len = 0;
    if (parse_uint64(len_text, len) != NumberStatus::ok || len > b_.size() - p) {
      warn(Where{false, cmd.line}, "$$USERDATA length not usable; read up to the next $$");
      return false;
    }
    cmd.params.assign(reinterpret_cast<const char*>(b_.data()) + pos_, p - pos_);
    for (std::size_t i = p; i < p + len; ++i) line_ += (b_[i] == '\n');
    pos_ = p + len;
    return true;
  }

  // Splits numeric parameters on commas and/or blanks; "1,,2" and a leading comma are
  // errors, a trailing comma is tolerated.
  void split_fields(const Command& cmd, std::vector<Field>& out) const {
    out.clear();
    const std::string_view s = cmd.params;
    std::size_t line = cmd.line, i = 0;
    bool expect_value = true;
    while (i < s.size()) {
      const auto c = static_cast<std::uint8_t>(s[i]);
      if (c == '\n') {
        ++line;
        ++i;
      } else if (is_blank(c)) {
        ++i;
      } else if (c == ',') {
        if (expect_value) fail_line(line, "$$" + cmd.key + ": empty field");
        expect_value = true;
        ++i;
      } else {
        std::size_t j = i;
        while (j < s.size() && s[j] != ',' && !is_blank(static_cast<std::uint8_t>(s[j]))) ++j;
        out.push_back({s.substr(i, j - i), line});
        expect_value = false;
        i = j;
      }
    }
  }

  double number(const Field& f, const char* what) const {
    double v = 0;
    const NumberStatus st = parse_double(f.text, v);  // core/parse_number.h, as the cloud readers
    if (st == NumberStatus::not_a_number)
      fail_line(f.line, std::string(what) + ": '" + excerpt(f.text) + "' is not a number");
    if (st == NumberStatus::out_of_range || !std::isfinite(v))
      fail_line(f.line, std::string(what) + ": '" + excerpt(f.text) + "' is not finite");
    return v;
  }
  std::int64_t integer(const Field& f, const char* what, double lo, double hi) const {
    const double v = number(f, what);
    if (v != std::floor(v) || v < lo || v > hi)
      fail_line(f.line, std::string(what) + ": '" + excerpt(f.text) +
                            "' is not an integer in [" + fmt_num(lo) + ", " + fmt_num(hi) + "]");
    return static_cast<std::int64_t>(v);
  }

  // ---- header ---------------------------------------------------------------------
  void parse_header() {
    skip_blanks_and_comments();
    if (eof()) fail_line(line_, "no $$HEADERSTART: the file holds only blanks and comments");
    if (!at_pair('$'))
      fail_line(line_, "not a CLI file: expected $$HEADERSTART, found '" +
                           excerpt(rest_excerpt()) + "'");
    Command start = read_command(false);
    if (start.key != "HEADERSTART")
      fail_line(start.line, "expected $$HEADERSTART, found $$" + start.key);
    const std::size_t header_line = start.line;
    bool units_seen = false, format_seen = false;
    std::vector<Field> f;
    for (;;) {
      skip_blanks_and_comments();
      if (eof())
        fail_line(header_line, "no $$HEADEREND: the header that starts here never ends");
      if (!at_pair('$'))
        fail_line(line_, "unexpected text in the header (missing $$HEADEREND?): '" +
                             excerpt(rest_excerpt()) + "'");
      const Command cmd = read_command(false);
      const Where w{false, cmd.line};
      const std::string& k = cmd.key;
      if (k == "HEADEREND") break;
      if (k == "BINARY" || k == "ASCII") {
        rep_.binary = (k == "BINARY");
        format_seen = true;
      } else if (k == "UNITS") {
        split_fields(cmd, f);
        if (f.size() != 1) fail_line(cmd.line, "$$UNITS: expected one number");
        rep_.units = number(f[0], "$$UNITS");
        if (!(rep_.units > 0)) fail_line(cmd.line, "$$UNITS must be positive");
        units_seen = true;
      } else if (k == "VERSION") {
        split_fields(cmd, f);
        if (f.size() != 1) fail_line(cmd.line, "$$VERSION: expected one number");
        rep_.version = static_cast<int>(integer(f[0], "$$VERSION", 0, 1e6));
        if (rep_.version != 200)
          warn(w, "$$VERSION/" + std::to_string(rep_.version) + " (read as 200)");
      } else if (k == "LABEL") {
        read_label(cmd);
      } else if (k == "DATE") {
        rep_.date = trimmed(cmd.params);
      } else if (k == "DIMENSION") {
        split_fields(cmd, f);
        if (f.size() != 6) fail_line(cmd.line, "$$DIMENSION: expected 6 numbers");
        std::array<double, 6> d{};
        for (int i = 0; i < 6; ++i) d[i] = number(f[i], "$$DIMENSION");
        rep_.dimension = d;
      } else if (k == "LAYERS") {
        split_fields(cmd, f);
        if (f.size() != 1) fail_line(cmd.line, "$$LAYERS: expected one number");
        rep_.declared_layers = integer(f[0], "$$LAYERS", 0, 9e15);
      } else if (k == "ALIGN") {
        rep_.aligned = true;
      } else if (k == "USERDATA") {
        // kept out of the stack: nothing in cloudrp uses it
      } else if (k == "HEADERSTART") {
        fail_line(cmd.line, "second $$HEADERSTART before $$HEADEREND");
      } else if (k == "GEOMETRYSTART" || k == "LAYER" || k == "POLYLINE" || k == "HATCHES") {
        fail_line(cmd.line, "missing $$HEADEREND before $$" + k);
      } else {
        warn(w, "unknown header command $$" + k + " skipped");
      }
    }
    if (!units_seen) fail_line(header_line, "the header has no $$UNITS");
    if (!format_seen) {
      // Detect: ASCII geometry starts with "$$GEOMETRYSTART" after blanks and comments.
      const std::size_t save_pos = pos_, save_line = line_;
      skip_blanks_and_comments();
      rep_.binary = !(at_pair('$') && pos_ + 15 <= b_.size() &&
                      upper_equals(pos_ + 2, "GEOMETRYSTART"));
      pos_ = save_pos;
      line_ = save_line;
      warn(Where{false, header_line}, std::string("no $$BINARY or $$ASCII; read as ") +
                                          (rep_.binary ? "binary" : "ASCII"));
    }
  }

  bool upper_equals(std::size_t at, std::string_view word) const {
    if (at + word.size() > b_.size()) return false;
    for (std::size_t i = 0; i < word.size(); ++i)
      if (std::toupper(b_[at + i]) != word[i]) return false;
    return true;
  }

  static std::string trimmed(std::string_view s) {
    while (!s.empty() && is_blank(static_cast<std::uint8_t>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && is_blank(static_cast<std::uint8_t>(s.back()))) s.remove_suffix(1);
    return std::string(s);
  }

  void read_label(const Command& cmd) {
    const std::string_view p = cmd.params;
    const std::size_t comma = p.find(',');
    const std::string id_text = trimmed(p.substr(0, comma));
    const Field id_field{id_text, cmd.line};
    LayerLabel label;
    label.part = static_cast<int>(integer(id_field, "$$LABEL id", -2147483648.0, 2147483647.0));
    label.name = comma == std::string_view::npos ? std::string() : trimmed(p.substr(comma + 1));
    stack_.labels.push_back(std::move(label));
  }

  // ---- geometry, shared -----------------------------------------------------------
  coord_t to_nm(double v_units, Where w) const {
    const double mm = v_units * rep_.units;
    if (!std::isfinite(v_units) || !std::isfinite(mm))
      fail(w, "coordinate " + fmt_num(v_units) + " is not finite");
    if (std::fabs(mm) > kMaxCoordMm)
      fail(w, "coordinate " + fmt_num(mm) + " mm is out of range (|x| <= 1e6 mm)");
    return to_coord(mm);
  }

  void add_layer(double z_units, Where w) {
    const double z = z_units * rep_.units;
    if (!std::isfinite(z_units) || !std::isfinite(z))
      fail(w, "layer " + std::to_string(stack_.layers.size()) + ": z is not finite");
    if (std::fabs(z) > kMaxCoordMm)
      fail(w, "layer " + std::to_string(stack_.layers.size()) + ": z " + fmt_num(z) +
                  " mm is out of range");
    if (!stack_.layers.empty() && z < stack_.layers.back().z_top)
      fail(w, "layer " + std::to_string(stack_.layers.size()) + " at z " + fmt_num(z) +
                  " mm is below layer " + std::to_string(stack_.layers.size() - 1) + " at z " +
                  fmt_num(stack_.layers.back().z_top) + " mm (layers must ascend)");
    Layer l;
    l.z_top = z;
    stack_.layers.push_back(std::move(l));
  }

  Layer& current_layer(Where w, const char* what) {
    if (stack_.layers.empty()) fail(w, std::string(what) + " before the first layer");
    return stack_.layers.back();
  }

  void add_polyline(Where w, std::int64_t id, std::int64_t dir, Path&& pts) {
    Layer& layer = current_layer(w, "polyline");
    const int part = static_cast<int>(id);
    if (dir == 2) {
      if (pts.empty()) {
        warn(w, "open polyline with no points skipped");
        return;
      }
      if (pts.size() < 2) warn(w, "open polyline with a single point");
      rep_.vertices += pts.size();
      ++rep_.open_polylines;
      layer.open_polylines.push_back(OpenPolyline{std::move(pts), part});
      return;
    }
    if (dir != 0 && dir != 1)
      fail(w, "polyline direction " + std::to_string(dir) + " (expected 0, 1 or 2)");
    if (pts.size() >= 2 && pts.back() == pts.front()) pts.pop_back();
    if (pts.empty()) {
      warn(w, "closed polyline with no points skipped");
      return;
    }
    if (pts.size() < 3) {
      warn(w, "closed polyline with " + std::to_string(pts.size()) + " distinct point(s)");
    } else {
      const int128_t a = signed_area2(pts);
      if (a == 0)
        warn(w, "closed polyline of zero area");
      else if ((a > 0) != (dir == 1))
        warn(w, std::string("polyline declared ") +
                    (dir == 1 ? "counter-clockwise (outer) but its points run clockwise"
                              : "clockwise (hole) but its points run counter-clockwise") +
                    "; kept as written");
    }
    rep_.vertices += pts.size();
    ++rep_.contours;
    layer.contours.push_back(Contour{std::move(pts), part});
  }

  void add_hatches(Where w, std::int64_t id, std::vector<Point2>&& ends) {
    Layer& layer = current_layer(w, "hatches");
    rep_.hatch_segments += ends.size() / 2;
    if (!ends.empty()) layer.hatches.push_back(Hatches{std::move(ends), static_cast<int>(id)});
  }

  // ---- ASCII geometry -------------------------------------------------------------
  void parse_ascii_geometry() {
    skip_blanks_and_comments();
    if (eof()) fail_line(line_, "no $$GEOMETRYSTART after the header");
    if (!at_pair('$'))
      fail_line(line_, "unexpected text after $$HEADEREND: '" + excerpt(rest_excerpt()) + "'");
    std::vector<Field> f;
    Command cmd = read_command(true);
    if (cmd.key != "GEOMETRYSTART") {
      if (cmd.key != "LAYER")
        fail_line(cmd.line, "expected $$GEOMETRYSTART, found $$" + cmd.key);
      warn(Where{false, cmd.line}, "no $$GEOMETRYSTART before the first $$LAYER");
      ascii_command(cmd, f);
    }
    for (;;) {
      skip_blanks_and_comments();
      if (eof()) fail_line(line_, "no $$GEOMETRYEND: the file is truncated");
      if (!at_pair('$'))
        fail_line(line_, "unexpected text in the geometry: '" + excerpt(rest_excerpt()) + "'");
      cmd = read_command(true);
      if (cmd.key == "GEOMETRYEND") break;
      ascii_command(cmd, f);
    }
    skip_blanks_and_comments();
    if (!eof()) warn(Where{false, line_}, "text after $$GEOMETRYEND ignored");
  }

  void ascii_command(const Command& cmd, std::vector<Field>& f) {
    const std::string& k = cmd.key;
    if (k == "LAYER") {
      split_fields(cmd, f);
      if (f.size() != 1) fail_line(cmd.line, "$$LAYER: expected one number (z)");
      add_layer(number(f[0], "$$LAYER z"), Where{false, f[0].line});
    } else if (k == "POLYLINE") {
      split_fields(cmd, f);
      if (f.size() < 3) fail_line(cmd.line, "$$POLYLINE: expected id,dir,n,points");
      const auto id = integer(f[0], "$$POLYLINE id", -2147483648.0, 2147483647.0);
      const auto dir = integer(f[1], "$$POLYLINE dir", -2147483648.0, 2147483647.0);
      const auto n = integer(f[2], "$$POLYLINE n", 0, 9e15);
      const std::size_t have = (f.size() - 3) / 2;
      if (static_cast<std::uint64_t>(n) != have || (f.size() - 3) % 2 != 0)
        fail_line(cmd.line, "$$POLYLINE claims " + std::to_string(n) + " points, " +
                                std::to_string(f.size() - 3) + " coordinates follow");
      Path pts;
      pts.reserve(have);
      for (std::size_t i = 0; i < have; ++i) {
        const Field& fx = f[3 + 2 * i];
        const Field& fy = f[4 + 2 * i];
        pts.push_back({to_nm(number(fx, "$$POLYLINE x"), Where{false, fx.line}),
                       to_nm(number(fy, "$$POLYLINE y"), Where{false, fy.line})});
      }
      add_polyline(Where{false, cmd.line}, id, dir, std::move(pts));
    } else if (k == "HATCHES") {
      split_fields(cmd, f);
      if (f.size() < 2) fail_line(cmd.line, "$$HATCHES: expected id,n,segments");
      const auto id = integer(f[0], "$$HATCHES id", -2147483648.0, 2147483647.0);
      const auto n = integer(f[1], "$$HATCHES n", 0, 9e15);
      const std::size_t have = (f.size() - 2) / 4;
      if (static_cast<std::uint64_t>(n) != have || (f.size() - 2) % 4 != 0)
        fail_line(cmd.line, "$$HATCHES claims " + std::to_string(n) + " hatches, " +
                                std::to_string(f.size() - 2) + " coordinates follow");
      std::vector<Point2> ends;
      ends.reserve(2 * have);
      for (std::size_t j = 0; j < 2 * have; ++j) {
        const Field& fx = f[2 + 2 * j];
        const Field& fy = f[3 + 2 * j];
        ends.push_back({to_nm(number(fx, "$$HATCHES x"), Where{false, fx.line}),
                        to_nm(number(fy, "$$HATCHES y"), Where{false, fy.line})});
      }
      add_hatches(Where{false, cmd.line}, id, std::move(ends));
    } else if (k == "HEADERSTART" || k == "HEADEREND" || k == "GEOMETRYSTART") {
      fail_line(cmd.line, "$$" + k + " inside the geometry");
    } else {
      warn(Where{false, cmd.line}, "unknown geometry command $$" + k + " skipped");
    }
  }

  // ---- binary geometry ------------------------------------------------------------
  void need(std::size_t n, std::size_t cmd_at, const char* what) const {
    if (b_.size() - pos_ < n)
      fail(Where{true, cmd_at}, std::string("truncated ") + what + ": needs " +
                                    std::to_string(n) + " bytes, " +
                                    std::to_string(b_.size() - pos_) + " remain");
  }
  std::uint16_t u16() {
    const std::uint16_t v = static_cast<std::uint16_t>(b_[pos_] | (b_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  std::uint32_t u32() {
    const std::uint32_t v = static_cast<std::uint32_t>(b_[pos_]) |
                            (static_cast<std::uint32_t>(b_[pos_ + 1]) << 8) |
                            (static_cast<std::uint32_t>(b_[pos_ + 2]) << 16) |
                            (static_cast<std::uint32_t>(b_[pos_ + 3]) << 24);
    pos_ += 4;
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() {
    const std::uint32_t u = u32();
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }

  // Reads n points (2 values each) of 2- or 4-byte values; the bytes were checked.
  Path binary_points(std::uint64_t n, bool is_long) {
    Path pts;
    pts.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::size_t at = pos_;
      const double x = is_long ? static_cast<double>(f32()) : u16();
      const double y = is_long ? static_cast<double>(f32()) : u16();
      pts.push_back({to_nm(x, Where{true, at}), to_nm(y, Where{true, at})});
    }
    return pts;
  }

  void check_count(std::int64_t n, std::uint64_t bytes_each, std::size_t cmd_at,
                   const char* what) const {
    if (n < 0) fail(Where{true, cmd_at}, std::string(what) + " count " + std::to_string(n) +
                                             " is negative");
    const std::uint64_t bytes = static_cast<std::uint64_t>(n) * bytes_each;  // n < 2^31
    if (bytes > b_.size() - pos_)
      fail(Where{true, cmd_at}, std::string(what) + " claims " + std::to_string(n) +
                                    " (" + std::to_string(bytes) + " bytes), only " +
                                    std::to_string(b_.size() - pos_) + " bytes remain");
  }

  void parse_binary_geometry() {
    while (!eof() && (b_[pos_] == '\r' || b_[pos_] == '\n' || b_[pos_] == ' ' || b_[pos_] == '\t'))
      ++pos_;
    if (at_pair('$') && upper_equals(pos_ + 2, "GEOMETRYSTART")) {
      pos_ += 15;
      while (!eof() && is_blank(b_[pos_])) ++pos_;
    }
    while (!eof()) {
      const std::size_t at = pos_;
      need(2, at, "command");
      const std::uint16_t code = u16();
      if (rep_.aligned) {
        need(2, at, "command padding ($$ALIGN)");
        pos_ += 2;
      }
      switch (code) {
        case 127:
          need(4, at, "layer command");
          add_layer(static_cast<double>(f32()), Where{true, at});
          break;
        case 128:
          need(2, at, "layer command");
          add_layer(u16(), Where{true, at});
          break;
        case 130: {
          need(12, at, "polyline command");
          const std::int32_t id = i32(), dir = i32(), n = i32();
          current_layer(Where{true, at}, "polyline");
          check_count(n, 8, at, "polyline point");
          add_polyline(Where{true, at}, id, dir, binary_points(static_cast<std::uint64_t>(n), true));
          break;
        }
        case 129: {
          need(6, at, "polyline command");
          const std::uint16_t id = u16(), dir = u16(), n = u16();
          current_layer(Where{true, at}, "polyline");
          check_count(n, 4, at, "polyline point");
          add_polyline(Where{true, at}, id, dir, binary_points(n, false));
          break;
        }
        case 132: {
          need(8, at, "hatches command");
          const std::int32_t id = i32(), n = i32();
          current_layer(Where{true, at}, "hatches");
          check_count(n, 16, at, "hatch");
          add_hatches(Where{true, at}, id, binary_points(2 * static_cast<std::uint64_t>(n), true));
          break;
        }
        case 131: {
          need(4, at, "hatches command");
          const std::uint16_t id = u16(), n = u16();
          current_layer(Where{true, at}, "hatches");
          check_count(n, 8, at, "hatch");
          add_hatches(Where{true, at}, id, binary_points(2 * static_cast<std::uint64_t>(n), false));
          break;
        }
        default:
          fail(Where{true, at}, "unknown binary command " + std::to_string(code) +
                                    " (expected 127..132)");
      }
    }
  }

  void finish() {
    rep_.layers = stack_.layers.size();
    if (rep_.declared_layers && static_cast<std::uint64_t>(*rep_.declared_layers) != rep_.layers)
      warn(Where{false, 1}, "$$LAYERS says " + std::to_string(*rep_.declared_layers) +
                                ", the file has " + std::to_string(rep_.layers) + " layers");
    stack_.z_platform = 0.0;
    if (!stack_.layers.empty() && stack_.layers.front().z_top < 0) {
      stack_.z_platform = stack_.layers.front().z_top;
      warn(Where{false, 1}, "first layer below z = 0; platform set to " +
                                fmt_num(stack_.z_platform) + " mm");
    }
  }

  std::span<const std::uint8_t> b_;
  const std::filesystem::path& name_;
  CliReadReport& rep_;
  LayerStack& stack_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace

LayerStack read_cli_from_memory(std::span<const std::uint8_t> bytes,
                                const std::filesystem::path& name, CliReadReport* report) {
  CliReadReport local;
  CliReadReport& rep = report ? *report : local;
  rep = CliReadReport{};
  LayerStack stack;
  CliParser(bytes, name, rep, stack).parse();
  return stack;
}

LayerStack read_cli(const std::filesystem::path& file, CliReadReport* report) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw FormatError(file, "is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FormatError(file, std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw FormatError(file, "read failed");
  return read_cli_from_memory(bytes, file, report);
}

}  // namespace cloudrp
