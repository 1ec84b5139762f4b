// loop_walk.h — one ANSAS walk: from an initial point, segment after segment, until the
// walk returns to its first vertex (thesis §2.2.3-2.2.4), with the verification,
// fallback, corner and closure rules listed in ansas_contours.h.
//
// State: vertices v[0..n) and, per edge j (v[j] -> v[j+1], and v[n-1] -> v[0] once
// closed), the indices of the points assigned to it: removed from the grid, and each
// within accept_distance of its edge when assigned (re-checked whenever a corner moves a
// vertex). The grid and the counters are shared with the caller; the walk only removes
// points of its own chain. Lifetime: references must outlive the walk.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slicer/ansas/ansas_contours.h"
#include "slicer/ansas/find_neighbourhood.h"
#include "slicer/geometry/segment.h"

namespace cloudrp::ansas {

// Distance from q to the segment [a, b] (a point if a == b), mm, as the walk has always
// measured it: segment.h with via_closest rounding, which its contours were fixed with.
inline double segment_distance(const Vec2& q, const Vec2& a, const Vec2& b) {
  return point_segment_distance(q, a, b, DistanceRounding::via_closest);
}

class LoopWalk {
 public:
  LoopWalk(const RemainingSet& c, PointGrid& grid, const AnsasResolved& p, AnsasStats& stats,
           SearchCounters& search);

  void run(const Vec2& ip);         // builds the loop; always ends closed (or empty)
  bool is_loop() const;              // big enough to be a loop rather than a noise cluster
  void sweep_covered();              // assigns live chain points within accept_distance
  const std::vector<Vec2>& vertices() const { return v_; }
  const std::vector<std::vector<int>>& edges() const { return e_; }

 private:
  struct Check {
    std::vector<int> idx;  // points of C inside the diameter circle
    double far = 0.0;      // largest distance of them to the segment
    int far_i = -1;
  };
  struct Line {
    Vec2 c, d;
  };

  bool first_segment(const Vec2& ip, double& r_last);
  bool next_segment(double& r_last);
  Vec2 segment_end(const Neighbourhood& nb, const Vec2& p_start) const;
  Neighbourhood circle_ahead(const Vec2& p_start, const Vec2& s, double r) const;
  Check check_edge(const Vec2& a, const Vec2& b) const;
  // b by value: callers pass v_.front(), which a split's push_back may move.
  void append_edge(Vec2 b, bool closing, int depth);
  void commit_edge(Vec2 b, const std::vector<int>& idx, bool closing);
  std::vector<int> sweep(const Vec2& a, const Vec2& b, double r);
  bool close_to_start(const Vec2& p, double r_last) const;
  // Whether data points (alive or not, this chain) lie all along [a, b]: within
  // accept_distance of it, no gap between their projections longer than
  // max(link_distance, 2 R_min). Rejects edges that bridge a slot or jump a gap.
  bool supported(const Vec2& a, const Vec2& b) const;

  // Corners (loop_walk_corners.cpp).
  void fix_corner(int k);
  void fix_all_corners();
  void finish_loop();       // merge_collinear, fix_all_corners, merge_collinear
  void merge_collinear();   // drop vertices whose two edges merge within accept_distance
  bool remove_vertex_if_redundant(int k);
  void rotate_one();        // v and e rotated together: edge j still joins v[j], v[j+1]
  // Whether [a, b] meets an edge outside skip_from..skip_to, other than at a shared vertex.
  bool crosses_rest(const Vec2& a, const Vec2& b, int skip_from, int skip_to) const;
  // Vertices first..first+count-1 (cyclic once closed) become the intersection of l1, l2.
  bool replace_by_intersection(int first, int count, const Line& l1, const Line& l2);
  bool replace_range(int first, int count, const Line& l1, const Line& l2);  // no wrap
  Line edge_line(int j) const;
  double edge_length(int j) const;
  int vertex_count() const { return static_cast<int>(v_.size()); }
  int edge_count() const { return static_cast<int>(e_.size()); }

  const RemainingSet& c_;
  PointGrid& grid_;
  const AnsasResolved& p_;
  AnsasStats& st_;
  SearchCounters& search_;
  std::vector<Vec2> v_;
  std::vector<std::vector<int>> e_;
  bool closed_ = false;
};

}  // namespace cloudrp::ansas
