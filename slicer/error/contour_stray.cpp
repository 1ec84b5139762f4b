#include "slicer/error/contour_stray.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "slicer/geometry/point_grid.h"

namespace cloudrp {

StrayParams report_stray_params(double tol) {
  StrayParams p;
  p.reach_mm = 0.5 * tol;
  p.sample_mm = 0.25 * tol;
  return p;
}

std::vector<double> contour_stray(const LayerStack& stack, const CloudPoints& pts,
                                  const StrayParams& prm) {
  std::vector<double> out(stack.size(), 0.0);
  // Points by height, so each slab is one range.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(pts.rows()));
  for (Eigen::Index i = 0; i < pts.rows(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return pts(a, 2) < pts(b, 2); });
  std::vector<double> zs(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) zs[i] = pts(order[i], 2);
  const double step = std::max(prm.sample_mm, 1e-6);

  tbb::parallel_for(std::size_t{0}, stack.size(), [&](std::size_t k) {
    const Layer& layer = stack.layers[k];
    if (layer.contours.empty()) return;
    const double zb = stack.z_bottom(k) - prm.reach_mm, zt = layer.z_top + prm.reach_mm;
    const auto b = std::lower_bound(zs.begin(), zs.end(), zb) - zs.begin();
    const auto e = std::upper_bound(zs.begin(), zs.end(), zt) - zs.begin();
    if (e <= b) {
      out[k] = std::numeric_limits<double>::infinity();
      return;
    }
    std::vector<Eigen::Vector2d> proj;
    proj.reserve(static_cast<std::size_t>(e - b));
    for (auto i = b; i < e; ++i)
      proj.emplace_back(pts(order[static_cast<std::size_t>(i)], 0), pts(order[static_cast<std::size_t>(i)], 1));
    const PointGrid grid(proj, 4.0 * step);
    double worst = 0.0;
    auto probe = [&](const Eigen::Vector2d& q) {
      // Nearest point, searching outward until found.
      for (double r = 4.0 * step;; r *= 4.0) {
        double d2;
        if (grid.nearest(q, r, &d2) >= 0) {
          worst = std::max(worst, std::sqrt(d2));
          return;
        }
        if (r > 1e6) return;
      }
    };
    for (const Contour& c : layer.contours) {
      const std::size_t n = c.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d a(to_mm(c.points[i].x), to_mm(c.points[i].y));
        const Eigen::Vector2d d(to_mm(c.points[(i + 1) % n].x), to_mm(c.points[(i + 1) % n].y));
        const int m = std::max(1, static_cast<int>(std::ceil((d - a).norm() / step)));
        for (int s = 0; s < m; ++s) probe(a + (d - a) * (static_cast<double>(s) / m));
      }
    }
    out[k] = worst;
  });
  return out;
}

}  // namespace cloudrp
