#include "slicer/slicing/surface_slope.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdint>
#include <utility>

namespace cloudrp {

namespace {

struct Moments {
  double n = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  void add(const Moments& o) {
    n += o.n;
    s += o.s;
    ss += o.ss;
  }
};

// 21 bits per axis; indices are >= 0 (measured from the cloud's minimum corner).
std::uint64_t voxel_key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  auto c = [](std::int64_t v) {
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(v, 0, (1 << 21) - 1));
  };
  return (c(ix) << 42) | (c(iy) << 21) | c(iz);
}

}  // namespace

std::vector<float> surface_slope(const CloudPoints& pts, double h) {
  const std::vector<Eigen::Vector3f> normals = surface_normals(pts, h);
  std::vector<float> out(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) out[i] = std::fabs(normals[i].z());
  return out;
}

std::vector<Eigen::Vector3f> surface_normals(const CloudPoints& pts, double h, std::vector<float>* variation,
                                             std::vector<float>* tilt_sd) {
  const std::size_t n = static_cast<std::size_t>(pts.rows());
  if (variation) variation->assign(n, 1.0f);
  if (tilt_sd) tilt_sd->assign(n, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3f> out(n, Eigen::Vector3f::Zero());
  if (n == 0) return out;
  const Eigen::Vector3d lo = pts.colwise().minCoeff().transpose();
  // Keep voxel indices within the 21-bit key range.
  const Eigen::Vector3d ext = pts.colwise().maxCoeff().transpose() - lo;
  h = std::max({h, ext.maxCoeff() / 1.0e6, 1e-9});

  std::vector<std::uint64_t> key(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const Eigen::Vector3d p = pts.row(static_cast<Eigen::Index>(i)).transpose() - lo;
    key[i] = voxel_key(static_cast<std::int64_t>(p.x() / h), static_cast<std::int64_t>(p.y() / h),
                       static_cast<std::int64_t>(p.z() / h));
  });
  // (key, row) pairs are unique: a parallel sort orders them as a sequential one would.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { keyed[i] = {key[i], static_cast<std::uint32_t>(i)}; });
  tbb::parallel_sort(keyed.begin(), keyed.end());

  // Distinct voxels and their moments (relative to lo, for numerical range); each voxel
  // sums its points in row order, whichever thread does it.
  std::vector<std::uint64_t> vkey;
  std::vector<std::size_t> vstart;
  for (std::size_t j = 0; j < n; ++j)
    if (vkey.empty() || vkey.back() != keyed[j].first) {
      vkey.push_back(keyed[j].first);
      vstart.push_back(j);
    }
  vstart.push_back(n);
  std::vector<Moments> vm(vkey.size());
  std::vector<std::uint32_t> voxel_of(n);
  tbb::parallel_for(std::size_t{0}, vkey.size(), [&](std::size_t v) {
    Moments& m = vm[v];
    for (std::size_t j = vstart[v]; j < vstart[v + 1]; ++j) {
      const std::uint32_t i = keyed[j].second;
      const Eigen::Vector3d p = pts.row(i).transpose() - lo;
      m.n += 1;
      m.s += p;
      m.ss += p * p.transpose();
      voxel_of[i] = static_cast<std::uint32_t>(v);
    }
  });

  // Per voxel: the normal of its 3×3×3 block.
  std::vector<Eigen::Vector3f> vnz(vkey.size(), Eigen::Vector3f::Zero());
  std::vector<float> vvar(vkey.size(), 1.0f);
  std::vector<float> vsd(vkey.size(), std::numeric_limits<float>::infinity());
  tbb::parallel_for(std::size_t{0}, vkey.size(), [&](std::size_t v) {
    const std::uint64_t k = vkey[v];
    const std::int64_t ix = static_cast<std::int64_t>(k >> 42), iy = static_cast<std::int64_t>((k >> 21) & 0x1FFFFF),
                       iz = static_cast<std::int64_t>(k & 0x1FFFFF);
    Moments sum;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::int64_t x = ix + dx, y = iy + dy, z = iz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= (1 << 21) || y >= (1 << 21) || z >= (1 << 21)) continue;
          const std::uint64_t nk = (static_cast<std::uint64_t>(x) << 42) |
                                   (static_cast<std::uint64_t>(y) << 21) | static_cast<std::uint64_t>(z);
          auto it = std::lower_bound(vkey.begin(), vkey.end(), nk);
          if (it != vkey.end() && *it == nk) sum.add(vm[static_cast<std::size_t>(it - vkey.begin())]);
        }
    if (sum.n < 4) return;
    const Eigen::Vector3d mean = sum.s / sum.n;
    const Eigen::Matrix3d cov = sum.ss / sum.n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    Eigen::Vector3d nrm = es.eigenvectors().col(0).normalized();
    if (nrm.z() < 0 || (nrm.z() == 0 && (nrm.y() < 0 || (nrm.y() == 0 && nrm.x() < 0)))) nrm = -nrm;
    vnz[v] = nrm.cast<float>();
    const double total = es.eigenvalues().sum();
    vvar[v] = total > 0 ? static_cast<float>(es.eigenvalues()(0) / total) : 1.0f;
    const double l1 = es.eigenvalues()(1);
    // From fewer than 10 points the spread itself is too uncertain to bound the tilt: unknown.
    if (l1 > 0 && sum.n >= 10) vsd[v] = static_cast<float>(std::sqrt(std::max(0.0, es.eigenvalues()(0)) / (l1 * sum.n)));
  });
  for (std::size_t i = 0; i < n; ++i) out[i] = vnz[voxel_of[i]];
  if (variation)
    for (std::size_t i = 0; i < n; ++i) (*variation)[i] = vvar[voxel_of[i]];
  if (tilt_sd)
    for (std::size_t i = 0; i < n; ++i) (*tilt_sd)[i] = vsd[voxel_of[i]];
  return out;
}

}  // namespace cloudrp
