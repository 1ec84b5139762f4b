// find_neighbourhood S^1 and S^i: the radius grows along straight data, stops before a
// corner would bend the neighbourhood beyond eps, the walking direction continues the
// curve, and every search ends within its iteration cap.
#include "slicer/ansas/find_neighbourhood.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp::ansas {
namespace {

using test::Rng;  // splitmix64: the same numbers on every platform

// Points along the polyline a -> b -> c at spacing sp with noise +-w in x and y.
std::vector<Vec2> polyline(const std::vector<Vec2>& v, double sp, double w, std::uint64_t seed) {
  Rng rng{seed};
  std::vector<Vec2> p;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const double len = (v[k + 1] - v[k]).norm();
    for (double s = 0; s < len; s += sp)
      p.push_back(v[k] + (s / len) * (v[k + 1] - v[k]) + Vec2(rng.sym(w), rng.sym(w)));
  }
  return p;
}

double max_distance_to_line(const std::vector<Vec2>& pts, const Neighbourhood& nb) {
  const Vec2 n(-nb.lin.direction.y(), nb.lin.direction.x());
  double worst = 0;
  for (int i : nb.idx)
    worst = std::max(worst, std::fabs((pts[static_cast<std::size_t>(i)] - nb.lin.centroid).dot(n)));
  return worst;
}

struct Fixture {
  std::vector<Vec2> pts;
  PointGrid grid;
  std::vector<int> chain;
  AnsasResolved p;
  Fixture(std::vector<Vec2> q, double eps)
      : pts(std::move(q)), grid(pts, 0.05), chain(pts.size(), 0),
        p(resolve_ansas_params(pts, eps, 0.0, {})) {}
  RemainingSet set() const { return {pts, grid, chain, 0}; }
};

TEST(AnsasNeighbourhood, S1GrowsAlongAStraightBand) {
  Fixture f(polyline({{-3, 0}, {3, 0}}, 0.003, 0.01, 1), 0.05);
  SearchCounters c;
  const Neighbourhood nb = find_neighbourhood_s1(f.set(), {0, 0}, f.p.initial_radius, f.p, c);
  ASSERT_TRUE(nb.found);
  EXPECT_TRUE(nb.admissible);
  EXPECT_GE(nb.radius, 5.0 * f.p.initial_radius);
  EXPECT_GT(c.grows, 0);
  EXPECT_LE(max_distance_to_line(f.pts, nb), 0.05);
}

TEST(AnsasNeighbourhood, S1StopsBeforeACornerBendsItBeyondEps) {
  // IP 0.4 from a right-angle corner; a circle reaching far past it would hold the other leg.
  const double eps = 0.05;
  Fixture f(polyline({{-3, 0}, {0.4, 0}, {0.4, 3}}, 0.003, 0.01, 2), eps);
  SearchCounters c;
  const Neighbourhood nb = find_neighbourhood_s1(f.set(), {0, 0}, f.p.initial_radius, f.p, c);
  ASSERT_TRUE(nb.found);
  EXPECT_TRUE(nb.admissible);
  // rho* bounds variance, not the maximum: a few points of the other leg may remain (the
  // walk's verification shortens the segment for them), but only a few.
  int other_leg = 0;
  for (int i : nb.idx) other_leg += f.pts[static_cast<std::size_t>(i)].y() > 0.03;  // 3 x noise
  std::printf("corner: R %.3f, %d of %zu points on the other leg, max deviation %.4f\n",
              nb.radius, other_leg, nb.idx.size(), max_distance_to_line(f.pts, nb));
  EXPECT_LT(other_leg, static_cast<int>(nb.idx.size()) / 20);
  EXPECT_LT(nb.radius, 0.4 + eps);
  EXPECT_GT(nb.radius, 0.2);  // but it did grow towards the corner
}

TEST(AnsasNeighbourhood, SiContinuesAlongACurveAndFitsWithinEps) {
  // A circle band, points behind the start already taken off C (as the walk leaves them).
  const double eps = 0.08;
  std::vector<Vec2> ring;
  Rng rng{3};
  for (int i = 0; i < 4000; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + rng.uniform()) / 4000;
    ring.push_back(2.0 * Vec2(std::cos(a), std::sin(a)) + Vec2(rng.sym(0.01), rng.sym(0.01)));
  }
  Fixture f(ring, eps);
  const Vec2 start(2.0, 0.0), tangent(0.0, 1.0);
  for (int i = 0; i < static_cast<int>(f.grid.size()); ++i)
    if (f.pts[static_cast<std::size_t>(i)].y() < f.p.sweep_radius) f.grid.remove(i);
  SearchCounters c;
  const Neighbourhood nb = find_neighbourhood_si(f.set(), start, tangent, f.p.initial_radius, f.p, c);
  ASSERT_TRUE(nb.found);
  EXPECT_TRUE(nb.admissible);
  EXPECT_GT(nb.direction.dot(tangent), 0.9);
  EXPECT_NEAR((nb.centre - start).norm(), nb.radius, 1e-12);  // centred at P_start + R s
  EXPECT_LE(max_distance_to_line(f.pts, nb), eps);
  EXPECT_GT(nb.radius, f.p.initial_radius);
}

TEST(AnsasNeighbourhood, SiWithNothingAheadFindsNothing) {
  Fixture f(polyline({{-3, 0}, {0, 0}}, 0.003, 0.01, 4), 0.05);
  for (int i = 0; i < static_cast<int>(f.grid.size()); ++i)
    if (f.pts[static_cast<std::size_t>(i)].x() > -1.0) f.grid.remove(i);
  SearchCounters c;
  const Neighbourhood nb = find_neighbourhood_si(f.set(), {0, 0}, {1, 0}, f.p.initial_radius, f.p, c);
  EXPECT_FALSE(nb.found);
}

TEST(AnsasNeighbourhood, EverySearchEndsWithinItsIterationCap) {
  Fixture f(polyline({{-3, 0}, {0.4, 0}, {0.4, 3}}, 0.003, 0.01, 5), 0.05);
  f.p.max_iterations = 2;
  SearchCounters c;
  const Neighbourhood nb = find_neighbourhood_s1(f.set(), {0, 0}, f.p.initial_radius, f.p, c);
  EXPECT_TRUE(nb.found);
  EXPECT_EQ(c.iteration_caps, 1);
  EXPECT_LE(c.grows + c.shrinks, 2);
}

}  // namespace
}  // namespace cloudrp::ansas
