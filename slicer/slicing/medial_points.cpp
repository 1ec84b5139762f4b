#include "slicer/slicing/medial_points.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>

#include "slicer/geometry/point_grid.h"

namespace cloudrp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Nearest-neighbour distance (capped at `reach`, else inf) and index in `grid` for each q.
void nearest_in(const PointGrid& grid, const std::vector<Eigen::Vector2d>& qs, double reach,
                std::vector<double>& dist, std::vector<int>& idx) {
  dist.assign(qs.size(), kInf);
  idx.assign(qs.size(), -1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, qs.size(), 2048),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        double d2;
                        const int j = grid.nearest(qs[i], reach, &d2);
                        if (j >= 0) {
                          idx[i] = j;
                          dist[i] = std::sqrt(d2);
                        }
                      }
                    });
}
}  // namespace

namespace {

// What a slab point is, before and after the neighbour test.
enum class Role : std::uint8_t { wall, bottom_cap, top_cap, flat_inside };

struct Halves {
  IndexRange lo, hi, slab;
  std::vector<Eigen::Vector2d> P, Q;   // wall points of each half (projected)
  std::vector<std::size_t> iP, iQ;     // their sorted-cloud indices
  std::vector<std::size_t> flat;
  std::size_t flat_inside = 0;
};

bool near_bottom(const ZSortedCloud& c, std::size_t i, double zb, const HalfSlabParams& p) {
  return c.z(i) >= zb && c.z(i) - zb <= p.cap_tol;
}
bool near_top(const ZSortedCloud& c, std::size_t i, double zt, const HalfSlabParams& p) {
  return p.top_is_cap && c.z(i) <= zt && zt - c.z(i) <= p.cap_tol;
}

// How many of the points i in r satisfy pred(i), counted in parallel.
template <class Pred>
std::size_t count_in(IndexRange r, Pred pred) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(r.begin, r.end, 1 << 15), std::size_t{0},
      [&](const tbb::blocked_range<std::size_t>& b, std::size_t n) {
        for (std::size_t i = b.begin(); i < b.end(); ++i) n += pred(i) ? 1 : 0;
        return n;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
}

// A flat point inside the slab [zb, zt], away from both cap planes (split's test).
bool flat_inside(const ZSortedCloud& c, std::size_t i, double zb, double zt, const HalfSlabParams& p) {
  return p.flat[i] && c.z(i) - zb > p.cap_tol && zt - c.z(i) > p.cap_tol;
}

// Split the slab into halves; flat points go to the cap lists (near a cap plane) or are
// counted as flat inside; the rest are wall points.
Halves split(const ZSortedCloud& cloud, double zb, double zt, bool closed_top,
             const HalfSlabParams& prm) {
  Halves h;
  // The window the walls are fitted from: the slab, widened by reach_below/above.
  const IndexRange all = cloud.range(zb - prm.reach_below, zt + prm.reach_above, closed_top);
  const double zm = 0.5 * (zb + zt);
  h.lo = {all.begin, cloud.range(zb - prm.reach_below, zm).end};
  h.hi = {h.lo.end, all.end};
  h.slab = cloud.range(zb, zt, closed_top);
  // Each half on its own thread (a thick slab of a large cloud is hundreds of thousands
  // of points, and this was the search's largest serial step), in index order; the
  // flat points of the lower half come first, as the lower half's indices do.
  struct Half {
    std::vector<Eigen::Vector2d> pts;
    std::vector<std::size_t> idx, flat;
    std::size_t flat_inside = 0;
  };
  auto place = [&](std::size_t i, Half& out) {
    const bool in_slab = i >= h.slab.begin && i < h.slab.end;
    if (!prm.flat.empty() && prm.flat[i]) {
      if (!in_slab) return;  // a neighbour slab's flat point: none of this layer's business
      out.flat.push_back(i);
      if (flat_inside(cloud, i, zb, zt, prm)) ++out.flat_inside;
      return;
    }
    if (prm.slope_shift.empty()) {
      out.pts.push_back(cloud.xy(i));
    } else {
      Eigen::Vector2d move = (zm - cloud.z(i)) * prm.slope_shift[i].cast<double>();
      const double len = move.norm();
      if (prm.max_move > 0 && len > prm.max_move) move *= prm.max_move / len;
      out.pts.push_back(cloud.xy(i) + move);
    }
    out.idx.push_back(i);
  };
  // Dense slabs: the walls are traced from every k-th point (in height order, so both
  // halves and every part of the slab keep their share); flat points are all kept.
  // (Counted without the flat points, which are all kept: a slab over a large flat face
  // would otherwise keep a few of its wall points.)
  std::size_t walls = all.size();
  if (!prm.flat.empty() && prm.max_wall_points > 0) walls = all.size() - count_in(all, [&](std::size_t i) { return prm.flat[i] != 0; });
  const std::size_t k = prm.max_wall_points > 0 && walls > prm.max_wall_points
                            ? (walls + prm.max_wall_points - 1) / prm.max_wall_points
                            : 1;
  auto fill = [&](IndexRange r, Half& out) {
    for (std::size_t i = r.begin; i < r.end; ++i)
      if ((i - all.begin) % k == 0 || (!prm.flat.empty() && prm.flat[i])) place(i, out);
  };
  Half lo, hi;
  tbb::parallel_invoke([&] { fill(h.lo, lo); }, [&] { fill(h.hi, hi); });
  h.P = std::move(lo.pts);
  h.iP = std::move(lo.idx);
  h.Q = std::move(hi.pts);
  h.iQ = std::move(hi.idx);
  h.flat = std::move(lo.flat);
  h.flat.insert(h.flat.end(), hi.flat.begin(), hi.flat.end());
  h.flat_inside = lo.flat_inside + hi.flat_inside;
  return h;
}

}  // namespace

HalfSlabs analyse_half_slabs(const ZSortedCloud& cloud, double zb, double zt, bool closed_top,
                             const HalfSlabParams& prm) {
  HalfSlabs out;
  Halves h = split(cloud, zb, zt, closed_top, prm);
  out.points = h.slab.size();
  out.flat_inside = h.flat_inside;
  out.flat = std::move(h.flat);
  const std::vector<Eigen::Vector2d>&P = h.P, &Q = h.Q;
  if (P.empty() || Q.empty()) {
    out.r1 = out.r2 = (P.empty() && Q.empty()) ? 0.0 : kInf;
    out.fit = P.empty() ? Q : P;
    return out;
  }
  const double reach = prm.band_tol;  // beyond: an orphan; R1/R2 then read as inf
  const PointGrid gP(P, 0.5 * prm.band_tol), gQ(Q, 0.5 * prm.band_tol);
  std::vector<double> dPQ, dQP;
  std::vector<int> iPQ, iQP;
  nearest_in(gQ, P, reach, dPQ, iPQ);
  nearest_in(gP, Q, reach, dQP, iQP);

  // Orphans near a cap plane are cap candidates too.
  std::vector<std::uint8_t> capP(P.size(), 0), capQ(Q.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (dPQ[i] > prm.band_tol && near_bottom(cloud, h.iP[i], zb, prm)) {
      capP[i] = 1;
      out.bottom_caps.push_back(h.iP[i]);
      continue;
    }
    out.r1 = std::max(out.r1, dPQ[i]);
  }
  for (std::size_t i = 0; i < Q.size(); ++i) {
    if (dQP[i] > prm.band_tol && near_top(cloud, h.iQ[i], zt, prm)) {
      capQ[i] = 1;
      out.top_caps.push_back(h.iQ[i]);
      continue;
    }
    out.r2 = std::max(out.r2, dQP[i]);
  }

  // Medial points: the lower-half points that are nearest neighbours of upper-half ones.
  std::vector<std::uint8_t> medial(P.size(), 0);
  for (std::size_t i = 0; i < Q.size(); ++i)
    if (!capQ[i] && iQP[i] >= 0 && dQP[i] <= prm.band_tol) medial[static_cast<std::size_t>(iQP[i])] = 1;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (medial[i]) out.medial.push_back(P[i]);
  out.fit.reserve(P.size() + Q.size());
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!capP[i]) out.fit.push_back(P[i]);
  for (std::size_t i = 0; i < Q.size(); ++i)
    if (!capQ[i]) out.fit.push_back(Q[i]);
  return out;
}

bool half_slab_bands_hold(const ZSortedCloud& cloud, double zb, double zt, bool closed_top,
                          const HalfSlabParams& prm, double orphan_fraction) {
  // A near-horizontal surface inside the slab. (Not one point in 500: on a sparse scan a
  // wall point's normal, fitted from the few points around it, comes out vertical by
  // chance now and then; a surface is many points.) Counted first: a slab that fails
  // here (most thick slabs of a large part) needs no halves.
  const IndexRange slab = cloud.range(zb, zt, closed_top);
  const std::size_t most_inside = std::max<std::size_t>(4, slab.size() / 500);
  if (!prm.flat.empty() &&
      count_in(slab, [&](std::size_t i) { return flat_inside(cloud, i, zb, zt, prm); }) > most_inside)
    return false;
  // (split's flat_inside is that same count: no need to test it again.)
  Halves h = split(cloud, zb, zt, closed_top, prm);
  if (h.P.empty() && h.Q.empty()) return true;
  if (h.P.empty() || h.Q.empty()) return false;
  const PointGrid gP(h.P, 0.5 * prm.band_tol), gQ(h.Q, 0.5 * prm.band_tol);
  // Orphans allowed (wall points with no partner in the other half within band_tol):
  // none for the thesis's conditions, a fraction for a randomly sampled scan's.
  const std::size_t allowed =
      static_cast<std::size_t>(std::max(0.0, orphan_fraction) * static_cast<double>(h.P.size() + h.Q.size()));
  std::atomic<std::size_t> orphans{0};
  std::atomic<bool> broken{false};
  auto scan = [&](const std::vector<Eigen::Vector2d>& pts, const std::vector<std::size_t>& idx,
                  const PointGrid& other, bool lower) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts.size(), 2048),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          if (broken.load(std::memory_order_relaxed)) return;
                          if (other.any_within(pts[i], prm.band_tol)) continue;
                          const bool cap = lower ? near_bottom(cloud, idx[i], zb, prm)
                                                 : near_top(cloud, idx[i], zt, prm);
                          if (cap || orphans.fetch_add(1, std::memory_order_relaxed) < allowed) continue;
                          if (std::getenv("CLOUDRP_TRACE_BAND"))
                            std::fprintf(stderr, "band breaks at (%.3f %.3f %.3f) slab [%.3f, %.3f] lower=%d\n",
                                         pts[i].x(), pts[i].y(), cloud.z(idx[i]), zb, zt, lower);
                          broken.store(true, std::memory_order_relaxed);
                          return;
                        }
                      });
  };
  scan(h.P, h.iP, gQ, true);
  if (!broken.load()) scan(h.Q, h.iQ, gP, false);
  return !broken.load();
}

}  // namespace cloudrp
