// simplify_loop (slicer/geometry/simplify_loop.h): the output is a subsequence of the
// input's vertices, and every input vertex lies within the tolerance of the output edge
// that spans it; on known shapes the expected vertices survive.
#include "slicer/geometry/simplify_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_segment_distance;
using test::Rng;
using V2 = Eigen::Vector2d;

// Indices of out's vertices in `in`, if out is a (cyclic) subsequence of in — the same
// vertices in the same order, starting anywhere; empty otherwise. in's vertices are
// distinct here, so equality identifies them.
std::vector<std::size_t> subsequence(const std::vector<V2>& in, const std::vector<V2>& out) {
  const std::size_t n = in.size();
  const std::size_t s = static_cast<std::size_t>(std::find(in.begin(), in.end(), out[0]) - in.begin());
  std::vector<std::size_t> idx;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n && s < n && j < out.size(); ++k)
    if (in[(s + k) % n] == out[j]) idx.push_back((s + k) % n), ++j;
  if (j != out.size()) idx.clear();
  return idx;
}

// The largest distance of an input vertex to the output edge between the kept vertices
// around it (cyclically).
double worst_deviation(const std::vector<V2>& in, const std::vector<V2>& out,
                       const std::vector<std::size_t>& idx) {
  double worst = 0;
  const std::size_t n = in.size(), m = idx.size();
  for (std::size_t e = 0; e < m; ++e) {
    const std::size_t a = idx[e], b = idx[(e + 1) % m];
    for (std::size_t k = (a + 1) % n; k != b; k = (k + 1) % n)
      worst = std::max(worst, bf_segment_distance(in[k], out[e], out[(e + 1) % m]));
  }
  return worst;
}

void check(const std::vector<V2>& in, double tol, const char* what) {
  const std::vector<V2> out = simplify_loop(in, tol);
  ASSERT_FALSE(out.empty()) << what;
  const std::vector<std::size_t> idx = subsequence(in, out);
  ASSERT_EQ(idx.size(), out.size()) << what << ": not a subsequence";
  EXPECT_LE(worst_deviation(in, out, idx), tol * (1 + 1e-12)) << what;
}

std::vector<V2> noisy_circle(double r, int n, double noise, Rng& rng) {
  std::vector<V2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    p.push_back((r + rng.sym(noise)) * V2(std::cos(a), std::sin(a)) + V2(3, -1));
  }
  return p;
}

TEST(SimplifyLoop, NoisyCirclesStayWithinTheTolerance) {
  Rng rng{1};
  for (double tol : {1e-4, 1e-3, 0.01, 0.1, 1.0}) {
    check(noisy_circle(10, 2000, 0.01, rng), tol, "noisy circle");
    check(noisy_circle(0.5, 300, 0.0, rng), tol, "small circle");
  }
  // The tolerance buys vertices: a coarser tolerance keeps fewer.
  const std::vector<V2> c = noisy_circle(10, 2000, 0.001, rng);
  EXPECT_LT(simplify_loop(c, 0.1).size(), simplify_loop(c, 0.01).size());
  EXPECT_LT(simplify_loop(c, 0.01).size(), 200u);
}

TEST(SimplifyLoop, RandomStarShapedLoopsStayWithinTheTolerance) {
  Rng rng{2};
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<V2> p;
    const int n = 10 + static_cast<int>(rng.index(500));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.5 * rng.uniform()) / n;
      p.push_back(rng.range(1, 5) * V2(std::cos(a), std::sin(a)));
    }
    check(p, rng.range(1e-3, 2.0), "star");
  }
}

TEST(SimplifyLoop, ASquareSampledDenselyKeepsItsCorners) {
  std::vector<V2> sq;
  for (int k = 0; k < 40; ++k) sq.push_back(V2(0.25 * k, 0));
  for (int k = 0; k < 40; ++k) sq.push_back(V2(10, 0.25 * k));
  for (int k = 0; k < 40; ++k) sq.push_back(V2(10 - 0.25 * k, 10));
  for (int k = 0; k < 40; ++k) sq.push_back(V2(0, 10 - 0.25 * k));
  std::rotate(sq.begin(), sq.begin() + 13, sq.end());  // start mid-edge
  const std::vector<V2> out = simplify_loop(sq, 1e-6);
  ASSERT_EQ(out.size(), 4u);
  for (const V2& corner : {V2(0, 0), V2(10, 0), V2(10, 10), V2(0, 10)})
    EXPECT_NE(std::find(out.begin(), out.end(), corner), out.end()) << corner.transpose();
  check(sq, 1e-6, "square");
}

TEST(SimplifyLoop, SmallAndDegenerateLoops) {
  const std::vector<V2> tri{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_EQ(simplify_loop(tri, 10.0), tri);  // three vertices or fewer: unchanged
  const std::vector<V2> same(5, V2(2, 2));
  const std::vector<V2> one = simplify_loop(same, 0.1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], V2(2, 2));
  // A thin loop within tolerance of its long diagonal keeps at least that diagonal's ends.
  const std::vector<V2> thin{{0, 0}, {5, 0.001}, {10, 0}, {5, -0.001}};
  check(thin, 0.01, "thin");
}

}  // namespace
}  // namespace cloudrp
