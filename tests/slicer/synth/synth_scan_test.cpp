#include "slicer/synth/synth_scan.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace cloudrp {
namespace {

double dist_point_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1 / (va + vb + vc);
  return (p - (a + ab * vb * den + ac * vc * den)).norm();
}

TEST(SynthScan, MeshIsAClosedSphereTopologyOfAFewThousandTriangles) {
  const ScanMesh m = scan_mesh();
  EXPECT_EQ(m.triangles.rows(), 5120);
  EXPECT_EQ(m.vertices.rows(), 2562);
  EXPECT_EQ(m.vertices.rows() - 3 * m.triangles.rows() / 2 + m.triangles.rows(), 2);  // Euler
  const Eigen::Vector3d ext = m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff();
  EXPECT_NEAR(ext.x(), 40, 3);
  EXPECT_NEAR(ext.y(), 30, 3);
  EXPECT_NEAR(ext.z(), 25, 3);
}

TEST(SynthScan, PointsAreNearTheMeshAboveTheCutWithUnevenDensity) {
  ScanParams sp;
  sp.points = 20000;
  const CloudPoints p = synth_scan(sp);
  const ScanMesh m = scan_mesh();
  ASSERT_EQ(p.rows(), 20000);
  EXPECT_GE(p.col(2).minCoeff(), m.cut_z);        // open at the bottom
  EXPECT_LT(p.col(2).minCoeff(), m.cut_z + 0.1);  // and the cut plane is its lowest point
  // Brute force: every 400th point within 5 sigma of the mesh.
  for (Eigen::Index k = 0; k < p.rows(); k += 400) {
    const Eigen::Vector3d q = p.row(k).transpose();
    double best = 1e9;
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
      best = std::min(best, dist_point_triangle(q, m.vertices.row(m.triangles(t, 0)).transpose(),
                                                m.vertices.row(m.triangles(t, 1)).transpose(),
                                                m.vertices.row(m.triangles(t, 2)).transpose()));
    ASSERT_LT(best, 5 * 0.02) << "point " << k;
  }
  // The +x side is sampled more densely than the -x side.
  const double cx = m.vertices.col(0).mean();
  int plus = 0;
  for (Eigen::Index k = 0; k < p.rows(); ++k) plus += p(k, 0) > cx;
  EXPECT_GT(plus, 0.55 * 20000);
}

TEST(SynthScan, HasOcclusionHoles) {
  // A hole is a patch of the surface with no points: some mesh vertex above the cut has
  // no cloud point within 1.5 mm although the spacing is ~0.2 mm.
  ScanParams sp;
  sp.points = 20000;
  const CloudPoints p = synth_scan(sp);
  const ScanMesh m = scan_mesh();
  int empty = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); v += 5) {
    if (m.vertices(v, 2) < m.cut_z + 2) continue;
    double best = 1e18;
    for (Eigen::Index k = 0; k < p.rows(); ++k) {
      const double* q = p.data() + 3 * k;
      const double dx = q[0] - m.vertices(v, 0), dy = q[1] - m.vertices(v, 1), dz = q[2] - m.vertices(v, 2);
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    empty += best > 1.5 * 1.5;
  }
  EXPECT_GE(empty, 2);
}

TEST(SynthScan, Deterministic) {
  ScanParams a;
  a.points = 2000;
  EXPECT_EQ(synth_scan(a), synth_scan(a));
  ScanParams b = a;
  b.seed = 2;
  EXPECT_NE(synth_scan(a), synth_scan(b));
}

}  // namespace
}  // namespace cloudrp
