#include "slicer/geometry/contour_validity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "slicer/geometry/clean_contours.h"
#include "slicer/geometry/segment.h"

namespace cloudrp {

namespace {

struct EdgeRef {
  std::uint32_t contour, index;  // edge from vertex index to index+1 (mod n)
};

}  // namespace

std::vector<std::string> contour_problems(const Paths& contours, std::size_t max_problems) {
  std::vector<std::string> out;
  auto report = [&](std::string s) {
    if (out.size() < max_problems) out.push_back(std::move(s));
  };
  std::vector<EdgeRef> edges;
  coord_t lox = 0, loy = 0, hix = 0, hiy = 0;
  bool first = true;
  for (std::uint32_t c = 0; c < contours.size(); ++c) {
    const Path& p = contours[c];
    if (p.size() < 3 || signed_area2(p) == 0) {
      report(fmt::format("contour {} is degenerate ({} vertices, zero area)", c, p.size()));
      continue;
    }
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      edges.push_back({c, i});
      if (first) {
        lox = hix = p[i].x;
        loy = hiy = p[i].y;
        first = false;
      }
      lox = std::min(lox, p[i].x);
      hix = std::max(hix, p[i].x);
      loy = std::min(loy, p[i].y);
      hiy = std::max(hiy, p[i].y);
    }
  }
  if (!edges.empty()) {
    // Grid with about one edge per cell.
    const double ext = std::max(static_cast<double>(hix - lox), static_cast<double>(hiy - loy)) + 1;
    const int n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(edges.size()))));
    const double cell = ext / n + 1;
    auto cx = [&](coord_t x) { return std::min(n - 1, static_cast<int>((x - lox) / cell)); };
    auto cy = [&](coord_t y) { return std::min(n - 1, static_cast<int>((y - loy) / cell)); };
    std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(n) * n);
    auto ends = [&](const EdgeRef& e, Point2& a, Point2& b) {
      const Path& p = contours[e.contour];
      a = p[e.index];
      b = p[(e.index + 1) % p.size()];
    };
    for (std::uint32_t k = 0; k < edges.size(); ++k) {
      Point2 a, b;
      ends(edges[k], a, b);
      for (int y = cy(std::min(a.y, b.y)); y <= cy(std::max(a.y, b.y)); ++y)
        for (int x = cx(std::min(a.x, b.x)); x <= cx(std::max(a.x, b.x)); ++x)
          grid[static_cast<std::size_t>(y) * n + x].push_back(k);
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (const auto& cellv : grid)
      for (std::size_t i = 0; i < cellv.size(); ++i)
        for (std::size_t j = i + 1; j < cellv.size(); ++j)
          pairs.emplace_back(std::min(cellv[i], cellv[j]), std::max(cellv[i], cellv[j]));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [i, j] : pairs) {
      const EdgeRef &e = edges[i], &f = edges[j];
      Point2 a, b, c, d;
      ends(e, a, b);
      ends(f, c, d);
      if (e.contour == f.contour) {
        const std::uint32_t m = static_cast<std::uint32_t>(contours[e.contour].size());
        const bool adjacent = (e.index + 1) % m == f.index || (f.index + 1) % m == e.index;
        if (adjacent) {
          // Adjacent edges share one vertex; they are bad only if they overlap (fold back).
          const Point2& shared = (e.index + 1) % m == f.index ? b : a;
          const Point2& u = (e.index + 1) % m == f.index ? a : b;
          const Point2& v = (e.index + 1) % m == f.index ? d : c;
          if (orientation(u, shared, v) == 0 &&
              (static_cast<int128_t>(u.x - shared.x) * (v.x - shared.x) +
               static_cast<int128_t>(u.y - shared.y) * (v.y - shared.y)) > 0)
            report(fmt::format("contour {} folds back on itself at ({:.6f}, {:.6f}) mm", e.contour,
                               to_mm(shared.x), to_mm(shared.y)));
          continue;
        }
        if (segments_intersect(a, b, c, d))
          report(fmt::format("contour {} crosses itself near ({:.6f}, {:.6f}) mm", e.contour,
                             to_mm(a.x), to_mm(a.y)));
      } else if (segments_intersect(a, b, c, d)) {
        report(fmt::format("contours {} and {} touch or cross near ({:.6f}, {:.6f}) mm", e.contour,
                           f.contour, to_mm(a.x), to_mm(a.y)));
      }
    }
  }
  const std::vector<int> depth = nesting_depths(contours);
  for (std::size_t c = 0; c < contours.size(); ++c) {
    if (contours[c].size() < 3) continue;
    const bool ccw = signed_area2(contours[c]) > 0;
    if (ccw != (depth[c] % 2 == 0))
      report(fmt::format("contour {} is {} but is {} (nesting depth {})", c,
                         ccw ? "counter-clockwise" : "clockwise",
                         depth[c] % 2 == 0 ? "an outer loop" : "a hole", depth[c]));
  }
  return out;
}

}  // namespace cloudrp
