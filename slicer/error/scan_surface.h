// scan_surface.h — the scanned surface as an inspector models it: the distance from any
// point in space to the surface a point cloud samples.
//
// Input: the cloud (#P by 3, mm, build coordinates). Model (a cloud-to-cloud local
// model, after CloudCompare's "local model" distance; unlike it, a clean plane's
// distance is not cut to the nearest point's, which would measure to the noise's upper
// envelope, short by up to the noise), for a query q:
//  1. the plane: the least-squares plane of q's mesh_k nearest points (centroid c, unit
//     normal n). It measures, |n·(q − c)|, where it is planar (surface variation
//     λ0 / (λ0+λ1+λ2) <= max_variation), q projects near its middle (within half the
//     neighbourhood's radius of c: not past the data's side), and it is clean: the
//     normals of the cached planes of q's 8 nearest points (each point's k nearest)
//     agree with it within agree_angle — so no point of another face has tilted it.
//     Where the plane is planar but q lies off its middle (a gap of a random sampling
//     beside q), the plane of its boundary_k nearest, on the same terms.
//  2. otherwise (an edge or corner, a gap, a tip; or a plane that is not clean, then the
//     least of it and these): the local triangulation — the Delaunay triangulation of
//     q's mesh_k nearest points seen in their least-squares plane, triangles steeper
//     than mesh_max_tilt to it, with an edge over mesh_max_edge radii, or turned more
//     than mesh_max_turn from a vertex's own (planar) plane — one that joins two faces
//     across a gap, seen from inside a corner — left out, the vertices kept (so never
//     more than the point distance) — or, nearer, the faces of
//     a sharp edge: the planar neighbourhoods among q's 4·boundary_k nearest, grouped
//     into faces (normals within face_angle, on one plane); the largest, and each next
//     largest that meets all kept at edge_angle or more and whose members' points lie
//     on its plane (a neighbourhood straddling the edge is nearly planar too, tilted
//     between the faces: such make small groups, chamfers that are not there, at about
//     half the edge's angle from either face and with their points off their plane).
//     Each face is its plane (through its members' points) bounded by its lines of
//     intersection with the others, on its own points' side, and counts only where its
//     nearest point to q lies near its own points (no face runs past its data).
//
// What it does with noise: the plane averages mesh_k points, so noise of σ adds about
// σ/4 to a distance measured in a plane; the triangulation interpolates its vertices, so
// it adds up to about σ, in either sense. With sharp edges: a random sampling leaves
// gaps of up to four spacings along a long edge, where the point distance (the earlier
// model's fall-back) read twice ε on a block sampled at 60 points per mm², ε 0.1. Now
// the faces' model is exact at an edge up to their noise however sparse the sampling
// beside it, where it finds the faces; at a corner, where few neighbourhoods are
// planar, it may find a face poorly, and the triangulation measures (the true box of
// ScanSurface.ARandomlySampledBoxIsNearItsOwnSurfaceAtItsEdgesAndCorners: within 0.092
// mm of that scan everywhere, where the point distance put it 0.21 mm off). Short: inside an edge, beside a gap, a triangle across
// the gap cuts the edge (a wall cutting a box's edge by 0.15 mm along the diagonal,
// 0.106 mm from both faces, read 0.045-0.10 mm); a wall thinner than about the
// neighbourhood's radius may be bridged the same way, and a query inside it measures
// short by up to half its thickness. The faces' model needs two faces at 50° or more: a
// rounded edge (a fillet wider than the neighbourhood) is a smooth surface, measured by
// the plane or the triangulation. All are approximations of the distance to the
// (unknown) surface and are documented as such in docs/slicing.md.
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
// Planes are fitted lazily, on the first query that needs them, and cached (or all at
// once, in parallel: fit_all()); queries are thread-safe and deterministic (the cached
// value does not depend on which thread fitted it). The ScanSurface keeps its own copy
// of the cloud, in spatial order (Morton order of the points: neighbours in space are
// neighbours in memory, which is most of a kd-tree query's cost on a large cloud);
// indices in its interface are rows of the cloud it was given.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "slicer/cloud/compact_kdtree.h"
#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

struct ScanSurfaceParams {
  std::size_t k = 16;           // neighbours of a local plane
  double max_variation = 0.02;  // planarity limit λ0 / (λ0+λ1+λ2)
  double agree_angle = 0.2617993877991494;  // rad (15°): the nearest points' planes agree with q's within
  std::size_t boundary_k = 32;  // neighbours of the boundary test (more than k: see fit())
  double boundary_gap = 2.0943951023931957;  // angular gap (rad, 120°) that marks a boundary point
  double boundary_shift = 1.0;  // or: their centroid this far off, in in-plane standard deviations
  std::size_t edge_neighbours = 2;  // flagged among a boundary point's boundary_k that make it an edge
  std::size_t mesh_k = 16;           // points of the local triangulation (where no plane measures)
  double mesh_max_tilt = 1.3962634015954636;  // rad (80°): steeper triangles are left out of it
  double mesh_max_edge = 1.5;        // longest triangle edge, in radii of the mesh_k neighbourhood
  double mesh_max_turn = 0.5235987755982988;  // rad (30°): a triangle this far off a vertex's face is left out
  double face_angle = 0.17453292519943295;  // rad (10°): planes of one face of an edge differ by less
  double edge_angle = 0.8726646259971648;   // rad (50°): faces this far apart make a sharp edge
  // rad (30°): a scanned bottom tilts at most this far from level where the platform
  // meets it (a ball's underside, 16° at the thesis sphere's first layer's rim); a wall
  // steeper than this at the platform is the side of a part whose bottom was not seen.
  double bottom_tilt = 0.5235987755982988;
  // A distance at or under this (mm) may be an upper bound: where a plane that is not
  // clean, the nearest point or the triangulation measures at or under it, the models
  // that could only lower it are not asked. A judge that asks "within ε?" sets ε/2 (its
  // figures under ε/2 are then bounds); 0: always the exact model.
  double settle = 0.0;
};

struct ScanSample {
  double distance = 0.0;   // mm
  bool unscanned = false;  // beyond the scan's boundary: no data to compare with
  // When a clean local plane measured the distance: its unit normal (either sense) and
  // the signed distance along it, normal·(q − centre) (|signed| == distance, or more
  // where the nearest point was nearer and gave the distance). Otherwise in_plane is
  // false (the triangulation or the faces measured) and these are zero.
  bool in_plane = false;
  Eigen::Vector3d normal{0, 0, 0};
  double signed_distance = 0.0;  // mm
};

// The model as a judge of "within ε?" uses it (the search, `slice`'s report, `check`):
// settle ε/2.
ScanSurfaceParams judge_scan_params(double tol);

class ScanSurface {
 public:
  explicit ScanSurface(const CloudPoints& points, const ScanSurfaceParams& params = {});
  ~ScanSurface();
  ScanSurface(const ScanSurface&) = delete;
  ScanSurface& operator=(const ScanSurface&) = delete;

  std::size_t size() const { return static_cast<std::size_t>(points_.rows()); }

  // Fit every point's plane now, in parallel and in spatial order: for a caller that
  // will query all over the cloud (the slicer's judge touches nearly every point's
  // plane; on the 1.1 M-point cow 1.3 s on 2 cores, 2.6 s of CPU, against 9.4 s of one
  // core fitting them one query at a time in the file's order). Optional; it also finds
  // each point's distance to the scan's boundary, which spares sample() its wider look
  // far from any opening (the same answers, sooner). Not thread-safe against queries
  // running at the same time: call it before querying from several threads.
  void fit_all() const;

  // Distance (mm) from q to the scanned surface (see the model above); +inf for an
  // empty cloud.
  double distance(const Eigen::Vector3d& q) const;
  // The distance, and whether q faces an opening of the scan (see above).
  ScanSample sample(const Eigen::Vector3d& q) const;
  // The cloud point nearest to q (the cloud must not be empty).
  Eigen::Vector3d nearest(const Eigen::Vector3d& q) const;
  // Whether the scan holds a bottom face at q: the cloud point nearest to q lies within
  // dz of q's height and its plane is planar and within bottom_tilt of level. The
  // platform face is judged only where this holds: a part scanned standing on a table
  // has its bottom never seen, and where the bottom was scanned it is level data there.
  bool level_data_at(const Eigen::Vector3d& q, double dz) const;
  // Whether cloud point i lies on the scan's boundary (see above), and the unit
  // direction toward the opening in its tangent plane (zero when it does not).
  bool on_boundary(std::size_t i) const { return plane(sorted_[i]).boundary; }
  // Whether cloud point i is on the boundary, so are edge_neighbours of its boundary_k
  // nearest, and no point but a boundary point lies past it (toward its opening by more
  // than a quarter of the radius of its 4·boundary_k nearest, or that far off its
  // tangent plane): a row of boundary points that ends the scan. Not a chance gap in a
  // randomly sampled surface (those are isolated), not a fold (where a leg meets a body
  // the other face is there, and the centroid test may flag the fold).
  bool on_edge(std::size_t i) const { return edge_of(sorted_[i]); }
  Eigen::Vector3d opening_direction(std::size_t i) const {
    const Plane& p = plane(sorted_[i]);
    return p.boundary ? p.gap : Eigen::Vector3d::Zero();
  }

 private:
  struct Plane {
    Eigen::Vector3d centre{0, 0, 0}, normal{0, 0, 1};
    double radius2 = 0.0;  // squared radius of the neighbourhood, mm²
    float wide_radius = 0.0f;  // distance to the farthest of its boundary_k nearest, mm
    bool planar = false;
    bool boundary = false;  // on the scan's boundary (angular gap)
    Eigen::Vector3d gap{0, 0, 0};  // unit, in the tangent plane: toward the opening
  };
  Plane fit(std::size_t i) const;
  // The plane of point i from its nb nearest idx (squared distances d2, nearest first).
  Plane fit(std::size_t i, const std::size_t* idx, const double* d2, std::size_t nb) const;
  // Distance from q to the local triangulation of its n nearest points idx (squared
  // distances d2, nearest first), seen in their least-squares plane (centroid c, axes:
  // the covariance's eigenvectors, ascending).
  double mesh_distance(const Eigen::Vector3d& q, const std::size_t* idx, const double* d2, std::size_t n,
                       const Eigen::Vector3d& c, const Eigen::Matrix3d& axes) const;
  // Distance from q to the faces of a sharp edge or corner among its n nearest points
  // idx (squared distances d2, nearest first; see above); +inf where there is none.
  double faces_distance(const Eigen::Vector3d& q, const std::size_t* idx, const double* d2, std::size_t n) const;
  ScanSurface(const CloudPoints& points, const std::vector<std::size_t>& order, const ScanSurfaceParams& params);
  // Below, point indices are rows of points_ (the spatially ordered copy).
  const Plane& plane(std::size_t i) const;
  bool edge_of(std::size_t i) const;

  CloudPoints points_;               // the cloud, in spatial order (the tree points here)
  std::vector<std::size_t> sorted_;  // row of the given cloud -> row of points_
  ScanSurfaceParams p_;
  CompactKdTree tree_;
  mutable std::vector<Plane> planes_;
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> state_;  // 0 none, 1 fitting, 2 done
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> edge_;   // 0 unknown, 1 no, 2 yes
  // After fit_all(): each point's distance to the nearest boundary point (mm, +inf when
  // the scan has none). A query whose boundary_k nearest cannot hold a boundary point
  // skips the wider look of sample() (see there); empty until fit_all().
  mutable std::vector<float> to_boundary_;
};

}  // namespace cloudrp
