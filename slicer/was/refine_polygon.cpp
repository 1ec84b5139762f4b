// refine_polygon.cpp — see refine_polygon.h and wavelet_curve.h (departures 1, 2, 4, 5).
#include "slicer/was/refine_polygon.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <utility>

#include "slicer/geometry/segment.h"
#include "slicer/was/segment_grid.h"

namespace cloudrp {

using Index = Eigen::Index;

PolygonRefiner::PolygonRefiner(std::vector<CurveVertex> poly, const CoefficientLevels* levels,
                               const Eigen::MatrixX2d& data, const NearestPoint& near_data,
                               double tol, WaveletCurveStats& stats)
    : poly_(std::move(poly)), L_(levels), data_(data), near_data_(near_data), tol_(tol),
      stats_(stats) {}

// Lift vertices until every data point is within ε or nothing can be lifted. A point
// farther than ε from the finest level (the resampled loop) is not chased: no lift can
// bring the polygon closer than the loop itself, and a layer that is too thick for ε
// should fail fast.
void PolygonRefiner::verify(int max_rounds) {
  if (poly_.empty()) return;
  // The data points are judged in parallel: each one's verdict reads the polygon only,
  // and the lifts they ask for are a set (apply() sorts them and drops repeats), so the
  // order in which they are found does not matter.
  const std::size_t n = static_cast<std::size_t>(data_.rows());
  auto point = [&](std::size_t i) -> Eigen::Vector2d { return data_.row(static_cast<Index>(i)).transpose(); };
  std::vector<char> hopeless(n, 0);
  if (L_) {
    const SegmentGrid finest(L_->at(L_->J), true);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& b) {
      for (std::size_t i = b.begin(); i < b.end(); ++i) hopeless[i] = finest.nearest(point(i)).distance > tol_;
    });
  }
  for (int round = 0; round < max_rounds; ++round) {
    const SegmentGrid grid(points_of(poly_), true);
    tbb::enumerable_thread_specific<std::vector<CurveKey>> found;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& b) {
      std::vector<CurveKey>& lift = found.local();
      for (std::size_t i = b.begin(); i < b.end(); ++i) {
        if (hopeless[i]) continue;
        const Eigen::Vector2d q = point(i);
        const SegmentGrid::Nearest hit = grid.nearest(q);
        if (hit.distance <= tol_) continue;
        if (!mark_edge(hit.edge, lift)) {
          // The nearest edge is finest already: the nearest coarser edge close by may be
          // what hides the detail.
          Index best = -1;
          double best_d = std::numeric_limits<double>::infinity();
          for (const Index e : grid.edges_within(q, hit.distance + tol_)) {
            const double d = grid.edge_distance(e, q);
            if (d < best_d && can_lift_edge(e)) best = e, best_d = d;
          }
          if (best >= 0) mark_edge(best, lift);
        }
      }
    });
    std::vector<CurveKey> lift;
    for (const std::vector<CurveKey>& part : found) lift.insert(lift.end(), part.begin(), part.end());
    if (!apply(lift)) break;
    ++stats_.refinement_rounds;
  }
}

// Lift the ends of crossing edges; true if anything changed.
bool PolygonRefiner::repair_crossings() {
  if (poly_.size() < 4) return false;
  const SegmentGrid grid(points_of(poly_), true);
  std::vector<CurveKey> lift;
  for (const auto& [a, b] : grid.crossings()) {
    mark_edge(a, lift);
    mark_edge(b, lift);
  }
  return apply(lift);
}

// Departure 5: drop duplicates and near-collinear vertices while the data stay within ε.
// A pass that would add self-crossings is redone with the vertices under the offending
// chords kept (and given up after a few tries).
void PolygonRefiner::simplify(double delta) {
  const std::size_t n = poly_.size();
  if (n <= 3) return;
  const std::size_t crossings_before = SegmentGrid(points_of(poly_), true).crossings().size();
  std::vector<char> keep(n, 0);
  for (int attempt = 0; attempt < 4; ++attempt) {
    const std::vector<char> removed = simplify_pass(delta, keep);
    std::vector<std::size_t> orig;  // surviving vertex -> index in poly_
    for (std::size_t v = 0; v < n; ++v)
      if (!removed[v]) orig.push_back(v);
    std::vector<CurveVertex> out;
    for (const std::size_t v : orig) out.push_back(poly_[v]);
    const auto crossings = SegmentGrid(points_of(out), true).crossings();
    if (crossings.size() <= crossings_before) {
      stats_.simplified_away += static_cast<Index>(n - out.size());
      poly_.swap(out);
      return;
    }
    for (const auto& [a, b] : crossings)
      for (const Index e : {a, b}) {
        const std::size_t from = orig[static_cast<std::size_t>(e)];
        const std::size_t to = orig[(static_cast<std::size_t>(e) + 1) % orig.size()];
        for (std::size_t v = (from + 1) % n; v != to; v = (v + 1) % n) keep[v] = 1;
      }
  }
}

// One sweep-until-stable of safe removals; vertices with keep[v] stay. Each data point is
// charged to its nearest edge; a removal must keep those of the two merged edges within
// ε (or no farther than before, for a point already beyond ε).
std::vector<char> PolygonRefiner::simplify_pass(double delta, const std::vector<char>& keep) const {
  const Index n = static_cast<Index>(poly_.size());
  const SegmentGrid grid(points_of(poly_), true);
  std::vector<std::vector<Index>> on_edge(static_cast<std::size_t>(n));  // edge from vertex v
  std::vector<double> dist(static_cast<std::size_t>(data_.rows()));
  for (Index i = 0; i < data_.rows(); ++i) {
    const SegmentGrid::Nearest hit = grid.nearest(data_.row(i).transpose());
    on_edge[static_cast<std::size_t>(hit.edge)].push_back(i);
    dist[static_cast<std::size_t>(i)] = hit.distance;
  }
  std::vector<Index> prev(static_cast<std::size_t>(n)), next(static_cast<std::size_t>(n));
  for (Index v = 0; v < n; ++v)
    prev[static_cast<std::size_t>(v)] = (v + n - 1) % n, next[static_cast<std::size_t>(v)] = (v + 1) % n;
  std::vector<char> removed(static_cast<std::size_t>(n), 0);
  Index alive = n;
  std::vector<double> trial;
  for (bool changed = true; changed;) {
    changed = false;
    for (Index v = 0; v < n && alive > 3; ++v) {
      const auto uv = static_cast<std::size_t>(v);
      if (removed[uv] || keep[uv]) continue;
      const auto u = static_cast<std::size_t>(prev[uv]), w = static_cast<std::size_t>(next[uv]);
      const Eigen::Vector2d &pu = poly_[u].p, &pw = poly_[w].p;
      if (point_segment_distance(poly_[uv].p, pu, pw, DistanceRounding::from_start) > delta) continue;
      bool ok = true;
      trial.clear();
      for (const auto* list : {&on_edge[u], &on_edge[uv]}) {
        for (const Index i : *list) {
          const double d = point_segment_distance(data_.row(i).transpose(), pu, pw, DistanceRounding::from_start);
          if (d > std::max(tol_, dist[static_cast<std::size_t>(i)])) { ok = false; break; }
          trial.push_back(d);
        }
        if (!ok) break;
      }
      if (!ok) continue;
      std::size_t t = 0;
      for (const auto* list : {&on_edge[u], &on_edge[uv]})
        for (const Index i : *list) dist[static_cast<std::size_t>(i)] = trial[t++];
      on_edge[u].insert(on_edge[u].end(), on_edge[uv].begin(), on_edge[uv].end());
      on_edge[uv].clear();
      next[u] = static_cast<Index>(w);
      prev[w] = static_cast<Index>(u);
      removed[uv] = 1;
      --alive;
      changed = true;
    }
  }
  return removed;
}

bool PolygonRefiner::can_lift_edge(Index e) const {
  const std::size_t n = poly_.size();
  return liftable(poly_[static_cast<std::size_t>(e) % n]) ||
         liftable(poly_[(static_cast<std::size_t>(e) + 1) % n]);
}

// Mark the coarser liftable end(s) of edge e; false if neither end can be lifted.
bool PolygonRefiner::mark_edge(Index e, std::vector<CurveKey>& lift) const {
  const std::size_t n = poly_.size();
  const CurveVertex& a = poly_[static_cast<std::size_t>(e) % n];
  const CurveVertex& b = poly_[(static_cast<std::size_t>(e) + 1) % n];
  const bool la = liftable(a), lb = liftable(b);
  if (!la && !lb) return false;
  const int level = std::min(la ? a.level : finest(), lb ? b.level : finest());
  if (la && a.level == level) lift.push_back(a.key);
  if (lb && b.level == level) lift.push_back(b.key);
  return true;
}

bool PolygonRefiner::apply(std::vector<CurveKey>& lift) {
  std::sort(lift.begin(), lift.end());
  lift.erase(std::unique(lift.begin(), lift.end()), lift.end());
  bool any = false;
  for (const CurveKey k : lift) any = lift_one(k) || any;
  return any;
}

// Replace the vertex with key k by the coefficients of the next finer level between its
// two neighbours (skipping levels whose coefficients stray beyond ε from the data).
bool PolygonRefiner::lift_one(CurveKey k) {
  const auto it = std::lower_bound(poly_.begin(), poly_.end(), k,
                                   [](const CurveVertex& v, CurveKey key) { return v.key < key; });
  if (it == poly_.end() || it->key != k || !liftable(*it)) return false;
  const std::size_t n = poly_.size(), x = static_cast<std::size_t>(it - poly_.begin());
  const CurveKey kp = poly_[(x + n - 1) % n].key, kn = poly_[(x + 1) % n].key;
  for (int j = it->level + 1; j <= L_->J; ++j) {
    const Eigen::MatrixX2d& c = L_->at(j);
    // Keys grow with the index: the coefficients strictly between kp and kn (cyclically)
    // are one index range, or two when the interval wraps past the seam.
    const auto above = [&](CurveKey key) {  // first index whose key is > key
      Index lo = 0, hi = c.rows();
      while (lo < hi) {
        const Index mid = (lo + hi) / 2;
        if (L_->key(j, mid) > key) hi = mid; else lo = mid + 1;
      }
      return lo;
    };
    const auto below = [&](CurveKey key) {  // first index whose key is >= key
      Index lo = 0, hi = c.rows();
      while (lo < hi) {
        const Index mid = (lo + hi) / 2;
        if (L_->key(j, mid) >= key) hi = mid; else lo = mid + 1;
      }
      return lo;
    };
    std::vector<std::pair<Index, Index>> ranges;  // [first, last)
    if (kp < kn) ranges.emplace_back(above(kp), below(kn));
    else ranges = {{0, below(kn)}, {above(kp), c.rows()}};
    if (kp == kn) ranges = {{0, below(kn)}, {above(kn), c.rows()}};
    std::vector<CurveVertex> fresh;
    bool strays = false;
    for (const auto& [first, last] : ranges)
      for (Index i = first; i < last && !strays; ++i) {
        fresh.push_back({L_->key(j, i), c.row(i).transpose(), j, true, false});
        if (j < L_->J && near_data_.nearest(fresh.back().p).distance > tol_) strays = true;
      }
    if (fresh.empty() || strays) continue;
    poly_.erase(poly_.begin() + static_cast<std::ptrdiff_t>(x));
    stats_.vertices_added += static_cast<Index>(fresh.size()) - 1;
    ++stats_.lifts;
    for (const CurveVertex& v : fresh)  // into the gap left by the lifted vertex
      poly_.insert(std::lower_bound(poly_.begin(), poly_.end(), v.key,
                                    [](const CurveVertex& a, CurveKey key) { return a.key < key; }),
                   v);
    return true;
  }
  return false;
}

}  // namespace cloudrp
