// test_stacks.h — layer stacks built in memory for the machine tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp::machine::testing {

// A closed CCW polygon of n vertices approximating a circle (centre cx, cy; radius r mm).
inline Path circle(double cx, double cy, double r, std::size_t n) {
  Path p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p.push_back(to_point(cx + r * std::cos(a), cy + r * std::sin(a)));
  }
  return p;
}

// Layers with the given thicknesses from z_platform; layer i is a circle whose radius
// and vertex count identify it (radius 5 + i/100 mm, 8 + i % 5 vertices), so a test can
// tell which job layer a contour came from.
inline LayerStack stack_of(const std::vector<double>& thicknesses, double z_platform = 0.0,
                           double cx = 50.0, double cy = 50.0) {
  LayerStack s;
  s.z_platform = z_platform;
  double z = z_platform;
  for (std::size_t i = 0; i < thicknesses.size(); ++i) {
    z += thicknesses[i];
    Layer l;
    l.z_top = z;
    l.contours.push_back({circle(cx, cy, 5.0 + static_cast<double>(i) / 100.0, 8 + i % 5), 1});
    l.err_3d = 0.01;
    s.layers.push_back(std::move(l));
  }
  return s;
}

// A sphere-like job of `n` variable layers: thin near the poles, thick at the equator,
// thicknesses in [t_min, t_max].
inline LayerStack variable_stack(std::size_t n, double t_min, double t_max) {
  std::vector<double> t;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::sin(std::numbers::pi * (static_cast<double>(i) + 0.5) / static_cast<double>(n));
    t.push_back(t_min + (t_max - t_min) * u);
  }
  return stack_of(t);
}

}  // namespace cloudrp::machine::testing
