// extract_coefficients.cpp — see extract_coefficients.h and wavelet_curve.h.
#include "slicer/was/extract_coefficients.h"

#include <algorithm>

#include "slicer/geometry/segment.h"
#include "slicer/was/segment_grid.h"

namespace cloudrp {

using Index = Eigen::Index;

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
    // The current polygon: fixed vertices merged with the free level-j coefficients, i.e.
    // those not at a fixed key and not inside a final (linked) stretch.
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
    auto& count = per_level[static_cast<std::size_t>(j - L.r)];
    if (j == L.J) {  // finest level: whatever is not extracted is kept as it is
      for (auto& v : V)
        if (!v.fixed) v.fixed = true, ++count;
      return V;
    }
    const Index nv = static_cast<Index>(V.size());
    const auto at = [&](Index a) -> CurveVertex& { return V[static_cast<std::size_t>(a)]; };
    const auto prev = [nv](Index a) { return (a + nv - 1) % nv; };
    const auto next = [nv](Index a) { return (a + 1) % nv; };
    const auto link_fixed_pairs = [&] {  // adjacent fixed vertices: a final edge
      for (Index a = 0; a < nv && nv > 1; ++a)
        if (at(a).fixed && at(next(a)).fixed) at(a).linked_next = true;
    };
    link_fixed_pairs();
    const auto final_edge = [&](Index a, Index b) { return b == next(a) && at(a).linked_next; };
    const auto near_edge = [&](const Eigen::Vector2d& q, Index a, Index b) {
      return point_segment_distance(q, at(a).p, at(b).p, DistanceRounding::from_start) <= tol;
    };
    const auto near_polyline = [&](const Eigen::Vector2d& q, Index a) {
      return near_edge(q, prev(a), a) || near_edge(q, a, next(a));
    };

    // Partition the remaining data by nearest coefficient (eq. 3.17) and test (eq. 3.16).
    const NearestPoint near_vertex(points_of(V));
    std::vector<char> bad(static_cast<std::size_t>(nv), 0), gone(pool.size(), 0);
    std::vector<Index> owner(pool.size());
    for (std::size_t s = 0; s < pool.size(); ++s) {
      const Eigen::Vector2d q = data.row(pool[s]).transpose();
      const Index a = owner[s] = near_vertex.nearest(q).index;
      if (!at(a).fixed) {
        if (!near_polyline(q, a)) bad[static_cast<std::size_t>(a)] = 1;
        continue;
      }
      const Index pa = prev(a), na = next(a);
      if ((final_edge(pa, a) && near_edge(q, pa, a)) || (final_edge(a, na) && near_edge(q, a, na))) {
        gone[s] = 1;  // already within ε of a final edge
        continue;
      }
      if (params.check_fixed_neighbours)  // departure 3
        for (const Index nb : {pa, na})
          if (!at(nb).fixed && !near_polyline(q, nb)) bad[static_cast<std::size_t>(nb)] = 1;
    }
    std::vector<char> member(static_cast<std::size_t>(nv));
    for (Index a = 0; a < nv; ++a)
      member[static_cast<std::size_t>(a)] =
          at(a).fixed || (!bad[static_cast<std::size_t>(a)] &&
                          (!params.storable_near_data ||  // departure 2
                           near_data.nearest(at(a).p).distance <= tol));
    // Runs of storable (or already fixed) coefficients, cyclically; extract the inner ones
    // (MSEs). Scanning starts after a non-member so that no run is cut at the seam.
    const auto is_member = [&](Index a) { return member[static_cast<std::size_t>(a % nv)] != 0; };
    Index start = 0;
    while (start < nv && is_member(start)) ++start;
    if (start == nv) {  // everything storable: the whole loop is one MSE without ends
      for (auto& v : V)
        if (!v.fixed) v.fixed = true, ++count;
    } else {
      for (Index a = start + 1; a <= start + nv;) {
        if (!is_member(a)) { ++a; continue; }
        Index b = a;
        while (b + 1 <= start + nv && is_member(b + 1)) ++b;
        if (b - a + 1 >= min_run)
          for (Index x = a + 1; x < b; ++x)
            if (!at(x % nv).fixed) at(x % nv).fixed = true, ++count;
        a = b + 1;
      }
    }
    link_fixed_pairs();
    // Data reduction (eq. 3.18): points of a fixed coefficient near one of its final edges.
    std::vector<Index> kept;
    kept.reserve(pool.size());
    for (std::size_t s = 0; s < pool.size(); ++s) {
      if (gone[s]) continue;
      const Index a = owner[s];
      if (at(a).fixed) {
        const Eigen::Vector2d q = data.row(pool[s]).transpose();
        const Index pa = prev(a), na = next(a);
        if ((final_edge(pa, a) && near_edge(q, pa, a)) || (final_edge(a, na) && near_edge(q, a, na)))
          continue;
      }
      kept.push_back(pool[s]);
    }
    pool.swap(kept);
    fixed.clear();
    for (const auto& v : V)
      if (v.fixed) fixed.push_back(v);
  }
}

}  // namespace cloudrp
