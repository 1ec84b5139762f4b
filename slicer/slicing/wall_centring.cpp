#include "slicer/slicing/wall_centring.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "slicer/geometry/clean_contours.h"
#include "slicer/geometry/simplify_loop.h"

namespace cloudrp {
namespace {

struct Term {
  double d, a;  // signed distance at s = 0 and its rate along the normal
};

// argmin over s in [-m, m] of max_k |d_k + s a_k|: convex, piecewise linear; ternary
// search to well under a nanometre.
double minimax_shift(const std::vector<Term>& terms, double m) {
  auto f = [&](double s) {
    double w = 0;
    for (const Term& t : terms) w = std::max(w, std::fabs(t.d + s * t.a));
    return w;
  };
  double lo = -m, hi = m;
  for (int it = 0; it < 60 && hi - lo > 1e-7; ++it) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    if (f(a) <= f(b))
      hi = b;
    else
      lo = a;
  }
  const double s = 0.5 * (lo + hi);
  return f(s) < f(0.0) ? s : 0.0;  // never worse than where it stood
}

// The loop with vertices inserted so that no edge is longer than `spacing` (mm).
Loop2d densified(const Path& p, double spacing) {
  Loop2d out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a(to_mm(p[i].x), to_mm(p[i].y));
    const Eigen::Vector2d b(to_mm(p[(i + 1) % n].x), to_mm(p[(i + 1) % n].y));
    const int m = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int j = 0; j < m; ++j) out.push_back(a + (b - a) * (static_cast<double>(j) / m));
  }
  return out;
}

// Vertex i of the dense loop moved along its normal to where the wall's worst distance
// to the scan's clean planes, over the heights, is least (or left where it is).
Eigen::Vector2d centred_vertex(const Loop2d& dense, std::size_t i, double z_bottom, double h,
                               double inset, int nk, const ScanSurface& scan,
                               const WallCentringParams& params, std::vector<Term>& terms) {
  const std::size_t n = dense.size();
  const Eigen::Vector2d v = dense[i];
  Eigen::Vector2d chord = dense[(i + 1) % n] - dense[(i + n - 1) % n];
  if (chord.norm() <= 0) return v;
  chord.normalize();
  const Eigen::Vector2d nrm(chord.y(), -chord.x());
  terms.clear();
  for (int k = 0; k < nk; ++k) {
    const double z = z_bottom + inset + (h - 2 * inset) * k / (nk - 1);
    const ScanSample s = scan.sample({v.x(), v.y(), z});
    if (s.unscanned || !s.in_plane || s.distance > params.reach) continue;
    const double ak = nrm.x() * s.normal.x() + nrm.y() * s.normal.y();
    if (std::fabs(ak) < params.min_slope) continue;
    terms.push_back({s.signed_distance, ak});
  }
  if (terms.size() < 2) return v;
  // The limit is on the distance's change, not the step's: a slope at angle α from
  // level has a_k = sin α, and a wall a horizontal h off it lies h·sin α from it.
  double amin = 1.0;
  for (const Term& t : terms) amin = std::min(amin, std::fabs(t.a));
  return v + minimax_shift(terms, params.max_move / amin) * nrm;
}

}  // namespace

Paths centre_walls(const Paths& region, double z_bottom, double z_top, const ScanSurface& scan,
                   const WallCentringParams& params) {
  if (region.empty() || scan.size() == 0 || !(z_top > z_bottom)) return region;
  const double h = z_top - z_bottom;
  const int nk = std::clamp(static_cast<int>(std::ceil(h / std::max(params.height_step, 1e-6))) + 1, 3,
                            params.max_heights);
  // Heights just inside the slab: its edges are where the wall meets the caps.
  const double inset = std::min(1e-4, 0.01 * h);
  std::vector<Loop2d> loops;
  loops.reserve(region.size());
  for (const Path& p : region) {
    if (p.size() < 3) continue;
    // Every part of an edge is wall, not only its ends: the loop is densified first (an
    // edge's middle would otherwise stay where the chord put it), simplified again after.
    const Loop2d dense = densified(p, params.spacing);
    const std::size_t n = dense.size();
    Loop2d out(dense);
    // Each vertex's shift reads only the dense loop and the scan: the vertices are
    // centred in parallel, each into its own slot (the same loop whatever the threads).
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& b) {
          std::vector<Term> terms;
          terms.reserve(static_cast<std::size_t>(nk));
          for (std::size_t i = b.begin(); i < b.end(); ++i)
            out[i] = centred_vertex(dense, i, z_bottom, h, inset, nk, scan, params, terms);
        });
    Loop2d simple = params.simplify_tol > 0 ? simplify_loop(out, params.simplify_tol) : out;
    if (simple.size() >= 3) loops.push_back(std::move(simple));
  }
  return clean_contours(loops);
}

}  // namespace cloudrp
