// Corner vertices of a LoopWalk (see loop_walk.h / ansas_contours.h), and the merge of
// collinear vertices after closing.
//
// At a sharp corner the walk's last segment stops short of the apex (the circle ahead
// stops growing once the other side enters it), and the next ones start from there: the
// thesis's zigzags and self-intersection of Fig. 4.18. When the turn at a vertex exceeds
// corner_angle, windows of up to kMaxCornerRun vertices around it, bounded by two edges at
// least twice as long as every edge inside, are tried (largest first): the window's
// vertices become the intersection X of the bounding edges' fitted lines. X is accepted
// only if it is within eps of a data point, every point of the affected edges stays within
// accept_distance of the new edges, and the new edges cross no other edge of the walk.
#include <algorithm>
#include <cmath>

#include "slicer/ansas/linearity.h"
#include "slicer/ansas/loop_walk.h"
#include "slicer/geometry/segment.h"

namespace cloudrp::ansas {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

constexpr double kMinSinBetweenLines = 0.2;  // below: lines too parallel to intersect well
constexpr int kMaxCornerRun = 6;             // most vertices one corner may replace

}  // namespace

double LoopWalk::edge_length(int j) const {
  const int n = vertex_count();
  return (v_[static_cast<std::size_t>((j + 1) % n)] - v_[static_cast<std::size_t>(j % n)]).norm();
}

LoopWalk::Line LoopWalk::edge_line(int j) const {
  const int n = vertex_count();
  const Vec2& a = v_[static_cast<std::size_t>(j % n)];
  const Vec2& b = v_[static_cast<std::size_t>((j + 1) % n)];
  const auto& idx = e_[static_cast<std::size_t>(j)];
  if (idx.size() >= 3) {
    const Linearity lin = linearity(c_.pts, idx);
    if (lin.rho_star > kRhoFloor) return {lin.centroid, lin.direction};
  }
  return {a, (b - a).normalized()};
}

void LoopWalk::fix_corner(int k) {
  const int n = vertex_count();
  if (n < 3 || (!closed_ && (k < 1 || k > n - 2))) return;
  auto wrap = [&](int i) { return ((i % n) + n) % n; };
  const Vec2 a = v_[static_cast<std::size_t>(wrap(k))] - v_[static_cast<std::size_t>(wrap(k - 1))];
  const Vec2 b = v_[static_cast<std::size_t>(wrap(k + 1))] - v_[static_cast<std::size_t>(wrap(k))];
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0 && nb > 0.0) || a.dot(b) / (na * nb) > p_.cos_corner) return;
  // Windows of up to kMaxCornerRun consecutive vertices holding k, largest first: the
  // vertices first..first+count-1 and the short edges between them (corner cuts,
  // zigzags) become one corner on the lines of the two bounding edges, which must each
  // be at least twice as long as every edge inside the window.
  for (int count = std::min(kMaxCornerRun, n - 2); count >= 1; --count) {
    for (int first = k - count + 1; first <= k; ++first) {
      const int before = first - 1, after = first + count - 1;  // bounding edge indices
      if (!closed_ && (before < 0 || after > n - 2)) continue;
      const double bound = std::min(edge_length(wrap(before)), edge_length(wrap(after)));
      bool short_inside = true;
      for (int j = first; j < first + count - 1 && short_inside; ++j)
        short_inside = edge_length(wrap(j)) < 0.5 * bound;
      if (!short_inside) continue;
      if (replace_by_intersection(first, count, edge_line(wrap(before)), edge_line(wrap(after)))) {
        ++(count == 1 ? st_.corners : st_.corner_merges);
        return;
      }
    }
  }
}

void LoopWalk::fix_all_corners() {
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < vertex_count() && vertex_count() >= 3; ++k) fix_corner(k);
}

void LoopWalk::rotate_one() {
  std::rotate(v_.begin(), v_.begin() + 1, v_.end());
  std::rotate(e_.begin(), e_.begin() + 1, e_.end());
}

bool LoopWalk::crosses_rest(const Vec2& a, const Vec2& b, int skip_from, int skip_to) const {
  const int n = vertex_count(), ne = edge_count();
  for (int j = 0; j < ne; ++j) {
    if (j >= skip_from && j <= skip_to) continue;
    const Vec2& c = v_[static_cast<std::size_t>(j)];
    const Vec2& d = v_[static_cast<std::size_t>((j + 1) % n)];
    if (c == a || c == b || d == a || d == b) continue;  // meets [a, b] at its end vertex
    if (segments_intersect_mm(a, b, c, d)) return true;  // exact, on the nm grid
  }
  return false;
}

bool LoopWalk::remove_vertex_if_redundant(int k) {
  const int n = vertex_count();
  if (!closed_ || n <= 3 || k < 1 || k > n - 2) return false;
  const Vec2& P = v_[static_cast<std::size_t>(k - 1)];
  const Vec2& X = v_[static_cast<std::size_t>(k)];
  const Vec2& Q = v_[static_cast<std::size_t>(k + 1)];
  const Vec2 a = X - P, b = Q - X;
  if (!(a.norm() > 0.0 && b.norm() > 0.0) || a.dot(b) / (a.norm() * b.norm()) <= p_.cos_corner)
    return false;
  for (int j = k - 1; j <= k; ++j)
    for (int i : e_[static_cast<std::size_t>(j)])
      if (segment_distance(c_.pts[static_cast<std::size_t>(i)], P, Q) > p_.accept_distance)
        return false;
  if (crosses_rest(P, Q, k - 1, k)) return false;
  auto& merged = e_[static_cast<std::size_t>(k - 1)];
  const auto& gone = e_[static_cast<std::size_t>(k)];
  merged.insert(merged.end(), gone.begin(), gone.end());
  e_.erase(e_.begin() + k);
  v_.erase(v_.begin() + k);
  return true;
}

void LoopWalk::merge_collinear() {
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    const int n = vertex_count();
    for (int t = 0; t < n && vertex_count() > 3; ++t) {
      rotate_one();
      if (remove_vertex_if_redundant(1)) {
        changed = true;
        ++st_.vertices_merged;
      }
    }
    if (!changed) break;
  }
}

void LoopWalk::finish_loop() {
  merge_collinear();
  fix_all_corners();
  merge_collinear();
}

bool LoopWalk::replace_by_intersection(int first, int count, const Line& l1, const Line& l2) {
  if (!closed_) return replace_range(first, count, l1, l2);
  // Closed: rotate so the range starts at 1 (no wrap), then rotate back.
  const int n = vertex_count();
  const int shift = (((first - 1) % n) + n) % n;
  std::rotate(v_.begin(), v_.begin() + shift, v_.end());
  std::rotate(e_.begin(), e_.begin() + shift, e_.end());
  const bool done = replace_range(1, count, l1, l2);
  // Back to the old start where it still exists (a wrapped range may have removed it).
  const auto back = static_cast<std::ptrdiff_t>(shift % vertex_count());
  std::rotate(v_.begin(), v_.end() - back, v_.end());
  std::rotate(e_.begin(), e_.end() - back, e_.end());
  return done;
}

bool LoopWalk::replace_range(int first, int count, const Line& l1, const Line& l2) {
  const int n = vertex_count(), ne = edge_count();
  // Vertices first .. first+count-1 go; P = v[first-1] and Q = v[first+count] stay.
  if (first < 1 || first + count > n - 1 || first + count - 1 >= ne) return false;
  const double cr = cross2(l1.d, l2.d);
  if (std::fabs(cr) < kMinSinBetweenLines) return false;
  const Vec2 x = l1.c + (cross2(l2.c - l1.c, l2.d) / cr) * l1.d;
  const Vec2 P = v_[static_cast<std::size_t>(first - 1)];
  const Vec2 Q = v_[static_cast<std::size_t>(first + count)];
  Vec2 mid = Vec2::Zero();
  for (int i = first; i < first + count; ++i) mid += v_[static_cast<std::size_t>(i)];
  mid /= static_cast<double>(count);
  if ((x - mid).norm() > 0.5 * std::min((P - mid).norm(), (Q - mid).norm())) return false;
  if (!((x - P).norm() > 0.0 && (x - Q).norm() > 0.0)) return false;
  bool at_data = false;  // any data point (removed or not) within accept_distance of x
  grid_.for_each_any(x, p_.accept_distance, [&](int) { at_data = true; });
  if (!at_data) return false;

  // Every point of the affected edges must stay within accept_distance.
  std::vector<int> to_px, to_xq;
  for (int j = first - 1; j <= first + count - 1; ++j) {
    for (int i : e_[static_cast<std::size_t>(j)]) {
      const Vec2& q = c_.pts[static_cast<std::size_t>(i)];
      const double d1 = segment_distance(q, P, x), d2 = segment_distance(q, x, Q);
      if (std::min(d1, d2) > p_.accept_distance) return false;
      (d1 <= d2 ? to_px : to_xq).push_back(i);
    }
  }
  // The new edges must not cross the rest of the walk.
  if (crosses_rest(P, x, first - 1, first + count - 1) ||
      crosses_rest(x, Q, first - 1, first + count - 1))
    return false;

  v_.erase(v_.begin() + first, v_.begin() + first + count);
  v_.insert(v_.begin() + first, x);
  e_.erase(e_.begin() + (first - 1), e_.begin() + (first + count));
  e_.insert(e_.begin() + (first - 1), std::move(to_xq));
  e_.insert(e_.begin() + (first - 1), std::move(to_px));
  // The apex points the cut left behind are now next to the new edges.
  for (int j = first - 1; j <= first; ++j) {
    const std::vector<int> more = sweep(v_[static_cast<std::size_t>(j)],
                                        v_[static_cast<std::size_t>((j + 1) % vertex_count())],
                                        p_.sweep_radius);
    auto& e = e_[static_cast<std::size_t>(j)];
    e.insert(e.end(), more.begin(), more.end());
  }
  return true;
}

}  // namespace cloudrp::ansas
