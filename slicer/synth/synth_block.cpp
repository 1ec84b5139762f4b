#include "slicer/synth/synth_block.h"

#include <array>
#include <cmath>
#include <numbers>

#include "slicer/synth/uniform_random.h"

namespace cloudrp {

namespace {

// An axis-aligned rectangle: coordinate `fixed_axis` = fixed, the other two in ranges.
struct Rect {
  int fixed_axis;
  double fixed;
  double lo[2], hi[2];  // ranges of the other two axes, in increasing axis order
  bool minus_hole;      // a horizontal face the hole passes through
};

constexpr double r = kBlockHoleRadius;

double rect_area(const Rect& f) {
  double a = (f.hi[0] - f.lo[0]) * (f.hi[1] - f.lo[1]);
  if (f.minus_hole) a -= std::numbers::pi * r * r;
  return a;
}

}  // namespace

CloudPoints synth_block(const BlockParams& p) {
  const std::array<Rect, 10> rects = {{
      {2, 0.0, {0, 0}, {4, 3}, true},        // bottom
      {2, 1.0, {0, 0}, {4, 1.5}, true},      // step face
      {2, 2.0, {0, 1.5}, {4, 3}, false},     // top
      {1, 0.0, {0, 0}, {4, 1}, false},       // front (x, z)
      {1, 3.0, {0, 0}, {4, 2}, false},       // back
      {1, 1.5, {0, 1}, {4, 2}, false},       // riser
      {0, 0.0, {0, 0}, {3, 1}, false},       // left, base part (y, z)
      {0, 0.0, {1.5, 1}, {3, 2}, false},     // left, step part
      {0, 4.0, {0, 0}, {3, 1}, false},       // right, base part
      {0, 4.0, {1.5, 1}, {3, 2}, false},     // right, step part
  }};
  const double wall_area = 2 * std::numbers::pi * r * 1.0;
  std::array<double, 11> cum{};
  double total = 0;
  for (std::size_t i = 0; i < rects.size(); ++i) cum[i] = (total += rect_area(rects[i]));
  cum[rects.size()] = (total += wall_area);

  UniformRandom rnd(p.seed);
  CloudPoints out(static_cast<Eigen::Index>(p.points), 3);
  for (Eigen::Index k = 0; k < out.rows(); ++k) {
    const double pick = rnd.unit() * total;
    std::size_t face = 0;
    while (face < rects.size() && pick >= cum[face]) ++face;
    double q[3];
    if (face == rects.size()) {  // the hole's wall
      const double t = 2 * std::numbers::pi * rnd.unit();
      q[0] = kBlockHoleX + r * std::cos(t);
      q[1] = kBlockHoleY + r * std::sin(t);
      q[2] = rnd.unit();
    } else {
      const Rect& f = rects[face];
      const int a0 = f.fixed_axis == 0 ? 1 : 0;
      const int a1 = f.fixed_axis == 2 ? 1 : 2;
      for (;;) {
        q[f.fixed_axis] = f.fixed;
        q[a0] = rnd.uniform(f.lo[0], f.hi[0]);
        q[a1] = rnd.uniform(f.lo[1], f.hi[1]);
        if (!f.minus_hole) break;
        const double dx = q[0] - kBlockHoleX, dy = q[1] - kBlockHoleY;
        if (dx * dx + dy * dy >= r * r) break;
      }
    }
    for (int c = 0; c < 3; ++c) out(k, c) = q[c] + rnd.uniform(-p.noise, p.noise);
  }
  return out;
}

}  // namespace cloudrp
