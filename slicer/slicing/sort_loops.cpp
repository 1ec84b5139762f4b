#include "slicer/slicing/sort_loops.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "slicer/geometry/cell_order.h"
#include "slicer/geometry/point_grid.h"

namespace cloudrp {

namespace {

using Vec2d = Eigen::Vector2d;

// One point per occupied grid cell (edge h): the centroid of the cell's points, in cell
// order.
std::vector<Vec2d> grid_thin(const std::vector<Vec2d>& pts, double h) {
  const auto keyed = cell_order(pts, h);
  std::vector<Vec2d> out;
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a;
    Vec2d c = Vec2d::Zero();
    while (b < keyed.size() && keyed[b].first == keyed[a].first) c += pts[keyed[b++].second];
    out.push_back(c / static_cast<double>(b - a));
    a = b;
  }
  return out;
}

struct Dsu {
  std::vector<int> parent;
  explicit Dsu(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a > b) std::swap(a, b);
    parent[static_cast<std::size_t>(b)] = a;
    return true;
  }
};

struct Edge {
  double len;
  int a, b;
  bool operator<(const Edge& o) const {
    return len != o.len ? len < o.len : (a != o.a ? a < o.a : b < o.b);
  }
};

struct Path {
  std::vector<int> nodes;
  std::size_t covered = 0;
};

class Orderer {
 public:
  Orderer(const std::vector<Vec2d>& nodes, const std::vector<std::size_t>& weight, double r)
      : nodes_(nodes), weight_(weight), r_(r), grid_(nodes, r) {}

  // Order the given nodes into paths (recursing on what a path leaves uncovered).
  void extract(std::vector<int> set, int depth, std::vector<Path>& out) {
    if (set.size() < 2 || depth > 8) return;
    std::sort(set.begin(), set.end());
    std::vector<int> local(nodes_.size(), -1);
    for (std::size_t i = 0; i < set.size(); ++i) local[static_cast<std::size_t>(set[i])] = static_cast<int>(i);
    std::vector<Edge> edges;
    for (int a : set)
      grid_.for_each_any(nodes_[static_cast<std::size_t>(a)], r_, [&](int b) {
        if (b > a && local[static_cast<std::size_t>(b)] >= 0)
          edges.push_back({(nodes_[static_cast<std::size_t>(a)] - nodes_[static_cast<std::size_t>(b)]).norm(), a, b});
      });
    std::sort(edges.begin(), edges.end());
    Dsu dsu(set.size());
    std::vector<std::vector<std::pair<int, double>>> adj(set.size());
    for (const Edge& e : edges) {
      const int la = local[static_cast<std::size_t>(e.a)], lb = local[static_cast<std::size_t>(e.b)];
      if (dsu.unite(la, lb)) {
        adj[static_cast<std::size_t>(la)].push_back({lb, e.len});
        adj[static_cast<std::size_t>(lb)].push_back({la, e.len});
      }
    }
    // Components in order of their smallest node.
    std::vector<std::vector<int>> comps;
    std::vector<int> comp_of(set.size(), -1);
    for (std::size_t i = 0; i < set.size(); ++i) {
      const int root = dsu.find(static_cast<int>(i));
      if (comp_of[static_cast<std::size_t>(root)] < 0) {
        comp_of[static_cast<std::size_t>(root)] = static_cast<int>(comps.size());
        comps.emplace_back();
      }
      comps[static_cast<std::size_t>(comp_of[static_cast<std::size_t>(root)])].push_back(static_cast<int>(i));
    }
    for (const std::vector<int>& comp : comps) {
      if (comp.size() < 2) continue;
      const std::vector<int> diam = diameter(comp, adj);  // local indices
      Path path;
      for (int l : diam) path.nodes.push_back(set[static_cast<std::size_t>(l)]);
      // Nodes of the component within r of the path are covered by it.
      std::vector<Vec2d> pp;
      for (int g : path.nodes) pp.push_back(nodes_[static_cast<std::size_t>(g)]);
      const PointGrid pg(pp, r_);
      std::vector<int> rest;
      for (int l : comp) {
        const int g = set[static_cast<std::size_t>(l)];
        if (pg.any_within(nodes_[static_cast<std::size_t>(g)], r_)) {
          path.covered += weight_[static_cast<std::size_t>(g)];
        } else {
          rest.push_back(g);
        }
      }
      out.push_back(std::move(path));
      if (rest.size() >= 2) extract(std::move(rest), depth + 1, out);
    }
  }

 private:
  // Longest path of a tree (two sweeps), as local node indices.
  std::vector<int> diameter(const std::vector<int>& comp,
                            const std::vector<std::vector<std::pair<int, double>>>& adj) const {
    std::vector<double> dist(adj.size(), -1.0);
    std::vector<int> parent(adj.size(), -1);
    auto sweep = [&](int from) {
      for (int l : comp) {
        dist[static_cast<std::size_t>(l)] = -1.0;
        parent[static_cast<std::size_t>(l)] = -1;
      }
      std::vector<int> stack{from};
      dist[static_cast<std::size_t>(from)] = 0.0;
      int far = from;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        if (dist[static_cast<std::size_t>(u)] > dist[static_cast<std::size_t>(far)] ||
            (dist[static_cast<std::size_t>(u)] == dist[static_cast<std::size_t>(far)] && u < far))
          far = u;
        for (const auto& [v, w] : adj[static_cast<std::size_t>(u)])
          if (dist[static_cast<std::size_t>(v)] < 0) {
            dist[static_cast<std::size_t>(v)] = dist[static_cast<std::size_t>(u)] + w;
            parent[static_cast<std::size_t>(v)] = u;
            stack.push_back(v);
          }
      }
      return far;
    };
    const int u = sweep(comp.front());
    const int v = sweep(u);
    std::vector<int> path;
    for (int x = v; x >= 0; x = parent[static_cast<std::size_t>(x)]) path.push_back(x);
    return path;
  }

  const std::vector<Vec2d>& nodes_;
  const std::vector<std::size_t>& weight_;
  double r_;
  PointGrid grid_;
};

double path_length(const std::vector<Vec2d>& p) {
  double L = 0;
  for (std::size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
  return L;
}

}  // namespace

double typical_spacing(const std::vector<Vec2d>& pts, double hint) {
  if (pts.size() < 2) return 0.0;
  const PointGrid g(pts, hint > 0 ? hint : 1.0);
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 512);
  std::vector<double> d;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    double best = 1e300;
    for (double reach = hint > 0 ? hint : 1.0; reach < 1e6 && best == 1e300; reach *= 4)
      g.for_each_within(pts[i], reach, [&](int j) {
        if (static_cast<std::size_t>(j) == i) return;
        best = std::min(best, (pts[static_cast<std::size_t>(j)] - pts[i]).norm());
      });
    if (best < 1e300) d.push_back(best);
  }
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

std::vector<SortedLoop> sort_loops(const std::vector<Vec2d>& pts, const SortLoopsParams& p) {
  std::vector<SortedLoop> loops;
  if (pts.size() < 3) return loops;
  const double r = std::max(p.radius, 5.0 * typical_spacing(pts, p.radius));

  // 1. The band's middle line, sampled about every r/3.
  std::vector<Vec2d> nodes = grid_thin(pts, r / 3.0);
  const PointGrid input(pts, r);
  for (int iter = 0; iter < p.contractions; ++iter) {
    tbb::parallel_for(std::size_t{0}, nodes.size(), [&](std::size_t i) {
      Vec2d c = Vec2d::Zero();
      int n = 0;
      input.for_each_any(nodes[i], r, [&](int j) {
        c += pts[static_cast<std::size_t>(j)];
        ++n;
      });
      if (n > 0) nodes[i] = c / n;
    });
  }
  // How many input points each node stands for (nearest node).
  std::vector<std::size_t> weight(nodes.size(), 0);
  {
    const PointGrid ng(nodes, r);
    std::vector<int> nearest(pts.size());  // found in parallel, counted in order
    tbb::parallel_for(std::size_t{0}, pts.size(), [&](std::size_t i) { nearest[i] = ng.nearest(pts[i], 2.0 * r); });
    for (const int k : nearest)
      if (k >= 0) ++weight[static_cast<std::size_t>(k)];
  }

  // 2–3. Trees and their longest paths.
  std::vector<int> all(nodes.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<Path> paths;
  Orderer(nodes, weight, r).extract(std::move(all), 0, paths);

  // 4. Join open paths across small gaps; close paths whose ends meet. Greedy: the two
  // nearest free ends of different open pieces are joined first, then the next nearest,
  // and so on. An end's position never changes, so the candidate pairs (ends closer than
  // the gap) are found once and taken in order of distance — not found again after each
  // join, which was cubic in the number of pieces on a sparse slab broken into many.
  struct Piece {
    std::vector<Vec2d> pts;
    std::size_t covered;
    double length;  // along pts
    bool closed;
    int front, back;  // end ids at pts.front() and pts.back()
  };
  std::vector<Piece> pieces;
  const double gap = p.gap_factor * r;
  auto closes = [&](const Piece& q) {
    // ends within the gap, and the closing chord short beside the loop itself
    return q.pts.size() >= 3 && q.length > 4.0 * gap && (q.pts.front() - q.pts.back()).norm() <= gap;
  };
  for (const Path& path : paths) {
    Piece pc;
    for (int g : path.nodes) pc.pts.push_back(nodes[static_cast<std::size_t>(g)]);
    pc.covered = path.covered;
    pc.length = path_length(pc.pts);
    pc.closed = closes(pc);
    const int id = static_cast<int>(pieces.size());
    pc.front = 2 * id;
    pc.back = 2 * id + 1;
    pieces.push_back(std::move(pc));
  }
  {
    // End e belongs to piece e / 2; its position is fixed from here on.
    std::vector<Vec2d> end_at;
    std::vector<int> end_id;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (pieces[i].closed || pieces[i].pts.empty()) continue;
      end_at.push_back(pieces[i].pts.front());
      end_id.push_back(static_cast<int>(2 * i));
      end_at.push_back(pieces[i].pts.back());
      end_id.push_back(static_cast<int>(2 * i + 1));
    }
    struct Pair {
      double d;
      int a, b;  // end ids, a < b
    };
    std::vector<Pair> pairs;
    if (!end_at.empty()) {
      const PointGrid eg(end_at, gap);
      for (std::size_t k = 0; k < end_at.size(); ++k)
        eg.for_each_within(end_at[k], gap, [&](int m) {
          const int a = end_id[k], b = end_id[static_cast<std::size_t>(m)];
          if (a / 2 >= b / 2) return;  // each pair of different pieces once
          const double d = (end_at[k] - end_at[static_cast<std::size_t>(m)]).norm();
          if (d < gap) pairs.push_back({d, a, b});
        });
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
      return x.d != y.d ? x.d < y.d : (x.a != y.a ? x.a < y.a : x.b < y.b);
    });
    std::vector<int> owner(pieces.size());  // union-find: the piece that holds a piece's points
    std::iota(owner.begin(), owner.end(), 0);
    auto find = [&](int x) {  // with path halving
      auto up = [&](int y) -> int& { return owner[static_cast<std::size_t>(y)]; };
      while (up(x) != x) {
        up(x) = up(up(x));
        x = up(x);
      }
      return x;
    };
    for (const Pair& pq : pairs) {
      int ia = find(pq.a / 2), ib = find(pq.b / 2);
      if (ia == ib) continue;
      Pair pr = pq;
      if (ia > ib) {  // the joined piece keeps the lower place, its points first
        std::swap(ia, ib);
        std::swap(pr.a, pr.b);
      }
      Piece& A = pieces[static_cast<std::size_t>(ia)];
      Piece& B = pieces[static_cast<std::size_t>(ib)];
      if (A.closed || B.closed) continue;
      const bool a_free = A.front == pr.a || A.back == pr.a, b_free = B.front == pr.b || B.back == pr.b;
      if (!a_free || !b_free) continue;  // an end joined already
      if (A.front == pr.a) {  // A's joining end last
        std::reverse(A.pts.begin(), A.pts.end());
        std::swap(A.front, A.back);
      }
      if (B.back == pr.b) {  // B's joining end first
        std::reverse(B.pts.begin(), B.pts.end());
        std::swap(B.front, B.back);
      }
      A.length += pr.d + B.length;
      A.pts.insert(A.pts.end(), B.pts.begin(), B.pts.end());
      A.covered += B.covered;
      A.back = B.back;
      A.closed = closes(A);
      B.pts.clear();
      B.front = B.back = -1;
      owner[static_cast<std::size_t>(ib)] = ia;
    }
  }
  for (Piece& pc : pieces) {
    if (pc.pts.size() < 3 || pc.covered < p.min_loop_points) continue;
    loops.push_back({std::move(pc.pts), pc.closed, pc.covered});
  }
  return loops;
}

}  // namespace cloudrp
