#include "slicer/slicing/build_frame.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cloudrp {

CloudPoints BuildFrame::apply(const CloudPoints& points) const {
  CloudPoints out(points.rows(), 3);
  const bool identity = rotation.isIdentity(0.0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Vector3d p = points.row(i).transpose();
    if (!identity) p = rotation * p;
    p.z() -= z_shift;
    out.row(i) = p.transpose();
  }
  return out;
}

BuildFrame build_frame(const CloudPoints& points, const Eigen::Vector3d& direction) {
  const double len = direction.norm();
  if (!(len > 0) || !std::isfinite(len))
    throw std::invalid_argument("build direction must be a non-zero finite vector");
  const Eigen::Vector3d d = direction / len;
  BuildFrame f;
  const Eigen::Vector3d z(0, 0, 1);
  if (d.isApprox(z, 1e-15)) {
    f.rotation.setIdentity();
  } else if (d.isApprox(-z, 1e-12)) {
    f.rotation = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  } else {
    f.rotation = Eigen::Quaterniond::FromTwoVectors(d, z).toRotationMatrix();
  }
  double zmin = 1e300;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    zmin = std::min(zmin, f.rotation.row(2).dot(points.row(i)));
  f.z_shift = points.rows() > 0 ? zmin : 0.0;
  return f;
}

}  // namespace cloudrp
