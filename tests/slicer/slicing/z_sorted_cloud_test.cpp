// ZSortedCloud (slicer/slicing/z_sorted_cloud.h): sorted by z, stable on the original
// index for equal z, coordinates carried along, and range() against brute force for
// half-open and closed-top slabs, with many ties and empty or inverted slabs.
#include "slicer/slicing/z_sorted_cloud.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;

TEST(ZSortedCloud, SortsStablyAndCarriesCoordinates) {
  Rng rng{1};
  const int n = 3000;
  CloudPoints p(n, 3);
  // z on a coarse lattice: many ties, which must keep the original order.
  for (int i = 0; i < n; ++i) p.row(i) << rng.sym(10), rng.sym(10), 0.25 * static_cast<double>(rng.integer(-8, 40));
  const ZSortedCloud c(p);
  ASSERT_EQ(c.size(), static_cast<std::size_t>(n));
  std::vector<char> seen(n, 0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto o = static_cast<Eigen::Index>(c.original_index(i));
    ASSERT_LT(o, n);
    EXPECT_FALSE(seen[static_cast<std::size_t>(o)]) << "index " << o << " twice";
    seen[static_cast<std::size_t>(o)] = 1;
    EXPECT_EQ(c.xyz(i), Eigen::Vector3d(p.row(o).transpose()));
    EXPECT_EQ(c.xy(i), Eigen::Vector2d(p(o, 0), p(o, 1)));
    EXPECT_EQ(c.x(i), p(o, 0));
    if (i > 0) {
      ASSERT_LE(c.z(i - 1), c.z(i));
      if (c.z(i - 1) == c.z(i)) {
        EXPECT_LT(c.original_index(i - 1), c.original_index(i));
      }
    }
  }
  EXPECT_EQ(c.z_min(), p.col(2).minCoeff());
  EXPECT_EQ(c.z_max(), p.col(2).maxCoeff());
}

TEST(ZSortedCloud, RangesMatchBruteForce) {
  Rng rng{2};
  const int n = 2000;
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i)
    p.row(i) << 0, 0, i % 3 ? rng.range(0, 10) : 0.5 * static_cast<double>(rng.integer(0, 20));
  const ZSortedCloud c(p);
  for (int q = 0; q < 2000; ++q) {
    // Slab ends on the lattice (ties at the ends), random, inverted or empty.
    double lo = q % 2 ? 0.5 * static_cast<double>(rng.integer(-2, 22)) : rng.range(-1, 11);
    double hi = q % 3 ? lo + rng.range(0, 3) : 0.5 * static_cast<double>(rng.integer(-2, 22));
    if (q % 7 == 0) hi = lo;
    for (bool closed : {false, true}) {
      const IndexRange r = c.range(lo, hi, closed);
      std::size_t want = 0;
      for (int i = 0; i < n; ++i) want += p(i, 2) >= lo && (closed ? p(i, 2) <= hi : p(i, 2) < hi);
      ASSERT_EQ(r.size(), want) << lo << " " << hi << " closed " << closed;
      EXPECT_LE(r.begin, r.end);
      EXPECT_EQ(r.empty(), want == 0);
      for (std::size_t i = r.begin; i < r.end; ++i) {  // the range is exactly those points
        ASSERT_GE(c.z(i), lo);
        ASSERT_TRUE(closed ? c.z(i) <= hi : c.z(i) < hi);
      }
    }
  }
}

TEST(ZSortedCloud, EmptyCloud) {
  const ZSortedCloud c{CloudPoints(0, 3)};
  EXPECT_EQ(c.size(), 0u);
  EXPECT_EQ(c.z_min(), 0.0);
  EXPECT_EQ(c.z_max(), 0.0);
  EXPECT_TRUE(c.range(-1, 1, true).empty());
}

}  // namespace
}  // namespace cloudrp
