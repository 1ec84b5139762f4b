#include "slicer/cloud/write_cloud.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <vector>

#include "slicer/cloud/finite_point.h"
#include "core/atomic_file.h"
#include "core/format_error.h"

namespace cloudrp {

namespace {

void check_finite(const CloudPoints& p, const std::string& name) {
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double xyz[3] = {p(i, 0), p(i, 1), p(i, 2)};
    if (!all_finite(xyz))
      throw FormatError(name, "cannot write: " + nonfinite_message("point", static_cast<std::uint64_t>(i), xyz));
  }
}

// Buffered writes: format into memory, flush in large blocks.
class Chunked {
 public:
  explicit Chunked(std::ostream& out) : out_(out) {}
  ~Chunked() { flush(); }
  Chunked(const Chunked&) = delete;
  Chunked& operator=(const Chunked&) = delete;
  fmt::memory_buffer& buf() { return buf_; }
  void maybe_flush() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }
  template <class T>
  void put_binary(T v, bool big_endian) {
    auto u = std::bit_cast<std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>(v);
    if (big_endian) {
      if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
      else u = __builtin_bswap64(u);
    }
    char b[sizeof u];
    std::memcpy(b, &u, sizeof u);
    buf_.append(b, b + sizeof u);
  }

 private:
  std::ostream& out_;
  fmt::memory_buffer buf_;
};

void check_stream(std::ostream& out, const std::string& name) {
  if (!out) throw FormatError(name, "write failed (disk full?)");
}

}  // namespace

void write_ply(std::ostream& out, const CloudPoints& p, const PlyWriteOptions& o,
               const std::string& name) {
  check_finite(p, name);
  const bool extra = !o.extra_name.empty();
  if (extra && o.extra_values.size() != p.rows())
    throw FormatError(name, fmt::format("cannot write: {} values for property '{}', {} points",
                                        o.extra_values.size(), o.extra_name, p.rows()));
  const char* enc = o.encoding == PlyEncoding::ascii                  ? "ascii"
                    : o.encoding == PlyEncoding::binary_little_endian ? "binary_little_endian"
                                                                      : "binary_big_endian";
  const char* type = o.double_precision ? "double" : "float";
  Chunked w(out);
  fmt::format_to(std::back_inserter(w.buf()), "ply\nformat {} 1.0\n", enc);
  if (!o.comment.empty()) fmt::format_to(std::back_inserter(w.buf()), "comment {}\n", o.comment);
  fmt::format_to(std::back_inserter(w.buf()),
                 "element vertex {}\nproperty {} x\nproperty {} y\nproperty {} z\n", p.rows(),
                 type, type, type);
  if (extra) fmt::format_to(std::back_inserter(w.buf()), "property float {}\n", o.extra_name);
  fmt::format_to(std::back_inserter(w.buf()), "end_header\n");
  const bool be = o.encoding == PlyEncoding::binary_big_endian;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (o.encoding == PlyEncoding::ascii) {
      if (o.double_precision)
        fmt::format_to(std::back_inserter(w.buf()), "{} {} {}", p(i, 0), p(i, 1), p(i, 2));
      else
        fmt::format_to(std::back_inserter(w.buf()), "{} {} {}", static_cast<float>(p(i, 0)),
                       static_cast<float>(p(i, 1)), static_cast<float>(p(i, 2)));
      if (extra) fmt::format_to(std::back_inserter(w.buf()), " {}", static_cast<float>(o.extra_values[i]));
      w.buf().push_back('\n');
    } else {
      for (int a = 0; a < 3; ++a) {
        if (o.double_precision) w.put_binary(p(i, a), be);
        else w.put_binary(static_cast<float>(p(i, a)), be);
      }
      if (extra) w.put_binary(static_cast<float>(o.extra_values[i]), be);
    }
    w.maybe_flush();
  }
  w.flush();
  check_stream(out, name);
}

void write_xyz(std::ostream& out, const CloudPoints& p, const std::string& name) {
  check_finite(p, name);
  Chunked w(out);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    fmt::format_to(std::back_inserter(w.buf()), "{} {} {}\n", p(i, 0), p(i, 1), p(i, 2));
    w.maybe_flush();
  }
  w.flush();
  check_stream(out, name);
}

void write_csv(std::ostream& out, const CloudPoints& p, const std::string& name) {
  check_finite(p, name);
  Chunked w(out);
  fmt::format_to(std::back_inserter(w.buf()), "x,y,z\n");
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    fmt::format_to(std::back_inserter(w.buf()), "{},{},{}\n", p(i, 0), p(i, 1), p(i, 2));
    w.maybe_flush();
  }
  w.flush();
  check_stream(out, name);
}

void write_pcd(std::ostream& out, const CloudPoints& p, PcdEncoding e, const std::string& name) {
  check_finite(p, name);
  Chunked w(out);
  fmt::format_to(std::back_inserter(w.buf()),
                 "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
                 "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {}\nHEIGHT 1\n"
                 "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA {}\n",
                 p.rows(), p.rows(), e == PcdEncoding::ascii ? "ascii" : "binary");
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (e == PcdEncoding::ascii) {
      fmt::format_to(std::back_inserter(w.buf()), "{} {} {}\n", static_cast<float>(p(i, 0)),
                     static_cast<float>(p(i, 1)), static_cast<float>(p(i, 2)));
    } else {
      for (int a = 0; a < 3; ++a) w.put_binary(static_cast<float>(p(i, a)), false);
    }
    w.maybe_flush();
  }
  w.flush();
  check_stream(out, name);
}

void write_ply(const std::filesystem::path& path, const CloudPoints& p, const PlyWriteOptions& o) {
  AtomicFile f(path, true);
  write_ply(f.stream(), p, o, path.string());
  f.commit();
}

void write_xyz(const std::filesystem::path& path, const CloudPoints& p) {
  AtomicFile f(path, true);
  write_xyz(f.stream(), p, path.string());
  f.commit();
}

void write_csv(const std::filesystem::path& path, const CloudPoints& p) {
  AtomicFile f(path, true);
  write_csv(f.stream(), p, path.string());
  f.commit();
}

void write_pcd(const std::filesystem::path& path, const CloudPoints& p, PcdEncoding e) {
  AtomicFile f(path, true);
  write_pcd(f.stream(), p, e, path.string());
  f.commit();
}

void write_cloud(const std::filesystem::path& path, const CloudPoints& p) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".xyz" || ext == ".txt") write_xyz(path, p);
  else if (ext == ".csv") write_csv(path, p);
  else if (ext == ".pcd") write_pcd(path, p, PcdEncoding::binary);
  else write_ply(path, p);
}

}  // namespace cloudrp
