#include "slicer/was/bspline_wavelets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>
#include <vector>

namespace cloudrp {
namespace {

Eigen::MatrixX2d random_coefficients(Eigen::Index m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  Eigen::MatrixX2d c(m, 2);
  for (Eigen::Index i = 0; i < m; ++i) c(i, 0) = u(rng), c(i, 1) = u(rng);
  return c;
}

// Rows of column k of a sparse matrix that hold a nonzero: [first, last].
std::pair<Eigen::Index, Eigen::Index> column_support(const Eigen::SparseMatrix<double>& S,
                                                     Eigen::Index k) {
  Eigen::Index first = S.rows(), last = -1;
  for (Eigen::SparseMatrix<double>::InnerIterator it(S, k); it; ++it)
    if (it.value() != 0.0) first = std::min(first, it.row()), last = std::max(last, it.row());
  return {first, last};
}

TEST(BSplineWavelets, CountsAndLevels) {
  EXPECT_EQ(scaling_count(0), 4);
  EXPECT_EQ(scaling_count(2), 7);
  EXPECT_EQ(scaling_count(10), 1027);
  EXPECT_EQ(wavelet_count(1), 2);
  EXPECT_EQ(level_of_count(35), 5);
  EXPECT_THROW(level_of_count(10), std::invalid_argument);
  EXPECT_THROW(scaling_count(-1), std::invalid_argument);
  EXPECT_THROW(refinement_matrix(0), std::invalid_argument);
  EXPECT_THROW(wavelet_filters(kMaxWaveletLevel + 1), std::invalid_argument);
}

TEST(BSplineWavelets, P2IsTheThesisMatrixExactly) {
  const double e[7][5] = {{16, 0, 0, 0, 0}, {8, 8, 0, 0, 0}, {0, 12, 4, 0, 0}, {0, 3, 10, 3, 0},
                          {0, 0, 4, 12, 0}, {0, 0, 0, 8, 8}, {0, 0, 0, 0, 16}};
  const Eigen::MatrixXd P(refinement_matrix(2));
  ASSERT_EQ(P.rows(), 7);
  ASSERT_EQ(P.cols(), 5);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(P(r, c), e[r][c] / 16.0) << "P2(" << r << "," << c << ")";
}

TEST(BSplineWavelets, PjIsExactDyadicWithTheUniformMaskInside) {
  // Interior columns of P^j are the cubic subdivision mask 1/8 [1 4 6 4 1], exactly.
  for (int j = 4; j <= 12; ++j) {
    const Eigen::SparseMatrix<double> P = refinement_matrix(j);
    for (Eigen::Index k = 3; k + 3 < P.cols(); ++k) {
      const auto [first, last] = column_support(P, k);
      ASSERT_EQ(first, 2 * k - 3) << "j=" << j << " k=" << k;
      ASSERT_EQ(last, 2 * k + 1);
      const double mask[5] = {1, 4, 6, 4, 1};
      for (int r = 0; r < 5; ++r) ASSERT_EQ(P.coeff(first + r, k), mask[r] / 8.0);
    }
    // Every entry is a multiple of 1/16.
    for (Eigen::Index k = 0; k < P.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(P, k); it; ++it)
        ASSERT_EQ(it.value() * 16.0, std::round(it.value() * 16.0));
  }
}

TEST(BSplineWavelets, Q2IsTheThesisMatrixUpToOneScalePerColumn) {
  const double e[7][2] = {{-1368, 0},    {2064, 240},   {-1793, -691}, {1053, 1053},
                          {-691, -1793}, {240, 2064},   {0, -1368}};
  const Eigen::MatrixXd Q(wavelet_matrix(2));
  ASSERT_EQ(Q.rows(), 7);
  ASSERT_EQ(Q.cols(), 2);
  for (int c = 0; c < 2; ++c) {
    Eigen::VectorXd ev(7);
    for (int r = 0; r < 7; ++r) ev(r) = e[r][c];
    const double scale = Q.col(c).dot(ev) / ev.squaredNorm();  // best fit Q ≈ scale · thesis
    EXPECT_LT((Q.col(c) - scale * ev).cwiseAbs().maxCoeff(), 1e-12 * std::abs(scale) * 2064.0);
    // Our normalisation (largest entry +1) is the thesis's 1/2064 exactly.
    EXPECT_NEAR(scale, 1.0 / 2064.0, 1e-15);
  }
}

TEST(BSplineWavelets, GramMatrixIntegratesExactly) {
  for (int j = 0; j <= 10; ++j) {
    const Eigen::SparseMatrix<double> G = gram_matrix(j);
    const Eigen::Index m = scaling_count(j);
    // Partition of unity: Σ_ab <φ_a, φ_b> = ∫ 1 = 1, and Σ_b <φ_a, φ_b> = ∫ φ_a = (t_{a+4} - t_a)/4.
    const Eigen::VectorXd row_sums = G * Eigen::VectorXd::Ones(m);
    double total = 0.0;
    for (Eigen::Index a = 0; a < m; ++a) total += row_sums(a);
    EXPECT_NEAR(total, 1.0, 1e-13) << "j=" << j;
    const double h = 1.0 / static_cast<double>(wavelet_count(j));
    const auto t = [&](Eigen::Index i) { return std::clamp<double>(static_cast<double>(i - 3), 0.0, static_cast<double>(wavelet_count(j))) * h; };
    for (Eigen::Index a = 0; a < m; ++a) EXPECT_NEAR(row_sums(a), (t(a + 4) - t(a)) / 4.0, 1e-15);
    // Symmetric, bandwidth 3.
    EXPECT_LT((Eigen::MatrixXd(G) - Eigen::MatrixXd(G).transpose()).cwiseAbs().maxCoeff(), 1e-18);
    for (Eigen::Index k = 0; k < G.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(G, k); it; ++it)
        EXPECT_LE(std::abs(it.row() - it.col()), 3);
  }
  // A brute-force midpoint-rule integral of one product agrees.
  const int j = 3;
  double brute = 0.0;
  const int steps = 200000;
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd v = scaling_function_values(j, (s + 0.5) / steps);
    brute += v(1) * v(3) / steps;
  }
  EXPECT_NEAR(gram_matrix(j).coeff(1, 3), brute, 1e-9);
}

TEST(BSplineWavelets, WaveletsAreOrthogonalToTheCoarseSpace) {
  for (int j = 2; j <= 8; ++j) {
    const Eigen::SparseMatrix<double> P = refinement_matrix(j), G = gram_matrix(j);
    const Eigen::SparseMatrix<double> Q = wavelet_matrix(j);
    const Eigen::MatrixXd PtG = Eigen::MatrixXd(Eigen::SparseMatrix<double>(P.transpose()) * G);
    const Eigen::MatrixXd R = PtG * Eigen::MatrixXd(Q);
    // Relative to the size of the products that cancel.
    const double scale = PtG.cwiseAbs().maxCoeff() * Eigen::MatrixXd(Q).cwiseAbs().maxCoeff();
    EXPECT_LT(R.cwiseAbs().maxCoeff(), 1e-13 * scale) << "j=" << j;
    // And Q spans a complement: [P | Q] has full rank.
    Eigen::MatrixXd PQ(P.rows(), P.rows());
    PQ << Eigen::MatrixXd(P), Eigen::MatrixXd(Q);
    EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(PQ).rank(), P.rows()) << "j=" << j;
  }
}

TEST(BSplineWavelets, QHasMinimalBandedSupport) {
  for (int j = 1; j <= 10; ++j) {
    const Eigen::SparseMatrix<double> Q = wavelet_matrix(j);
    const Eigen::Index m = Q.rows(), n = Q.cols();
    for (Eigen::Index k = 0; k < n; ++k) {
      // Expected [lo, hi] for the left half; the right half is its mirror image.
      const Eigen::Index kk = k < (n + 1) / 2 ? k : n - 1 - k;
      Eigen::Index lo = 0, hi = 0;
      if (j == 1) lo = 0, hi = 4;
      else if (j == 2) lo = kk, hi = kk + 5;
      else if (j == 3) lo = kk, hi = kk + 7;
      else if (kk <= 2) lo = kk, hi = 7 + 2 * kk;
      else lo = 2 * kk - 3, hi = 2 * kk + 7;
      if (kk != k) std::tie(lo, hi) = std::pair{m - 1 - hi, m - 1 - lo};
      EXPECT_EQ(column_support(Q, k), std::make_pair(lo, hi)) << "j=" << j << " k=" << k;
      EXPECT_EQ(Q.col(k).nonZeros(), hi - lo + 1);
      // Normalised: the largest entry is +1.
      EXPECT_EQ(Eigen::VectorXd(Q.col(k)).maxCoeff(), 1.0);
    }
  }
  // Interior wavelets are the Chui–Wang cubic semi-orthogonal wavelet, up to scale.
  const double cw[11] = {1, -124, 1677, -7904, 18482, -24264, 18482, -7904, 1677, -124, 1};
  const Eigen::SparseMatrix<double> Q = wavelet_matrix(7);
  for (Eigen::Index k = 3; k + 3 < Q.cols(); ++k)
    for (int r = 0; r < 11; ++r)
      ASSERT_NEAR(Q.coeff(2 * k - 3 + r, k), cw[r] / -24264.0, 1e-13) << "k=" << k << " r=" << r;
}

TEST(BSplineWavelets, RefinementReproducesTheSameCurve) {
  for (int j = 1; j <= 10; ++j) {
    const Eigen::MatrixX2d coarse = random_coefficients(scaling_count(j - 1), 100 + j);
    const Eigen::MatrixX2d fine = refinement_matrix(j) * coarse;
    for (int s = 0; s <= 500; ++s) {
      const double u = s / 500.0;
      ASSERT_LT((evaluate_curve(coarse, u) - evaluate_curve(fine, u)).norm(), 1e-12)
          << "j=" << j << " u=" << u;
    }
  }
}

TEST(BSplineWavelets, EndpointsInterpolateAndBasisIsAPartitionOfUnity) {
  const Eigen::MatrixX2d c = random_coefficients(scaling_count(5), 7);
  EXPECT_LT((evaluate_curve(c, 0.0) - c.row(0)).norm(), 1e-15);
  EXPECT_LT((evaluate_curve(c, 1.0) - c.row(c.rows() - 1)).norm(), 1e-13);
  for (double u : {0.0, 0.013, 0.5, 0.77, 1.0})
    EXPECT_NEAR(scaling_function_values(5, u).sum(), 1.0, 1e-15);
  for (Eigen::Index i = 1; i < c.rows(); ++i) EXPECT_LT(greville_abscissa(5, i - 1), greville_abscissa(5, i));
}

TEST(BSplineWavelets, PerfectReconstructionOfRandomData) {
  for (int j = 2; j <= 10; ++j) {
    const Eigen::MatrixX2d c = random_coefficients(scaling_count(j), 200 + j);
    const WaveletSplit s = decompose(c);
    ASSERT_EQ(s.coarse.rows(), scaling_count(j - 1));
    ASSERT_EQ(s.detail.rows(), wavelet_count(j - 1));
    EXPECT_LT((reconstruct(s.coarse, s.detail) - c).cwiseAbs().maxCoeff(), 1e-11) << "j=" << j;
  }
}

TEST(BSplineWavelets, CoarseCurveIsTheLeastSquaresProjection) {
  // <f^j - f^{j-1}, φ^{j-1}_i> = 0 for every i: (P^j)ᵀ G^j (c^j - P^j c^{j-1}) = 0.
  for (int j = 2; j <= 9; ++j) {
    const Eigen::MatrixX2d c = random_coefficients(scaling_count(j), 300 + j);
    const WaveletSplit s = decompose(c);
    const Eigen::SparseMatrix<double> P = refinement_matrix(j);
    const Eigen::MatrixX2d r = Eigen::SparseMatrix<double>(P.transpose()) * gram_matrix(j) * (c - P * s.coarse);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-12) << "j=" << j;
  }
}

TEST(BSplineWavelets, AnalysisFiltersInvertTheSynthesisFilters) {
  for (int j : {1, 2, 3, 6}) {
    const AnalysisFilters af = analysis_filters(j);
    const Eigen::MatrixXd P(refinement_matrix(j)), Q(wavelet_matrix(j));
    EXPECT_LT((af.A * P - Eigen::MatrixXd::Identity(P.cols(), P.cols())).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((af.B * Q - Eigen::MatrixXd::Identity(Q.cols(), Q.cols())).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((af.A * Q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((af.B * P).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(BSplineWavelets, MultiLevelDecompositionRoundTripsAndCoarseCurvesHaveNoDetail) {
  const Eigen::MatrixX2d c = random_coefficients(scaling_count(9), 9);
  const MultiResolution mr = decompose_to_level(c, 3);
  ASSERT_EQ(mr.scaling.size(), 7u);
  ASSERT_EQ(mr.detail.size(), 6u);
  Eigen::MatrixX2d up = mr.scaling.front();
  for (std::size_t k = 0; k < mr.detail.size(); ++k) up = reconstruct(up, mr.detail[k]);
  EXPECT_LT((up - c).cwiseAbs().maxCoeff(), 1e-10);
  // A curve that lives in V^3, refined to level 9, decomposes to itself with zero details.
  Eigen::MatrixX2d coarse = random_coefficients(scaling_count(3), 10), fine = coarse;
  for (int j = 4; j <= 9; ++j) fine = refinement_matrix(j) * fine;
  const MultiResolution mc = decompose_to_level(fine, 3);
  EXPECT_LT((mc.scaling.front() - coarse).cwiseAbs().maxCoeff(), 1e-10);
  for (const auto& d : mc.detail) EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_THROW(decompose_to_level(c, 10), std::invalid_argument);
  EXPECT_THROW(reconstruct(mr.scaling.front(), mr.detail[1]), std::invalid_argument);
}

TEST(BSplineWavelets, FiltersAreSharedSafelyBetweenThreads) {
  const Eigen::MatrixX2d c = random_coefficients(scaling_count(11), 11);
  std::vector<Eigen::MatrixX2d> out(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < out.size(); ++t)
    threads.emplace_back([&, t] { const WaveletSplit s = decompose(c); out[t] = reconstruct(s.coarse, s.detail); });
  for (auto& th : threads) th.join();
  for (const auto& o : out) EXPECT_EQ(o, out.front());  // deterministic, same bits
  EXPECT_LT((out.front() - c).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace cloudrp
