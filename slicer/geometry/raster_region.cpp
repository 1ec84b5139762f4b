#include "slicer/geometry/raster_region.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

#include "slicer/geometry/simplify_loop.h"

namespace cloudrp {

namespace {

class Bitmap {
 public:
  Bitmap(int nx, int ny) : nx_(nx), ny_(ny), bits_(static_cast<std::size_t>(nx) * ny, 0) {}
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool at(int x, int y) const {
    return x >= 0 && y >= 0 && x < nx_ && y < ny_ && bits_[static_cast<std::size_t>(y) * nx_ + x];
  }
  void set(int x, int y, bool v) { bits_[static_cast<std::size_t>(y) * nx_ + x] = v; }

  // Square (Chebyshev) dilation or erosion by r cells, separable.
  Bitmap morph(int r, bool dilate) const {
    Bitmap tmp(nx_, ny_), out(nx_, ny_);
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) {
        bool v = !dilate;
        for (int d = -r; d <= r; ++d) {
          const bool b = at(x + d, y);
          v = dilate ? (v || b) : (v && b);
        }
        tmp.set(x, y, v);
      }
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) {
        bool v = !dilate;
        for (int d = -r; d <= r; ++d) {
          const bool b = tmp.at(x, y + d);
          v = dilate ? (v || b) : (v && b);
        }
        out.set(x, y, v);
      }
    return out;
  }

 private:
  int nx_, ny_;
  std::vector<std::uint8_t> bits_;
};

}  // namespace

std::vector<Loop2d> raster_region(const std::vector<Eigen::Vector2d>& pts, double cell,
                                  int close_cells) {
  if (pts.empty() || !(cell > 0)) return {};
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int margin = close_cells + 2;
  for (;;) {
    const double nx = std::ceil((hi.x() - lo.x()) / cell) + 1 + 2 * margin;
    const double ny = std::ceil((hi.y() - lo.y()) / cell) + 1 + 2 * margin;
    if (nx * ny <= 4.0e6) break;
    cell *= 1.5;
  }
  const Eigen::Vector2d origin = lo - Eigen::Vector2d::Constant(margin * cell);
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)) + 1 + 2 * margin;
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)) + 1 + 2 * margin;
  Bitmap bm(nx, ny);
  for (const auto& p : pts) {
    const int x = static_cast<int>((p.x() - origin.x()) / cell);
    const int y = static_cast<int>((p.y() - origin.y()) / cell);
    bm.set(std::clamp(x, 0, nx - 1), std::clamp(y, 0, ny - 1), true);
  }
  if (close_cells > 0) bm = bm.morph(close_cells, true).morph(close_cells, false);
  CellGrid grid{nx, ny, origin, cell, std::vector<std::uint8_t>(static_cast<std::size_t>(nx) * ny, 0)};
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) grid.on[static_cast<std::size_t>(y) * nx + x] = bm.at(x, y);
  return trace_cells(std::move(grid));
}

std::vector<Loop2d> trace_cells(CellGrid grid) {
  std::vector<Loop2d> loops;
  const int nx = grid.nx, ny = grid.ny;
  const double cell = grid.cell;
  const Eigen::Vector2d origin = grid.origin;
  struct View {
    CellGrid& g;
    bool at(int x, int y) const {
      return x >= 0 && y >= 0 && x < g.nx && y < g.ny && g.on[static_cast<std::size_t>(y) * g.nx + x];
    }
    void set(int x, int y, bool v) { g.on[static_cast<std::size_t>(y) * g.nx + x] = v; }
  } bm{grid};
  // No two cells may meet at a corner only (a 2×2 checkerboard): fill one of the empty
  // pair, so that neither the region nor its holes touch themselves at a vertex.
  for (int y = 0; y + 1 < ny; ++y)
    for (int x = 0; x + 1 < nx; ++x) {
      const bool a = bm.at(x, y), b = bm.at(x + 1, y), c = bm.at(x, y + 1), d = bm.at(x + 1, y + 1);
      if (a == d && b == c && a != b) bm.set(a ? x + 1 : x, y, true);
    }

  // Directed boundary edges, filled cell on the left; keyed by start vertex.
  using V = std::pair<int, int>;
  std::multimap<V, V> edges;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (!bm.at(x, y)) continue;
      if (!bm.at(x, y - 1)) edges.insert({{x, y}, {x + 1, y}});
      if (!bm.at(x + 1, y)) edges.insert({{x + 1, y}, {x + 1, y + 1}});
      if (!bm.at(x, y + 1)) edges.insert({{x + 1, y + 1}, {x, y + 1}});
      if (!bm.at(x - 1, y)) edges.insert({{x, y + 1}, {x, y}});
    }
  // Follow edges into loops; at a vertex with two ways out (cells touching diagonally)
  // turn left, which keeps the diagonal cells in separate loops.
  while (!edges.empty()) {
    auto it = edges.begin();
    const V start = it->first;
    V prev = start, cur = it->second;
    edges.erase(it);
    std::vector<V> verts{start};
    while (cur != start) {
      verts.push_back(cur);
      auto range = edges.equal_range(cur);
      if (range.first == range.second) break;  // cannot happen on a closed boundary
      auto pick = range.first;
      if (std::next(range.first) != range.second) {
        const int dx = cur.first - prev.first, dy = cur.second - prev.second;
        const V left{cur.first - dy, cur.second + dx};
        for (auto e = range.first; e != range.second; ++e)
          if (e->second == left) pick = e;
      }
      prev = cur;
      cur = pick->second;
      edges.erase(pick);
    }
    // Drop collinear vertices, convert to mm.
    Loop2d loop;
    const std::size_t n = verts.size();
    for (std::size_t i = 0; i < n; ++i) {
      const V& a = verts[(i + n - 1) % n];
      const V& b = verts[i];
      const V& c = verts[(i + 1) % n];
      const long cross = static_cast<long>(b.first - a.first) * (c.second - b.second) -
                         static_cast<long>(b.second - a.second) * (c.first - b.first);
      if (cross != 0) loop.emplace_back(origin.x() + b.first * cell, origin.y() + b.second * cell);
    }
    if (loop.size() >= 3) loops.push_back(simplify_loop(loop, 0.5 * cell));
  }
  return loops;
}

}  // namespace cloudrp
