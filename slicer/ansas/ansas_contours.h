// ansas_contours.h — the closed polygons of one layer from its projected points, by the
// adaptive neighbourhood search of ANSAS (thesis ch. 2, §2.2).
//
// Input:  pts      #D x 2 (or #D points), mm, unorganised, noisy, any number of loops
//                  (separate bodies, holes); all finite (std::invalid_argument otherwise).
//         epsilon  shape tolerance eps, mm (> 0).
//         spacing  typical point spacing along the band, mm; <= 0: estimated.
//         params   AnsasParams (ansas_params.h); every field may stay "auto".
// Output: loops    closed polylines, first vertex not repeated, mm, in traversal order;
//                  orientation and nesting NOT normalised (the caller's post-processing).
//         point_loop  per input point, the loop whose edges it was assigned to (within
//                  accept_distance <= eps of that loop), or -1 (unassigned: stray noise).
//         stats    what the construction did (segments, radius adaptations, fallbacks...).
//         params   the resolved parameters actually used.
// Deterministic: the thesis's random start point is a seeded permutation (params.seed).
// Complexity: O(#D log #D) setup (chains, estimates); each neighbourhood query costs its
// grid cells and points, a few tens per segment. Measured (bench/ansas_contour_bench):
// ~4 ms CPU for a 10k-point band, ~2.5 ms for the 2510-point trihedron layer.
//
// The algorithm, as the thesis: (1) initial point: a start point from the seeded order,
// its neighbourhood at R0 must pass the linearity check, IP = its point nearest the
// neighbourhood's centre; (2) S^1 by find_neighbourhood S^1, the line through IP, segment
// ends = neighbourhood points nearest the line's intersections with the circle; (3) S^i by
// find_neighbourhood S^i from the previous end; (4) after each segment the points inside
// the circle on the segment as diameter leave the data set C; (5) the walk closes when it
// returns to the loop's first vertex; (6) more loops while C holds start points.
//
// Departures from the thesis (each because the thesis's version fails on the listed data):
//  * rho* instead of eq. 2.2 and a total-least-squares line through the start point instead
//    of eq. 2.3 (axis-aligned bands have rho ~ 0; vertical lines) — linearity.h.
//  * Bounds, R0, R_min, min_points derived from eps and the measured band noise and
//    spacing, one bracketed radius search for the rho rule and the count rule, caps on
//    every loop — ansas_params.h, find_neighbourhood.h. (The jaw at eps = 0.5 mm:
//    "bounds, initial radius and minimum point count conflict".) S^i starts from the
//    previous segment's radius rather than R0 (the bracket makes either converge).
//  * Segment end points are the chosen data points projected onto the neighbourhood's
//    total-least-squares line (noise does not become vertex zigzag).
//  * Every segment is verified: the points inside its diameter circle must lie within
//    accept_distance of it and data must run along all of it (no gap many times the local
//    spacing: slots, occlusions); if not, R shrinks (fallback), and at R_min a segment
//    that is supported but too far from its points is split at the farthest point
//    (Douglas-Peucker). Only verified points leave C, so no point is ever claimed by an
//    edge farther than eps from it; points within sweep_radius of a new edge also leave C
//    (the lens between consecutive diameter circles would otherwise strand points that
//    seed spurious loops).
//  * Corners (turn > corner_angle): up to six vertices between two edges that are long
//    next to them (a corner cut, a zigzag, a spike) are replaced by the intersection of
//    the two edges' fitted lines, if it lies within eps of a data point, every point of the
//    affected edges stays within accept_distance and no edge is crossed (trihedron,
//    Fig. 4.18: zigzags and self-intersection at corners). A direction estimate folding
//    back onto the last edge is reversed. After closing, vertices whose two edges merge
//    within accept_distance are dropped (fewer segments, as the thesis aims for).
//  * Points are grouped into chains (link distance adapting to the local spacing) first;
//    a walk only sees its own chain, so two loops closer than 2R never exchange points.
//  * Closure needs the first vertex inside the circle ahead, ahead of the walk, and data
//    along the closing edge. A walk that runs out of points away from its start walks back
//    from the start, then is closed straight (counted: open_chains_closed); walks too small
//    for a loop are dropped (counted) and their points reported unassigned, never emitted
//    as tiny loops.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slicer/ansas/ansas_params.h"
#include "core/coord.h"

namespace cloudrp::ansas {

struct AnsasStats {
  int loops = 0;               // loops emitted
  int segments = 0;            // edges built by neighbourhood searches (incl. closing edges)
  int radius_grows = 0;        // R increased (rho* above rho_high, or too few points)
  int radius_shrinks = 0;      // R decreased (rho* below rho_low)
  int bisections = 0;          // radius steps replaced by bisection of the bracket
  int fallback_shrinks = 0;    // R shrunk because a point lay farther than accept_distance
  int fallback_splits = 0;     // edges split at their farthest point
  int inadmissible = 0;        // neighbourhoods used without meeting the bounds
  int corners = 0;             // vertices moved to the intersection of two fitted lines
  int corner_merges = 0;       // runs of short corner edges replaced by one intersection
  int vertices_merged = 0;     // vertices dropped: their two edges merge within accept
  int iteration_caps = 0;      // searches or walks stopped by a cap
  int ip_attempts = 0;         // start points given the linearity check
  int loops_rejected = 0;      // walks too small to be a loop
  int open_chains_closed = 0;  // walks closed straight after running out of points
  int points_unassigned = 0;   // points not within eps of any emitted loop
};

struct AnsasContours {
  std::vector<std::vector<Eigen::Vector2d>> loops;  // mm, first vertex not repeated
  std::vector<int> point_loop;                       // #D, loop index or -1
  AnsasStats stats;
  AnsasResolved params;
};

AnsasContours ansas_contours(const std::vector<Eigen::Vector2d>& pts, double epsilon,
                             double spacing, const AnsasParams& params = {});

AnsasContours ansas_contours(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 2>>& pts,
                             double epsilon, double spacing, const AnsasParams& params = {});

}  // namespace cloudrp::ansas
