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
      state_(std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(points.rows()))) {
  if (p_.k < 3) p_.k = 3;
}

ScanSurface::~ScanSurface() = default;

ScanSurface::Plane ScanSurface::fit(std::size_t i) const {
  Plane pl;
  const std::size_t k = std::min(p_.k, size());
  std::vector<std::size_t> idx(k);
  std::vector<double> d2(k);
  const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
  const std::size_t n = tree_.knn(q.data(), k, idx.data(), d2.data());
  if (n < 3) return pl;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < n; ++j) c += points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
  c /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d d = points_.row(static_cast<Eigen::Index>(idx[j])).transpose() - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  const double sum = ev.sum();
  pl.centre = c;
  pl.normal = es.eigenvectors().col(0).normalized();
  pl.radius2 = d2[n - 1];
  pl.planar = sum > 0 && ev(0) / sum <= p_.max_variation;
  // Boundary: the largest angular gap between the neighbours around p in the plane of
  // the two larger principal directions.
  const Eigen::Vector3d u = es.eigenvectors().col(2), v = es.eigenvectors().col(1);
  std::vector<double> angles;
  angles.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (idx[j] == i) continue;
    const Eigen::Vector3d d = points_.row(static_cast<Eigen::Index>(idx[j])).transpose() - q;
    if (d.squaredNorm() == 0) continue;
    angles.push_back(std::atan2(d.dot(v), d.dot(u)));
  }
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
  // across it) closes the angular gap of a point on the edge; the shift of its
  // neighbourhood's centroid away from it, in the tangent plane, still shows (about 0.42
  // of the radius for a half-disc, near zero inside).
  const Eigen::Vector3d shift = c - q;
  const Eigen::Vector2d in_plane(shift.dot(u), shift.dot(v));
  if (!pl.boundary && in_plane.norm() > p_.boundary_shift * std::sqrt(pl.radius2)) {
    pl.boundary = true;
    pl.gap = -(in_plane.x() * u + in_plane.y() * v).normalized();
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
  // Past a boundary point, on the open side (not clearly behind it, toward its
  // neighbours): beyond its neighbourhood, or beside its edge farther than noise.
  // A query beyond the nearest point's neighbourhood asks the same of its other nearest
  // points: with noise as large as the spacing, the point nearest to a query past an
  // open edge is often one a row inside the edge, not on it.
  const std::size_t asked = d2 > pl.radius2 ? m : 1;
  for (std::size_t j = 0; j < asked; ++j) {
    const Plane& pj = j == 0 ? pl : plane(idx[j]);
    if (!pj.boundary) continue;
    const Eigen::Vector3d v = q - points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
    const double len = v.norm();
    if (len > 0 && v.dot(pj.gap) >= -0.5 * len && (dd[j] > pj.radius2 || v.dot(pj.gap) >= 0.5 * len)) {
      s.unscanned = true;
      return s;
    }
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
