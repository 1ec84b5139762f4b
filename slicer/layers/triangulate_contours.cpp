#include "slicer/layers/triangulate_contours.h"

#include <algorithm>
#include <numeric>

#include "slicer/geometry/segment.h"

namespace cloudrp {

namespace {

int128_t cross(const Point2& a, const Point2& b, const Point2& c) {
  return static_cast<int128_t>(b.x - a.x) * (c.y - a.y) -
         static_cast<int128_t>(b.y - a.y) * (c.x - a.x);
}

// -1 outside, 0 on the boundary, +1 strictly inside (crossing number, exact).
int point_in_ring(const Point2& p, const Path& ring) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = ring[j];
    const Point2& b = ring[i];
    if (point_on_segment(a, b, p)) return 0;
    if ((a.y > p.y) != (b.y > p.y)) {
      // x of the edge at p.y compared with p.x, exactly: sign of cross(a, b, p) with the
      // edge oriented upward.
      const int s = b.y > a.y ? orientation(a, b, p) : orientation(b, a, p);
      if (s > 0) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

// ---- the ring as a doubly linked list of nodes ------------------------------------
struct Node {
  std::uint32_t i;  // vertex index
  Point2 p;
  int prev = -1, next = -1;
};

class EarClipper {
 public:
  explicit EarClipper(Triangulation& t) : t_(t) {}

  int add_ring(std::uint32_t first, std::uint32_t count) {
    int start = -1, last = -1;
    for (std::uint32_t k = 0; k < count; ++k) {
      const int id = static_cast<int>(nodes_.size());
      nodes_.push_back(Node{first + k, t_.vertices[first + k]});
      if (last >= 0) {
        nodes_[static_cast<std::size_t>(last)].next = id;
        nodes_[static_cast<std::size_t>(id)].prev = last;
      } else {
        start = id;
      }
      last = id;
    }
    if (start >= 0) {
      N(start).prev = last;
      N(last).next = start;
    }
    return start;
  }

  const Point2& point(int k) const { return N(k).p; }

  int leftmost(int start) const {
    int best = start, p = start;
    do {
      const Point2& q = N(p).p;
      const Point2& b = N(best).p;
      if (q.x < b.x || (q.x == b.x && q.y < b.y)) best = p;
      p = N(p).next;
    } while (p != start);
    return best;
  }

  // Links the hole (at its leftmost node h) into the outer ring.
  void eliminate_hole(int h, int outer) {
    const int bridge = find_hole_bridge(h, outer);
    if (bridge < 0) return;  // no visible outer vertex: the hole is left out
    split(bridge, h);
  }

  void clip(int ear, int pass) {
    if (ear < 0) return;
    int stop = ear;
    while (N(ear).prev != N(ear).next) {
      const int prev = N(ear).prev, next = N(ear).next;
      if (pass < 2 ? is_ear(ear) : cross(P(prev), P(ear), P(next)) > 0) {
        t_.triangles.push_back({N(prev).i, N(ear).i, N(next).i});
        remove(ear);
        ear = N(next).next;
        stop = ear;
        continue;
      }
      ear = next;
      if (ear == stop) {
        // No ear in a whole turn: drop zero-length edges and spikes, then, as a last
        // resort for invalid input, cut any convex corner.
        if (pass < 2) clip(filter(ear), pass + 1);
        return;
      }
    }
  }

 private:
  Node& N(int k) { return nodes_[static_cast<std::size_t>(k)]; }
  const Node& N(int k) const { return nodes_[static_cast<std::size_t>(k)]; }
  const Point2& P(int k) const { return N(k).p; }
  int prev_of(int k) const { return N(k).prev; }
  int next_of(int k) const { return N(k).next; }

  void remove(int k) {
    N(N(k).prev).next = N(k).next;
    N(N(k).next).prev = N(k).prev;
  }

  // Zero-length edges and spikes (a -> p -> a) carry no area: removing them changes no
  // triangle edge that is still needed.
  int filter(int start) {
    int p = start;
    std::size_t guard = 0;
    bool again = true;
    while (again && guard++ < 4 * nodes_.size() + 8) {
      again = false;
      int q = p;
      do {
        if (N(q).next == N(q).prev) return q;  // two nodes left
        const int nx = next_of(q);
        if (P(q) == P(nx)) {
          remove(nx);
          again = true;
          continue;
        }
        if (P(prev_of(q)) == P(nx)) {  // spike at q
          const int pv = prev_of(q);
          remove(q);
          remove(nx);
          q = pv;
          p = pv;
          again = true;
          if (N(q).next == N(q).prev) return q;
          continue;
        }
        q = nx;
      } while (q != p);
    }
    return p;
  }

  static bool in_triangle(const Point2& a, const Point2& b, const Point2& c, const Point2& p) {
    return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
  }

  bool is_ear(int ear) const {
    const int a = prev_of(ear), c = next_of(ear);
    const Point2 &pa = P(a), &pb = P(ear), &pc = P(c);
    if (cross(pa, pb, pc) <= 0) return false;  // reflex or flat
    const coord_t x0 = std::min({pa.x, pb.x, pc.x}), x1 = std::max({pa.x, pb.x, pc.x});
    const coord_t y0 = std::min({pa.y, pb.y, pc.y}), y1 = std::max({pa.y, pb.y, pc.y});
    for (int p = next_of(c); p != a; p = next_of(p)) {
      const Point2& q = P(p);
      if (q.x < x0 || q.x > x1 || q.y < y0 || q.y > y1 || q == pa) continue;
      if (in_triangle(pa, pb, pc, q) && cross(P(prev_of(p)), q, P(next_of(p))) <= 0) return false;
    }
    return true;
  }

  // Is the diagonal a-b inside the ring near a?
  bool locally_inside(int a, int b) const {
    const Point2 &pp = P(prev_of(a)), &pa = P(a), &pn = P(next_of(a)), &pb = P(b);
    return cross(pp, pa, pn) > 0 ? cross(pa, pb, pn) <= 0 && cross(pa, pp, pb) <= 0
                                 : cross(pa, pb, pp) > 0 || cross(pa, pn, pb) > 0;
  }
  bool sector_contains_sector(int m, int p) const {
    return cross(P(prev_of(m)), P(m), P(prev_of(p))) > 0 &&
           cross(P(next_of(p)), P(m), P(next_of(m))) > 0;
  }

  // earcut's findHoleBridge, exact: the ray from h to -x meets the outer ring at q on
  // edge (a, b); m is that edge's endpoint of lesser x, replaced by the ring vertex in the
  // triangle (h, q, m) that makes the smallest angle with the ray.
  int find_hole_bridge(int h, int outer) const {
    const Point2 hp = P(h);
    int m = -1, ea = -1, eb = -1;
    int128_t qn = 0, qd = 1;  // q.x = qn / qd, qd > 0
    int p = outer;
    do {
      const int nx = next_of(p);
      const Point2 &a = P(p), &b = P(nx);
      if (hp.y <= a.y && hp.y >= b.y && b.y != a.y) {
        int128_t num = static_cast<int128_t>(a.x) * (b.y - a.y) +
                       static_cast<int128_t>(hp.y - a.y) * (b.x - a.x);
        int128_t den = b.y - a.y;
        if (den < 0) {
          num = -num;
          den = -den;
        }
        const bool left_of_h = num <= static_cast<int128_t>(hp.x) * den;
        if (left_of_h && (m < 0 || num * qd > qn * den)) {
          qn = num;
          qd = den;
          m = a.x < b.x ? p : nx;
          ea = p;
          eb = nx;
          if (num == static_cast<int128_t>(hp.x) * den) return m;  // h on the edge
        }
      }
      p = nx;
    } while (p != outer);
    if (m < 0) return -1;

    const Point2 mp = P(m);
    const Point2 ep_a = P(ea), ep_b = P(eb);
    // Strictly: is v in the closed triangle (h, q, m)?
    auto in_bridge_triangle = [&](const Point2& v) {
      if (mp.y == hp.y) return v.y == hp.y && v.x >= mp.x && v.x <= hp.x;
      if ((static_cast<int128_t>(v.y - hp.y) * (mp.y - hp.y)) < 0) return false;  // side of h-q
      const int s_edge_h = orientation(ep_a, ep_b, hp);
      const int s_edge_v = orientation(ep_a, ep_b, v);
      if (s_edge_h * s_edge_v < 0) return false;  // side of q-m, the edge line
      const int s_q = hp.y > mp.y ? 1 : -1;       // side of q relative to m -> h
      return orientation(mp, hp, v) * s_q >= 0;
    };
    int best = m;
    bool have_tan = false;
    int128_t tan_n = 0, tan_d = 1;  // |hy - py| / (hx - px)
    p = m;
    do {
      const Point2& v = P(p);
      if (hp.x >= v.x && v.x >= mp.x && hp.x != v.x && in_bridge_triangle(v)) {
        const int128_t tn = hp.y > v.y ? hp.y - v.y : v.y - hp.y;
        const int128_t td = hp.x - v.x;
        if (locally_inside(p, h)) {
          const bool less = !have_tan || tn * tan_d < tan_n * td;
          const bool equal = have_tan && tn * tan_d == tan_n * td;
          const Point2& bp = P(best);
          if (less || (equal && (v.x > bp.x || (v.x == bp.x && sector_contains_sector(best, p))))) {
            best = p;
            tan_n = tn;
            tan_d = td;
            have_tan = true;
          }
        }
      }
      p = next_of(p);
    } while (p != m);
    return best;
  }

  // Connects a and b with two new nodes (earcut's splitPolygon): the ring goes
  // a -> b ... b2 -> a2 -> (old a.next).
  void split(int a, int b) {
    const int a2 = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{N(a).i, N(a).p});
    const int b2 = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{N(b).i, N(b).p});
    const int an = N(a).next, bp = N(b).prev;
    N(a).next = b;
    N(b).prev = a;
    N(a2).next = an;
    N(an).prev = a2;
    N(b2).next = a2;
    N(a2).prev = b2;
    N(bp).next = b2;
    N(b2).prev = bp;
  }

  Triangulation& t_;
  std::vector<Node> nodes_;
};

}  // namespace

Path clean_ring(const Path& ring) {
  Path r;
  r.reserve(ring.size());
  for (const Point2& p : ring)
    if (r.empty() || !(r.back() == p)) r.push_back(p);
  while (r.size() > 1 && r.back() == r.front()) r.pop_back();
  // Remove vertices collinear with their neighbours until none is left; a spike (the
  // ring turning back on itself) is collinear too.
  bool changed = true;
  while (changed && r.size() >= 3) {
    changed = false;
    Path out;
    out.reserve(r.size());
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& prev = out.empty() ? r[(i + n - 1) % n] : out.back();
      const Point2& next = r[(i + 1) % n];
      if (orientation(prev, r[i], next) == 0) {
        changed = true;
        continue;
      }
      out.push_back(r[i]);
    }
    r.swap(out);
    // consecutive duplicates can appear once a spike is cut
    Path d;
    for (const Point2& p : r)
      if (d.empty() || !(d.back() == p)) d.push_back(p);
    while (d.size() > 1 && d.back() == d.front()) d.pop_back();
    r.swap(d);
  }
  return r;
}

std::vector<PolygonWithHoles> group_contours(const std::vector<Contour>& contours,
                                             std::size_t* orphan_holes) {
  std::vector<Path> outers, holes;
  std::vector<int128_t> outer_area;
  for (const Contour& c : contours) {
    Path r = clean_ring(c.points);
    if (r.size() < 3) continue;
    const int128_t a = signed_area2(r);
    if (a == 0) continue;
    if (a > 0) {
      outers.push_back(std::move(r));
      outer_area.push_back(a);
    } else {
      holes.push_back(std::move(r));
    }
  }
  std::vector<std::size_t> order(outers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return outer_area[a] < outer_area[b]; });
  std::vector<PolygonWithHoles> out(outers.size());
  for (std::size_t k = 0; k < outers.size(); ++k) out[k].outer = outers[k];
  std::size_t orphans = 0;
  for (Path& h : holes) {
    bool placed = false;
    for (std::size_t k : order) {
      int where = 0;
      for (const Point2& v : h) {
        where = point_in_ring(v, outers[k]);
        if (where != 0) break;
      }
      if (where > 0) {
        out[k].holes.push_back(std::move(h));
        placed = true;
        break;
      }
    }
    if (!placed) ++orphans;
  }
  if (orphan_holes) *orphan_holes = orphans;
  return out;
}

Triangulation triangulate(const PolygonWithHoles& polygon) {
  Triangulation t;
  if (polygon.outer.size() < 3) return t;
  // Rings as the clipper needs them: outer counter-clockwise, holes clockwise.
  t.vertices = polygon.outer;
  if (signed_area2(polygon.outer) < 0) std::reverse(t.vertices.begin(), t.vertices.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> hole_rings;  // first, count
  for (const Path& h : polygon.holes) {
    if (h.size() < 3) continue;
    const auto first = static_cast<std::uint32_t>(t.vertices.size());
    t.vertices.insert(t.vertices.end(), h.begin(), h.end());
    if (signed_area2(h) > 0) std::reverse(t.vertices.begin() + first, t.vertices.end());
    hole_rings.push_back({first, static_cast<std::uint32_t>(h.size())});
  }
  EarClipper ec(t);
  const int outer = ec.add_ring(0, static_cast<std::uint32_t>(polygon.outer.size()));
  std::vector<int> holes;
  for (const auto& [first, count] : hole_rings) holes.push_back(ec.leftmost(ec.add_ring(first, count)));
  std::stable_sort(holes.begin(), holes.end(), [&](int a, int b) {
    const Point2 &pa = ec.point(a), &pb = ec.point(b);
    return pa.x < pb.x || (pa.x == pb.x && pa.y < pb.y);
  });
  for (int h : holes) ec.eliminate_hole(h, outer);
  ec.clip(outer, 0);
  return t;
}

}  // namespace cloudrp
