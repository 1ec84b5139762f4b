#include "slicer/geometry/simplify_loop.h"

#include <cmath>

#include "slicer/geometry/segment.h"

namespace cloudrp {

namespace {
using V = Eigen::Vector2d;

// Keep-flags for the open chain loop[a..b] (indices mod n), iterative DP.
void dp(const std::vector<V>& p, std::size_t a, std::size_t b, double tol2,
        std::vector<char>& keep) {
  const std::size_t n = p.size();
  std::vector<std::pair<std::size_t, std::size_t>> stack{{a, b}};
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    stack.pop_back();
    const std::size_t len = (j + n - i) % n;
    if (len < 2) continue;
    double worst = -1;
    std::size_t w = i;
    for (std::size_t s = 1; s < len; ++s) {
      const std::size_t k = (i + s) % n;
      const double d2 = point_segment_distance2(p[k], p[i], p[j], DistanceRounding::via_closest);
      if (d2 > worst) {
        worst = d2;
        w = k;
      }
    }
    if (worst > tol2) {
      keep[w] = 1;
      stack.push_back({i, w});
      stack.push_back({w, j});
    }
  }
}
}  // namespace

std::vector<V> simplify_loop(const std::vector<V>& loop, double tol) {
  const std::size_t n = loop.size();
  if (n <= 3) return loop;
  std::size_t a = 0;
  double far = -1;
  for (std::size_t i = 0; i < n; ++i)
    if (double d = (loop[i] - loop[0]).squaredNorm(); d > far) far = d, a = i;
  std::size_t b = a;
  far = -1;
  for (std::size_t i = 0; i < n; ++i)
    if (double d = (loop[i] - loop[a]).squaredNorm(); d > far) far = d, b = i;
  if (a == b) return {loop[0]};
  std::vector<char> keep(n, 0);
  keep[a] = keep[b] = 1;
  dp(loop, a, b, tol * tol, keep);
  dp(loop, b, a, tol * tol, keep);
  std::vector<V> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(loop[i]);
  return out;
}

}  // namespace cloudrp
