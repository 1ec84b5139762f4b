// delaunay2 (slicer/geometry/delaunay2.h): the Delaunay triangulation of a few points —
// the empty-circle property and a full cover of the convex hull on random sets, a square,
// and degenerate input (collinear points, duplicates).
#include "slicer/geometry/delaunay2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using P = std::array<double, 2>;

double cross(const P& a, const P& b, const P& c) { return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]); }

// Twice the area of the convex hull (monotone chain).
double hull_area2(std::vector<P> p) {
  std::sort(p.begin(), p.end());
  std::vector<P> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  double a = 0;
  for (std::size_t i = 0; i < h.size(); ++i) a += cross({0, 0}, h[i], h[(i + 1) % h.size()]);
  return a;
}

TEST(Delaunay2, RandomSetsAreCoveredAndNoPointIsInsideACircumcircle) {
  test::Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<P> p;
    const int n = 4 + trial % 20;
    for (int i = 0; i < n; ++i) p.push_back({rng.sym(1.0), rng.sym(1.0)});
    const auto tris = delaunay2(p);
    double area2 = 0;
    for (const auto& t : tris) {
      const P &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
      ASSERT_GT(cross(a, b, c), 0) << "counter-clockwise";
      area2 += cross(a, b, c);
      // The circumcircle holds no other point (up to rounding).
      const double d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
      const double ux = ((a[0] * a[0] + a[1] * a[1]) * (b[1] - c[1]) + (b[0] * b[0] + b[1] * b[1]) * (c[1] - a[1]) +
                         (c[0] * c[0] + c[1] * c[1]) * (a[1] - b[1])) / d;
      const double uy = ((a[0] * a[0] + a[1] * a[1]) * (c[0] - b[0]) + (b[0] * b[0] + b[1] * b[1]) * (a[0] - c[0]) +
                         (c[0] * c[0] + c[1] * c[1]) * (b[0] - a[0])) / d;
      const double r2 = (a[0] - ux) * (a[0] - ux) + (a[1] - uy) * (a[1] - uy);
      for (int i = 0; i < n; ++i) {
        if (i == t[0] || i == t[1] || i == t[2]) continue;
        const double e2 = (p[i][0] - ux) * (p[i][0] - ux) + (p[i][1] - uy) * (p[i][1] - uy);
        EXPECT_GE(e2, r2 * (1 - 1e-9)) << "trial " << trial << " point " << i;
      }
    }
    // Together the triangles tile the convex hull.
    EXPECT_NEAR(area2, hull_area2(p), 1e-9) << "trial " << trial;
  }
}

TEST(Delaunay2, ASquareIsTwoTriangles) {
  const std::vector<P> p{{0, 0}, {1, 0}, {1, 1}, {0, 1.0001}};
  EXPECT_EQ(delaunay2(p).size(), 2u);
}

TEST(Delaunay2, CollinearOrRepeatedPointsGiveNoTriangle) {
  EXPECT_TRUE(delaunay2({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).empty());
  EXPECT_TRUE(delaunay2({{1, 1}, {1, 1}, {1, 1}}).empty());
  EXPECT_TRUE(delaunay2({{0, 0}, {1, 0}}).empty());
  // A repeated point is left out; the rest is triangulated.
  EXPECT_EQ(delaunay2({{0, 0}, {1, 0}, {0, 1}, {0, 0}}).size(), 1u);
}

}  // namespace
}  // namespace cloudrp
