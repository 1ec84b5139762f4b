#include "slicer/error/scan_surface.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "slicer/cloud/scratch.h"
#include "slicer/geometry/delaunay2.h"

namespace cloudrp {

ScanSurfaceParams judge_scan_params(double tol) {
  ScanSurfaceParams p;
  p.settle = 0.5 * tol;
  return p;
}

namespace {

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// The boundary test's pre-test (fit()): the circle in 24 sectors of 15°, counter-clockwise
// from +x. sector_of(x, y) is the sector of the direction (x, y) — up to rounding, that
// of atan2(y, x) — by comparisons alone (tan of 15°, 30°, ..., 75° within a quadrant).
constexpr double kSector = std::numbers::pi / 12.0;
int sector_of(double x, double y) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const int c = (ay > 0.2679491924311227 * ax) + (ay > 0.5773502691896257 * ax) + (ay > ax) +
                (ay > 1.7320508075688772 * ax) + (ay > 3.7320508075688772 * ax);
  if (y >= 0) return x >= 0 ? c : 11 - c;
  return x >= 0 ? 23 - c : 12 + c;
}

// The longest run of empty sectors (clear bits of the 24-bit mask), around the circle.
int longest_empty_run(std::uint32_t mask) {
  std::uint64_t e = ~(std::uint64_t{mask} | std::uint64_t{mask} << 24) & 0xffffffffffffULL;
  int run = 0;
  for (; e != 0 && run < 24; ++run) e &= e >> 1;
  return run;
}

// 21 bits -> every third of 63, and back.
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}
std::uint64_t compact(std::uint64_t x) {
  x &= 0x1249249249249249ULL;
  x = (x ^ (x >> 2)) & 0x10c30c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x100f00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x1f0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0x1f00000000ffffULL;
  x = (x ^ (x >> 32)) & 0x1fffffULL;
  return x;
}

// The grid of the Morton (z-) order: 2^21 cells a side over the points' bounding box
// (cubes of its longest side). A point's key interleaves its cell's three coordinates'
// bits, so the points of any aligned block of 2^s cells a side have consecutive keys.
struct MortonGrid {
  static constexpr double kCells = 2097151.0;  // 2^21 - 1
  Eigen::RowVector3d lo{0, 0, 0};
  double extent = 1e-12;  // mm
  explicit MortonGrid(const CloudPoints& points) {
    if (points.rows() == 0) return;
    lo = points.colwise().minCoeff();
    extent = std::max((points.colwise().maxCoeff() - lo).maxCoeff(), 1e-12);
  }
  // x along axis d in cells, in [0, 2^21 - 1] (a NaN goes to 0); its floor is the cell.
  double cell(double x, int d) const {
    const double f = (x - lo(d)) / extent;
    return f > 0 ? std::min(f, 1.0) * kCells : 0.0;
  }
  std::uint64_t key(const CloudPoints& points, std::size_t i) const {
    std::uint64_t key = 0;
    for (int d = 0; d < 3; ++d)
      key |= spread(static_cast<std::uint64_t>(cell(points(static_cast<Eigen::Index>(i), d), d))) << d;
    return key;
  }
};

// The rows of `points` in Morton order; ties by row, so the order is a function of the
// input.
std::vector<std::size_t> spatial_order(const CloudPoints& points) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  if (n == 0) return order;
  const MortonGrid grid(points);
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t i = b.begin(); i < b.end(); ++i) keyed[i] = {grid.key(points, i), i};
  });
  // (Keys with their rows are unique: the order is the same however the sort runs.)
  tbb::parallel_sort(keyed.begin(), keyed.end());
  for (std::size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

CloudPoints reordered(const CloudPoints& points, const std::vector<std::size_t>& order) {
  CloudPoints out(points.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 16384), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t i = b.begin(); i < b.end(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = points.row(static_cast<Eigen::Index>(order[i]));
  });
  return out;
}

std::vector<std::size_t> inverse(const std::vector<std::size_t>& order) {
  std::vector<std::size_t> inv(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) inv[order[i]] = i;
  return inv;
}

}  // namespace

ScanSurface::ScanSurface(const CloudPoints& points, const ScanSurfaceParams& params)
    : ScanSurface(points, spatial_order(points), params) {}

ScanSurface::ScanSurface(const CloudPoints& points, const std::vector<std::size_t>& order,
                         const ScanSurfaceParams& params)
    : points_(reordered(points, order)),
      sorted_(inverse(order)),
      p_(params),
      tree_(points_),
      planes_(static_cast<std::size_t>(points.rows())),
      state_(std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(points.rows()))),
      edge_(std::make_unique<std::atomic<std::uint8_t>[]>(static_cast<std::size_t>(points.rows()))) {
  if (p_.k < 3) p_.k = 3;
}

ScanSurface::~ScanSurface() = default;

ScanSurface::Plane ScanSurface::fit(std::size_t i) const {
  // One query serves both: the plane's k nearest come first in the boundary test's
  // larger neighbourhood (knn returns them nearest first).
  const std::size_t kb = std::min(std::max(p_.k, p_.boundary_k), size());
  Scratch<std::size_t, 64> idx(kb);
  Scratch<double, 64> d2(kb);
  const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
  return fit(i, idx.data(), d2.data(), tree_.knn(q.data(), kb, idx.data(), d2.data()));
}

ScanSurface::Plane ScanSurface::fit(std::size_t i, const std::size_t* idx, const double* d2, std::size_t nb) const {
  Plane pl;
  const std::size_t n = std::min(p_.k, nb);
  if (n < 3) return pl;
  Scratch<double, 64> angle_buf(nb), ax_buf(nb), ay_buf(nb);
  double *angle = angle_buf.data(), *ax = ax_buf.data(), *ay = ay_buf.data();
  const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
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
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  const double sum = ev.sum();
  pl.centre = c;
  pl.normal = es.eigenvectors().col(0).normalized();
  pl.radius2 = d2[n - 1];
  pl.wide_radius = static_cast<float>(std::sqrt(d2[nb - 1]));
  pl.planar = sum > 0 && ev(0) / sum <= p_.max_variation;
  // Boundary: the largest angular gap between the boundary_k neighbours around p in the
  // plane of the two larger principal directions. (With randomly placed points a gap
  // of 90° among 15 neighbours is common inside a surface, about one point in four;
  // among 31 neighbours a gap of 120° is rare, about one in a thousand.)
  const Eigen::Vector3d u = es.eigenvectors().col(2), v = es.eigenvectors().col(1);
  std::size_t na = 0;
  Eigen::Vector3d cb = Eigen::Vector3d::Zero();
  std::uint32_t sectors = 0;  // which of the 24 sectors hold a neighbour
  bool finite = true;
  for (std::size_t j = 0; j < nb; ++j) {
    cb += at(j);
    if (idx[j] == i) continue;
    const Eigen::Vector3d d = at(j) - q;
    if (d.squaredNorm() == 0) continue;
    const double x = d.dot(u), y = d.dot(v);
    finite = finite && std::isfinite(x) && std::isfinite(y);
    sectors |= std::uint32_t{1} << sector_of(x, y);
    ax[na] = x;
    ay[na++] = y;
  }
  cb /= static_cast<double>(nb);
  // Most points are inside the surface, their neighbours all around: where no run of
  // empty sectors can hide a gap of boundary_gap (a gap spans at most its run and the
  // two sectors at its ends; the margin is far above the rounding of atan2 and of the
  // sectors), the gap below would find none, and its atan2s and sort are spared. A
  // point that is not on the boundary has no opening direction to find (gap is read
  // only where boundary is set).
  if (na >= 2 && !(finite && (longest_empty_run(sectors) + 2) * kSector < p_.boundary_gap - 1e-9)) {
    for (std::size_t j = 0; j < na; ++j) angle[j] = std::atan2(ay[j], ax[j]);
    std::sort(angle, angle + na);
    double gap = angle[0] + 2.0 * std::numbers::pi - angle[na - 1];
    double mid = angle[na - 1] + 0.5 * gap;  // the gap's bisector
    for (std::size_t j = 1; j < na; ++j)
      if (angle[j] - angle[j - 1] > gap) {
        gap = angle[j] - angle[j - 1];
        mid = angle[j - 1] + 0.5 * gap;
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

void ScanSurface::fit_all() const {
  const std::size_t n_all = size();
  const std::size_t kb = std::min(std::max(p_.k, p_.boundary_k), n_all);
  // The neighbours of a whole block at once: points_ is in Morton order, so the points of
  // an aligned cube of the Morton grid are consecutive rows, and a query's kb nearest lie
  // among the 27 cubes about its own when their distance is under its distance to the
  // block's outside. knn_among() takes them from there where that gives the tree's very
  // answer (elsewhere the tree answers): the same planes, for a fraction of the tree's
  // search. Cubes of 2^shift cells a side, about the (kb+1)-th neighbour's distance of
  // most points (from a sample).
  const MortonGrid grid(points_);
  int shift = 21;
  if (n_all > kb) {
    constexpr std::size_t kSamples = 256;
    std::vector<double> reach;
    Scratch<std::size_t, 64> idx(kb + 1);
    Scratch<double, 64> d2(kb + 1);
    for (std::size_t t = 0; t < kSamples; ++t) {
      const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>((2 * t + 1) * n_all / (2 * kSamples))).transpose();
      if (tree_.knn(q.data(), kb + 1, idx.data(), d2.data()) == kb + 1) reach.push_back(std::sqrt(d2.data()[kb]));
    }
    if (!reach.empty()) {
      const auto q3 = reach.begin() + static_cast<std::ptrdiff_t>(3 * reach.size() / 4);
      std::nth_element(reach.begin(), q3, reach.end());
      const double want = *q3 * MortonGrid::kCells / grid.extent;  // in cells
      shift = 0;
      while (shift < 21 && std::ldexp(1.0, shift) < want) ++shift;
    }
  }
  std::vector<std::uint64_t> cube;        // the occupied cubes' keys (a point's key >> 3 shift)
  std::vector<std::size_t> cube_begin;    // and their first rows; then size()
  for (std::size_t i = 0; i < n_all; ++i) {
    const std::uint64_t c = grid.key(points_, i) >> (3 * shift);
    if (cube.empty() || cube.back() != c) {
      cube.push_back(c);
      cube_begin.push_back(i);
    }
  }
  cube_begin.push_back(n_all);
  const double side = std::ldexp(1.0, shift);  // cells
  const std::int64_t last = std::int64_t{0x1fffff} >> shift;
  // The next point's (kb+1)-th neighbour is rarely over 1.1 times as far (a guess; a
  // wrong one costs a second pass over the candidates).
  constexpr float kGuess = 1.2f;
  constexpr std::size_t kMaxCandidates = 4096;  // a denser block is left to the tree
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cube.size(), 16), [&](const tbb::blocked_range<std::size_t>& b) {
    CompactKdTree::Candidates cand;
    Scratch<std::size_t, 64> idx(kb);
    Scratch<double, 64> d2(kb);
    for (std::size_t c = b.begin(); c < b.end(); ++c) {
      std::int64_t at[3];
      for (int d = 0; d < 3; ++d) at[d] = static_cast<std::int64_t>(compact(cube[c] << (3 * shift) >> d) >> shift);
      cand.clear();
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dx = -1; dx <= 1; ++dx) {
            const std::int64_t x = at[0] + dx, y = at[1] + dy, z = at[2] + dz;
            if (x < 0 || y < 0 || z < 0 || x > last || y > last || z > last) continue;
            const std::uint64_t key = (spread(static_cast<std::uint64_t>(x) << shift) |
                                       spread(static_cast<std::uint64_t>(y) << shift) << 1 |
                                       spread(static_cast<std::uint64_t>(z) << shift) << 2) >>
                                      (3 * shift);
            const auto it = std::lower_bound(cube.begin(), cube.end(), key);
            if (it == cube.end() || *it != key) continue;
            const auto j = static_cast<std::size_t>(it - cube.begin());
            tree_.gather(cube_begin[j], cube_begin[j + 1], cand);
          }
      float limit2 = std::numeric_limits<float>::infinity();
      for (std::size_t i = cube_begin[c]; i < cube_begin[c + 1]; ++i) {
        std::atomic<std::uint8_t>& st = state_[i];
        std::uint8_t expected = 0;
        if (!st.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;  // fitted, or being fitted
        const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
        // Every point outside the block is at least this far from q (mm): its cell is
        // off the block's on some axis. (Less a margin for the rounding of the cells.)
        double reach = std::numeric_limits<double>::infinity();
        for (int d = 0; d < 3; ++d) {
          const double v = grid.cell(q(d), d);
          reach = std::min({reach, v - (static_cast<double>(at[d]) - 1.0) * side, (static_cast<double>(at[d]) + 2.0) * side - v});
        }
        reach = (reach - 1e-6 * side) * grid.extent / MortonGrid::kCells;
        // A guess at the next neighbourhood's size: this one's, moved (only narrows the
        // candidates knn_among() sorts; it checks its answer regardless).
        if (std::isfinite(limit2)) limit2 *= kGuess;
        std::size_t nb = kb;
        if (cand.row.size() > kMaxCandidates || !tree_.knn_among(q.data(), kb, cand, reach, limit2, idx.data(), d2.data())) {
          nb = tree_.knn(q.data(), kb, idx.data(), d2.data());
          limit2 = std::numeric_limits<float>::infinity();
        }
        planes_[i] = fit(i, idx.data(), d2.data(), nb);
        st.store(2, std::memory_order_release);
      }
    }
  });
  // Any point another thread was fitting meanwhile: wait for it.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_all, 4096), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t i = b.begin(); i < b.end(); ++i) plane(i);
  });
  // Each point's distance to the nearest boundary point: a tree of the boundary points
  // (few on a closed scan), one nearest query per point.
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < size(); ++i)
    if (planes_[i].boundary) rows.push_back(static_cast<Eigen::Index>(i));
  std::vector<float> field(size(), std::numeric_limits<float>::infinity());
  if (!rows.empty()) {
    CloudPoints bpts(static_cast<Eigen::Index>(rows.size()), 3);
    for (std::size_t j = 0; j < rows.size(); ++j) bpts.row(static_cast<Eigen::Index>(j)) = points_.row(rows[j]);
    const CompactKdTree btree(bpts);
    // Less a margin for float's rounding (the trees pick neighbours as float sees them:
    // within ~1e-5 of the extent), so the field is never more than the true distance.
    const double margin = 1e-4 * std::max((points_.colwise().maxCoeff() - points_.colwise().minCoeff()).maxCoeff(), 1e-3);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, size(), 4096), [&](const tbb::blocked_range<std::size_t>& b) {
      for (std::size_t i = b.begin(); i < b.end(); ++i) {
        std::size_t j[2] = {0, 0};  // (two slots: the compiler cannot see that knn writes one)
        double d2[2] = {0, 0};
        const Eigen::Vector3d q = points_.row(static_cast<Eigen::Index>(i)).transpose();
        if (btree.knn(q.data(), 1, j, d2) == 1)
          field[i] = static_cast<float>(std::max(0.0, std::sqrt(d2[0]) - margin) * (1.0 - 1e-6));
      }
    });
  }
  to_boundary_ = std::move(field);
}

bool ScanSurface::edge_of(std::size_t i) const {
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

double ScanSurface::mesh_distance(const Eigen::Vector3d& q, const std::size_t* idx, const double* d2, std::size_t n,
                                  const Eigen::Vector3d& c, const Eigen::Matrix3d& axes) const {
  double best2 = d2[0];  // the vertices count: never more than the point distance
  if (n < 3) return std::sqrt(best2);
  std::vector<Eigen::Vector3d> v(n);
  for (std::size_t j = 0; j < n; ++j) v[j] = points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
  const Eigen::Vector3d nrm = axes.col(0), u = axes.col(2), w = axes.col(1);
  std::vector<std::array<double, 2>> flat(n);
  for (std::size_t j = 0; j < n; ++j) flat[j] = {(v[j] - c).dot(u), (v[j] - c).dot(w)};
  const double max_edge2 = p_.mesh_max_edge * p_.mesh_max_edge * d2[n - 1];
  const double min_cos = std::cos(p_.mesh_max_tilt);
  const double max_turn = std::cos(p_.mesh_max_turn);
  for (const auto& t : delaunay2(flat)) {
    const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &e = v[t[2]];
    if ((b - a).squaredNorm() > max_edge2 || (e - b).squaredNorm() > max_edge2 || (a - e).squaredNorm() > max_edge2)
      continue;
    const Eigen::Vector3d tn = (b - a).cross(e - a);
    const double len = tn.norm();
    if (!(len > 0) || std::fabs(tn.dot(nrm)) < min_cos * len) continue;
    // Not across a gap between two faces: a triangle whose vertex lies on a face (a planar
    // neighbourhood) at more than mesh_max_turn to it joins points of different faces
    // (seen from inside a corner, or where one face hides behind another).
    bool across = false;
    for (int k = 0; k < 3 && !across; ++k) {
      const Plane& pk = plane(idx[t[static_cast<std::size_t>(k)]]);
      across = pk.planar && std::fabs(pk.normal.dot(tn)) < max_turn * len;
    }
    if (across) continue;
    best2 = std::min(best2, (closest_on_triangle(q, a, b, e) - q).squaredNorm());
  }
  return std::sqrt(best2);
}

double ScanSurface::faces_distance(const Eigen::Vector3d& q, const std::size_t* idx, const double* d2,
                                   std::size_t n) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (n < 6) return kInf;
  // Faces: the planar neighbourhoods among q's nearest, grouped by plane (normals within
  // face_angle, centres on the first member's plane within a quarter of its radius).
  struct Face {
    Eigen::Vector3d ref{0, 0, 0}, normal{0, 0, 0}, centre{0, 0, 0};
    double ref_offset = 0, reach2 = 0;
    std::vector<std::size_t> members;  // indices into idx
  };
  std::vector<Face> faces;
  const double same = std::cos(p_.face_angle);
  for (std::size_t j = 0; j < n; ++j) {
    const Plane& pj = plane(idx[j]);
    if (!pj.planar) continue;
    Face* home = nullptr;
    for (Face& f : faces) {
      if (std::fabs(f.ref.dot(pj.normal)) < same) continue;
      if (std::fabs(f.ref.dot(pj.centre) - f.ref_offset) > 0.25 * std::sqrt(f.reach2)) continue;
      home = &f;
      break;
    }
    if (!home) {
      faces.push_back(Face{});
      home = &faces.back();
      home->ref = pj.normal;
      home->ref_offset = pj.normal.dot(pj.centre);
      home->reach2 = pj.radius2;
    }
    home->normal += home->ref.dot(pj.normal) >= 0 ? pj.normal : Eigen::Vector3d(-pj.normal);
    home->centre += pj.centre;
    home->members.push_back(j);
  }
  // The faces: the largest group, then each next largest that meets every face kept so
  // far at edge_angle or more, and whose members' points lie on its plane. (A
  // neighbourhood that straddles the edge with a few points of the other face is still
  // nearly planar, tilted between the faces; along the edge such neighbourhoods make a
  // small group of their own, a chamfer that is not there: at about half the edge's
  // angle from either face, its members' points on the faces, off its plane.)
  const double sharp = std::cos(p_.edge_angle);
  std::stable_sort(faces.begin(), faces.end(),
                   [](const Face& a, const Face& b) { return a.members.size() > b.members.size(); });
  std::vector<Face> kept;
  for (Face& f : faces) {
    if (f.members.size() < 3) break;
    f.normal.normalize();
    bool apart = true;
    for (const Face& k : kept) apart = apart && std::fabs(k.normal.dot(f.normal)) <= sharp;
    if (!apart) continue;
    // The face's plane through its members' own points (each lies on the face, even
    // where its neighbourhood, tilted by the other face's points, does not).
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t j : f.members) c += points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
    c /= static_cast<double>(f.members.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j : f.members) {
      const Eigen::Vector3d d = points_.row(static_cast<Eigen::Index>(idx[j])).transpose() - c;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    // Members along a line (a row beside the edge) leave the plane unfixed about it: then
    // the mean of their planes' normals, through their points' centroid.
    if (f.members.size() >= 4 && es.eigenvalues()(1) > 0.1 * es.eigenvalues()(2)) {
      // On its plane: residuals (√λ0) under half the members' spread across it (√λ1).
      if (es.eigenvalues()(0) > 0.25 * es.eigenvalues()(1)) continue;
      f.normal = es.eigenvectors().col(0).normalized();
      bool still_apart = true;
      for (const Face& k : kept) still_apart = still_apart && std::fabs(k.normal.dot(f.normal)) <= sharp;
      if (!still_apart) continue;
    }
    f.centre = c;
    kept.push_back(std::move(f));
  }
  if (kept.size() < 2) return kInf;  // no sharp edge
  // Each face is its plane on its own side of its lines of intersection with the other
  // faces; the distance is to the nearest face's region, where that region's nearest
  // point lies near the face's own points (no face is extended past its data).
  const double reach2 = d2[n - 1];
  double best = kInf;
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const Face& fa = kept[a];
    struct Line {
      Eigen::Vector3d x, dir, m;  // a point, the direction, the in-plane normal toward the face
    };
    std::vector<Line> lines;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t j : fa.members) mean += points_.row(static_cast<Eigen::Index>(idx[j])).transpose();
    mean /= static_cast<double>(fa.members.size());
    for (std::size_t b = 0; b < kept.size(); ++b) {
      if (b == a) continue;
      const Face& fb = kept[b];
      // Only faces of a sharp edge bound each other (a plane tilted by a point or two of
      // the other face, a few degrees off its own face, would cut that face short).
      if (std::fabs(fa.normal.dot(fb.normal)) > sharp) continue;
      const Eigen::Vector3d dir = fa.normal.cross(fb.normal);
      const Eigen::Vector3d u = dir.normalized();
      // The point of both planes nearest to the face's centre.
      Eigen::Matrix3d M;
      M.row(0) = fa.normal.transpose();
      M.row(1) = fb.normal.transpose();
      M.row(2) = u.transpose();
      const Eigen::Vector3d rhs(fa.normal.dot(fa.centre), fb.normal.dot(fb.centre), u.dot(fa.centre));
      const Eigen::Vector3d x = M.colPivHouseholderQr().solve(rhs);
      Eigen::Vector3d m = fa.normal.cross(u);
      if (m.dot(mean - x) < 0) m = -m;
      lines.push_back({x, u, m});
    }
    auto inside = [&](const Eigen::Vector3d& y, std::size_t skip) {
      for (std::size_t l = 0; l < lines.size(); ++l)
        if (l != skip && lines[l].m.dot(y - lines[l].x) < -1e-9) return false;
      return true;
    };
    auto near_data = [&](const Eigen::Vector3d& y) {
      for (std::size_t j : fa.members)
        if ((points_.row(static_cast<Eigen::Index>(idx[j])).transpose() - y).squaredNorm() <= reach2) return true;
      return false;
    };
    const Eigen::Vector3d qa = q - fa.normal * fa.normal.dot(q - fa.centre);
    auto consider = [&](const Eigen::Vector3d& y) {
      if (near_data(y)) best = std::min(best, (q - y).norm());
    };
    if (inside(qa, lines.size())) {
      consider(qa);
      continue;
    }
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const Line& L = lines[l];
      const Eigen::Vector3d y = L.x + L.dir * L.dir.dot(q - L.x);  // q's foot on the line
      if (inside(y, l)) consider(y);
      for (std::size_t k = l + 1; k < lines.size(); ++k) {
        // Where two lines of the face meet (a corner): in the face's plane.
        const Line& K = lines[k];
        const double den = L.dir.dot(K.m);
        if (std::fabs(den) < 1e-9) continue;
        const Eigen::Vector3d v = L.x + L.dir * (K.m.dot(K.x - L.x) / den);
        if (inside(v, lines.size())) consider(v);
      }
    }
  }
  return best;
}

Eigen::Vector3d ScanSurface::nearest(const Eigen::Vector3d& q) const {
  std::size_t i = 0;
  double d2 = 0;
  tree_.knn(q.data(), 1, &i, &d2);
  return points_.row(static_cast<Eigen::Index>(i)).transpose();
}

bool ScanSurface::level_data_at(const Eigen::Vector3d& q, double dz) const {
  if (size() == 0) return false;
  std::size_t i = 0;
  double d2 = 0;
  tree_.knn(q.data(), 1, &i, &d2);
  if (!(std::fabs(points_(static_cast<Eigen::Index>(i), 2) - q.z()) <= dz)) return false;
  const Plane& pl = plane(i);
  return pl.planar && std::fabs(pl.normal.z()) >= std::cos(p_.bottom_tilt);
}

double ScanSurface::distance(const Eigen::Vector3d& q) const { return sample(q).distance; }

ScanSample ScanSurface::sample(const Eigen::Vector3d& q) const {
  ScanSample s;
  if (size() == 0) {
    s.distance = std::numeric_limits<double>::infinity();
    return s;
  }
  // The opening test's 8 nearest (the local model asks for its mesh_k nearest only
  // where the nearest point's own plane does not measure).
  constexpr std::size_t kProbe = 8;
  std::size_t idx[kProbe];
  double dd[kProbe];
  const std::size_t n_all = tree_.knn(q.data(), kProbe, idx, dd);
  const std::size_t m = std::min(kProbe, n_all);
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
  bool open = opens(i, d2, pl) || (past(i, pl, kLenient) && edge_of(i));
  bool any_flagged = pl.boundary;
  int flagged = 0;
  for (std::size_t j = 1; j < m && !open; ++j) {
    const Plane& pj = plane(idx[j]);
    any_flagged = any_flagged || pj.boundary;
    open = (opens(idx[j], dd[j], pj) && ++flagged >= 2) || (past(idx[j], pj, kLenient) && edge_of(idx[j]));
  }
  // The wider look (boundary_k nearest): only near flagged points, or far from the data;
  // and not where no boundary point can be among them. q's boundary_k nearest lie within
  // d + r of q (r: the nearest point's own boundary_k radius; its neighbours are that near
  // q), so within 2d + r of the nearest point: if the nearest boundary point is farther
  // (to_boundary_, after fit_all), the look would find nothing to open.
  const bool boundary_near = to_boundary_.empty() || static_cast<double>(to_boundary_[i]) <=
                                                         2.0 * s.distance + static_cast<double>(pl.wide_radius) * (1.0 + 1e-6);
  if (!open && (any_flagged || d2 > pl.radius2) && boundary_near) {
    const std::size_t kb = std::min(p_.boundary_k, size());
    std::vector<std::size_t> ib(kb);
    std::vector<double> db(kb);
    const std::size_t nb = tree_.knn(q.data(), kb, ib.data(), db.data());
    for (std::size_t j = m; j < nb && !open; ++j) {
      const Plane& pj = plane(ib[j]);
      open = (past(ib[j], pj, kStrict) && ++flagged >= 2) || (past(ib[j], pj, kLenient) && edge_of(ib[j]));
    }
  }
  if (open) {
    s.unscanned = true;
    return s;
  }
  // The local model (see the header): the nearest point's cached plane, or the plane of
  // q's mesh_k nearest, or of its boundary_k nearest (q in a gap beside the first), where
  // planar, clean and q lies near its middle; otherwise the least of the local
  // triangulation, the faces of a sharp edge and a plane that was not clean.
  // Clean: the nearest points' own planes agree with it (none straddles an edge, none is
  // tilted away), so no other face has tilted it. (Planar or not: on a dense, noisy scan
  // a small neighbourhood's variation is mostly noise, its normal still sound.)
  const double agree = std::cos(p_.agree_angle);
  auto agrees = [&](const Eigen::Vector3d& normal) {
    for (std::size_t j = 0; j < m; ++j)
      if (std::fabs(plane(idx[j]).normal.dot(normal)) < agree) return false;
    return true;
  };
  struct Local {
    Eigen::Vector3d c{0, 0, 0};
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // eigenvectors, ascending
    bool planar = false, centred = false, clean = false;
    double along = 0;
  };
  auto local = [&](const std::size_t* ids, const double* d2s, std::size_t n) {
    Local l;
    for (std::size_t j = 0; j < n; ++j) l.c += points_.row(static_cast<Eigen::Index>(ids[j])).transpose();
    l.c /= static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d d = points_.row(static_cast<Eigen::Index>(ids[j])).transpose() - l.c;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    l.axes = es.eigenvectors();
    l.axes.col(0).normalize();
    const Eigen::Vector3d ev = es.eigenvalues();
    const double sum = ev.sum();
    const Eigen::Vector3d v = q - l.c;
    l.along = l.axes.col(0).dot(v);
    const double tangential2 = v.squaredNorm() - l.along * l.along;
    l.planar = n >= 3 && sum > 0 && ev(0) / sum <= p_.max_variation;
    l.clean = l.planar && agrees(l.axes.col(0));
    l.centred = tangential2 <= 0.25 * d2s[n - 1];
    return l;
  };
  auto measures = [&](const Local& l) {
    if (!l.planar || !l.centred) return false;
    s.distance = std::fabs(l.along);
    s.in_plane = true;
    s.normal = l.axes.col(0);
    s.signed_distance = l.along;
    return true;
  };
  // First the nearest point's own (cached) plane — most queries, on a smooth surface.
  if (pl.planar) {
    const Eigen::Vector3d v = q - pl.centre;
    const double along = pl.normal.dot(v);
    if (v.squaredNorm() - along * along <= 0.25 * pl.radius2 && agrees(pl.normal)) {
      s.distance = std::fabs(along);
      s.in_plane = true;
      s.normal = pl.normal;
      s.signed_distance = along;
      return s;
    }
  }
  const std::size_t want = std::min(std::max<std::size_t>(p_.mesh_k, 3), size());
  Scratch<std::size_t, 64> idx16_buf(want);
  Scratch<double, 64> dd16_buf(want);
  std::size_t* idx16 = idx16_buf.data();
  double* dd16 = dd16_buf.data();
  const std::size_t n = tree_.knn(q.data(), want, idx16, dd16);
  const Local near = local(idx16, dd16, n);
  if (measures(near) && near.clean) return s;
  // Under `settle` an upper bound is enough, and the least below can only be less: the
  // plane that measured, or the nearest point (a vertex of the triangulation).
  if (s.in_plane && s.distance <= p_.settle) return s;
  if (std::sqrt(d2) <= p_.settle) {
    s = ScanSample{};
    s.distance = std::sqrt(d2);
    return s;
  }
  // A plane that is planar but not clean may be tilted by a few points of another face
  // (next to an edge): the triangulation and the faces of an edge check it, and the
  // least stands. The wide look (4·boundary_k nearest) only where it is needed: q off the
  // middle of a planar neighbourhood, or the faces of an edge.
  const std::size_t kw = std::min(4 * std::max(p_.k, p_.boundary_k), size());
  std::vector<std::size_t> iw;
  std::vector<double> dw;
  std::size_t nw = 0;
  auto wide_look = [&] {
    if (!iw.empty()) return;
    iw.resize(kw);
    dw.resize(kw);
    nw = tree_.knn(q.data(), kw, iw.data(), dw.data());
  };
  if (!s.in_plane && near.planar && !near.centred) {
    wide_look();
    const std::size_t nb = std::min(nw, std::max(p_.k, p_.boundary_k));
    if (nb > n) {
      const Local wide = local(iw.data(), dw.data(), nb);
      if (measures(wide) && wide.clean) return s;
    }
  }
  // The least of the triangulation and the faces of a sharp edge: each overestimates
  // where the other does not (the triangulation across a gap beside the edge, the faces
  // where few neighbourhoods are planar, at a corner). The least may be short inside an
  // edge, where a triangle bridges a gap of the sampling (see the header). A
  // triangulation's distance at or under `settle` is taken as it is (the faces could
  // only lower it, and no judge asks).
  double other = mesh_distance(q, idx16, dd16, n, near.c, near.axes);
  // The faces only near an edge: one of the 8 nearest points' planes straddles it (not
  // planar), or two of them turn by half a sharp edge's angle or more (on a smooth
  // surface they turn by a few degrees, and the wide look would be wasted).
  bool edge_near = false;
  const double half_turn = std::cos(0.5 * p_.edge_angle);
  for (std::size_t j = 0; j < m && !edge_near; ++j) {
    const Plane& pj = plane(idx[j]);
    edge_near = !pj.planar;
    for (std::size_t k = 0; k < j && !edge_near; ++k) edge_near = std::fabs(plane(idx[k]).normal.dot(pj.normal)) < half_turn;
  }
  if (edge_near && !(other <= p_.settle)) {
    wide_look();
    other = std::min(other, faces_distance(q, iw.data(), dw.data(), nw));
  }
  if (s.in_plane && s.distance <= other) return s;
  s = ScanSample{};
  s.distance = other;
  return s;
}

}  // namespace cloudrp
