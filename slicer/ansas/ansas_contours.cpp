#include "slicer/ansas/ansas_contours.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "slicer/ansas/chain_labels.h"
#include "slicer/ansas/find_neighbourhood.h"
#include "slicer/ansas/linearity.h"
#include "slicer/ansas/loop_walk.h"
#include "slicer/geometry/point_grid.h"

namespace cloudrp::ansas {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The thesis's "randomly select a start point", made deterministic: a seeded permutation.
std::vector<int> start_order(std::size_t n, std::uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::uint64_t s = seed;
  for (std::size_t i = n; i > 1; --i) {
    const auto j = static_cast<std::size_t>(splitmix64(s) % i);
    std::swap(order[i - 1], order[j]);
  }
  return order;
}

double polyline_distance(const Vec2& q, const std::vector<Vec2>& loop) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < loop.size(); ++j)
    best = std::min(best, segment_distance(q, loop[j], loop[(j + 1) % loop.size()]));
  return best;
}

class LayerContours {
 public:
  LayerContours(const std::vector<Vec2>& pts, const AnsasResolved& p, AnsasContours& out)
      : pts_(pts),
        p_(p),
        out_(out),
        grid_(pts, 1.5 * p.initial_radius),
        chain_(chain_labels(pts, p.link_distance)),
        order_(start_order(pts.size(), p.seed)),
        tested_(pts.size(), 0) {
    out_.point_loop.assign(pts.size(), -1);
  }

  void run() {
    AnsasStats& st = out_.stats;
    for (;;) {
      const int ip = find_initial_point();
      if (ip < 0) break;
      const RemainingSet c{pts_, grid_, chain_, chain_[static_cast<std::size_t>(ip)]};
      LoopWalk walk(c, grid_, p_, st, search_);
      walk.run(pts_[static_cast<std::size_t>(ip)]);
      if (!walk.is_loop()) {
        ++st.loops_rejected;
        continue;  // its points stay off C and count as unassigned unless near a loop
      }
      walk.sweep_covered();
      const int id = static_cast<int>(out_.loops.size());
      for (const auto& e : walk.edges())
        for (int i : e) out_.point_loop[static_cast<std::size_t>(i)] = id;
      out_.loops.push_back(walk.vertices());
    }
    st.loops = static_cast<int>(out_.loops.size());
    st.radius_grows = search_.grows;
    st.radius_shrinks = search_.shrinks;
    st.bisections = search_.bisections;
    st.iteration_caps += search_.iteration_caps;
    // Points no edge claimed: within accept_distance of an emitted loop they count as
    // covered (the loop passes by them), otherwise they are strays.
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      if (out_.point_loop[i] >= 0) continue;
      for (std::size_t l = 0; l < out_.loops.size(); ++l) {
        if (polyline_distance(pts_[i], out_.loops[l]) <= p_.accept_distance) {
          out_.point_loop[i] = static_cast<int>(l);
          break;
        }
      }
      if (out_.point_loop[i] < 0) ++st.points_unassigned;
    }
  }

 private:
  // Initial point (§2.2.2): next live start point whose neighbourhood at R0 (grown until it
  // holds min_points, up to 4 R0) passes the linearity check; IP = its point nearest the
  // neighbourhood's centre. Each point is tested at most once per layer. -1: none left.
  int find_initial_point() {
    std::vector<int> idx;
    while (cursor_ < order_.size()) {
      const int cand = order_[cursor_++];
      const auto k = static_cast<std::size_t>(cand);
      if (grid_.removed(cand) || tested_[k]) continue;
      tested_[k] = 1;
      ++out_.stats.ip_attempts;
      const RemainingSet c{pts_, grid_, chain_, chain_[k]};
      double r = p_.initial_radius;
      c.disk(pts_[k], r, idx);
      while (static_cast<int>(idx.size()) < p_.min_points && r < 4.0 * p_.initial_radius) {
        r *= 1.5;
        c.disk(pts_[k], r, idx);
      }
      if (static_cast<int>(idx.size()) < p_.min_points) continue;
      const Linearity lin = linearity(pts_, idx);
      if (lin.rho_star < p_.rho_low_at(lin.lambda1)) continue;
      int best = idx.front();
      double best_d = std::numeric_limits<double>::infinity();
      for (int i : idx) {
        const double d = (pts_[static_cast<std::size_t>(i)] - lin.centroid).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      return best;
    }
    return -1;
  }

  const std::vector<Vec2>& pts_;
  const AnsasResolved& p_;
  AnsasContours& out_;
  PointGrid grid_;
  std::vector<int> chain_;
  std::vector<int> order_;
  std::size_t cursor_ = 0;
  std::vector<std::uint8_t> tested_;
  SearchCounters search_;
};

}  // namespace

AnsasContours ansas_contours(const std::vector<Vec2>& pts, double epsilon, double spacing,
                             const AnsasParams& params) {
  for (const auto& q : pts)
    if (!q.allFinite()) throw std::invalid_argument("ansas: input point is not finite");
  AnsasContours out;
  out.params = resolve_ansas_params(pts, epsilon, spacing, params);
  if (pts.empty()) return out;
  LayerContours(pts, out.params, out).run();
  return out;
}

AnsasContours ansas_contours(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 2>>& pts,
                             double epsilon, double spacing, const AnsasParams& params) {
  std::vector<Vec2> v(static_cast<std::size_t>(pts.rows()));
  for (Eigen::Index i = 0; i < pts.rows(); ++i) v[static_cast<std::size_t>(i)] = pts.row(i).transpose();
  return ansas_contours(v, epsilon, spacing, params);
}

}  // namespace cloudrp::ansas
