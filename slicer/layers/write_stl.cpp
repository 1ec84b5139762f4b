#include "slicer/layers/write_stl.h"

#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/atomic_file.h"
#include "core/format_error.h"
#include "slicer/layers/triangulate_contours.h"

namespace cloudrp {

namespace {

Eigen::Vector3d at(const Point2& p, double z) { return {to_mm(p.x), to_mm(p.y), z}; }

void add_walls(const Path& ring, double z0, double z1, std::vector<Triangle3>& out) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& p = ring[i];
    const Point2& q = ring[(i + 1) % n];
    // Solid on the left of p -> q: the wall faces right, out of the solid.
    out.push_back({at(p, z0), at(q, z0), at(q, z1)});
    out.push_back({at(p, z0), at(q, z1), at(p, z1)});
  }
}

Eigen::Vector3f unit_normal(const Triangle3& t) {
  const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double len = n.norm();
  if (!(len > 0)) return Eigen::Vector3f::Zero();
  return (n / len).cast<float>();
}

void put_f32(std::ostream& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  const char b[4] = {static_cast<char>(u & 0xff), static_cast<char>((u >> 8) & 0xff),
                     static_cast<char>((u >> 16) & 0xff), static_cast<char>(u >> 24)};
  out.write(b, 4);
}

}  // namespace

std::vector<Triangle3> extrude_layers(const LayerStack& stack) {
  std::vector<Triangle3> out;
  for (std::size_t i = 0; i < stack.size(); ++i) {
    const double z0 = stack.z_bottom(i), z1 = stack.layers[i].z_top;
    if (!(z1 > z0)) continue;
    for (const PolygonWithHoles& poly : group_contours(stack.layers[i].contours)) {
      const Triangulation t = triangulate(poly);
      for (const auto& tri : t.triangles) {
        const Point2 &a = t.vertices[tri[0]], &b = t.vertices[tri[1]], &c = t.vertices[tri[2]];
        out.push_back({at(a, z1), at(b, z1), at(c, z1)});  // top: counter-clockwise, +z
        out.push_back({at(a, z0), at(c, z0), at(b, z0)});  // bottom: reversed, -z
      }
      add_walls(poly.outer, z0, z1, out);
      for (const Path& h : poly.holes) add_walls(h, z0, z1, out);
    }
  }
  return out;
}

void write_stl(const LayerStack& stack, std::ostream& out, const StlWriteOptions& options,
               const std::filesystem::path& name) {
  const std::vector<Triangle3> tris = extrude_layers(stack);
  if (options.binary) {
    if (tris.size() > std::numeric_limits<std::uint32_t>::max())
      throw FormatError(name, "too many triangles for binary STL");
    char header[80] = {};
    std::snprintf(header, sizeof header, "cloudrp layer stack: %zu layers, solid %s",
                  stack.size(), options.solid_name.c_str());
    // A binary STL header must not start with "solid": readers take that for ASCII.
    out.write(header, sizeof header);
    const auto n = static_cast<std::uint32_t>(tris.size());
    const char count[4] = {static_cast<char>(n & 0xff), static_cast<char>((n >> 8) & 0xff),
                           static_cast<char>((n >> 16) & 0xff), static_cast<char>(n >> 24)};
    out.write(count, 4);
    for (const Triangle3& t : tris) {
      const Eigen::Vector3f nrm = unit_normal(t);
      for (int k = 0; k < 3; ++k) put_f32(out, nrm[k]);
      for (const Eigen::Vector3d& v : t)
        for (int k = 0; k < 3; ++k) put_f32(out, static_cast<float>(v[k]));
      out.write("\0\0", 2);
    }
  } else {
    std::string solid = options.solid_name.empty() ? "cloudrp" : options.solid_name;
    for (char& c : solid)
      if (c == '\n' || c == '\r' || c == ' ') c = '_';
    out << "solid " << solid << "\n";
    char buf[256];
    for (const Triangle3& t : tris) {
      const Eigen::Vector3f nrm = unit_normal(t);
      std::snprintf(buf, sizeof buf, "  facet normal %.7g %.7g %.7g\n    outer loop\n",
                    static_cast<double>(nrm[0]), static_cast<double>(nrm[1]),
                    static_cast<double>(nrm[2]));
      out << buf;
      for (const Eigen::Vector3d& v : t) {
        std::snprintf(buf, sizeof buf, "      vertex %.9g %.9g %.9g\n", v[0], v[1], v[2]);
        out << buf;
      }
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid " << solid << "\n";
  }
  if (!out) throw FormatError(name, "write failed");
}

void write_stl(const LayerStack& stack, const std::filesystem::path& file,
               const StlWriteOptions& options) {
  AtomicFile f(file, true);
  write_stl(stack, f.stream(), options, file);
  f.commit();
}

}  // namespace cloudrp
