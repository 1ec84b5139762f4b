// extract_coefficients.cpp — see extract_coefficients.h and wavelet_curve.h.
#include "slicer/was/extract_coefficients.h"

#include <algorithm>

#include "slicer/geometry/segment.h"

namespace cloudrp {

using Index = Eigen::Index;

namespace {

// The polygon of level j: the fixed vertices merged with the free level-j coefficients,
// i.e. those not at a fixed key and not inside a final (linked) stretch.
std::vector<CurveVertex> current_polygon(const CoefficientLevels& L, int j, const std::vector<CurveVertex>& fixed) {
  const Eigen::MatrixX2d& c = L.at(j);
  std::vector<CurveVertex> V;
  V.reserve(static_cast<std::size_t>(c.rows()) + fixed.size());
  // The loop is cyclic: the stretch from the last fixed vertex round to the first one is
  // final too when the last is linked.
  const bool wrap_linked = !fixed.empty() && fixed.back().linked_next;
  std::size_t f = 0;
  for (Index i = 0; i < c.rows(); ++i) {
    const CurveKey k = L.key(j, i);
    while (f < fixed.size() && fixed[f].key < k) V.push_back(fixed[f++]);
    if (f < fixed.size() && fixed[f].key == k) continue;
    if (f > 0 && f < fixed.size() && fixed[f - 1].linked_next) continue;
    if ((f == 0 || f == fixed.size()) && wrap_linked) continue;
    V.push_back({k, c.row(i).transpose(), j, false, false});
  }
  while (f < fixed.size()) V.push_back(fixed[f++]);
  return V;
}

// The polygon as a closed loop: its neighbours, its final edges (between two fixed
// vertices, linked), and what lies within ε of its edges.
class Polygon {
 public:
  Polygon(std::vector<CurveVertex>& v, double tol) : v_(v), n_(static_cast<Index>(v.size())), tol_(tol) {}
  Index size() const { return n_; }
  const std::vector<CurveVertex>& vertices() const { return v_; }
  CurveVertex& at(Index a) const { return v_[static_cast<std::size_t>(a)]; }
  Index prev(Index a) const { return (a + n_ - 1) % n_; }
  Index next(Index a) const { return (a + 1) % n_; }
  void link_fixed_pairs() const {  // adjacent fixed vertices: a final edge
    for (Index a = 0; a < n_ && n_ > 1; ++a)
      if (at(a).fixed && at(next(a)).fixed) at(a).linked_next = true;
  }
  bool final_edge(Index a, Index b) const { return b == next(a) && at(a).linked_next; }
  bool near_edge(const Eigen::Vector2d& q, Index a, Index b) const {
    return point_segment_distance(q, at(a).p, at(b).p, DistanceRounding::from_start) <= tol_;
  }
  bool near_polyline(const Eigen::Vector2d& q, Index a) const {
    return near_edge(q, prev(a), a) || near_edge(q, a, next(a));
  }
  // q lies within ε of a final edge at fixed vertex a.
  bool near_final_edge(const Eigen::Vector2d& q, Index a) const {
    const Index pa = prev(a), na = next(a);
    return (final_edge(pa, a) && near_edge(q, pa, a)) || (final_edge(a, na) && near_edge(q, a, na));
  }

 private:
  std::vector<CurveVertex>& v_;
  Index n_;
  double tol_;
};

// The remaining data partitioned by nearest coefficient (eq. 3.17) and tested (eq. 3.16):
// the coefficients a point is not within ε of (bad), the points already within ε of a
// final edge (gone), each point's nearest vertex (owner).
struct Partition {
  std::vector<char> bad, gone;
  std::vector<Index> owner;
};

Partition partition_data(const Polygon& V, const Eigen::MatrixX2d& data, const std::vector<Index>& pool,
                         bool check_fixed_neighbours) {
  const Index nv = V.size();
  const NearestPoint near_vertex(points_of(V.vertices()));
  Partition part{std::vector<char>(static_cast<std::size_t>(nv), 0), std::vector<char>(pool.size(), 0),
                 std::vector<Index>(pool.size())};
  for (std::size_t s = 0; s < pool.size(); ++s) {
    const Eigen::Vector2d q = data.row(pool[s]).transpose();
    const Index a = part.owner[s] = near_vertex.nearest(q).index;
    if (!V.at(a).fixed) {
      if (!V.near_polyline(q, a)) part.bad[static_cast<std::size_t>(a)] = 1;
      continue;
    }
    if (V.near_final_edge(q, a)) {
      part.gone[s] = 1;  // already within ε of a final edge
      continue;
    }
    if (check_fixed_neighbours)  // departure 3
      for (const Index nb : {V.prev(a), V.next(a)})
        if (!V.at(nb).fixed && !V.near_polyline(q, nb)) part.bad[static_cast<std::size_t>(nb)] = 1;
  }
  return part;
}

// Runs of storable (or already fixed) coefficients, cyclically: the inner ones of each
// run of at least min_run are extracted (MSEs). Scanning starts after a non-member so
// that no run is cut at the seam. Returns how many were extracted.
Index extract_runs(const Polygon& V, const std::vector<char>& member, Index min_run) {
  const Index nv = V.size();
  Index count = 0;
  const auto is_member = [&](Index a) { return member[static_cast<std::size_t>(a % nv)] != 0; };
  Index start = 0;
  while (start < nv && is_member(start)) ++start;
  if (start == nv) {  // everything storable: the whole loop is one MSE without ends
    for (Index a = 0; a < nv; ++a)
      if (!V.at(a).fixed) V.at(a).fixed = true, ++count;
    return count;
  }
  for (Index a = start + 1; a <= start + nv;) {
    if (!is_member(a)) {
      ++a;
      continue;
    }
    Index b = a;
    while (b + 1 <= start + nv && is_member(b + 1)) ++b;
    if (b - a + 1 >= min_run)
      for (Index x = a + 1; x < b; ++x)
        if (!V.at(x % nv).fixed) V.at(x % nv).fixed = true, ++count;
    a = b + 1;
  }
  return count;
}

// Data reduction (eq. 3.18): the points of a fixed coefficient near one of its final
// edges leave the pool, with those already gone.
std::vector<Index> reduced_pool(const Polygon& V, const Eigen::MatrixX2d& data, const std::vector<Index>& pool,
                                const Partition& part) {
  std::vector<Index> kept;
  kept.reserve(pool.size());
  for (std::size_t s = 0; s < pool.size(); ++s) {
    if (part.gone[s]) continue;
    const Index a = part.owner[s];
    if (V.at(a).fixed && V.near_final_edge(data.row(pool[s]).transpose(), a)) continue;
    kept.push_back(pool[s]);
  }
  return kept;
}

}  // namespace

std::vector<CurveVertex> extract_coefficients(const CoefficientLevels& L,
                                              const Eigen::MatrixX2d& data,
                                              const NearestPoint& near_data, double tol,
                                              const WaveletCurveParams& params,
                                              std::vector<Index>& per_level) {
  const Index min_run = std::max(params.min_run, 3);
  per_level.assign(static_cast<std::size_t>(L.J - L.r + 1), 0);
  std::vector<CurveVertex> fixed;  // extracted so far, by key
  std::vector<Index> pool(static_cast<std::size_t>(data.rows()));
  for (Index i = 0; i < data.rows(); ++i) pool[static_cast<std::size_t>(i)] = i;

  for (int j = L.r;; ++j) {
    std::vector<CurveVertex> V = current_polygon(L, j, fixed);
    auto& count = per_level[static_cast<std::size_t>(j - L.r)];
    if (j == L.J) {  // finest level: whatever is not extracted is kept as it is
      for (auto& v : V)
        if (!v.fixed) v.fixed = true, ++count;
      return V;
    }
    const Polygon poly(V, tol);
    poly.link_fixed_pairs();
    const Partition part = partition_data(poly, data, pool, params.check_fixed_neighbours);
    std::vector<char> member(V.size());
    for (Index a = 0; a < poly.size(); ++a)
      member[static_cast<std::size_t>(a)] =
          poly.at(a).fixed || (!part.bad[static_cast<std::size_t>(a)] &&
                               (!params.storable_near_data ||  // departure 2
                                near_data.nearest(poly.at(a).p).distance <= tol));
    count += extract_runs(poly, member, min_run);
    poly.link_fixed_pairs();
    pool = reduced_pool(poly, data, pool, part);
    fixed.clear();
    for (const auto& v : V)
      if (v.fixed) fixed.push_back(v);
  }
}

}  // namespace cloudrp
