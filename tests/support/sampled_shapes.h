// sampled_shapes.h — clouds of real shapes sampled at random as a scanner would, for the
// slicer's tests: a ball open below a cut (uniform by area, Gaussian noise), and the
// conversion of a list of points to the slicer's cloud matrix. Units mm.
//
// Header-only (see brute_force_geometry.h: tests/support/*.cpp go into every room).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/cloud/point_cloud.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp::test {

inline CloudPoints to_cloud(const std::vector<Eigen::Vector3d>& v) {
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

// A sphere of radius r about the origin, sampled uniformly by area above z_cut (open
// below it: nothing there is sampled), `per_mm2` points per mm², Gaussian noise of
// standard deviation sigma on each coordinate.
inline std::vector<Eigen::Vector3d> random_ball(double r, double z_cut, double per_mm2, double sigma, Rng& rng) {
  std::vector<Eigen::Vector3d> v;
  const int n = static_cast<int>(2 * std::numbers::pi * r * (r - z_cut) * per_mm2);
  for (int i = 0; i < n; ++i) {
    const double z = rng.range(z_cut, r), a = rng.range(0, 2 * std::numbers::pi), rho = std::sqrt(r * r - z * z);
    v.emplace_back(rho * std::cos(a) + sigma * rng.normal(), rho * std::sin(a) + sigma * rng.normal(),
                   z + sigma * rng.normal());
  }
  return v;
}

}  // namespace cloudrp::test
