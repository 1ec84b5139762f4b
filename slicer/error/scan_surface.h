// scan_surface.h — the scanned surface as an inspector models it: the distance from any
// point in space to the surface a point cloud samples.
//
// Input: the cloud (#P by 3, mm, build coordinates). Model (the usual cloud-to-cloud
// local model, as CloudCompare's "local model" distance): for a query q, take its 8
// nearest cloud points p_j, nearest first; for each, the least-squares plane of p_j's k
// nearest points (centroid c, unit normal n, radius r = distance from p_j to its k-th
// neighbour). The first that is planar (surface variation λ0 / (λ0+λ1+λ2) <=
// max_variation) and onto which q projects within r of c gives the distance |n·(q − c)|;
// if none does — q beyond every neighbourhood, or at a sharp edge or corner where no
// plane fits — it is the point distance |q − p_0|. (Near an edge the nearest point's own
// neighbourhood straddles both faces; a face's plane next to it still measures.)
//
// What it does with noise: the plane averages k points, so noise of σ adds about σ/√k
// to a distance measured in a plane, and about σ where the point distance is used. With
// sharp edges: a neighbourhood across the edge is not planar and is never used (a tilted
// plane across an edge would underestimate); the faces' planes on either side measure,
// and where none reaches, the point distance overestimates by at most about the spacing. Both are approximations of the
// distance to the (unknown) surface and are documented as such in docs/slicing.md.
//
// Openings of the scan: a scan is often open (the face an object stood on, an occluded
// patch, the thesis trihedron's open ring). A cloud point is on the scan's boundary
// when its boundary_k nearest neighbours, seen in its tangent plane, leave an angular
// gap wider than boundary_gap (the usual angle criterion), or when their centroid lies
// more than boundary_shift standard deviations of their spread away from it in that
// plane (the centroid criterion, for noise as large as the spacing, which closes the
// gap). The neighbourhood is larger than the plane's (32 against 16) and the gap 120°, not 90°:
// on a randomly sampled surface 15 neighbours leave a 90° gap around one point in four,
// and a closed scan would have been all "openings"; 31 neighbours leave a 120° gap
// around about one in a thousand (ScanSurface.ARandomlySampledClosedSurfaceHasNoBoundary).
// A query whose nearest point is a boundary point and that lies on the open side of it
// (not behind it, toward its neighbours), beyond its neighbourhood or clearly past its
// edge, faces no scan data at all; so does a query for which the same holds of two of
// its 8 nearest points (noise as large as the spacing puts the point nearest to a query
// past an open edge a row inside it; one chance boundary point among eight is not an
// edge), or of one of them that is on an edge (on_edge: a row of boundary points with
// nothing past it but other boundary points, not a chance gap and not a fold where a
// leg meets a body), anywhere on its open side. Noise blurs an edge over its last few
// rows, a third of them flagged, and a query's 8 nearest may hold none: a query far
// from the data, or near a flagged point, asks the same of its boundary_k nearest (two
// clearly past, or one on an edge). Then
// sample() says so (`unscanned`), and the part → scan measure counts such surface apart
// instead of calling it an error — the part must close an opening the scan left, and
// nothing measured says where. A surface facing an interior point (a filled hole, a
// missing half) is an error as usual.
//
// Planes are fitted lazily, on the first query that needs them, and cached; queries
// are thread-safe and deterministic (the cached value does not depend on which thread
// fitted it). The cloud must outlive the ScanSurface and must not change.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

struct ScanSurfaceParams {
  std::size_t k = 16;           // neighbours of a local plane
  double max_variation = 0.02;  // planarity limit λ0 / (λ0+λ1+λ2)
  std::size_t boundary_k = 32;  // neighbours of the boundary test (more than k: see fit())
  double boundary_gap = 2.0943951023931957;  // angular gap (rad, 120°) that marks a boundary point
  double boundary_shift = 1.0;  // or: their centroid this far off, in in-plane standard deviations
  std::size_t edge_neighbours = 2;  // flagged among a boundary point's boundary_k that make it an edge
};

struct ScanSample {
  double distance = 0.0;   // mm
  bool unscanned = false;  // beyond the scan's boundary: no data to compare with
  // When a local plane measured the distance: its unit normal (either sense) and the
  // signed distance along it, normal·(q − centre) (|signed| == distance). Otherwise
  // in_plane is false (the point distance was used) and these are zero.
  bool in_plane = false;
  Eigen::Vector3d normal{0, 0, 0};
  double signed_distance = 0.0;  // mm
};

class ScanSurface {
 public:
  explicit ScanSurface(const CloudPoints& points, const ScanSurfaceParams& params = {});
  ~ScanSurface();
  ScanSurface(const ScanSurface&) = delete;
  ScanSurface& operator=(const ScanSurface&) = delete;

  std::size_t size() const { return static_cast<std::size_t>(points_.rows()); }

  // Distance (mm) from q to the scanned surface (see the model above); +inf for an
  // empty cloud.
  double distance(const Eigen::Vector3d& q) const;
  // The distance, and whether q faces an opening of the scan (see above).
  ScanSample sample(const Eigen::Vector3d& q) const;
  // The cloud point nearest to q (the cloud must not be empty).
  Eigen::Vector3d nearest(const Eigen::Vector3d& q) const;
  // Whether cloud point i lies on the scan's boundary (see above), and the unit
  // direction toward the opening in its tangent plane (zero when it does not).
  bool on_boundary(std::size_t i) const { return plane(i).boundary; }
  // Whether cloud point i is on the boundary, so are edge_neighbours of its boundary_k
  // nearest, and no point but a boundary point lies past it (toward its opening by more
  // than a quarter of the radius of its 4·boundary_k nearest, or that far off its
  // tangent plane): a row of boundary points that ends the scan. Not a chance gap in a
  // randomly sampled surface (those are isolated), not a fold (where a leg meets a body
  // the other face is there, and the centroid test may flag the fold).
  bool on_edge(std::size_t i) const;
  Eigen::Vector3d opening_direction(std::size_t i) const {
    const Plane& p = plane(i);
    return p.boundary ? p.gap : Eigen::Vector3d::Zero();
  }

 private:
  struct Plane {
    Eigen::Vector3d centre{0, 0, 0}, normal{0, 0, 1};
    double radius2 = 0.0;  // squared radius of the neighbourhood, mm²
    bool planar = false;
    bool boundary = false;  // on the scan's boundary (angular gap)
    Eigen::Vector3d gap{0, 0, 0};  // unit, in the tangent plane: toward the opening
  };
  Plane fit(std::size_t i) const;
  const Plane& plane(std::size_t i) const;

  const CloudPoints& points_;
  ScanSurfaceParams p_;
  CloudKdTree tree_;
  mutable std::vector<Plane> planes_;
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> state_;  // 0 none, 1 fitting, 2 done
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> edge_;   // 0 unknown, 1 no, 2 yes
};

}  // namespace cloudrp
