#include "slicer/geometry/distance_transform.h"

#include <algorithm>

namespace cloudrp {

std::vector<double> squared_distance_cells(const std::vector<std::uint8_t>& src, int nx, int ny) {
  constexpr double kFar = 1e20;
  std::vector<double> d(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) d[i] = src[i] ? 0.0 : kFar;
  const int n_max = std::max(nx, ny);
  std::vector<double> f(n_max), out(n_max), z(n_max + 1);
  std::vector<int> v(n_max);
  auto pass = [&](int n) {  // lower envelope of parabolas over f[0..n)
    int k = 0;
    v[0] = 0;
    z[0] = -kFar;
    z[1] = kFar;
    for (int q = 1; q < n; ++q) {
      double sq = ((f[q] + q * static_cast<double>(q)) - (f[v[k]] + v[k] * static_cast<double>(v[k]))) / (2.0 * (q - v[k]));
      while (sq <= z[k]) {
        --k;
        sq = ((f[q] + q * static_cast<double>(q)) - (f[v[k]] + v[k] * static_cast<double>(v[k]))) / (2.0 * (q - v[k]));
      }
      ++k;
      v[k] = q;
      z[k] = sq;
      z[k + 1] = kFar;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[k + 1] < q) ++k;
      out[q] = (q - v[k]) * static_cast<double>(q - v[k]) + f[v[k]];
    }
  };
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) f[x] = d[static_cast<std::size_t>(y) * nx + x];
    pass(nx);
    for (int x = 0; x < nx; ++x) d[static_cast<std::size_t>(y) * nx + x] = out[x];
  }
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) f[y] = d[static_cast<std::size_t>(y) * nx + x];
    pass(ny);
    for (int y = 0; y < ny; ++y) d[static_cast<std::size_t>(y) * nx + x] = out[y];
  }
  return d;
}

}  // namespace cloudrp
