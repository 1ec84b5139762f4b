// stray_points.h — the stray points of issue 14, added to a clean cloud, for the outlier
// tests (tests/slicer/cloud/outliers_test.cpp, tests/app/slice_outliers_test.cpp).
//
// add_sphere_strays(clean, centre, radius): the thesis sphere (radius 2 about the
// origin) as a scanner with a shiny edge and a reflection would leave it: the clean
// rows, unchanged and first, then
//   - 14 isolated points 0.4 to 1.4 mm off the surface (d_i = 0.4 + i/13 mm, i = 0..13;
//     10 outside, 4 inside), on directions spread by a golden-angle spiral;
//   - a cluster of 30 points within 0.08 mm of a centre 1.0 mm outside the surface.
// So rows [clean.rows(), clean.rows() + 14) are the isolated strays and the next 30 the
// cluster. add_spike(clean, foot, dir, ...) appends a thin real feature: a spike of
// `count` points standing on the surface at `foot` along unit `dir`, one point wide
// (a line at `step` mm) or, with ring > 0, a thin tube of that radius (8 points a ring).
// Header-only, deterministic, units mm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "slicer/cloud/point_cloud.h"

namespace cloudrp::test {

inline constexpr int kIsolatedStrays = 14;
inline constexpr int kClusterStrays = 30;

// Unit direction number i of n on a golden-angle spiral (evenly spread over the sphere).
inline Eigen::Vector3d spiral_direction(int i, int n) {
  const double golden = 2.399963229728653;  // pi (3 - sqrt 5)
  const double z = 1.0 - (2.0 * i + 1.0) / n;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(golden * i), r * std::sin(golden * i), z};
}

inline CloudPoints append_rows(const CloudPoints& a, const CloudPoints& b) {
  CloudPoints out(a.rows() + b.rows(), 3);
  out.topRows(a.rows()) = a;
  out.bottomRows(b.rows()) = b;
  return out;
}

inline CloudPoints sphere_strays(double radius = 2.0) {
  CloudPoints s(kIsolatedStrays + kClusterStrays, 3);
  for (int i = 0; i < kIsolatedStrays; ++i) {
    const double off = 0.4 + i / 13.0;
    const bool inside = i % 4 == 1;  // i = 1, 5, 9, 13
    const Eigen::Vector3d d = spiral_direction(i, kIsolatedStrays);
    s.row(i) = ((radius + (inside ? -off : off)) * d).transpose();
  }
  const Eigen::Vector3d c = (radius + 1.0) * Eigen::Vector3d(1, 1, 0.5).normalized();
  for (int i = 0; i < kClusterStrays; ++i) {
    const double r = 0.08 * std::cbrt((i + 0.5) / kClusterStrays);
    s.row(kIsolatedStrays + i) = (c + r * spiral_direction(i, kClusterStrays)).transpose();
  }
  return s;
}

inline CloudPoints add_sphere_strays(const CloudPoints& clean, double radius = 2.0) {
  return append_rows(clean, sphere_strays(radius));
}

inline CloudPoints add_spike(const CloudPoints& clean, const Eigen::Vector3d& foot,
                             const Eigen::Vector3d& dir, int count, double step, double ring = 0.0) {
  CloudPoints s(count, 3);
  const Eigen::Vector3d u = dir.unitOrthogonal(), v = dir.cross(u);
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p;
    if (ring > 0) {
      const int level = i / 8, k = i % 8;
      const double a = 2.0 * std::numbers::pi * (k + 0.5 * (level % 2)) / 8.0;
      p = foot + step * (level + 1) * dir + ring * (std::cos(a) * u + std::sin(a) * v);
    } else {
      p = foot + step * (i + 1) * dir;
    }
    s.row(i) = p.transpose();
  }
  return append_rows(clean, s);
}

}  // namespace cloudrp::test
