#include "slicer/geometry/delaunay2.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cloudrp {

namespace {

struct Tri {
  int a, b, c;  // counter-clockwise
  double cx, cy, r2;  // circumcircle
};

double orient(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

bool make_tri(const std::vector<std::array<double, 2>>& p, int a, int b, int c, Tri& t) {
  if (orient(p[a], p[b], p[c]) < 0) std::swap(b, c);
  const double ax = p[a][0], ay = p[a][1];
  const double bx = p[b][0] - ax, by = p[b][1] - ay, cx = p[c][0] - ax, cy = p[c][1] - ay;
  const double d = 2.0 * (bx * cy - by * cx);
  if (!(std::fabs(d) > 0)) return false;
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
  t = {a, b, c, ax + ux, ay + uy, ux * ux + uy * uy};
  return true;
}

}  // namespace

std::vector<std::array<int, 3>> delaunay2(const std::vector<std::array<double, 2>>& in) {
  std::vector<std::array<int, 3>> out;
  const int n = static_cast<int>(in.size());
  if (n < 3) return out;
  double x0 = in[0][0], x1 = x0, y0 = in[0][1], y1 = y0;
  for (const auto& q : in) {
    x0 = std::min(x0, q[0]);
    x1 = std::max(x1, q[0]);
    y0 = std::min(y0, q[1]);
    y1 = std::max(y1, q[1]);
  }
  const double ext = std::max(x1 - x0, y1 - y0);
  if (!(ext > 0) || !std::isfinite(ext)) return out;
  // Working copy: the input, then the super-triangle's three corners.
  std::vector<std::array<double, 2>> p(in);
  const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1), big = 1e4 * ext;  // far enough that no hull edge is lost to it
  p.push_back({mx - big, my - big});
  p.push_back({mx + big, my - big});
  p.push_back({mx, my + big});
  std::vector<Tri> tris;
  Tri t0;
  make_tri(p, n, n + 1, n + 2, t0);
  tris.push_back(t0);
  const double dup2 = std::pow(1e-12 * ext, 2);
  std::vector<std::array<int, 2>> edges;
  for (int i = 0; i < n; ++i) {
    bool dup = false;
    for (int j = 0; j < i && !dup; ++j) {
      const double dx = p[i][0] - p[j][0], dy = p[i][1] - p[j][1];
      dup = dx * dx + dy * dy <= dup2;
    }
    if (dup) continue;
    // Remove the triangles whose circumcircle holds p[i]; keep the cavity's boundary.
    edges.clear();
    std::vector<Tri> keep;
    keep.reserve(tris.size() + 2);
    for (const Tri& t : tris) {
      const double dx = p[i][0] - t.cx, dy = p[i][1] - t.cy;
      if (dx * dx + dy * dy < t.r2) {
        edges.push_back({t.a, t.b});
        edges.push_back({t.b, t.c});
        edges.push_back({t.c, t.a});
      } else {
        keep.push_back(t);
      }
    }
    // An edge shared by two removed triangles is inside the cavity.
    for (std::size_t e = 0; e < edges.size(); ++e) {
      bool shared = false;
      for (std::size_t f = 0; f < edges.size() && !shared; ++f)
        shared = f != e && edges[f][0] == edges[e][1] && edges[f][1] == edges[e][0];
      if (shared) continue;
      Tri t;
      if (make_tri(p, edges[e][0], edges[e][1], i, t)) keep.push_back(t);
    }
    tris.swap(keep);
  }
  for (const Tri& t : tris)
    if (t.a < n && t.b < n && t.c < n) out.push_back({t.a, t.b, t.c});
  return out;
}

}  // namespace cloudrp
