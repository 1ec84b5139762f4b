#include "slicer/synth/synth_cow.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/synth/uniform_random.h"

namespace cloudrp {

namespace {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

struct Primitive {
  bool capsule = false;
  // ellipsoid: world = centre + rot * diag(radii) * unit vector
  V3 centre = V3::Zero(), radii = V3::Ones();
  M3 rot = M3::Identity();
  // capsule: segment a-b, radius r
  V3 a = V3::Zero(), b = V3::Zero();
  double r = 0;
  double area = 0;

  // Signed "inside" measure: < 0 strictly inside (by more than margin, mm, roughly).
  bool contains(const V3& q, double margin) const {
    if (capsule) {
      const V3 ab = b - a;
      const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      return (q - (a + t * ab)).norm() < r - margin;
    }
    const V3 l = rot.transpose() * (q - centre);
    const double rmin = radii.minCoeff();
    // Scale the margin by the smallest radius: conservative for the test's purpose.
    const double s = 1.0 - margin / rmin;
    return s > 0 && (l.array() / radii.array()).matrix().squaredNorm() < s * s;
  }
};

M3 rot_axis(const V3& axis, double deg) {
  return Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, axis.normalized()).toRotationMatrix();
}

Primitive ellipsoid(V3 c, V3 radii, M3 rot = M3::Identity()) {
  Primitive p;
  p.centre = c;
  p.radii = radii;
  p.rot = rot;
  // Area by the midpoint rule over the unit sphere in (z, φ), on which dA = dz dφ.
  const int nz = 256, nphi = 512;
  double sum = 0;
  for (int i = 0; i < nz; ++i) {
    const double z = -1.0 + (i + 0.5) * 2.0 / nz;
    const double s = std::sqrt(1 - z * z);
    for (int j = 0; j < nphi; ++j) {
      const double ph = (j + 0.5) * 2 * std::numbers::pi / nphi;
      const V3 u(s * std::cos(ph), s * std::sin(ph), z);
      sum += (u.array() / radii.array()).matrix().norm();
    }
  }
  p.area = radii.prod() * sum * (2.0 / nz) * (2 * std::numbers::pi / nphi);
  return p;
}

Primitive capsule(V3 a, V3 b, double r) {
  Primitive p;
  p.capsule = true;
  p.a = a;
  p.b = b;
  p.r = r;
  p.area = 2 * std::numbers::pi * r * (b - a).norm() + 4 * std::numbers::pi * r * r;
  return p;
}

const std::vector<Primitive>& cow_primitives() {
  static const std::vector<Primitive> prims = [] {
    std::vector<Primitive> v;
    v.push_back(ellipsoid({0, 0, 68}, {48, 26, 27}));  // body
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        v.push_back(capsule({30 * sx, 15 * sy, 55}, {30 * sx, 15 * sy, 8}, 8));  // legs
    v.push_back(capsule({36, 0, 80}, {58, 0, 98}, 13));                          // neck
    v.push_back(ellipsoid({70, 0, 100}, {17, 13, 12}, rot_axis(V3::UnitY(), 25)));  // head
    for (double sy : {-1.0, 1.0})
      v.push_back(ellipsoid({64, 17 * sy, 108}, {4, 10, 3}, rot_axis(V3::UnitX(), 20 * sy)));  // ears
    for (double sy : {-1.0, 1.0})
      v.push_back(capsule({66, 8 * sy, 110}, {62, 42 * sy, 117}, 2.5));  // horns
    v.push_back(capsule({-46, 0, 82}, {-62, 0, 45}, 3));                   // tail
    return v;
  }();
  return prims;
}

V3 unit_vector(UniformRandom& rnd) {
  const double z = rnd.uniform(-1.0, 1.0);
  const double ph = 2 * std::numbers::pi * rnd.unit();
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(ph), s * std::sin(ph), z};
}

V3 sample_on(const Primitive& p, UniformRandom& rnd) {
  if (p.capsule) {
    const V3 ab = p.b - p.a;
    const double len = ab.norm();
    const V3 axis = ab / len;
    const double side = 2 * std::numbers::pi * p.r * len;
    if (rnd.unit() * p.area < side) {
      // A frame around the axis.
      const V3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      const double t = rnd.unit() * len, ph = 2 * std::numbers::pi * rnd.unit();
      return p.a + t * axis + p.r * (std::cos(ph) * e1 + std::sin(ph) * e2);
    }
    const V3 u = unit_vector(rnd);
    return (u.dot(axis) < 0 ? p.a : p.b) + p.r * u;
  }
  const double rmin = p.radii.minCoeff();
  for (;;) {
    const V3 u = unit_vector(rnd);
    // Area element of the ellipsoid relative to the sphere, divided by its maximum.
    const double w = rmin * (u.array() / p.radii.array()).matrix().norm();
    if (rnd.unit() < w) return p.centre + p.rot * (p.radii.array() * u.array()).matrix();
  }
}

}  // namespace

bool inside_cow(const Eigen::Vector3d& q, double margin) {
  for (const Primitive& p : cow_primitives())
    if (p.contains(q, margin)) return true;
  return false;
}

CloudPoints synth_cow(const CowParams& params) {
  const std::vector<Primitive>& prims = cow_primitives();
  std::vector<double> cum;
  double total = 0;
  for (const Primitive& p : prims) cum.push_back(total += p.area);
  UniformRandom rnd(params.seed);
  CloudPoints out(static_cast<Eigen::Index>(params.points), 3);
  for (Eigen::Index k = 0; k < out.rows();) {
    const double pick = rnd.unit() * total;
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), pick) - cum.begin()),
        prims.size() - 1);
    const V3 q = sample_on(prims[i], rnd);
    bool hidden = false;
    for (std::size_t j = 0; j < prims.size() && !hidden; ++j)
      if (j != i) hidden = prims[j].contains(q, 0.0);
    if (hidden) continue;
    for (int c = 0; c < 3; ++c) out(k, c) = q[c] + rnd.uniform(-params.noise, params.noise);
    ++k;
  }
  return out;
}

}  // namespace cloudrp
