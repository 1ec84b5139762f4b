// ANSAS contour construction speed: a 10k-point noisy circle band (and 50k, the largest
// layer expected) and the thesis's trihedron layer (§4.2.3, 2510 points). Baseline in the same run: sorting the same
// 10k points by x (an O(#D log #D) pass over the layer), so the figure to read is the
// ratio, not the absolute time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "slicer/ansas/ansas_contours.h"

namespace {

using V2 = Eigen::Vector2d;

struct Rng {
  std::uint64_t s;
  double sym(double a) {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return a * (2.0 * static_cast<double>(z >> 11) * 0x1.0p-53 - 1.0);
  }
};

// n points stratified along a closed polygon, noise tau in [-xy, xy] on x and y and a
// uniform normal offset in [-normal, normal].
std::vector<V2> sample_closed(const std::vector<V2>& poly, int n, double xy, double normal,
                              std::uint64_t seed) {
  Rng rng{seed};
  std::vector<double> cum{0.0};
  for (std::size_t i = 0; i < poly.size(); ++i)
    cum.push_back(cum.back() + (poly[(i + 1) % poly.size()] - poly[i]).norm());
  std::vector<V2> out;
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5 + rng.sym(0.5)) / n * cum.back();
    while (seg + 1 < poly.size() && cum[seg + 1] < s) ++seg;
    const V2 a = poly[seg], b = poly[(seg + 1) % poly.size()];
    const V2 t = (b - a).normalized(), nrm(-t.y(), t.x());
    out.push_back(a + (s - cum[seg]) * t + rng.sym(normal) * nrm + V2(rng.sym(xy), rng.sym(xy)));
  }
  return out;
}

// A circle band of half-width 0.03 (eps 0.08), n points, radius growing with n so the
// spacing along the band stays that of the 10k case, 4 pi / 10000 = 0.0013 mm.
std::vector<V2> circle_band(int n) {
  const double r = 2.0 * n / 10000.0;
  std::vector<V2> c;
  for (int i = 0; i < 4096; ++i)
    c.push_back(r * V2(std::cos(2 * std::numbers::pi * i / 4096), std::sin(2 * std::numbers::pi * i / 4096)));
  return sample_closed(c, n, 0.0, 0.03, 1);
}

std::vector<V2> circle_band_10k() { return circle_band(10000); }

std::vector<V2> trihedron_layer() {
  std::vector<V2> tri;
  for (int k = 0; k < 3; ++k)
    tri.push_back(V2(std::cos(std::numbers::pi / 2 + 2 * std::numbers::pi * k / 3), std::sin(std::numbers::pi / 2 + 2 * std::numbers::pi * k / 3)));
  return sample_closed(tri, 2510, 0.01, 0.0, 2);
}

void BM_AnsasCircleBand10k(benchmark::State& state) {
  const auto pts = circle_band_10k();
  std::size_t vertices = 0;
  for (auto _ : state) {
    auto r = cloudrp::ansas::ansas_contours(pts, 0.08, 0.0);
    vertices = r.loops.empty() ? 0 : r.loops[0].size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_AnsasCircleBand10k)->Unit(benchmark::kMillisecond);

void BM_AnsasCircleBand50k(benchmark::State& state) {  // the largest layer size expected
  const auto pts = circle_band(50000);
  for (auto _ : state) benchmark::DoNotOptimize(cloudrp::ansas::ansas_contours(pts, 0.08, 0.0));
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_AnsasCircleBand50k)->Unit(benchmark::kMillisecond);

void BM_AnsasTrihedronLayer(benchmark::State& state) {
  const auto pts = trihedron_layer();
  std::size_t vertices = 0;
  for (auto _ : state) {
    auto r = cloudrp::ansas::ansas_contours(pts, 0.05, 0.0);
    vertices = r.loops.empty() ? 0 : r.loops[0].size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_AnsasTrihedronLayer)->Unit(benchmark::kMillisecond);

void BM_BaselineSort10k(benchmark::State& state) {
  const auto pts = circle_band_10k();
  for (auto _ : state) {
    auto p = pts;
    std::sort(p.begin(), p.end(), [](const V2& a, const V2& b) { return a.x() < b.x(); });
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_BaselineSort10k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
