// wavelet_curve_bench — the polygon of a 2,000-point sorted loop with 10,000 data points
// (ε = 0.05 mm), on a smooth flower and on a 5-tip star, with its parts (decomposition,
// point-to-polygon distances through the segment grid) and a baseline measured in the same
// run: the brute-force distance of every data point to the finished polygon, O(#D × #P),
// the work a verification pass would cost without the grid. Compare ratios, not times.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "slicer/geometry/segment.h"
#include "slicer/was/bspline_wavelets.h"
#include "slicer/was/resample_loop.h"
#include "slicer/was/segment_grid.h"
#include "slicer/was/wavelet_curve.h"

namespace {

using cloudrp::WaveletCurve;
using Eigen::Index;

constexpr double kTol = 0.05;

struct Loop {
  Eigen::MatrixX2d sorted, data;
};

// r(t) on [0, 2π): the sorted loop (2000 points, ±0.1 ε along the normal) and the data
// (10000 points in a band ±0.4 ε), deterministic.
template <class Radius>
Loop make_loop(Radius radius, unsigned seed) {
  constexpr int kDense = 20000;
  std::vector<Eigen::Vector2d> curve(kDense);
  for (int k = 0; k < kDense; ++k) {
    const double t = 2 * std::numbers::pi * k / kDense;
    curve[static_cast<std::size_t>(k)] = radius(t) * Eigen::Vector2d(std::cos(t), std::sin(t));
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, kDense - 1);
  const auto normal = [&](int k) {
    const Eigen::Vector2d d = curve[static_cast<std::size_t>((k + 1) % kDense)] -
                              curve[static_cast<std::size_t>((k + kDense - 1) % kDense)];
    return Eigen::Vector2d(-d.y(), d.x()).normalized();
  };
  Loop loop;
  loop.sorted.resize(2000, 2);
  for (int i = 0; i < 2000; ++i) {
    const int k = i * (kDense / 2000);
    loop.sorted.row(i) = (curve[static_cast<std::size_t>(k)] + 0.1 * kTol * u(rng) * normal(k)).transpose();
  }
  loop.data.resize(10000, 2);
  for (int i = 0; i < 10000; ++i) {
    const int k = pick(rng);
    loop.data.row(i) = (curve[static_cast<std::size_t>(k)] + 0.4 * kTol * u(rng) * normal(k)).transpose();
  }
  return loop;
}

const Loop& flower() {
  static const Loop loop = make_loop([](double t) { return 2.0 + 0.4 * std::cos(5 * t); }, 1);
  return loop;
}

const Loop& star() {  // 5 sharp tips: r linear in the angle between tip (2.0) and notch (0.8)
  static const Loop loop = make_loop(
      [](double t) {
        const double sector = 2 * std::numbers::pi / 5, x = std::fmod(t, sector) / sector;
        return 2.0 - 1.2 * (1.0 - std::abs(2.0 * x - 1.0));
      },
      2);
  return loop;
}

void report(benchmark::State& state, const WaveletCurve& wc) {
  state.counters["vertices"] = static_cast<double>(wc.stats.vertices);
  state.counters["max_dist_mm"] = wc.stats.max_distance;
  state.counters["outside"] = static_cast<double>(wc.stats.points_outside);
  state.counters["lifts"] = static_cast<double>(wc.stats.lifts);
}

void BM_WaveletCurve_Flower(benchmark::State& state) {
  const Loop& loop = flower();
  WaveletCurve wc;
  for (auto _ : state) {
    wc = cloudrp::wavelet_curve(loop.sorted, loop.data, kTol);
    benchmark::DoNotOptimize(wc.polygon.data());
  }
  report(state, wc);
}
BENCHMARK(BM_WaveletCurve_Flower)->Unit(benchmark::kMillisecond);

void BM_WaveletCurve_Star(benchmark::State& state) {
  const Loop& loop = star();
  WaveletCurve wc;
  for (auto _ : state) {
    wc = cloudrp::wavelet_curve(loop.sorted, loop.data, kTol);
    benchmark::DoNotOptimize(wc.polygon.data());
  }
  report(state, wc);
}
BENCHMARK(BM_WaveletCurve_Star)->Unit(benchmark::kMillisecond);

void BM_DecomposeLevel11To3(benchmark::State& state) {
  const Eigen::MatrixX2d c = cloudrp::resample_closed_loop(flower().sorted, cloudrp::scaling_count(11));
  for (auto _ : state) {
    const cloudrp::MultiResolution mr = cloudrp::decompose_to_level(c, 3);
    benchmark::DoNotOptimize(mr.scaling.front().data());
  }
}
BENCHMARK(BM_DecomposeLevel11To3)->Unit(benchmark::kMillisecond);

void BM_DistancesThroughGrid(benchmark::State& state) {
  const Loop& loop = flower();
  const Eigen::MatrixX2d poly = cloudrp::wavelet_curve(loop.sorted, loop.data, kTol).polygon;
  for (auto _ : state) {
    const cloudrp::SegmentGrid grid(poly, true);
    double worst = 0.0;
    for (Index i = 0; i < loop.data.rows(); ++i)
      worst = std::max(worst, grid.nearest(loop.data.row(i).transpose()).distance);
    benchmark::DoNotOptimize(worst);
  }
}
BENCHMARK(BM_DistancesThroughGrid)->Unit(benchmark::kMillisecond);

void BM_BaselineBruteForceDistances(benchmark::State& state) {
  const Loop& loop = flower();
  const Eigen::MatrixX2d poly = cloudrp::wavelet_curve(loop.sorted, loop.data, kTol).polygon;
  const Index n = poly.rows();
  for (auto _ : state) {
    double worst = 0.0;
    for (Index i = 0; i < loop.data.rows(); ++i) {
      const Eigen::Vector2d p = loop.data.row(i).transpose();
      double best = std::numeric_limits<double>::infinity();
      for (Index e = 0; e < n; ++e)
        best = std::min(best, cloudrp::point_segment_distance(p, poly.row(e).transpose(),
                                                              poly.row((e + 1) % n).transpose(),
                                                              cloudrp::DistanceRounding::from_start));
      worst = std::max(worst, best);
    }
    benchmark::DoNotOptimize(worst);
  }
  state.counters["edges"] = static_cast<double>(n);
}
BENCHMARK(BM_BaselineBruteForceDistances)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
