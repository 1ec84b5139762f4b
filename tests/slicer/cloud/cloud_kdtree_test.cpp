#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/compact_kdtree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace cloudrp {
namespace {

CloudPoints random_cloud(int n) {
  std::mt19937_64 rng(9);
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(i, a) = static_cast<double>(rng() % 100000) / 1000.0;
  return p;
}

// A query point in the cloud's box (offset: the box's corner), and every point's
// squared distance to it, by brute force.
struct BruteForce {
  double query[3];
  std::vector<double> all;  // per row
};
BruteForce brute_force(const CloudPoints& p, std::mt19937_64& rng, double offset = 0.0) {
  BruteForce b;
  for (double& c : b.query) c = offset + static_cast<double>(rng() % 100000) / 1000.0;
  const Eigen::RowVector3d qv(b.query[0], b.query[1], b.query[2]);
  b.all.resize(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) b.all[static_cast<std::size_t>(i)] = (p.row(i) - qv).squaredNorm();
  return b;
}

TEST(CloudKdTree, KnnAndRadiusMatchBruteForce) {
  const CloudPoints p = random_cloud(3000);
  const CloudKdTree tree(p);
  std::mt19937_64 rng(10);
  for (int q = 0; q < 100; ++q) {
    const BruteForce bf = brute_force(p, rng);
    const double* query = bf.query;
    const std::vector<double>& all = bf.all;
    std::vector<double> sorted = all;
    std::sort(sorted.begin(), sorted.end());

    std::size_t idx[8];
    double d2[8];
    ASSERT_EQ(tree.knn(query, 8, idx, d2), 8u);
    for (int k = 0; k < 8; ++k) {
      EXPECT_DOUBLE_EQ(d2[k], sorted[static_cast<std::size_t>(k)]);
      EXPECT_DOUBLE_EQ(all[idx[k]], d2[k]);
    }
    const double radius = 6.0;
    const auto within = tree.within(query, radius);
    const auto expected = std::count_if(all.begin(), all.end(), [&](double v) { return v <= radius * radius; });
    EXPECT_EQ(static_cast<std::ptrdiff_t>(within.size()), expected);
    for (const auto& [i, d] : within) EXPECT_DOUBLE_EQ(all[i], d);
  }
}

// The float tree finds the same neighbours (its coordinates are centred, so float's
// rounding is ~1e-5 mm on this 100 mm cloud, far under the spacing) and reports their
// exact double distances, nearest first — also far from the origin, where float
// coordinates would not have told neighbours apart.
TEST(CompactKdTree, KnnMatchesBruteForceAndGivesExactDistances) {
  for (const double offset : {0.0, 1.0e6}) {
    CloudPoints p = random_cloud(3000);
    p.array() += offset;
    const CompactKdTree tree(p);
    std::mt19937_64 rng(10);
    for (int q = 0; q < 100; ++q) {
      const BruteForce bf = brute_force(p, rng, offset);
      const double* query = bf.query;
      const std::vector<double>& all = bf.all;
      std::vector<double> sorted = all;
      std::sort(sorted.begin(), sorted.end());
      for (const std::size_t k : {std::size_t{1}, std::size_t{8}, std::size_t{200}}) {
        std::vector<std::size_t> idx(k);
        std::vector<double> d2(k);
        ASSERT_EQ(tree.knn(query, k, idx.data(), d2.data()), k);
        for (std::size_t j = 0; j < k; ++j) {
          EXPECT_NEAR(d2[j], sorted[j], 1e-9 * (1.0 + sorted[j]));
          EXPECT_EQ(all[idx[j]], d2[j]);
          if (j > 0) {
            EXPECT_LE(d2[j - 1], d2[j]);
          }
        }
      }
    }
  }
}

// knn_among gives knn's very answer, or declines: on a random cloud (where it mostly
// answers), on a lattice (every distance tied many times over) and on a cloud of
// doubled points; its candidates every point within a cube about the query (reach: half
// the cube's side), its guesses none, too small and too large.
TEST(CompactKdTree, KnnAmongIsKnnOrDeclines) {
  CloudPoints lattice(1000, 3), doubled = random_cloud(1000);
  for (int i = 0; i < 1000; ++i) {
    lattice.row(i) << i % 10, i / 10 % 10, i / 100;
    if (i % 2 == 1) doubled.row(i) = doubled.row(i - 1);
  }
  const std::vector<CloudPoints> clouds = {random_cloud(3000), lattice, doubled};
  const double half[] = {30.0, 3.0, 40.0};  // mm
  std::mt19937_64 rng(11);
  int answered[3] = {0, 0, 0}, asked = 0;
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const CloudPoints& p = clouds[c];
    const CompactKdTree tree(p);
    const double box = p.col(0).maxCoeff();
    for (int t = 0; t < 200; ++t) {
      Eigen::RowVector3d q = p.row(static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(p.rows())));
      if (t % 2 == 1)
        for (int a = 0; a < 3; ++a) q(a) = box * static_cast<double>(rng() % 10000) / 10000.0;
      CompactKdTree::Candidates cand;
      for (Eigen::Index i = 0; i < p.rows(); ++i)
        if (((p.row(i) - q).array().abs() < half[c]).all())
          tree.gather(static_cast<std::size_t>(i), static_cast<std::size_t>(i) + 1, cand);
      for (const std::size_t k : {std::size_t{1}, std::size_t{8}, std::size_t{32}})
        for (const float guess : {std::numeric_limits<float>::infinity(), 1e-3f, 1e4f}) {
          std::vector<std::size_t> idx(k), ref_idx(k);
          std::vector<double> d2(k), ref_d2(k);
          float limit2 = guess;
          if (c == 0) ++asked;
          if (!tree.knn_among(q.data(), k, cand, half[c], limit2, idx.data(), d2.data())) continue;
          ++answered[c];
          ASSERT_EQ(tree.knn(q.data(), k, ref_idx.data(), ref_d2.data()), k);
          EXPECT_EQ(idx, ref_idx);
          EXPECT_EQ(d2, ref_d2);
          EXPECT_GT(limit2, 0.0f);
        }
    }
  }
  EXPECT_GT(answered[0], asked * 9 / 10);
  EXPECT_GT(answered[1], 0);  // (where the k-th and the next are not tied)
}

TEST(CompactKdTree, AnEmptyCloudHasNoNeighbours) {
  const CloudPoints p(0, 3);
  const CompactKdTree tree(p);
  const double q[3] = {0, 0, 0};
  std::size_t idx[2];
  double d2[2];
  EXPECT_EQ(tree.knn(q, 2, idx, d2), 0u);
}

TEST(CloudKdTree, AMovedTreeStillAnswers) {
  const CloudPoints p = random_cloud(100);
  CloudKdTree a(p);
  CloudKdTree b = std::move(a);
  const double q[3] = {p(17, 0), p(17, 1), p(17, 2)};
  std::size_t idx;
  double d2;
  ASSERT_EQ(b.knn(q, 1, &idx, &d2), 1u);
  EXPECT_EQ(idx, 17u);
  EXPECT_EQ(d2, 0.0);
}

// leaf_order: every row once, and spatially coherent — consecutive entries are far
// nearer each other than rows taken in file order (here random).
TEST(CloudKdTree, LeafOrderIsAPermutationThatStaysLocal) {
  const CloudPoints p = random_cloud(5000);
  const CloudKdTree tree(p);
  std::vector<std::size_t> order = tree.leaf_order();
  ASSERT_EQ(order.size(), 5000u);
  double step_leaf = 0, step_file = 0;
  for (std::size_t t = 1; t < order.size(); ++t) {
    step_leaf += (p.row(static_cast<Eigen::Index>(order[t])) - p.row(static_cast<Eigen::Index>(order[t - 1]))).norm();
    step_file += (p.row(static_cast<Eigen::Index>(t)) - p.row(static_cast<Eigen::Index>(t - 1))).norm();
  }
  EXPECT_LT(step_leaf, 0.25 * step_file);
  std::sort(order.begin(), order.end());
  for (std::size_t t = 0; t < order.size(); ++t) ASSERT_EQ(order[t], t);
}

TEST(CloudKdTree, EmptyCloud) {
  const CloudPoints p(0, 3);
  const CloudKdTree tree(p);
  const double q[3] = {0, 0, 0};
  std::size_t idx[2];
  double d2[2];
  EXPECT_EQ(tree.knn(q, 2, idx, d2), 0u);
  EXPECT_TRUE(tree.within(q, 1.0).empty());
}

}  // namespace
}  // namespace cloudrp
