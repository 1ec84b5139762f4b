#include "slicer/ansas/loop_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slicer/ansas/linearity.h"

namespace cloudrp::ansas {
namespace {

constexpr int kMaxSplitDepth = 12;
constexpr int kGapWindow = 4;       // neighbouring gaps on each side that set the local spacing
constexpr double kGapRatio = 10.0;  // a gap this many times the local spacing breaks support

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The point of the TLS line of lin closest to q.
Vec2 snap(const Vec2& q, const Linearity& lin) {
  return lin.centroid + (q - lin.centroid).dot(lin.direction) * lin.direction;
}

int nearest_of(const std::vector<Vec2>& pts, const std::vector<int>& idx, const Vec2& q) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i : idx) {
    const double d = (pts[static_cast<std::size_t>(i)] - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace

LoopWalk::LoopWalk(const RemainingSet& c, PointGrid& grid, const AnsasResolved& p,
                   AnsasStats& stats, SearchCounters& search)
    : c_(c), grid_(grid), p_(p), st_(stats), search_(search) {}

void LoopWalk::run(const Vec2& ip) {
  v_.clear();
  e_.clear();
  closed_ = false;
  double r_last = p_.initial_radius;
  if (!first_segment(ip, r_last)) return;
  bool reversed = false;
  int no_progress = 0;
  const int cap = static_cast<int>(grid_.size()) + 16;  // every useful segment removes points: a backstop
  for (int step = 0; !closed_; ++step) {
    if (step >= cap) {
      ++st_.iteration_caps;
      ++st_.open_chains_closed;
      append_edge(v_.front(), true, 0);
      break;
    }
    const std::size_t before = grid_.live();
    const bool ok = next_segment(r_last);
    if (closed_) break;
    if (ok && grid_.live() < before) {
      no_progress = 0;
      continue;
    }
    if (ok && ++no_progress < 3) continue;
    // Stuck: no points ahead. Close if the start is within reach, else walk back from it.
    if (close_to_start(v_.back(), r_last) && supported(v_.back(), v_.front())) {
      append_edge(v_.front(), true, 0);
      break;
    }
    if (!reversed) {
      reversed = true;
      no_progress = 0;
      std::reverse(v_.begin(), v_.end());
      std::reverse(e_.begin(), e_.end());
      continue;
    }
    ++st_.open_chains_closed;
    append_edge(v_.front(), true, 0);
  }
  if (closed_) finish_loop();
}

bool LoopWalk::first_segment(const Vec2& ip, double& r_last) {
  Neighbourhood nb = find_neighbourhood_s1(c_, ip, p_.initial_radius, p_, search_);
  if (!nb.found) return false;
  if (!nb.admissible) ++st_.inadmissible;
  Vec2 a = ip, b = ip;
  for (int it = 0;; ++it) {
    // Eq. 2.3 as TLS: the line through IP; its intersections with the circle; the
    // neighbourhood points nearest them, put on the neighbourhood's fitted line.
    const Vec2 d = line_direction_through(c_.pts, nb.idx, ip);
    const int ia = nearest_of(c_.pts, nb.idx, ip - nb.radius * d);
    const int ib = nearest_of(c_.pts, nb.idx, ip + nb.radius * d);
    a = snap(c_.pts[static_cast<std::size_t>(ia)], nb.lin);
    b = snap(c_.pts[static_cast<std::size_t>(ib)], nb.lin);
    if (check_edge(a, b).far <= p_.accept_distance || nb.radius <= p_.min_radius ||
        it >= p_.max_iterations)
      break;
    Neighbourhood smaller;
    smaller.radius = std::max(p_.min_radius, nb.radius - p_.step(nb.radius));
    smaller.centre = ip;
    c_.disk(ip, smaller.radius, smaller.idx);
    if (smaller.idx.size() < 3) break;
    smaller.lin = linearity(c_.pts, smaller.idx);
    nb = std::move(smaller);
    ++st_.fallback_shrinks;
  }
  if (!((b - a).norm() > 0.0)) return false;
  v_ = {a};
  append_edge(b, false, 0);
  r_last = nb.radius;
  return true;
}

bool LoopWalk::next_segment(double& r_last) {
  const Vec2 ps = v_.back();
  const Vec2 back = ps - v_[v_.size() - 2];
  const Vec2 s_prev = back.norm() > 0.0 ? Vec2(back.normalized()) : Vec2::UnitX();
  Neighbourhood nb = find_neighbourhood_si(c_, ps, s_prev, r_last, p_, search_);
  if (!nb.found) return false;
  if (!nb.admissible) ++st_.inadmissible;
  // Closure: the walk is back at its first vertex when the circle ahead holds it and the
  // data run all along the closing edge (not across a gap to another part of the loop).
  auto closes = [&](const Neighbourhood& h) {
    return v_.size() >= 3 && (v_.front() - h.centre).norm() <= h.radius &&
           (v_.front() - ps).dot(h.direction) > 0.0 && supported(ps, v_.front());
  };
  bool closing = closes(nb);
  Vec2 b = closing ? v_.front() : segment_end(nb, ps);
  bool ok = closing || supported(ps, b);
  for (int it = 0; !closing && it < p_.max_iterations; ++it) {
    if (ok && check_edge(ps, b).far <= p_.accept_distance) break;
    if (nb.radius <= p_.min_radius) break;
    // Fallback: a point of the segment's circle is farther than eps, or the segment
    // bridges a gap: a shorter segment.
    Neighbourhood smaller =
        circle_ahead(ps, nb.direction, std::max(p_.min_radius, nb.radius - p_.step(nb.radius)));
    if (smaller.idx.size() < 3) break;
    nb = std::move(smaller);
    ++st_.fallback_shrinks;
    closing = closes(nb);
    b = closing ? v_.front() : segment_end(nb, ps);
    ok = closing || supported(ps, b);
  }
  if (!ok || !((b - ps).norm() > 0.0)) return false;  // a gap ahead: the caller decides
  r_last = nb.radius;
  append_edge(b, closing, 0);
  return true;
}

bool LoopWalk::supported(const Vec2& a, const Vec2& b) const {
  const double len = (b - a).norm();
  if (!(len > 0.0)) return true;
  std::vector<int> near;
  grid_.for_each_any(0.5 * (a + b), 0.5 * len + p_.accept_distance,
                     [&](int i) { near.push_back(i); });
  std::vector<double> t;
  const Vec2 u = (b - a) / len;
  for (int i : near) {
    if (c_.chain[static_cast<std::size_t>(i)] != c_.chain_id) continue;
    const Vec2& q = c_.pts[static_cast<std::size_t>(i)];
    if (segment_distance(q, a, b) <= p_.accept_distance)
      t.push_back(std::clamp((q - a).dot(u), 0.0, len));
  }
  std::sort(t.begin(), t.end());
  // Gaps between consecutive projections (and the ends). A gap is a break in the data if
  // it exceeds the floor and kGapRatio times the mean of its neighbouring gaps (sampling
  // density varies along a loop; a slot or a jump is many times the local spacing).
  std::vector<double> gaps;
  double prev = 0.0;
  for (double x : t) {
    gaps.push_back(x - prev);
    prev = x;
  }
  gaps.push_back(len - prev);
  const double floor = std::max(p_.link_distance, 2.0 * p_.min_radius);
  const int m = static_cast<int>(gaps.size());
  for (int i = 0; i < m; ++i) {
    if (gaps[static_cast<std::size_t>(i)] <= floor) continue;
    double sum = 0.0;
    int cnt = 0;
    for (int j = std::max(0, i - kGapWindow); j <= std::min(m - 1, i + kGapWindow); ++j) {
      if (j == i) continue;
      sum += gaps[static_cast<std::size_t>(j)];
      ++cnt;
    }
    if (cnt == 0 || gaps[static_cast<std::size_t>(i)] > kGapRatio * sum / cnt) return false;
  }
  return true;
}

Vec2 LoopWalk::segment_end(const Neighbourhood& nb, const Vec2& p_start) const {
  Vec2 d = line_direction_through(c_.pts, nb.idx, p_start);
  if (d.dot(nb.direction) < 0.0) d = -d;
  // The line through P_start meets the circle (centre P_start + R s) again here:
  const Vec2 target = p_start + 2.0 * nb.radius * d.dot(nb.direction) * d;
  const int k = nearest_of(c_.pts, nb.idx, target);
  return snap(c_.pts[static_cast<std::size_t>(k)], nb.lin);
}

Neighbourhood LoopWalk::circle_ahead(const Vec2& p_start, const Vec2& s, double r) const {
  Neighbourhood nb;
  nb.radius = r;
  nb.centre = p_start + r * s;
  nb.direction = s;
  c_.disk(nb.centre, r, nb.idx);
  nb.lin = linearity(c_.pts, nb.idx);
  nb.found = nb.idx.size() >= 3;
  return nb;
}

LoopWalk::Check LoopWalk::check_edge(const Vec2& a, const Vec2& b) const {
  Check ch;
  const double half = 0.5 * (b - a).norm();
  c_.disk(0.5 * (a + b), half * (1.0 + 1e-12), ch.idx);
  for (int i : ch.idx) {
    const double d = segment_distance(c_.pts[static_cast<std::size_t>(i)], a, b);
    if (d > ch.far) {
      ch.far = d;
      ch.far_i = i;
    }
  }
  return ch;
}

void LoopWalk::append_edge(Vec2 b, bool closing, int depth) {
  const Vec2 a = v_.back();
  Check ch = check_edge(a, b);
  if (ch.far <= p_.accept_distance || ch.far_i < 0 || depth >= kMaxSplitDepth) {
    if (ch.far > p_.accept_distance) ++st_.iteration_caps;
    commit_edge(b, ch.idx, closing);
    return;
  }
  // Split at the farthest point (Douglas-Peucker), each half verified in turn.
  ++st_.fallback_splits;
  const Vec2 f = c_.pts[static_cast<std::size_t>(ch.far_i)];
  append_edge(f, false, depth + 1);
  append_edge(b, closing, depth + 1);
}

void LoopWalk::commit_edge(Vec2 b, const std::vector<int>& idx, bool closing) {
  const Vec2 a = v_.back();
  std::vector<int> mine;
  for (int i : idx) {
    if (!grid_.removed(i) &&
        segment_distance(c_.pts[static_cast<std::size_t>(i)], a, b) <= p_.accept_distance) {
      grid_.remove(i);
      mine.push_back(i);
    }
  }
  const std::vector<int> swept = sweep(a, b, p_.sweep_radius);
  mine.insert(mine.end(), swept.begin(), swept.end());
  e_.push_back(std::move(mine));
  ++st_.segments;
  if (closing) {
    closed_ = true;
    return;
  }
  v_.push_back(b);
  if (v_.size() >= 3) fix_corner(vertex_count() - 2);
}

std::vector<int> LoopWalk::sweep(const Vec2& a, const Vec2& b, double r) {
  std::vector<int> near, out;
  c_.disk(0.5 * (a + b), 0.5 * (b - a).norm() + r, near);
  for (int i : near) {
    if (segment_distance(c_.pts[static_cast<std::size_t>(i)], a, b) <= r) {
      grid_.remove(i);
      out.push_back(i);
    }
  }
  return out;
}

bool LoopWalk::close_to_start(const Vec2& p, double r_last) const {
  return v_.size() >= 3 &&
         (v_.front() - p).norm() <= 2.0 * std::max(r_last, p_.initial_radius) + p_.epsilon;
}

bool LoopWalk::is_loop() const {
  if (!closed_ || v_.size() < 3) return false;
  double perimeter = 0.0, area2 = 0.0;
  std::size_t assigned = 0;
  for (std::size_t j = 0; j < v_.size(); ++j) {
    const Vec2& a = v_[j];
    const Vec2& b = v_[(j + 1) % v_.size()];
    perimeter += (b - a).norm();
    area2 += cross2(a, b);
  }
  for (const auto& e : e_) assigned += e.size();
  const double scale = std::max(p_.epsilon, p_.initial_radius);
  return perimeter >= 4.0 * scale && 0.5 * std::fabs(area2) >= p_.epsilon * p_.epsilon &&
         assigned >= 2 * static_cast<std::size_t>(p_.min_points);
}

void LoopWalk::sweep_covered() {
  for (std::size_t j = 0; j < e_.size(); ++j) {
    const std::vector<int> more = sweep(v_[j], v_[(j + 1) % v_.size()], p_.accept_distance);
    e_[j].insert(e_[j].end(), more.begin(), more.end());
  }
}

}  // namespace cloudrp::ansas
