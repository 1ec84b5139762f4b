#include "slicer/error/scan_surface.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cloudrp {

ScanSurface::ScanSurface(const CloudPoints& points, const ScanSurfaceParams& params)
    : points_(points),
      p_(params),
      tree_(points),
      planes_(static_cast<std::size_t>(points.rows())),
      state_(std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(points.rows()))),
      edge_(std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(points.rows()))) {
  if (p_.k < 3) p_.k = 3;
}

ScanSurface::~ScanSurface() = default;

ScanSurface::Plane ScanSurface::fit(std::size_t i) const {
  Plane pl;
  // One query serves both: the plane's k nearest come first in the boundary test's
  // larger neighbourhood (knn returns them nearest first).
  const std::size_t kb = std::min(std::max(p_.k, p_.boundary_k), size());
  const std::size_t k = std::min(p_.k, kb);
  std::vector<std::size_t> idx(kb);
  std::vector<double> d2(kb);
  const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
  const std::size_t nb = tree_.knn(q.data(), kb, idx.data(), d2.data());
  const std::size_t n = std::min(k, nb);
  if (n < 3) return pl;
  auto at = [&](std::size_t j) -> Eigen::Vector3d {
    return points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
  };
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < n; ++j) c += at(j);
  c /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d d = at(j) - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  const double sum = ev.sum();
  pl.centre = c;
  pl.normal = es.eigenvectors().col(0).normalized();
  pl.radius2 = d2[n - 1];
  pl.planar = sum > 0 && ev(0) / sum <= p_.max_variation;
  // Boundary: the largest angular gap between the boundary_k neighbours around p in the
  // plane of the two larger principal directions. (With randomly placed points a gap
  // of 90° among 15 neighbours is common inside a surface, about one point in four;
  // among 31 neighbours a gap of 120° is rare, about one in a thousand.)
  const Eigen::Vector3d u = es.eigenvectors().col(2), v = es.eigenvectors().col(1);
  std::vector<double> angles;
  angles.reserve(nb);
  Eigen::Vector3d cb = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < nb; ++j) {
    cb += at(j);
    if (idx[j] == i) continue;
    const Eigen::Vector3d d = at(j) - q;
    if (d.squaredNorm() == 0) continue;
    angles.push_back(std::atan2(d.dot(v), d.dot(u)));
  }
  cb /= static_cast<double>(nb);
  if (angles.size() >= 2) {
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2.0 * M_PI - angles.back();
    double mid = angles.back() + 0.5 * gap;  // the gap's bisector
    for (std::size_t j = 1; j < angles.size(); ++j)
      if (angles[j] - angles[j - 1] > gap) {
        gap = angles[j] - angles[j - 1];
        mid = angles[j - 1] + 0.5 * gap;
      }
    pl.boundary = gap > p_.boundary_gap;
    pl.gap = std::cos(mid) * u + std::sin(mid) * v;
  }
  // Noise as large as the spacing (a row of points on the edge of a scan, jittered
  // across it) closes the angular gap of a point on the edge; its neighbourhood still
  // lies to one side of it. The in-plane shift s of the neighbours' centroid from the
  // point, measured against their own spread (the Mahalanobis length sqrt(sᵀ C⁻¹ s), C
  // their in-plane covariance), is about 1.6 for a point on a straight edge of a
  // uniformly sampled patch (a half-disc) and about 0.18 · √2 inside, among 31 random
  // neighbours; measured against the spread, not the radius, it also holds where the
  // sampling is anisotropic (rows far apart, points close along them: a neighbourhood
  // that is a few rows, whose radius runs along them).
  const Eigen::Vector3d shift = cb - q;
  const Eigen::Vector2d in_plane(shift.dot(u), shift.dot(v));
  Eigen::Matrix2d c2 = Eigen::Matrix2d::Zero();
  for (std::size_t j = 0; j < nb; ++j) {
    const Eigen::Vector3d d = at(j) - cb;
    const Eigen::Vector2d e(d.dot(u), d.dot(v));
    c2 += e * e.transpose();
  }
  c2 /= static_cast<double>(nb);
  const double det = c2.determinant();
  if (!pl.boundary && det > 0 && in_plane.squaredNorm() > 0) {
    const double m2 = in_plane.dot(c2.inverse() * in_plane);
    if (m2 > p_.boundary_shift * p_.boundary_shift) {
      pl.boundary = true;
      pl.gap = -(in_plane.x() * u + in_plane.y() * v).normalized();
    }
  }
  return pl;
}

const ScanSurface::Plane& ScanSurface::plane(std::size_t i) const {
  std::atomic<std::uint8_t>& s = state_[i];
  if (s.load(std::memory_order_acquire) == 2) return planes_[i];
  std::uint8_t expected = 0;
  if (s.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
    planes_[i] = fit(i);
    s.store(2, std::memory_order_release);
    return planes_[i];
  }
  // Another thread is fitting it: wait (a fit takes microseconds). The result is the
  // same whoever computes it.
  while (s.load(std::memory_order_acquire) != 2) {
  }
  return planes_[i];
}

bool ScanSurface::on_edge(std::size_t i) const {
  std::atomic<std::uint8_t>& e = edge_[i];
  const std::uint8_t known = e.load(std::memory_order_acquire);
  if (known != 0) return known == 2;
  bool edge = false;
  const Plane& pl = plane(i);
  if (pl.boundary) {
    // The same value whichever thread computes it, so a race only repeats the work.
    // An opening, not a fold: where a leg or a tail meets a body, the other face's
    // points lie past the point toward the "gap", or rise off its tangent plane (the
    // centroid test flags the fold); past an open edge there is nothing, in the plane or
    // off it, beyond noise, but another scan edge (two openings meeting: the thesis
    // trihedron's base corners on the patch's rim). Seen over four times the boundary
    // neighbourhood, past a quarter of its radius.
    const std::size_t kf = std::min(4 * std::max(p_.k, p_.boundary_k), size());
    std::vector<std::size_t> idx(kf);
    std::vector<double> d2(kf);
    const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
    const std::size_t nb = tree_.knn(q.data(), kf, idx.data(), d2.data());
    const std::size_t kb = std::min(std::max(p_.k, p_.boundary_k), nb);
    const double reach = 0.25 * std::sqrt(d2[nb - 1]);
    std::size_t flagged = 0, ahead = 0;
    for (std::size_t j = 0; j < nb; ++j) {
      if (idx[j] == i) continue;
      const Eigen::Vector3d d = points_.row(static_cast<Eigen::Index>(idx[j])).transpose() - q;
      const bool boundary = plane(idx[j]).boundary;
      if (!boundary && (d.dot(pl.gap) > reach || std::fabs(d.dot(pl.normal)) > reach)) ++ahead;
      if (j < kb && boundary) ++flagged;
    }
    edge = flagged >= p_.edge_neighbours && ahead < 3;
  }
  e.store(edge ? 2 : 1, std::memory_order_release);
  return edge;
}

Eigen::Vector3d ScanSurface::nearest(const Eigen::Vector3d& q) const {
  std::size_t i = 0;
  double d2 = 0;
  tree_.knn(q.data(), 1, &i, &d2);
  return points_.row(static_cast<Eigen::Index>(i)).transpose();
}

double ScanSurface::distance(const Eigen::Vector3d& q) const { return sample(q).distance; }

ScanSample ScanSurface::sample(const Eigen::Vector3d& q) const {
  ScanSample s;
  if (size() == 0) {
    s.distance = std::numeric_limits<double>::infinity();
    return s;
  }
  constexpr std::size_t kProbe = 8;
  std::size_t idx[kProbe];
  double dd[kProbe];
  const std::size_t m = tree_.knn(q.data(), kProbe, idx, dd);
  const std::size_t i = idx[0];
  const double d2 = dd[0];
  s.distance = std::sqrt(d2);
  const Plane& pl = plane(i);
  // Past a boundary point, on the open side (not behind it, toward its neighbours):
  // beside its edge farther than noise, or beyond its neighbourhood. A query beyond the
  // nearest point's neighbourhood asks the same of its other nearest points (with noise
  // as large as the spacing, the point nearest to a query past an open edge is often one
  // a row inside the edge, not on it) and needs two of them to agree, unless it is the
  // nearest itself: one boundary point among eight may be a chance gap in a randomly
  // sampled surface (about one point in a thousand is), a real edge is a row; within
  // the nearest's neighbourhood two others past whom q lies in their tangent planes
  // (where two openings meet, a point on neither edge may be nearest). A point
  // on an edge (on_edge: a row of boundary points, not a chance gap) decides alone, near
  // or far: a cap that closes an opening leaves the edge of a steep face at an angle,
  // and a sample on it just inside the edge's neighbourhood is no more measured than
  // one just outside. Noise blurs an edge over its last few rows, a third of them
  // flagged, so a query far from the data, or near a flagged point, asks the same of
  // its boundary_k nearest.
  auto past = [&](std::size_t j_point, const Plane& pj, double cone) {
    if (!pj.boundary) return false;
    const Eigen::Vector3d v = q - points_.row(static_cast<Eigen::Index>(j_point)).transpose();
    return v.squaredNorm() > 0 && v.dot(pj.gap) >= cone * v.norm();
  };
  constexpr double kStrict = 0.5, kLenient = -0.25;  // cos of the cone about the opening
  // A neighbour "opens" toward q when q lies past it in its tangent plane, or on its
  // open side beyond its neighbourhood.
  auto opens = [&](std::size_t j_point, double d2j, const Plane& pj) {
    return past(j_point, pj, kStrict) || (d2j > pj.radius2 && past(j_point, pj, kLenient));
  };
  bool open = opens(i, d2, pl) || (past(i, pl, kLenient) && on_edge(i));
  bool any_flagged = pl.boundary;
  int flagged = 0;
  for (std::size_t j = 1; j < m && !open; ++j) {
    const Plane& pj = plane(idx[j]);
    any_flagged = any_flagged || pj.boundary;
    open = (opens(idx[j], dd[j], pj) && ++flagged >= 2) || (past(idx[j], pj, kLenient) && on_edge(idx[j]));
  }
  if (!open && (any_flagged || d2 > pl.radius2)) {
    // The wider look (boundary_k nearest): only near flagged points, or far from the data.
    const std::size_t kb = std::min(p_.boundary_k, size());
    std::vector<std::size_t> ib(kb);
    std::vector<double> db(kb);
    const std::size_t nb = tree_.knn(q.data(), kb, ib.data(), db.data());
    for (std::size_t j = m; j < nb && !open; ++j) {
      const Plane& pj = plane(ib[j]);
      open = (past(ib[j], pj, kStrict) && ++flagged >= 2) || (past(ib[j], pj, kLenient) && on_edge(ib[j]));
    }
  }
  if (open) {
    s.unscanned = true;
    return s;
  }
  // The nearest planar neighbourhood that q projects into, among its nearest points'
  // (near an edge the nearest point's own is not planar, but a face's next to it is).
  for (std::size_t j = 0; j < m; ++j) {
    const Plane& pj = j == 0 ? pl : plane(idx[j]);
    if (!pj.planar) continue;
    const Eigen::Vector3d v = q - pj.centre;
    const double along = pj.normal.dot(v);
    const double tangential2 = v.squaredNorm() - along * along;
    if (tangential2 <= pj.radius2) {
      s.distance = std::fabs(along);
      s.in_plane = true;
      s.normal = pj.normal;
      s.signed_distance = along;
      break;
    }
  }
  return s;
}

}  // namespace cloudrp
