#include "slicer/error/part_surface_error.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <optional>
#include <limits>
#include <cmath>

#include "slicer/error/sample_cache.h"
#include "slicer/geometry/region_index.h"
#include "slicer/geometry/region_ops.h"

namespace cloudrp {

void SurfacePatchError::merge(const SurfacePatchError& o) {
  // Ties go to the lexicographically smaller location, so the result is independent of
  // the merge order.
  const bool better = o.samples > 0 && (samples == 0 || o.worst > worst ||
                                        (o.worst == worst && std::lexicographical_compare(
                                                                 o.where.data(), o.where.data() + 3,
                                                                 where.data(), where.data() + 3)));
  if (better) {
    worst = o.worst;
    where = o.where;
  }
  area += o.area;
  area_over += o.area_over;
  area_unscanned += o.area_unscanned;
  samples += o.samples;
}

SurfacePatchError LayerSurfaceError::all() const {
  SurfacePatchError e = walls;
  e.merge(bottom_cap);
  e.merge(top_cap);
  return e;
}

namespace {

struct Resolved {
  double tol, finest, refine_above;
  bool stop;
  bool platform = false;  // the cap measured is the platform face (nothing below it)
};

Resolved resolve(const PartSurfaceParams& p) {
  Resolved r;
  r.tol = p.tol;
  r.finest = p.finest > 0 ? p.finest : p.tol / 4.0;
  r.refine_above = p.refine_above > 0 ? std::min(p.refine_above, p.tol) : p.tol;
  r.stop = p.stop_at_first;
  return r;
}

// The cells a patch starts from are about ε wide (four finest cells).
double start_cell(const Resolved& r) { return 4.0 * r.finest; }

void record(SurfacePatchError& e, double d, const Eigen::Vector3d& q, double area, const Resolved& r) {
  SurfacePatchError s;
  s.worst = d;
  s.where = q;
  s.area = area;
  s.area_over = d > r.tol ? area : 0.0;
  s.samples = 1;
  e.merge(s);
}

// One closed loop, by arc length.
struct Loop {
  std::vector<Eigen::Vector2d> v;
  std::vector<double> s;  // s[i]: arc length at v[i]; s[n] = total
  double length() const { return s.back(); }
  Eigen::Vector2d at(double t) const {
    const std::size_t n = v.size();
    auto it = std::upper_bound(s.begin(), s.end(), t);
    std::size_t i = it == s.begin() ? 0 : static_cast<std::size_t>(it - s.begin()) - 1;
    if (i >= n) i = n - 1;
    const double len = s[i + 1] - s[i];
    const double f = len > 0 ? std::clamp((t - s[i]) / len, 0.0, 1.0) : 0.0;
    return v[i] + f * (v[(i + 1) % n] - v[i]);
  }
};

Loop make_loop(const Path& p) {
  Loop l;
  l.v.reserve(p.size());
  for (const Point2& q : p) l.v.emplace_back(to_mm(q.x), to_mm(q.y));
  l.s.assign(1, 0.0);
  for (std::size_t i = 0; i < l.v.size(); ++i)
    l.s.push_back(l.s.back() + (l.v[(i + 1) % l.v.size()] - l.v[i]).norm());
  return l;
}

// A wall cell [s0, s1] × [z0, z1] of one loop. Euclidean distance <= arc length, so every
// point of the cell lies within half its diagonal of the centre.
// rim: bit 0 when the cell's bottom is the slab's bottom edge, bit 1 its top.
void wall_cell(const Loop& loop, double s0, double s1, double z0, double z1, int rim, const ScanSurface& scan,
               const Resolved& r, std::atomic<bool>& stop, SurfacePatchError& e) {
  if (r.stop && stop.load(std::memory_order_relaxed)) return;
  const double ds = s1 - s0, dz = z1 - z0;
  const Eigen::Vector2d c2 = loop.at(0.5 * (s0 + s1));
  const Eigen::Vector3d q(c2.x(), c2.y(), 0.5 * (z0 + z1));
  const ScanSample smp = scan.sample(q);
  const double d = smp.distance;
  const double radius = 0.5 * std::hypot(ds, dz);
  const bool finest = std::max(ds, dz) <= r.finest * (1.0 + 1e-9);
  if (smp.unscanned && (finest || d > radius + r.finest)) {
    e.area_unscanned += ds * dz;
    return;
  }
  if (d + radius <= r.refine_above || finest) {
    // A finest cell on the slab's top or bottom edge is also sampled on the edge itself:
    // the rim is where a sloping wall lies farthest from the surface, and where the cap
    // beside it begins (a rim beyond ε is beyond ε whatever the next layer does).
    double worst = d;
    Eigen::Vector3d at = q;
    for (int edge = 0; edge < 2 && finest; ++edge) {
      if (!(rim & (1 << edge))) continue;
      const Eigen::Vector3d qe(c2.x(), c2.y(), edge == 0 ? z0 : z1);
      const ScanSample se = scan.sample(qe);
      if (!se.unscanned && se.distance > worst) {
        worst = se.distance;
        at = qe;
      }
    }
    record(e, worst, at, ds * dz, r);
    if (worst > r.tol) stop.store(true, std::memory_order_relaxed);
    return;
  }
  const bool split_s = ds > r.finest * (1.0 + 1e-9), split_z = dz > r.finest * (1.0 + 1e-9);
  const double sm = 0.5 * (s0 + s1), zm = 0.5 * (z0 + z1);
  const int lower = rim & 1, upper = rim & 2;
  if (split_s && split_z) {
    wall_cell(loop, s0, sm, z0, zm, lower, scan, r, stop, e);
    wall_cell(loop, sm, s1, z0, zm, lower, scan, r, stop, e);
    wall_cell(loop, s0, sm, zm, z1, upper, scan, r, stop, e);
    wall_cell(loop, sm, s1, zm, z1, upper, scan, r, stop, e);
  } else if (split_s) {
    wall_cell(loop, s0, sm, z0, z1, rim, scan, r, stop, e);
    wall_cell(loop, sm, s1, z0, z1, rim, scan, r, stop, e);
  } else {
    wall_cell(loop, s0, s1, z0, zm, lower, scan, r, stop, e);
    wall_cell(loop, s0, s1, zm, z1, upper, scan, r, stop, e);
  }
}

// A cap cell: the square (ix, iy) of side h = coarse / 2^level on the grid anchored at
// the origin (centre ((ix + ½)h, (iy + ½)h)): every cap on one plane is cut on one grid,
// so a judge that measures several caps on a plane may keep the samples (cache).
// `start`: the start cell's side.
void cap_cell(const RegionIndex& cap, std::int64_t ix, std::int64_t iy, int level, double coarse, double start,
              double z, const ScanSurface& scan, const Resolved& r, SampleCache* cache, std::atomic<bool>& stop,
              SurfacePatchError& e) {
  if (r.stop && stop.load(std::memory_order_relaxed)) return;
  const double h = std::ldexp(coarse, -level);
  const Eigen::Vector2d c((static_cast<double>(ix) + 0.5) * h, (static_cast<double>(iy) + 0.5) * h);
  const double radius = h * std::sqrt(0.5);
  const bool inside = cap.contains(c);
  if (!inside && cap.boundary_distance(c, radius) == RegionIndex::kInf) return;  // off the cap
  auto split = [&] {
    for (int i = 0; i < 4; ++i)
      cap_cell(cap, 2 * ix + (i & 1), 2 * iy + ((i >> 1) & 1), level + 1, coarse, start, z, scan, r, cache, stop, e);
  };
  // Wider than a start cell (the coarse cells that find the cap in its bounding box):
  // no bound could hold, so no sample is taken; the start cells below decide.
  if (h > start + 1e-12) {
    split();
    return;
  }
  const Eigen::Vector3d q(c.x(), c.y(), z);
  const bool finest = h <= r.finest * (1.0 + 1e-9);
  if (finest && !inside) return;  // the part in the cap lies at its rim: measured on the wall
  ScanSample smp;
  const SampleCache::Key key = SampleCache::key(z, level, ix, iy);
  if (std::optional<ScanSample> kept = cache ? cache->find(key) : std::nullopt) {
    smp = *kept;
  } else {
    smp = scan.sample(q);
    // The platform face is compared with the scan only where the scan holds a level face
    // there (a scanned bottom); elsewhere the scan never saw it (the part stood on it).
    if (r.platform && !smp.unscanned && !scan.level_data_at(q, r.tol)) smp.unscanned = true;
    if (cache) cache->insert(key, smp);
  }
  const double d = smp.distance;
  if (smp.unscanned && (finest || d > radius + r.finest)) {
    if (inside) e.area_unscanned += h * h;
    return;
  }
  if (d + radius <= r.refine_above || finest) {
    if (inside) {
      record(e, d, q, h * h, r);
      if (d > r.tol) stop.store(true, std::memory_order_relaxed);
    }
    return;
  }
  split();
}

// Merge per-task results in task order: deterministic whatever the scheduling.
SurfacePatchError merge_all(const std::vector<SurfacePatchError>& parts, std::size_t end) {
  SurfacePatchError e;
  for (std::size_t i = 0; i < std::min(end, parts.size()); ++i) e.merge(parts[i]);
  return e;
}

// Stopping at the first sample beyond ε, deterministically: each task stops at its own
// first (its cells run in order), a task after the first task known to have one is
// skipped, and only the tasks up to the first that has one are merged. Every task before
// it ran to its end (none is skipped that comes before a failing one), so the figures do
// not depend on which thread ran what.
class FirstFailure {
 public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  bool skip(std::size_t task) const { return task > first_.load(std::memory_order_relaxed); }
  void failed(std::size_t task) {
    std::size_t seen = first_.load(std::memory_order_relaxed);
    while (task < seen && !first_.compare_exchange_weak(seen, task, std::memory_order_relaxed)) {
    }
  }
  // One past the last task whose result counts.
  std::size_t end() const {
    const std::size_t f = first_.load();
    return f == kNone ? kNone : f + 1;
  }

 private:
  std::atomic<std::size_t> first_{kNone};
};

}  // namespace

SurfacePatchError wall_error(const Paths& region, double z_bottom, double z_top,
                             const ScanSurface& scan, const PartSurfaceParams& params) {
  const Resolved r = resolve(params);
  if (!(z_top > z_bottom) || region.empty()) return {};
  struct Task {
    std::size_t loop;
    double s0, s1;
  };
  std::vector<Loop> loops;
  std::vector<Task> tasks;
  const double h = start_cell(r);
  for (const Path& p : region) {
    if (p.size() < 2) continue;
    loops.push_back(make_loop(p));
    const double len = loops.back().length();
    if (!(len > 0)) continue;
    const std::size_t n = static_cast<std::size_t>(std::ceil(len / h));
    for (std::size_t i = 0; i < n; ++i)
      tasks.push_back({loops.size() - 1, len * static_cast<double>(i) / static_cast<double>(n),
                       len * static_cast<double>(i + 1) / static_cast<double>(n)});
  }
  const std::size_t nz = static_cast<std::size_t>(std::ceil((z_top - z_bottom) / h));
  std::vector<SurfacePatchError> parts(tasks.size());
  FirstFailure first;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& b) {
                      for (std::size_t i = b.begin(); i < b.end(); ++i) {
                        if (r.stop && first.skip(i)) return;
                        std::atomic<bool> stop{false};  // this task's own
                        for (std::size_t j = 0; j < nz && !(r.stop && stop.load()); ++j) {
                          const double z0 = z_bottom + (z_top - z_bottom) * static_cast<double>(j) / static_cast<double>(nz);
                          const double z1 = z_bottom + (z_top - z_bottom) * static_cast<double>(j + 1) / static_cast<double>(nz);
                          const int rim = (j == 0 ? 1 : 0) | (j + 1 == nz ? 2 : 0);
                          wall_cell(loops[tasks[i].loop], tasks[i].s0, tasks[i].s1, z0, z1, rim, scan, r, stop, parts[i]);
                        }
                        if (stop.load()) first.failed(i);
                      }
                    });
  return merge_all(parts, r.stop ? first.end() : parts.size());
}

SurfacePatchError cap_error(const Paths& below, const Paths& above, double z,
                            const ScanSurface& scan, const PartSurfaceParams& params) {
  Resolved r = resolve(params);
  r.platform = below.empty() && std::fabs(z - params.platform_z) <= 1e-9;  // NaN: never
  const Paths cap = region_union(region_difference(below, above), region_difference(above, below));
  if (cap.empty()) return {};
  const RegionIndex index(cap);
  Eigen::Vector2d lo(RegionIndex::kInf, RegionIndex::kInf), hi = -lo;
  for (const Path& p : cap)
    for (const Point2& q : p) {
      const Eigen::Vector2d v(to_mm(q.x), to_mm(q.y));
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  // Start cells of side h, found from coarse cells of 8h on the same grid (anchored at
  // the origin, see cap_cell): a cap is mostly a thin ring in a wide bounding box, and a
  // coarse cell off it costs one test, not 64.
  const double h = start_cell(r), coarse = 8.0 * h;
  const auto cell_of = [&](double v) { return static_cast<std::int64_t>(std::floor(v / coarse)); };
  const std::int64_t i0 = cell_of(lo.x()), i1 = cell_of(hi.x()), j0 = cell_of(lo.y()), j1 = cell_of(hi.y());
  const std::size_t ny = static_cast<std::size_t>(j1 - j0 + 1);
  std::vector<SurfacePatchError> parts(ny);
  FirstFailure first;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny, 1), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t j = b.begin(); j < b.end(); ++j) {
      if (r.stop && first.skip(j)) return;
      std::atomic<bool> stop{false};  // this row's own
      for (std::int64_t i = i0; i <= i1 && !(r.stop && stop.load()); ++i)
        cap_cell(index, i, j0 + static_cast<std::int64_t>(j), 0, coarse, h, z, scan, r, params.cap_cache, stop,
                 parts[j]);
      if (stop.load()) first.failed(j);
    }
  });
  return merge_all(parts, r.stop ? first.end() : parts.size());
}

LayerSurfaceError layer_surface_error(const Paths& below, const Paths& region, double z_bottom,
                                      double z_top, bool top, const ScanSurface& scan,
                                      const PartSurfaceParams& params) {
  LayerSurfaceError e;
  e.walls = wall_error(region, z_bottom, z_top, scan, params);
  if (params.stop_at_first && !e.walls.holds(params.tol)) return e;
  e.bottom_cap = cap_error(below, region, z_bottom, scan, params);
  if (params.stop_at_first && !e.bottom_cap.holds(params.tol)) return e;
  if (top) e.top_cap = cap_error(region, {}, z_top, scan, params);
  return e;
}

PartSurfaceParams report_surface_params(double tol) {
  PartSurfaceParams p;
  p.tol = tol;
  p.finest = tol / 4.0;
  p.refine_above = tol;
  return p;
}

PartSurfaceError measure_part_surface_error(const LayerStack& stack, const ScanSurface& scan,
                                            const PartSurfaceParams& params) {
  PartSurfaceError out;
  out.layers.resize(stack.size());
  PartSurfaceParams p = params;
  if (std::isnan(p.platform_z) && !stack.empty()) p.platform_z = stack.z_bottom(0);
  Paths below;
  for (std::size_t k = 0; k < stack.size(); ++k) {
    Paths region = contour_paths(stack.layers[k]);
    out.layers[k] = layer_surface_error(below, region, stack.z_bottom(k), stack.layers[k].z_top,
                                        k + 1 == stack.size(), scan, p);
    const SurfacePatchError all = out.layers[k].all();
    const bool worse = all.samples > 0 && (out.total.samples == 0 || all.worst > out.total.worst);
    out.total.merge(all);
    if (worse) out.worst_layer = k;
    if (all.area_over > 0) ++out.layers_over;
    below = std::move(region);
  }
  return out;
}

}  // namespace cloudrp
