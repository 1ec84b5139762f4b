#include "slicer/slicing/layer_contours.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#include "slicer/ansas/ansas_contours.h"
#include "slicer/geometry/cell_order.h"
#include "slicer/geometry/clean_contours.h"
#include "slicer/geometry/raster_region.h"
#include "slicer/geometry/region_ops.h"
#include "slicer/geometry/point_grid.h"
#include "slicer/geometry/simplify_loop.h"
#include "slicer/was/wavelet_curve.h"
#include "slicer/slicing/sort_loops.h"

namespace cloudrp {

namespace {

// One point per occupied cell of edge h: the first of the cell's points in input order.
std::vector<Eigen::Vector2d> thin_points(const std::vector<Eigen::Vector2d>& pts, double h) {
  const auto keyed = cell_order(pts, h);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t a = 0; a < keyed.size(); ++a)
    if (a == 0 || keyed[a].first != keyed[a - 1].first) out.push_back(pts[keyed[a].second]);
  return out;
}

// Convex hull (Andrew's monotone chain), counter-clockwise; fewer than 3 points: empty.
Loop2d convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  if (pts.size() < 3) return {};
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Loop2d h;
  h.reserve(2 * pts.size());
  for (const Eigen::Vector2d& q : pts) {
    while (h.size() >= 2 && cross(h[h.size() - 2], h.back(), q) <= 0) h.pop_back();
    h.push_back(q);
  }
  const std::size_t lower = h.size() + 1;
  for (std::size_t i = pts.size() - 1; i-- > 0;) {
    while (h.size() >= lower && cross(h[h.size() - 2], h.back(), pts[i]) <= 0) h.pop_back();
    h.push_back(pts[i]);
  }
  h.pop_back();  // the first point again
  return h.size() >= 3 ? h : Loop2d{};
}

// Clusters of points (linked within `link`) no wider than `max_extent`, as hulls.
std::vector<Loop2d> small_cluster_hulls(const std::vector<Eigen::Vector2d>& pts, double link,
                                        double max_extent) {
  std::vector<Loop2d> out;
  if (pts.size() < 3) return out;
  PointGrid grid(pts, link);
  std::vector<int> stack;
  for (std::size_t s = 0; s < pts.size(); ++s) {
    if (grid.removed(static_cast<int>(s))) continue;
    std::vector<Eigen::Vector2d> cluster;
    stack.assign(1, static_cast<int>(s));
    grid.remove(static_cast<int>(s));
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      cluster.push_back(pts[static_cast<std::size_t>(i)]);
      grid.for_each_within(pts[static_cast<std::size_t>(i)], link, [&](int j) {
        grid.remove(j);
        stack.push_back(j);
      });
    }
    Eigen::Vector2d lo = pts[s], hi = pts[s];  // the cluster holds pts[s]
    for (const auto& q : cluster) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    if ((hi - lo).norm() > max_extent) continue;
    Loop2d h = convex_hull(std::move(cluster));
    if (!h.empty()) out.push_back(std::move(h));
  }
  return out;
}

// Do the medial points lie within `reach` of at least 97% of the fit points?
bool medial_covers(const std::vector<Eigen::Vector2d>& medial,
                   const std::vector<Eigen::Vector2d>& fit, double reach) {
  if (medial.size() < 8) return false;
  const PointGrid grid(medial, reach);
  std::size_t covered = 0, n = 0;
  const std::size_t stride = std::max<std::size_t>(1, fit.size() / 2000);
  for (std::size_t i = 0; i < fit.size(); i += stride, ++n) covered += grid.any_within(fit[i], reach);
  return covered >= 0.97 * static_cast<double>(n);
}

std::vector<Loop2d> was_loops(const HalfSlabs& slab, const LayerContourParams& p,
                              LayerContours& out) {
  // The medial points are the thesis's input to sorting. Where the two halves of a slab
  // face each other only in part (a thin slab of a sparse cloud: a single row of points
  // per half) they cover only part of the walls, and then the fit points themselves (a
  // thin band already) are sorted instead.
  const std::vector<Eigen::Vector2d>& input =
      medial_covers(slab.medial, slab.fit, 2.0 * std::max(p.sort_radius, p.tol)) ? slab.medial : slab.fit;
  out.sort_points = input.size();
  SortLoopsParams sp;
  sp.radius = p.sort_radius;
  std::vector<SortedLoop> sorted = sort_loops(input, sp);
  // An open loop is closed across its gap only when it is mostly complete (a loop round
  // a hole in the scan); a short arc closed by a long chord would put material where
  // there are no points, so such fragments are left out.
  std::erase_if(sorted, [](const SortedLoop& s) {
    if (s.closed) return false;
    double length = 0;
    for (std::size_t i = 1; i < s.points.size(); ++i) length += (s.points[i] - s.points[i - 1]).norm();
    return (s.points.front() - s.points.back()).norm() > 0.25 * length;
  });
  out.raw_loops = sorted.size();

  // Each fit point belongs to the loop of its nearest sorted point (within reach).
  std::vector<Eigen::Vector2d> all;
  std::vector<std::size_t> owner;
  for (std::size_t l = 0; l < sorted.size(); ++l)
    for (const Eigen::Vector2d& q : sorted[l].points) {
      all.push_back(q);
      owner.push_back(l);
    }
  // The fit points are thinned to one per cell of ε/8 first (the first in slab order):
  // the curve step then sees every part of the band at a fraction of the cost, and the
  // 3D measure afterwards checks every point anyway.
  std::vector<std::vector<Eigen::Vector2d>> data(sorted.size());
  std::vector<Eigen::Vector2d> unowned;
  const double reach = 2.0 * std::max(p.sort_radius, p.tol);
  {
    const PointGrid grid(all, reach);
    for (const Eigen::Vector2d& q : thin_points(slab.fit, p.tol / p.data_cells_per_tol)) {
      const int k = all.empty() ? -1 : grid.nearest(q, reach);
      if (k >= 0) {
        data[owner[static_cast<std::size_t>(k)]].push_back(q);
      } else {
        unowned.push_back(q);
      }
    }
  }

  // Each loop's polygon by the coarse-to-fine wavelet extraction (wavelet_curve.h).
  WaveletCurveParams wp;
  wp.collinear_fraction = p.collinear_fraction;
  std::vector<Loop2d> loops(sorted.size());
  tbb::parallel_for(std::size_t{0}, sorted.size(), [&](std::size_t l) {
    const auto& sp_l = sorted[l].points;
    Eigen::MatrixX2d S(static_cast<Eigen::Index>(sp_l.size()), 2);
    for (std::size_t i = 0; i < sp_l.size(); ++i) S.row(static_cast<Eigen::Index>(i)) = sp_l[i].transpose();
    Eigen::MatrixX2d D(static_cast<Eigen::Index>(data[l].size()), 2);
    for (std::size_t i = 0; i < data[l].size(); ++i) D.row(static_cast<Eigen::Index>(i)) = data[l][i].transpose();
    const WaveletCurve wc = wavelet_curve(S, D, p.curve_tol > 0 ? p.curve_tol : p.tol, wp);
    Loop2d& poly = loops[l];
    for (Eigen::Index i = 0; i < wc.polygon.rows(); ++i) poly.emplace_back(wc.polygon(i, 0), wc.polygon(i, 1));
  });
  std::erase_if(loops, [](const Loop2d& l) { return l.size() < 3; });
  // Features smaller than the sorting neighbourhood (a tip's last cross-section, a thin
  // pin) give the sorter too few points for a loop; such a small cluster of points no
  // loop took becomes the loop of its convex hull.
  for (Loop2d& hull : small_cluster_hulls(unowned, 0.5 * reach, 2.0 * reach))
    loops.push_back(std::move(hull));
  return loops;
}

}  // namespace

LayerContours build_layer_contours(const HalfSlabs& slab, const LayerContourParams& p) {
  LayerContours out;
  std::vector<Loop2d> loops;
  switch (p.method) {
    case ContourMethod::was:
      loops = was_loops(slab, p, out);
      break;
    case ContourMethod::ansas: {
      // Chapter 2: the adaptive-neighbourhood walk over the fit points themselves.
      const ansas::AnsasContours a = ansas::ansas_contours(slab.fit, p.tol, 0.0, p.ansas);
      out.sort_points = slab.fit.size();
      out.raw_loops = a.loops.size();
      loops.assign(a.loops.begin(), a.loops.end());
      // As for WAS: small clusters no loop took (a tip) become their convex hull.
      std::vector<Eigen::Vector2d> unowned;
      for (std::size_t i = 0; i < slab.fit.size() && i < a.point_loop.size(); ++i)
        if (a.point_loop[i] < 0) unowned.push_back(slab.fit[i]);
      const double reach = 2.0 * std::max(p.sort_radius, p.tol);
      for (Loop2d& hull : small_cluster_hulls(unowned, 0.5 * reach, 2.0 * reach))
        loops.push_back(std::move(hull));
      // Where the walk closes nothing at all on a slab that has points (a thin slab at a
      // corner, where no neighbourhood passes the linearity check), the layer would be
      // left empty under material above it: fall back to WAS's construction there.
      if (loops.empty() && !slab.fit.empty()) {
        loops = was_loops(slab, p, out);
        out.fallback = true;
      }
      break;
    }
  }
  CleanContoursParams cp;
  cp.min_area_mm2 = p.min_loop_area;
  out.contours = clean_contours(loops, cp);
  return out;
}

Paths add_cap_regions(const Paths& walls, const CapDemands& caps, const LayerContourParams& p) {
  CleanContoursParams cp;
  cp.min_area_mm2 = p.min_loop_area;
  Paths region = walls;
  if (!caps.inside.empty())
    region = region_union(region, clean_contours(raster_region(caps.inside, p.cap_cell, p.cap_close_cells), cp));
  if (!caps.outside.empty())
    region = region_difference(region,
                               clean_contours(raster_region(caps.outside, p.cap_cell, p.cap_close_cells), cp));
  return region;
}

}  // namespace cloudrp
