#include "slicer/slicing/thickness_search.h"

#include "core/units.h"

#include "slicer/geometry/contour_validity.h"
#include "slicer/geometry/region_ops.h"
#include "slicer/slicing/band_walls.h"
#include "slicer/slicing/bridge_openings.h"
#include "slicer/slicing/empty_columns.h"
#include "slicer/slicing/wall_centring.h"
#include "slicer/slicing/wall_coverage.h"

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>

namespace cloudrp {

ThicknessSearch::ThicknessSearch(const ZSortedCloud& cloud, std::vector<std::uint8_t> flat,
                                 const ThicknessSearchParams& params, double z_platform)
    : cloud_(cloud), flat_(std::move(flat)), p_(params), z_platform_(z_platform), z_(z_platform),
      columns_(cloud, params.contour.cap_cell),
      trace_(std::getenv("CLOUDRP_TRACE_SEARCH") != nullptr) {
  solid_.set_platform(z_platform);
  if (p_.through_hole_reach > 0) through_holes_ = empty_columns(cloud, p_.contour.cap_cell, p_.through_hole_reach);
}

double ThicknessSearch::snap_top(double z_top, bool up) const {
  if (p_.step <= 0) return z_top;
  // A top on the grid (within the one same-height tolerance, units.h) is its grid line;
  // any other goes up or down to the next.
  const double m = (z_top - z_platform_) / p_.step;
  const double r = units::on_step(z_top, p_.step, z_platform_) ? std::round(m) : up ? std::ceil(m) : std::floor(m);
  return z_platform_ + r * p_.step;
}

double ThicknessSearch::rough_thickness(double t_max, double* t_far) const {
  HalfSlabParams hp;
  hp.band_tol = p_.band_tol;
  hp.cap_tol = p_.cap_tol;
  hp.flat = flat_;
  const double zmax = cloud_.z_max();
  auto band_ok = [&](double t, double orphan_fraction = 0.0) {
    const bool top = z_ + t >= zmax;
    hp.top_is_cap = top;
    // As for the contours, a slab thinner than the window is judged on the window around
    // it: the halves of a very thin slab of a sparse scan are too sparse to face each
    // other, which says nothing about the band.
    const double widen = std::max(0.0, 0.5 * (p_.contour_window - t));
    hp.reach_below = std::min(widen, z_ - z_platform_);
    hp.reach_above = top ? 0.0 : widen;
    return half_slab_bands_hold(cloud_, z_, z_ + t, top, hp, orphan_fraction);
  };
  // Grow from `from` (known to hold) until the band fails (the thesis's
  // find_thickness_layer, step 1: the band width is a local measure, a whole symmetric
  // body can look "thin"), then bisect between the last thickness that held and the
  // first that failed. `failed`: the first failure seen (t_max if none).
  auto grow = [&](double from, double& failed, double orphans) {
    double lo = from, hi = -1;
    for (double t = std::min(t_max, from * p_.grow); lo < t_max;) {
      if (!band_ok(t, orphans)) {
        hi = t;
        break;
      }
      lo = t;
      t = std::min(t_max, t * p_.grow);
    }
    failed = hi > 0 ? hi : t_max;
    if (hi <= lo) return lo;
    while (hi - lo > p_.precision * lo) {
      const double mid = 0.5 * (lo + hi);
      (band_ok(mid, orphans) ? lo : hi) = mid;
    }
    return lo;
  };
  // On a sparse scan (a random sampling, spacing near ε) the halves of a thin slab are
  // too few to face each other even on a vertical wall, which says nothing of a
  // thicker slab, whose halves are denser: past the first failure, thicker slabs are
  // probed, ×2 apart, and the first whose band holds is grown from — the far
  // thickness, which the search tries first (a sloped wall's band only widens with the
  // slab: there no thicker slab holds). Their bands may leave kFarOrphans of their
  // points without a partner: by chance, a few points of a randomly sampled half-slab
  // have none within the band however thick the slab (1 in 100 at 5 partners
  // expected), and the judge decides anyway.
  constexpr double kFarOrphans = 0.005;
  auto probe_past = [&](double failed) {
    for (double t = 2.0 * failed;; t *= 2.0) {
      const double tt = std::min(t, t_max);
      if (band_ok(tt, kFarOrphans)) return tt;
      if (tt >= t_max) return -1.0;
    }
  };
  if (t_far) *t_far = -1;
  double failed = p_.min_layer;
  const bool min_holds = band_ok(p_.min_layer);
  const double rough = min_holds ? grow(p_.min_layer, failed, 0.0) : p_.min_layer;
  if (failed >= t_max) return rough;
  const double far_start = probe_past(failed);
  if (far_start < 0) return rough;
  double far_failed = 0;  // (unused: nothing is probed past the far thickness)
  const double far = far_start >= t_max ? t_max : grow(far_start, far_failed, kFarOrphans);
  if (!min_holds) return far;  // nothing thin holds: the far thickness is the rough one
  if (t_far) *t_far = far;
  return rough;
}

bool ThicknessSearch::holds(double z_top, bool top, bool strict, const LayeredSolid::ExtraLayer& layer,
                            std::vector<std::size_t>& pending, std::size_t& failed_at) const {
  // The top layer answers for every point above it too.
  const IndexRange r = cloud_.range(z_, top ? std::max(z_top, cloud_.z_max()) : z_top, top);
  const LayeredSolid::Horizon h{solid_.size(), top};
  const double tol = p_.tol;
  // Strict (after a backtrack): only flat points may wait for the next layer's cap — a
  // near-horizontal surface needs that cap whatever this layer's thickness.
  const bool may_defer = !top;
  std::mutex mu;
  pending.clear();
  // A point fails, or is deferred to the next layer when only a cap on this layer's top
  // plane could hold it.
  // A point the layer below left to this one is not passed on again: it lies below this
  // layer's bottom plane, and a cap two planes up that holds it would leave the layer
  // below it the one that cannot (the backtrack re-sizes that layer instead). (Passing
  // it on within ε under this top, tried at stop 18, left 32 of the ANSAS cow's points
  // beyond ε; with the shadow reading the scan-like body did not need it.)
  auto check = [&](std::size_t i, std::vector<std::size_t>& local, bool from_below) {
    if (solid_.within(cloud_.xyz(i), h, tol, &layer)) return true;
    if (may_defer && !from_below && z_top - cloud_.z(i) <= tol && (!strict || (!flat_.empty() && flat_[i]))) {
      local.push_back(i);
      return true;
    }
    return false;
  };
  // The slab from the top down (without a cap above, its top points fail first), then
  // the points the layer below left to this one. The point reported is the first that
  // fails in that order, whatever the threads did: the search moves the walls by where it
  // lies, and must not depend on scheduling. (A block past a known failure stops; blocks
  // before it finish.)
  const std::size_t n = r.size(), m = pending_.size();
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::atomic<std::size_t> first_failure{kNone};  // in scan order j
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n + m, 1024),
                    [&](const tbb::blocked_range<std::size_t>& b) {
                      std::vector<std::size_t> local;
                      for (std::size_t j = b.begin(); j < b.end(); ++j) {
                        if (j > first_failure.load(std::memory_order_relaxed)) return;
                        const std::size_t i = j < n ? r.end - 1 - j : pending_[j - n];
                        if (!check(i, local, j >= n)) {
                          std::size_t seen = first_failure.load(std::memory_order_relaxed);
                          while (j < seen && !first_failure.compare_exchange_weak(seen, j, std::memory_order_relaxed)) {
                          }
                          return;
                        }
                      }
                      if (!local.empty()) {
                        std::lock_guard<std::mutex> lock(mu);
                        pending.insert(pending.end(), local.begin(), local.end());
                      }
                    });
  if (const std::size_t j = first_failure.load(); j != kNone) {
    failed_at = j < n ? r.end - 1 - j : pending_[j - n];
    return false;
  }
  std::sort(pending.begin(), pending.end());
  return true;
}

CapDemands ThicknessSearch::cap_demands(const HalfSlabs& slab, bool top, double z_top,
                                        const LayeredSolid::ExtraLayer& walls) const {
  // Where walls cannot do — a surface near-horizontal inside the slab — the flat points
  // shape the region by the mid-plane rule: the layer's region is the part's cross-section
  // at the slab's mid-height z_m. A flat point on a surface facing up (material below it)
  // lies inside that cross-section when it is above z_m, outside when below; facing down,
  // the other way round. Then the layer's wall stands where the surface crosses z_m, and
  // the caps on its planes lie between the surface's heights on either side: within t/2
  // of the scanned surface both ways (part → scan), and every flat point within t/2 of a
  // cap (scan → part) — the cap of the plane on its side of z_m, where the neighbouring
  // layer's region, by the same rule, differs.
  // Facing: up where the point lies inside the layer below (material under it), down
  // where it lies outside; on the first layer (nothing below: the platform touches the
  // lowest point) down; on the top layer, whose top is the highest point, up.
  // Points the layer below left pending (within ε under this bottom plane, flat or not)
  // and orphans near the bottom plane follow the XOR rule at the bottom plane; orphans
  // near the top plane of the top layer are in; of those, only points the wall region
  // leaves farther than ε make demands.
  CapDemands d;
  const std::size_t k = solid_.size();  // this layer's index; the walls are its region
  const double zb = z_, zt = z_top, zm = 0.5 * (zb + zt), tol = p_.cap_tol;
  auto in_below = [&](const Eigen::Vector2d& q) { return k > 0 && solid_.region(k - 1).contains(q); };
  // With the wall region as this layer: a point it already holds needs nothing.
  const LayeredSolid::Horizon h{k, top};
  auto held = [&](std::size_t i) { return solid_.within(cloud_.xyz(i), h, tol, &walls); };
  auto put = [&](const Eigen::Vector2d& q, bool inside) { (inside ? d.inside : d.outside).push_back(q); };
  // (A flat point demands its side wherever the wall region puts it on the other: being
  // near some cap of the solid as it stands is not enough, as that cap may be a region
  // the scanned surface is nowhere near.)
  // Decided per raster cell, not per point: a face that is horizontal within noise lies
  // at one height, its points scattered either side of it; the cell's mean height and
  // its points' majority facing say on which side of the mid-plane the face is.
  struct Cell {
    double z = 0;
    int n = 0, up = 0;
  };
  const double cell = p_.contour.cap_cell;
  auto key = [&](const Eigen::Vector2d& q) {
    return (static_cast<std::int64_t>(std::floor(q.x() / cell)) << 32) ^
           (static_cast<std::int64_t>(std::floor(q.y() / cell)) & 0xffffffff);
  };
  std::unordered_map<std::int64_t, Cell> cells;
  cells.reserve(slab.flat.size());
  for (std::size_t i : slab.flat) {
    const Eigen::Vector2d q = cloud_.xy(i);
    Cell& c = cells[key(q)];
    c.z += cloud_.z(i);
    ++c.n;
    c.up += top || in_below(q) ? 1 : 0;
  }
  for (std::size_t i : slab.flat) {
    const Eigen::Vector2d q = cloud_.xy(i);
    const Cell& c = cells[key(q)];
    const bool up = 2 * c.up >= c.n;
    const bool inside = up == (c.z / c.n >= zm);
    if (walls.region->contains(q) != inside) put(q, inside);
  }
  for (std::size_t i : slab.bottom_caps) {
    if (held(i)) continue;
    const Eigen::Vector2d q = cloud_.xy(i);
    put(q, !in_below(q));
  }
  for (std::size_t i : pending_)
    if (!held(i)) {
      const Eigen::Vector2d q = cloud_.xy(i);
      put(q, !in_below(q));
    }
  if (top)
    for (std::size_t i : slab.top_caps)
      if (!held(i)) d.inside.push_back(cloud_.xy(i));
  return d;
}

Paths ThicknessSearch::fill_enclosed_holes(const Paths& region, double z_top, bool top) const {
  // A hole of this layer's region that holds none of the slab's points, with scanned
  // surface both below and above it, is inside the part (the interior of a sphere's
  // lowest rings, under a dome, at a pole): the flat points around it shaped a ring
  // only because none lie inside. A real hole is open below or above (a torus's, a
  // cup's interior) or has the surface running through it (its points are in it).
  // Pieces that touch at their corners (a disc cut into three segments by a triangle
  // whose corners lie on its rim), or one piece whose slit at such a corner stays open,
  // enclose a gap that is no hole of the region itself: the holes are those of the region
  // closed by δ (grown, then shrunk), and a filled gap takes the closing's material
  // within δ of it too.
  auto outer_loops = [](const Paths& rg) {
    Paths o;
    for (const Path& p : rg)
      if (!is_hole(p)) o.push_back(p);
    return o;
  };
  const double delta = 0.5 * p_.tol;
  const Paths closed = offset_region(offset_region(region, delta), -delta);
  const Paths holes = region_difference(outer_loops(closed), closed);
  if (holes.empty()) return region;
  const IndexRange r = cloud_.range(z_, z_top, top);
  // Points this near its rim are the ring's own: two raster cells, or ε (the walls stand
  // within ε of the ring's points, on either side of them).
  const double rim = std::max(2.0 * p_.contour.cap_cell, p_.tol);
  Paths fill;
  for (const Path& h : holes) {
    if (is_hole(h)) continue;  // an island inside a hole: leave it as it is
    const RegionIndex hole({h});
    bool empty = true;
    for (std::size_t i = r.begin; i < r.end && empty; ++i) {
      const Eigen::Vector2d q = cloud_.xy(i);
      empty = !hole.contains(q) || hole.boundary_distance(q, rim) <= rim;
    }
    if (empty && columns_.encloses(h, z_, z_top, rim)) fill.push_back(h);
  }
  if (fill.empty()) return region;
  {  // the gap and the closing's material around it: (fill + δ) ∩ closed
    const Paths grown = offset_region(fill, delta);
    fill = region_union(fill, region_difference(grown, region_difference(grown, closed)));
  }
  return region_union(region, fill);
}

std::pair<double, bool> ThicknessSearch::candidate_top(double t) const {
  const double zmax = cloud_.z_max();
  double zt = snap_top(z_ + t, false);
  if (zt - z_ < p_.min_layer - 1e-12) zt = snap_top(z_ + p_.min_layer, true);
  // A top within ε under the highest point is the top: the points above it are held by
  // its top cap (holds() measures them), and a top cap at the very highest point would
  // stand a rim's height above a dome's surface.
  const bool top = zt >= zmax - p_.tol;
  if (zt >= zmax) zt = snap_top(std::max(zmax, z_ + p_.min_layer), true);
  return {zt, top};
}

ThicknessSearch::Candidate ThicknessSearch::evaluate(double t, bool strict, bool was_reading,
                                                     const std::atomic<bool>* cancel) const {
  const auto t_start = std::chrono::steady_clock::now();
  Candidate c;
  // Asked between stages: a candidate whose answer is no longer wanted stops there.
  auto cancelled = [&] {
    if (cancel == nullptr || !cancel->load(std::memory_order_relaxed)) return false;
    c.cancelled = true;
    return true;
  };
  const auto [zt, top] = candidate_top(t);
  c.top = top;
  c.z_top = zt;
  c.t = zt - z_;

  HalfSlabParams hp;
  hp.band_tol = p_.band_tol;
  hp.cap_tol = p_.cap_tol;
  hp.top_is_cap = c.top;
  hp.flat = flat_;
  hp.max_wall_points = p_.max_wall_points;
  hp.slope_shift = p_.slope_shift;
  hp.max_move = 2.0 * p_.tol;
  HalfSlabs slab;
  Paths walls;
  // Walls first; then only the flat points the walls leave unheld make demands on caps.
  // Walls of a slab thinner than the contour window are fitted from the window around
  // it; a slab whose wall points are too sparse to trace (no loop at all) is traced again
  // from a window twice, then four times as tall: the walls continue above and below.
  // (Loops thinner than the sliver width count as none.)
  // Then, for a scan sampled more sparsely along its rings than the walk's radius (a
  // sphere sampled in columns 0.1 mm apart, ε 0.06), the walk's radius twice, then four
  // times as large.
  struct Attempt {
    double window, radius;
    bool level = false;  // trace with the `level` mask (see ThicknessSearchParams)
  };
  // Walls that account for too few of their points (a speck closed out of a broken ring,
  // the rest lost: wall_coverage.h) are traced again the same way; the attempt that
  // accounts for most of its points stands.
  const double w0 = p_.contour_window;
  const double cover_reach = 2.0 * std::max(p_.tol, p_.contour.sort_radius);
  // The attempts, in order, with the contour method `method`: the first whose walls
  // account for enough of their points stands, else the one that accounts for most.
  // Sets the slab read, its walls, whether ANSAS fell back to WAS's loops, and the
  // window (hp's reach).
  const bool has_level = !p_.level.empty();
  // A ring of sparse points may also be read as a chain of fragments, each near its own
  // points (the coverage holds) with the ring's inside lost: outer loops narrower than
  // kFragmentWidth ε on average, kFragments or more of them. Such a reading stands only if
  // no later attempt accounts for its points with fewer fragments.
  constexpr double kFragmentWidth = 3.0;
  constexpr std::size_t kFragments = 3;
  auto fragments = [&](const Paths& w) {
    std::size_t n = 0;
    for (const Path& loop : w)
      if (!is_hole(loop) && mean_width_mm(loop) < kFragmentWidth * p_.tol) ++n;
    return n;
  };
  auto read_walls = [&](ContourMethod method, HalfSlabs& slab_out, Paths& walls_out, bool& fallback_out,
                        HalfSlabParams& hp_io) {
    // An attempt kept while none has stood: the one that accounts for most of its
    // points, and the covering one with the fewest fragments (while each has kFragments or
    // more). The first attempt usually stands.
    struct Reading {
      HalfSlabs slab;
      Paths walls;
      bool fallback = false;
      double below = 0.0, above = 0.0;  // the window the walls came from (the band reading's key)
      std::span<const std::uint8_t> mask;  // and the mask it was read with (flat or level)
    };
    auto keep = [&](const LayerContours& lc) {
      return Reading{slab_out, walls_out, lc.fallback, hp_io.reach_below, hp_io.reach_above, hp_io.flat};
    };
    double best_cover = -1.0;
    std::size_t broken_count = std::numeric_limits<std::size_t>::max();
    Reading best, broken;
    for (const Attempt a : {Attempt{1, 1}, Attempt{2, 1}, Attempt{4, 1}, Attempt{4, 2}, Attempt{4, 4},
                            Attempt{1, 1, true}, Attempt{4, 1, true}}) {
      if (a.level && !has_level) break;
      if (cancelled()) return;
      const double widen = std::max(0.0, 0.5 * (a.window * w0 - c.t));
      hp_io.reach_below = std::min(widen, z_ - z_platform_);
      hp_io.reach_above = c.top ? 0.0 : widen;
      hp_io.flat = a.level ? p_.level : std::span<const std::uint8_t>(flat_);
      if (a.radius == 1)  // a larger radius walks the last window again
        slab_out = analyse_half_slabs(cloud_, z_, zt, c.top, hp_io);
      LayerContourParams cp = p_.contour;
      cp.method = method;
      cp.sort_radius *= a.radius;
      LayerContours lc = build_layer_contours(slab_out, cp);
      // Slivers are no walls: a ring of sparse points broken into specks is no loop.
      walls_out = p_.sliver_width > 0 ? drop_slivers(lc.contours, p_.sliver_width) : std::move(lc.contours);
      const double cover = slab_out.fit.empty() ? 1.0
                           : walls_out.empty()  ? 0.0
                                                : wall_coverage(walls_out, slab_out.fit, cover_reach);
      if (cover >= p_.min_wall_coverage) {
        const std::size_t nf = fragments(walls_out);
        if (nf < kFragments) {  // this attempt stands as it is
          fallback_out = lc.fallback;
          return;
        }
        if (nf < broken_count) {
          broken_count = nf;
          broken = keep(lc);
        }
      } else if (cover > best_cover) {
        best_cover = cover;
        best = keep(lc);
      }
    }
    // A covering reading, if broken; else the one that covers most.
    Reading& r = broken_count != std::numeric_limits<std::size_t>::max() ? broken : best;
    slab_out = std::move(r.slab);
    walls_out = std::move(r.walls);
    fallback_out = r.fallback;
    hp_io.reach_below = r.below;
    hp_io.reach_above = r.above;
    hp_io.flat = r.mask;
  };
  read_walls(p_.contour.method, slab, walls, c.wall_fallback, hp);
  if (cancelled()) return c;
  c.points = slab.points;
  // The layer's region from its walls: the caps' demands, touching pieces parted,
  // enclosed gaps filled, slivers dropped.
  auto region_from_walls = [&](const Paths& wall_loops, CapDemands* demands) {
    const RegionIndex wall_region(wall_loops);
    *demands = cap_demands(slab, c.top, zt, {zt, &wall_region});
    Paths out = demands->inside.empty() && demands->outside.empty()
                    ? wall_loops
                    : add_cap_regions(wall_loops, *demands, p_.contour);
    if (!contour_problems(out, 1).empty()) out = separate_touching(out);
    out = fill_enclosed_holes(out, zt, c.top);
    // No material over a through-hole (a ring's lowest slab closes its walls around the
    // whole ring).
    if (!through_holes_.empty()) out = region_difference(out, through_holes_);
    if (p_.sliver_width > 0) out = drop_slivers(out, p_.sliver_width);
    return out;
  };
  // The shadow of the cloud above the mid-plane (ColumnExtent::shadow), as a region.
  auto shadow_region = [&](ColumnExtent::Side side) {
    CleanContoursParams scp;
    scp.min_area_mm2 = p_.contour.min_loop_area;
    Paths shadow = clean_contours(columns_.shadow(0.5 * (z_ + zt), p_.shadow_close_cells, side), scp);
    if (!through_holes_.empty()) shadow = region_difference(shadow, through_holes_);
    if (p_.sliver_width > 0) shadow = drop_slivers(shadow, p_.sliver_width);
    return shadow;
  };
  // Shadow first: a slab of mostly gentle points (80 % within 60° of level) whose shadow
  // lies within the layer below grown by ε (under 1 % of its area outside): a dome, a
  // crown, nested above; or else whose shadow below holds the layer below (within ε, the
  // same 1 %): an underside, the body widening upwards, its bottom open. There a thin
  // slab holds a ring of points one sparse row wide, which any walk breaks into pieces
  // and chords or follows jagged by the noise; the shadow's boundary runs along the
  // outermost points past the mid-plane, whatever the slab's own points. It is read as
  // the whole region (the caps' demands would carve it by the slab's points). If it
  // fails, the walls' reading is judged as a second reading (below), kept only if it
  // holds; else the shadow's figures stand for this candidate (on the scan-like body,
  // where both failed, the shadows' stack missed by 0.32 mm part -> scan, the walls' by
  // 0.73 mm). Only for candidates no thicker than ε: a thicker slab's band of points is
  // rows wide, which the walls read (on the cow, ε 0.7 and layers of 1–2 mm, the shadow
  // held 15 of 112 times and cost 2 s of 16.6).
  bool shadow_first = false;
  Paths shadow;
  if (p_.scan && p_.shadow_reading && !p_.gentle.empty() && !regions_.empty() && c.t <= p_.tol) {
    const IndexRange r = cloud_.range(z_, zt, c.top);
    std::size_t g = 0;
    for (std::size_t i = r.begin; i < r.end; ++i) g += p_.gentle[i];
    if (r.size() > 0 && g >= 0.8 * static_cast<double>(r.size())) {
      shadow = shadow_region(ColumnExtent::Side::above);
      if (!shadow.empty()) {
        const double out = region_area_mm2(region_difference(shadow, offset_region(regions_.back(), p_.tol)));
        shadow_first = out <= 0.01 * region_area_mm2(shadow);
        // Nested in the layer below: where an opening of the scan (an occluded patch on
        // the side) left the columns empty, the part is closed across it within the layer
        // below, as the walls' chord would (bridge_openings.h).
        if (shadow_first) {
          shadow = bridge_openings(shadow, regions_.back(), 0.5 * (z_ + zt), *p_.scan, p_.contour.cap_cell,
                                   p_.contour.cap_close_cells, p_.tol);
          if (p_.sliver_width > 0) shadow = drop_slivers(shadow, p_.sliver_width);
        }
      }
      if (!shadow_first && !regions_.back().empty()) {
        // An underside (the body widens upwards here): the shadow below, which holds the
        // layer below.
        shadow = shadow_region(ColumnExtent::Side::below);
        const double below = region_area_mm2(regions_.back());
        const double out = region_area_mm2(region_difference(regions_.back(), offset_region(shadow, p_.tol)));
        shadow_first = !shadow.empty() && out <= 0.01 * below;
      }
    }
  }
  CapDemands caps;
  c.contours = shadow_first ? shadow : region_from_walls(walls, &caps);
  if (cancelled()) return c;
  // A slab that holds points holds material: a layer left empty between two others
  // would leave a gap in the solid (a floating tip above it) even where every point is
  // near some cap. Only the top layer may end up empty (slice_cloud drops it).
  std::size_t failed_at = 0;
  // The direction a failed judgement asks the wall to move: +1 grow, -1 shrink, 0 none
  // (no region to move). A point beyond ε inside the region: the wall runs outside the
  // surface there, shrink; outside: grow. A part sample beyond ε whose nearest scanned
  // point lies inside the region: shrink; outside: grow.
  int direction = 0;
  double miss = 0;  // how far the first failure found lies from the other surface, mm
  auto judge = [&](const Paths& contours, const RegionIndex& region) {
    c.part = {};
    direction = 0;
    miss = std::numeric_limits<double>::infinity();
    if (!(!contours.empty() || slab.points == 0 || c.top)) return false;
    if (!holds(zt, c.top, strict, {zt, &region}, c.pending, failed_at)) {
      direction = region.contains(cloud_.xy(failed_at)) ? -1 : 1;
      const LayeredSolid::ExtraLayer layer{zt, &region};
      miss = solid_.distance(cloud_.xyz(failed_at), {solid_.size(), c.top}, 0.0, &layer);
      return false;
    }
    if (!p_.scan) return true;
    // The other half: the candidate's own surface near the scanned one.
    // Sampled exactly as the report samples it (so `check` finds what the search found),
    // stopping at the first sample beyond ε.
    PartSurfaceParams sp = report_surface_params(p_.tol);
    sp.stop_at_first = true;
    sp.cap_cache = &cap_cache_;
    sp.platform_z = z_platform_;
    static const Paths kNone;
    c.part = layer_surface_error(regions_.empty() ? kNone : regions_.back(), contours, z_, zt, c.top,
                                 *p_.scan, sp);
    if (c.part.all().holds(p_.tol)) return true;
    miss = c.part.all().worst;
    if (!c.part.walls.holds(p_.tol)) {
      const Eigen::Vector3d s = p_.scan->nearest(c.part.walls.where);
      direction = region.contains({s.x(), s.y()}) ? -1 : 1;
    }
    return false;
  };
  auto region = std::make_unique<RegionIndex>(c.contours);
  c.ok = judge(c.contours, *region);
  auto apply_moves = [&] {
    // A wall at the surface's mid-height crossing is not the best wall over a curved slab
    // (a sphere's slab near its equator bulges past it). Where the miss is one a move of
    // ε/2 can make up, each vertex goes to its own best place against the scanned
    // surface's planes (wall_centring.h) and the candidate is judged again; if a wall still
    // fails, the unmoved region is moved as a whole the way the failure asks, by ε/4 then
    // ε/2.
    // The unmoved walls' judgement, restored where no move holds (judge() is a pure
    // function of the walls: judging them again would only repeat it).
    struct Judgement {
      LayerSurfaceError part;
      std::vector<std::size_t> pending;
      int direction = 0;
      double miss = 0;
      std::size_t failed_at = 0;
    };
    Judgement first;
    if (!c.ok) first = Judgement{c.part, c.pending, direction, miss, failed_at};
    if (cancelled()) return;
    if (!c.ok && p_.scan && !c.contours.empty() && miss <= 1.5 * p_.tol) {
      WallCentringParams wp;
      wp.max_move = 0.5 * p_.tol;
      wp.reach = 3.0 * p_.tol;
      wp.height_step = 0.5 * p_.tol;
      wp.spacing = p_.tol;
      wp.simplify_tol = p_.tol / 16;
      Paths centred = centre_walls(c.contours, z_, zt, *p_.scan, wp);
      if (p_.sliver_width > 0) centred = drop_slivers(centred, p_.sliver_width);
      if (!contour_problems(centred, 1).empty()) centred = separate_touching(centred);
      auto centred_region = std::make_unique<RegionIndex>(centred);
      const bool centred_ok = judge(centred, *centred_region);
      if (trace_) {
        const SurfacePatchError pe = c.part.all();
        std::fprintf(stderr, "    centred t=%.4f -> %s part %.4f at (%.3f %.3f %.3f) walls %.4f bottom %.4f\n", c.t,
                     centred_ok ? "holds" : "fails", pe.worst, pe.where.x(), pe.where.y(), pe.where.z(),
                     c.part.walls.worst, c.part.bottom_cap.worst);
      }
      if (centred_ok) {
        c.contours = std::move(centred);
        region = std::move(centred_region);
        c.ok = true;
      } else {  // the unmoved walls' judgement, for the moves below and the report
        direction = first.direction;
        c.part = first.part;
        c.pending = first.pending;
      }
    }
    if (!c.ok && direction != 0 && !c.contours.empty()) {
      const double sign = direction;
      const Paths unmoved = c.contours;
      for (const double f : {0.25, 0.5}) {
        if (cancelled()) return;
        Paths moved = offset_region(unmoved, sign * f * p_.tol);
        if (p_.sliver_width > 0) moved = drop_slivers(moved, p_.sliver_width);
        auto moved_region = std::make_unique<RegionIndex>(moved);
        if (judge(moved, *moved_region)) {
          c.contours = std::move(moved);
          region = std::move(moved_region);
          c.ok = true;
          break;
        }
        if (direction != sign) break;  // overshot: the other half now fails the other way
      }
      if (!c.ok) {  // the figures of the unmoved walls
        c.part = std::move(first.part);
        c.pending = std::move(first.pending);
        direction = first.direction;
        miss = first.miss;
        failed_at = first.failed_at;
      }
    }
  };
  if (cancelled()) return c;
  apply_moves();
  if (cancelled()) return c;
  if (trace_ && shadow_first)
    std::fprintf(stderr, "    shadow first t=%.4f loops=%zu -> %s, misses %.4f\n", c.t, c.contours.size(),
                 c.ok ? "holds" : "fails", miss);
  // Another reading of the slab's walls, judged with the same moves: it stands (walls,
  // caps, region) if it holds, else the first reading stands with its figures.
  auto second_reading = [&](Paths other_walls, const char* name) {
    Paths first_contours = std::move(c.contours);
    std::unique_ptr<RegionIndex> first_region = std::move(region);
    LayerSurfaceError first_part = c.part;
    std::vector<std::size_t> first_pending = c.pending;
    const int first_direction = direction;
    const double first_miss = miss;
    const std::size_t first_failed_at = failed_at;
    CapDemands other_caps;
    c.contours = region_from_walls(other_walls, &other_caps);
    region = std::make_unique<RegionIndex>(c.contours);
    c.ok = judge(c.contours, *region);
    apply_moves();
    if (trace_) {
      // Where it fails: the part's worst sample, or (scan -> part failed first) the point.
      const SurfacePatchError pe = c.part.all();
      const Eigen::Vector3d at = pe.samples ? pe.where : cloud_.xyz(failed_at);
      std::fprintf(stderr, "    %s t=%.4f loops=%zu -> %s, misses %.4f, part %.4f at (%.3f %.3f %.3f) (first reading misses %.4f)\n",
                   name, c.t, c.contours.size(), c.ok ? "holds" : "fails", miss, pe.worst, at.x(), at.y(), at.z(),
                   first_miss);
    }
    if (c.ok) {
      walls = std::move(other_walls);
      caps = std::move(other_caps);
      return true;
    }
    c.contours = std::move(first_contours);
    region = std::move(first_region);
    c.part = std::move(first_part);
    c.pending = std::move(first_pending);
    direction = first_direction;
    miss = first_miss;
    failed_at = first_failed_at;
    return false;
  };
  if (shadow_first && !c.ok) second_reading(walls, "walls");
  // The second reading of the same wall points (band_walls.h): the region their band
  // encloses, for a scan whose loops the ordering broke or rounded (a crease). Tried
  // where the layer is down to the minimum thickness (where the search would otherwise
  // give up) and the first reading, moved as above, still misses by at most 1.5ε: the
  // reading costs raster passes over the slab's extent, too much for every candidate.
  // It gets the same moves; kept only if it holds, else the first reading stands with
  // its figures.
  if (cancelled()) return c;
  if (!c.ok && p_.scan && p_.band_walls && slab.fit.size() >= 8 && miss <= 1.5 * p_.tol &&
      c.t <= 1.5 * p_.min_layer) {
    // (The mask is part of the key: the level mask's slab over the same window is another
    // slab. Without it the first candidate to ask decided the answer for both, which made
    // the stack depend on the threads' timing once a candidate could be cancelled.)
    const double level_mask = !p_.level.empty() && hp.flat.data() == p_.level.data() ? 1.0 : 0.0;
    const std::array<double, 5> window{z_, zt, hp.reach_below, hp.reach_above, level_mask};
    Paths band;
    bool cached = false;
    {
      std::lock_guard<std::mutex> lock(band_mutex_);
      auto it = band_cache_.find(window);
      if (it != band_cache_.end()) {
        band = it->second;
        cached = true;
      }
    }
    if (!cached) {
      BandWallsParams bp;
      bp.tol = p_.tol;
      band = band_walls(slab.fit, bp);
      std::lock_guard<std::mutex> lock(band_mutex_);
      if (band_cache_.size() > 256) band_cache_.clear();  // the search moves on upwards
      band_cache_.emplace(window, band);
    }
    if (!band.empty()) second_reading(std::move(band), "band");
  }
  // ANSAS's loops over a gently sloping face (a wide band of points in a thin slab)
  // break into many. When no thickness of a layer holds with ANSAS's loops, the layer is
  // sized again (size_layer, was_reading) with WAS's loops read where ANSAS's fail, with
  // the same moves, kept only if they hold. Reported per layer as WAS's walls
  // (ansas_fallback_layers), as when ANSAS closes no loop. WAS's walls are read as WAS
  // reads them, by its own attempts (the window and walk that account for its points),
  // not from the slab ANSAS's attempts chose (a torus's tube bottom, all flat points in
  // a 0.04 mm slab: ANSAS's walk holds its 15 wall points in one loop, where WAS closes
  // none; WAS reads the annulus from a taller window).
  if (cancelled()) return c;
  if (!c.ok && was_reading && !c.wall_fallback) {
    HalfSlabs was_slab;
    Paths was_walls;
    bool was_fallback = false;
    HalfSlabParams was_hp = hp;
    read_walls(ContourMethod::was, was_slab, was_walls, was_fallback, was_hp);
    if (!was_walls.empty()) {
      std::swap(slab, was_slab);  // the caps' demands come from the slab the walls are read from
      if (second_reading(std::move(was_walls), "was")) {
        c.wall_fallback = true;
      } else {
        std::swap(slab, was_slab);
      }
    }
  }
  if (trace_) {
    const SurfacePatchError pe = c.part.all();
    std::string line = fmt::format(
        "  try zb={:.4f} t={:.4f} top={:d} pts={} flat={} walls={} in={} out={} ({:.0f} ms) -> {}", z_, c.t,
        c.top, slab.points, slab.flat.size(), walls.size(), caps.inside.size(),
        caps.outside.size(), 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
        c.ok ? "holds" : "fails");
    if (pe.samples > 0)
      line += fmt::format(" part {:.4f} at ({:.3f} {:.3f} {:.3f})", pe.worst, pe.where.x(), pe.where.y(),
                          pe.where.z());
    if (!c.ok && !c.contours.empty() && pe.holds(p_.tol)) {
      const Eigen::Vector3d q = cloud_.xyz(failed_at);
      const LayeredSolid::ExtraLayer layer{zt, region.get()};
      line += fmt::format(" at ({:.3f} {:.3f} {:.3f}) d={:.4f} flat={:d}", q.x(), q.y(), q.z(),
                          solid_.distance(q, {solid_.size(), c.top}, 0.0, &layer),
                          !flat_.empty() && flat_[failed_at]);
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return c;
}

ThicknessSearch::Built ThicknessSearch::size_layer(bool strict) {
  const double z0 = z_, last0 = last_thickness_;
  const std::vector<std::size_t> pending0 = pending_;
  Built b = size_layer_once(strict, false);
  if (!p_.scan || p_.contour.method != ContourMethod::ansas) return b;
  // No thickness holds with ANSAS's loops: again, with WAS's as a second reading of a
  // slab whose ANSAS loops fail. If that holds, it stands; if not, the first sizing.
  // (Within the backtrack too: the re-sizes of run() are sizings like any other. Only
  // after the backtrack, it missed the cow's back, where the layers of a backtrack
  // hold together only with WAS's reading.)
  // Also where one held but at under half the rough thickness: the band test found a
  // far thicker slab consistent, and ANSAS's loops may be what fails it (the random
  // block's base: 0.068 mm of specks by ANSAS's loops, where its 8 mm slab holds with
  // WAS's). Then the thicker of the two sizings stands.
  const double t_first = b.choice.z_top - b.choice.z_bottom;
  const bool thin = b.choice.within_tol && !b.choice.top && t_first < 0.5 * b.choice.rough_thickness;
  if (b.choice.within_tol && !thin) return b;
  pop_layer();
  z_ = z0;
  last_thickness_ = last0;
  pending_ = pending0;
  Built r = size_layer_once(strict, true);
  if (r.choice.within_tol && (!thin || r.choice.z_top - r.choice.z_bottom > t_first)) return r;
  pop_layer();
  push_layer(b.choice.z_top, b.choice.contours);
  z_ = b.choice.z_top;
  last_thickness_ = b.choice.z_top - b.choice.z_bottom;
  pending_ = b.pending_out;
  return b;
}

// One layer's candidates while it is sized. A candidate is a pure function of its top
// while the layer is sized (the stack below, its pending points and `strict` stay put),
// and the phases ask for the same top more than once (the start at the minimum, then
// "the minimum" again; a step grid that rounds two thicknesses to one top): each top is
// judged once. Candidates are judged two at a time, in parallel: the same two whatever
// the thread count, so the result does not depend on it.
class ThicknessSearch::Sizing {
 public:
  Sizing(const ThicknessSearch& search, bool strict, bool was_reading)
      : s_(search), strict_(strict), was_reading_(was_reading) {}

  Candidate one(double t) {
    auto it = known(t);
    if (it == judged_.end()) {
      ++evals_;
      Candidate c = s_.evaluate(t, strict_, was_reading_);
      it = judged_.emplace(c.z_top, std::move(c)).first;
    }
    return it->second;
  }
  // The two, judged side by side. `decides(a)`: a's answer alone settles what the caller
  // does (b's is then not looked at): b stops at its next stage and is not kept, so a
  // top asked for again is judged again, the same way (the caller never asks again for a
  // top past the bracket a settles). The answer does not depend on when b stops.
  template <class Decides>
  std::pair<Candidate, Candidate> two(double ta, double tb, Decides decides) {
    if (known(ta) != judged_.end() || known(tb) != judged_.end() ||
        s_.candidate_top(ta).first == s_.candidate_top(tb).first)
      return {one(ta), one(tb)};
    evals_ += 2;
    std::pair<Candidate, Candidate> r;
    std::atomic<bool> stop_b{false};
    tbb::parallel_invoke(
        [&] {
          r.first = s_.evaluate(ta, strict_, was_reading_);
          if (decides(r.first)) stop_b.store(true, std::memory_order_relaxed);
        },
        [&] { r.second = s_.evaluate(tb, strict_, was_reading_, &stop_b); });
    judged_.emplace(r.first.z_top, r.first);
    if (!r.second.cancelled) judged_.emplace(r.second.z_top, r.second);
    return r;
  }
  std::pair<Candidate, Candidate> two(double ta, double tb) {
    return two(ta, tb, [](const Candidate&) { return false; });
  }
  const std::map<double, Candidate>& judged() const { return judged_; }
  std::size_t evaluations() const { return evals_; }

 private:
  std::map<double, Candidate>::iterator known(double t) { return judged_.find(s_.candidate_top(t).first); }

  const ThicknessSearch& s_;
  const bool strict_, was_reading_;
  std::map<double, Candidate> judged_;  // by top, mm
  std::size_t evals_ = 0;
};

ThicknessSearch::Bracket ThicknessSearch::start_bracket(Sizing& sizing, double t_first, double t_rough,
                                                        double t_far, double t_cap, double remaining) const {
  Bracket br;
  Candidate& lo = br.lo;
  double& hi = br.hi;
  // A sparse scan's far thickness (rough_thickness) first, beside the start: where it
  // holds, it is grown from.
  if (t_far > t_first * (1.0 + p_.precision)) {
    auto [far, first] = sizing.two(t_far, t_first, [](const Candidate& a) { return a.ok; });
    if (far.ok) lo = std::move(far);
  }
  if (!lo.ok && t_first > t_rough * (1.0 + p_.precision)) {
    auto [first, rough] = sizing.two(t_first, t_rough, [](const Candidate& a) { return a.ok; });
    if (first.ok) {
      lo = std::move(first);
    } else {
      hi = first.t;
      lo = std::move(rough);
      if (!lo.ok) hi = lo.t;
    }
  } else if (!lo.ok) {
    lo = sizing.one(t_first);
    if (!lo.ok) hi = lo.t;
  }
  if (lo.ok) return br;
  // Even the start failed: try the minimum and, near the top, the top layer's own cap,
  // which may hold what no thinner layer can. Near: within the reach of the probes
  // below — 4 rough thicknesses or 4ε, whichever is more. (A slab thicker than that
  // fails the band test several times over: its walls cannot hold. Judging the whole
  // rest of a large part as one layer, on every layer that fails, was a third of the
  // search's time on the cow.)
  const double reach = std::min(t_cap, std::max(4.0 * t_rough, 4.0 * p_.tol));
  const bool try_top = remaining <= std::min(p_.max_layer, reach);
  auto [thin, whole] =
      sizing.two(p_.min_layer, try_top ? remaining : p_.min_layer, [](const Candidate& a) { return a.ok; });
  if (thin.ok || !try_top || !whole.ok || !whole.top) {
    lo = std::move(thin);
  } else {
    lo = std::move(whole);
    hi = -1;
  }
  // Neither: thinner is not always easier once the part's own surface is judged (a
  // face horizontal within noise is split by a thin slab's mid-plane; a thicker slab
  // puts it clearly on one side). Probe thicker slabs, ×4 apart, up to the reach; the
  // first that holds is grown and bracketed from as usual.
  if (!lo.ok && 4.0 * p_.min_layer >= reach && reach > p_.min_layer * (1.0 + p_.precision)) {
    // The reach is under the first probe (a backtrack's cap): the reach itself.
    Candidate r = sizing.one(reach);
    if (r.ok) lo = std::move(r);
  }
  if (!lo.ok) {
    for (double t = 4.0 * p_.min_layer; t < reach; t *= 16.0) {
      auto [a, b] = sizing.two(t, std::min(reach, 4.0 * t));
      if (a.ok) {
        hi = b.ok ? -1 : b.t;
        lo = std::move(b.ok ? b : a);
        break;
      }
      if (b.ok) {
        lo = std::move(b);
        hi = -1;
        break;
      }
    }
  }
  return br;
}

void ThicknessSearch::grow(Sizing& sizing, Bracket& br, double t_max) const {
  // Two steps at a time. The first pair stays near the start (×1.15, ×1.4): the start
  // is the last layer's thickness or the rough one, and a layer is most often within a
  // few tens of percent of it (on the cow, 14 layers in 15), so the bracket is narrow
  // from the first round; past it, ×grow.
  Candidate& lo = br.lo;
  auto next = [&](double t, double f) { return std::min(t_max, std::max(t * f, t + p_.min_layer)); };
  bool near_start = true;
  while (!lo.top && lo.t < t_max - 1e-12) {
    const double ta = next(lo.t, near_start ? 1.15 : p_.grow);
    const double tb = near_start ? next(lo.t, 1.4) : next(ta, p_.grow);
    near_start = false;
    auto [a, b] = sizing.two(ta, tb, [](const Candidate& x) { return !x.ok; });
    if (!a.ok) {
      br.hi = a.t;
      return;
    }
    if (a.t <= lo.t) return;  // the step grid allows nothing thicker
    lo = std::move(a);
    if (lo.top || lo.t >= t_max - 1e-12) return;
    if (!b.ok) {
      br.hi = b.t;
      return;
    }
    if (b.t <= lo.t) return;
    lo = std::move(b);
  }
}

void ThicknessSearch::narrow(Sizing& sizing, Bracket& br) const {
  // Shrink the bracket [lo, hi) by three each round: two candidates at its thirds, down
  // to the step or the relative precision.
  const double resolution = std::max(p_.step, 1e-4);
  while (br.hi - br.lo.t > std::max(resolution, p_.precision * br.lo.t)) {
    const double w = br.hi - br.lo.t;
    auto [a, b] = sizing.two(br.lo.t + w / 3.0, br.lo.t + 2.0 * w / 3.0, [](const Candidate& x) { return !x.ok; });
    if (a.t <= br.lo.t + 1e-12 || b.t >= br.hi - 1e-12) return;
    if (!a.ok) {
      br.hi = a.t;
    } else if (!b.ok) {
      br.lo = std::move(a);
      br.hi = b.t;
    } else {
      br.lo = std::move(b);
    }
  }
}

void ThicknessSearch::least_miss(const Sizing& sizing, Candidate& lo) const {
  // No thickness held: the candidate that misses least stands, not merely the thinnest
  // (on a sparse dome the thinnest's walls may be pieces, 0.5 mm off, where a thicker
  // one misses by a hundredth). A judge stops at its first failure, which says nothing
  // of how far the rest is off: each candidate is measured whole here, both halves
  // (worst of the part's surface to the scan, and of the slab's points to the solid),
  // only on layers that hold at no thickness. Ties keep the thinner.
  double best = std::numeric_limits<double>::infinity();
  const Candidate* pick = nullptr;
  for (const auto& [z_top, c] : sizing.judged()) {
    const double b = exact_miss(c, best);
    if (b < best) {
      best = b;
      pick = &c;
    }
  }
  if (trace_ && pick) std::fprintf(stderr, "  no thickness holds: t=%.4f misses least, %.4f\n", pick->t, best);
  if (pick && pick->z_top != lo.z_top) lo = *pick;
}

ThicknessSearch::Built ThicknessSearch::size_layer_once(bool strict, bool was_reading) {
  Built built;
  LayerChoice& out = built.choice;
  out.z_bottom = z_;
  out.strict = strict;
  built.pending_in = pending_;
  cap_cache_.clear();  // a new bottom plane (no candidate is being judged)
  const double zmax = cloud_.z_max();
  const double remaining = zmax - z_;
  const double t_max = std::max(p_.min_layer, std::min(p_.max_layer, t_limit_));
  const double t_cap = std::max(p_.min_layer, std::min(t_max, remaining));

  double t_far = -1;
  const double t_rough = rough_thickness(t_cap, &t_far);
  out.rough_thickness = t_rough;
  if (trace_) std::fprintf(stderr, "  layer zb=%.4f rough %.4f far %.4f last %.4f\n", z_, t_rough, t_far, last_thickness_);
  Sizing sizing(*this, strict, was_reading);
  // Start from the rough thickness and the last layer's (the thicker one first):
  // neighbouring layers of a smooth surface are alike, and the rough estimate (a 2D
  // band criterion) is blind to the slack the true 3D measure leaves.
  const double t_first = std::min(t_cap, std::max(t_rough, last_thickness_));
  Bracket br = start_bracket(sizing, t_first, t_rough, t_far, t_cap, remaining);
  if (br.lo.ok && br.hi < 0) grow(sizing, br, t_max);
  if (br.lo.ok && br.hi > 0) narrow(sizing, br);
  if (!br.lo.ok && p_.scan && sizing.judged().size() > 1) least_miss(sizing, br.lo);
  Candidate& lo = br.lo;
  push_layer(lo.z_top, lo.contours);

  out.part = lo.part;
  out.z_top = lo.z_top;
  out.contours = std::move(lo.contours);
  out.points = lo.points;
  out.candidates = sizing.evaluations();
  out.within_tol = lo.ok;
  out.wall_fallback = lo.wall_fallback;
  out.top = lo.top || lo.z_top >= zmax;
  out.pending_out = lo.pending.size();
  built.pending_out = std::move(lo.pending);
  z_ = out.z_top;
  last_thickness_ = out.z_top - out.z_bottom;
  pending_ = built.pending_out;
  return built;
}

double ThicknessSearch::exact_miss(const Candidate& c, double bound) const {
  if (c.contours.empty() && !c.top) return std::numeric_limits<double>::infinity();  // no empty layer
  PartSurfaceParams sp = report_surface_params(p_.tol);
  sp.cap_cache = &cap_cache_;
  sp.platform_z = z_platform_;
  if (std::isfinite(bound)) {  // stop at the first sample past the bound (sampled as the report samples)
    sp.tol = std::max(bound, p_.tol);
    sp.stop_at_first = true;
  }
  static const Paths kNone;
  const LayerSurfaceError part =
      layer_surface_error(regions_.empty() ? kNone : regions_.back(), c.contours, z_, c.z_top, c.top, *p_.scan, sp);
  const RegionIndex region(c.contours);
  const LayeredSolid::ExtraLayer layer{c.z_top, &region};
  const LayeredSolid::Horizon h{solid_.size(), c.top};
  const IndexRange r = cloud_.range(z_, c.top ? std::max(c.z_top, cloud_.z_max()) : c.z_top, c.top);
  const std::size_t n = r.size(), m = pending_.size();
  if (part.all().worst > bound) return part.all().worst;
  const double points = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n + m, 1024), 0.0,
      [&](const tbb::blocked_range<std::size_t>& b, double worst) {
        for (std::size_t j = b.begin(); j < b.end() && !(worst > bound); ++j) {
          const std::size_t i = j < n ? r.begin + j : pending_[j - n];
          worst = std::max(worst, solid_.distance(cloud_.xyz(i), h, 0.0, &layer));
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });
  return std::max(points, part.all().worst);
}

void ThicknessSearch::push_layer(double z_top, const Paths& contours) {
  solid_.push_layer(z_top, contours);
  regions_.push_back(contours);
}

void ThicknessSearch::pop_layer() {
  solid_.pop_layer();
  regions_.pop_back();
}

std::vector<LayerChoice> ThicknessSearch::run(const std::function<void(double)>& progress) {
  std::vector<Built> layers;
  while (cloud_.size() > 0 && (layers.empty() || !layers.back().choice.top)) {
    Built b = size_layer(false);
    if (!b.choice.within_tol && (!b.pending_in.empty() || p_.scan) && !layers.empty() &&
        !layers.back().choice.strict) {
      // The layer below left points, or a top region, that no thickness of this one could
      // hold: re-size it without deferring anything, then this one again. If this one
      // still fails (most often at its bottom, where it meets the top of the layer
      // below), the layer below is sized thinner, ×0.7 each time, up to kThinner times;
      // if none of those lets both hold, the first re-size stands (sized again: the search is
      // deterministic) — unless it left the layer below failing too where that layer
      // held as first sized: then the first sizing of both stands.
      constexpr int kThinner = 2;
      const Built first = b;
      pop_layer();  // this one
      Built prev = std::move(layers.back());
      layers.pop_back();
      pop_layer();
      Built again;
      // Sizes the layer below (capped at `limit`) and this one; false when the layer
      // below turned out to be the top (then `b` is not sized).
      auto resize = [&](double limit) {
        z_ = prev.choice.z_bottom;
        pending_ = prev.pending_in;
        last_thickness_ = 0.0;
        t_limit_ = limit;
        again = size_layer(true);
        t_limit_ = std::numeric_limits<double>::infinity();
        if (again.choice.top) return false;
        b = size_layer(false);
        return true;
      };
      auto undo = [&] {
        pop_layer();  // b
        pop_layer();  // again
      };
      bool top = !resize(std::numeric_limits<double>::infinity());
      if (!top && !b.choice.within_tol) {
        bool held = false;
        double t_again = again.choice.z_top - again.choice.z_bottom;
        for (int i = 0; i < kThinner && t_again > p_.min_layer + 1e-9 && !held && !top; ++i) {
          undo();
          top = !resize(std::max(p_.min_layer, 0.7 * t_again));
          held = !top && b.choice.within_tol && again.choice.within_tol;
          t_again = again.choice.z_top - again.choice.z_bottom;
        }
        if (!held && !top) {
          undo();
          top = !resize(std::numeric_limits<double>::infinity());
        }
      }
      if (!top && prev.choice.within_tol && !again.choice.within_tol && !b.choice.within_tol) {
        undo();
        push_layer(prev.choice.z_top, prev.choice.contours);
        push_layer(first.choice.z_top, first.choice.contours);
        again = std::move(prev);
        b = first;
        z_ = b.choice.z_top;
        pending_ = b.pending_out;
        last_thickness_ = b.choice.z_top - b.choice.z_bottom;
      }
      layers.push_back(std::move(again));
      if (top) break;
    }
    layers.push_back(std::move(b));
    if (progress) progress(layers.back().choice.z_top);
  }
  std::vector<LayerChoice> out;
  out.reserve(layers.size());
  for (Built& b : layers) out.push_back(std::move(b.choice));
  return out;
}

}  // namespace cloudrp
