// ScanSurface (slicer/error/scan_surface.h): the local model against exact distances —
// a noisy plane, a sphere, a box edge (the faces' model), a randomly sampled box (its
// own edges and corners within noise, a cut corner and a face run past its edge
// measured), the boundary of an open patch, and a randomly sampled closed surface, which
// has none.
#include "slicer/error/scan_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/cloud/cloud_kdtree.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;

CloudPoints grid_plane(double half, double step, double noise, Rng& rng) {
  std::vector<Eigen::Vector3d> v;
  for (double x = -half; x <= half; x += step)
    for (double y = -half; y <= half; y += step) v.emplace_back(x, y, rng.sym(noise));
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

TEST(ScanSurface, NoisyPlaneDistanceIsTheHeight) {
  Rng rng(3);
  const CloudPoints pts = grid_plane(2.0, 0.05, 0.01, rng);
  const ScanSurface s(pts);
  for (int i = 0; i < 200; ++i) {
    const double x = rng.sym(1.5), y = rng.sym(1.5), z = rng.sym(0.2);
    // The plane averages 16 points of uniform noise ±0.01: within a few µm of |z|.
    EXPECT_NEAR(s.distance({x, y, z}), std::fabs(z), 0.006) << x << " " << y << " " << z;
    EXPECT_FALSE(s.sample({x, y, z}).unscanned);
  }
}

TEST(ScanSurface, SphereDistanceIsRadial) {
  std::vector<Eigen::Vector3d> v;
  const double R = 2.0;
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 240; ++j) {
      const double b = -std::numbers::pi / 2 + std::numbers::pi * (i + 0.5) / 120, a = 2 * std::numbers::pi * j / 240;
      v.emplace_back(R * std::cos(b) * std::cos(a), R * std::cos(b) * std::sin(a), R * std::sin(b));
    }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d d(rng.sym(1), rng.sym(1), rng.sym(1));
    if (d.norm() < 0.1) continue;
    d.normalize();
    const double r = R + rng.sym(0.1);
    EXPECT_NEAR(s.distance(r * d), std::fabs(r - R), 0.005);
  }
}

TEST(ScanSurface, AtASharpEdgeTheFacesMeasure) {
  // Two faces of a box meeting at the x axis: z = 0 for y >= 0, y = 0 for z <= 0.
  std::vector<Eigen::Vector3d> v;
  for (double x = -1; x <= 1; x += 0.05)
    for (double t = 0; t <= 1; t += 0.05) {
      v.emplace_back(x, t, 0.0);
      if (t > 0) v.emplace_back(x, 0.0, -t);
    }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  // Off the edge, outside the solid: the true distance is the distance to the edge.
  for (double d : {0.05, 0.1, 0.3}) {
    const Eigen::Vector3d q(0.0, -d / std::sqrt(2.0), d / std::sqrt(2.0));
    EXPECT_NEAR(s.distance(q), d, 1e-6) << d;
  }
  // Inside, cutting the edge: the nearer face.
  for (double d : {0.05, 0.1, 0.2}) {
    const Eigen::Vector3d q(0.3, d, -d);
    EXPECT_NEAR(s.distance(q), d, 1e-6) << d;
  }
}

// A box sampled at random, as a scanner that is not a line scanner samples it: every face
// uniformly at `density` points per mm², Gaussian noise of σ on every coordinate.
CloudPoints random_box(const Eigen::Vector3d& size, double density, double sigma, Rng& rng) {
  std::vector<Eigen::Vector3d> v;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int n = static_cast<int>(density * size[a] * size[b]);
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d p;
        p[axis] = side * size[axis];
        p[a] = rng.range(0, size[a]);
        p[b] = rng.range(0, size[b]);
        v.push_back(p + sigma * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()));
      }
    }
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

TEST(ScanSurface, ARandomlySampledBoxIsNearItsOwnSurfaceAtItsEdgesAndCorners) {
  // The block of issue 9 in small: 60 points per mm², σ 0.01 mm, ε 0.1. Its random
  // sampling leaves gaps beside its edges wider than ε, where the point distance (the
  // earlier model's fall-back) put the true box beyond ε: every sample of the box's own
  // surface, edges and corners included, is now within ε of the scan (0.092 mm at worst,
  // in a gap beside an edge where no face was found and the triangulation measured).
  Rng rng(21);
  const Eigen::Vector3d size(4, 3, 2);
  const CloudPoints pts = random_box(size, 60, 0.01, rng);
  const ScanSurface s(pts);
  const CloudKdTree tree(pts);
  double worst = 0, worst_point = 0;
  int samples = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (double u = 0; u <= size[a] + 1e-9; u += 0.025)
        for (double w = 0; w <= size[b] + 1e-9; w += 0.025) {
          // Only the band within 0.3 mm of an edge of the face, where planes straddle.
          if (u > 0.3 && u < size[a] - 0.3 && w > 0.3 && w < size[b] - 0.3) continue;
          Eigen::Vector3d q;
          q[axis] = side * size[axis];
          q[a] = u;
          q[b] = w;
          const ScanSample sm = s.sample(q);
          if (sm.unscanned) continue;  // a chance gap the boundary test reads as an opening
          ++samples;
          worst = std::max(worst, sm.distance);
          std::size_t i = 0;
          double d2 = 0;
          tree.knn(q.data(), 1, &i, &d2);
          worst_point = std::max(worst_point, std::sqrt(d2));
        }
    }
  EXPECT_GT(samples, 20000);
  EXPECT_GT(worst_point, 0.1) << "the sampling has gaps wider than ε beside its edges";
  EXPECT_LT(worst, 0.1) << "worst point distance " << worst_point;
}

TEST(ScanSurface, ACutCornerOrAFaceRunOnPastItsEdgeOfARandomBoxIsMeasured) {
  // Not lenient where it was made exact: a wall cutting the box's vertical edge, or a
  // face carried on past the edge, measures beyond ε where it lies beyond ε. (Inside
  // the edge a triangle across a gap of the sampling may measure a cut short: a cut of
  // 0.15 mm along the diagonal, 0.106 mm from both faces, read 0.045-0.10 mm.)
  Rng rng(22);
  const Eigen::Vector3d size(4, 3, 2);
  const CloudPoints pts = random_box(size, 60, 0.01, rng);
  const ScanSurface s(pts);
  for (double z = 0.5; z <= 1.5; z += 0.1) {
    // Inside the edge x = 4, y = 3, 0.3 mm along the diagonal: 0.21 mm from both faces.
    const Eigen::Vector3d cut(4 - 0.3 / std::sqrt(2.0), 3 - 0.3 / std::sqrt(2.0), z);
    EXPECT_GT(s.distance(cut), 0.1) << z;
    EXPECT_LT(s.distance(cut), 0.23) << z;
    // The face x = 4 run on 0.15 mm past the edge y = 3.
    const Eigen::Vector3d past(4, 3.15, z);
    EXPECT_GT(s.distance(past), 0.12) << z;
  }
}

TEST(ScanSurface, BeyondTheBoundaryOfAnOpenPatchIsUnscanned) {
  Rng rng(7);
  const CloudPoints pts = grid_plane(1.0, 0.05, 0.0, rng);  // the square [-1, 1]²
  const ScanSurface s(pts);
  EXPECT_TRUE(s.sample({1.5, 0.0, 0.0}).unscanned);     // in the plane, past the edge
  EXPECT_TRUE(s.sample({0.0, -1.4, 0.2}).unscanned);
  EXPECT_FALSE(s.sample({0.0, 0.0, 0.5}).unscanned);    // above the middle: measured
  EXPECT_NEAR(s.distance({0.0, 0.0, 0.5}), 0.5, 1e-9);
  EXPECT_FALSE(s.sample({0.9, 0.0, 0.01}).unscanned);   // near the edge, over the patch
}

// Points uniform by area on the sphere of radius R about the origin, z >= z_cut.
CloudPoints random_sphere(double R, double z_cut, std::size_t n, Rng& rng) {
  std::vector<Eigen::Vector3d> v;
  while (v.size() < n) {
    const double z = rng.range(-1.0, 1.0), a = 2 * std::numbers::pi * rng.uniform();
    const double s = std::sqrt(1 - z * z);
    if (R * z >= z_cut) v.emplace_back(R * s * std::cos(a), R * s * std::sin(a), R * z);
  }
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

TEST(ScanSurface, ARandomlySampledClosedSurfaceHasNoBoundary) {
  // Random sampling leaves wide angular gaps among a point's nearest few: with 15
  // neighbours, a gap over 90° in one point of four. A closed surface has no boundary,
  // so a query from inside it (a cap over a leg's interior, a filled hole) is measured.
  Rng rng(11);
  const CloudPoints pts = random_sphere(5.0, -10.0, 40000, rng);
  const ScanSurface s(pts);
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < s.size(); ++i) flagged += s.on_boundary(i) ? 1 : 0;
  EXPECT_LT(static_cast<double>(flagged), 0.003 * static_cast<double>(s.size())) << flagged;
  std::size_t edge = 0;
  for (std::size_t i = 0; i < s.size(); ++i) edge += s.on_edge(i) ? 1 : 0;
  EXPECT_LT(static_cast<double>(edge), 0.0005 * static_cast<double>(s.size())) << edge;
  std::size_t unscanned = 0;
  for (int i = 0; i < 400; ++i) {
    Eigen::Vector3d d(rng.sym(1), rng.sym(1), rng.sym(1));
    const double r = 4.8 * rng.uniform();  // anywhere inside
    if (d.norm() < 0.1) continue;
    const ScanSample m = s.sample(r * d.normalized());
    unscanned += m.unscanned ? 1 : 0;
    EXPECT_NEAR(m.distance, 5.0 - r, 0.06 + 0.02 * (5.0 - r));
  }
  EXPECT_EQ(unscanned, 0u);
}

TEST(ScanSurface, ARandomlySampledOpenRimIsFoundAndTheCapAcrossItIsUnscanned) {
  // The upper half of a sphere, sampled at random: open along its equator. The disc that
  // closes it faces no scan data; a point inside the dome, off that disc, faces the dome.
  Rng rng(13);
  const CloudPoints pts = random_sphere(5.0, 0.0, 20000, rng);
  const ScanSurface s(pts);
  std::size_t rim = 0, rim_flagged = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (pts(static_cast<Eigen::Index>(i), 2) < 0.05) {
      ++rim;
      rim_flagged += s.on_boundary(i) ? 1 : 0;
    }
  ASSERT_GT(rim, 20u);
  EXPECT_GT(rim_flagged, rim / 3) << rim_flagged << " of " << rim;
  // (Near its centre every point of the dome is about as near as the rim; within a rim
  // point's neighbourhood, about 0.2 mm here, the disc is measured
  // against the rim's own plane: it is that close to the data.)
  std::size_t cap_unscanned = 0, cap_samples = 0;
  for (int i = 0; i < 200; ++i) {
    const double r = 2.0 + 2.3 * rng.uniform(), a = 2 * std::numbers::pi * rng.uniform();
    ++cap_samples;
    const Eigen::Vector3d q(r * std::cos(a), r * std::sin(a), 0.0);
    const bool u = s.sample(q).unscanned;
    cap_unscanned += u ? 1 : 0;
    EXPECT_TRUE(u) << q.transpose() << " nearest " << s.nearest(q).transpose();
  }
  EXPECT_EQ(cap_unscanned, cap_samples);
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d d(rng.sym(1), rng.sym(1), rng.range(0.3, 1.0));
    const double r = 3.0 * rng.uniform();
    EXPECT_FALSE(s.sample(r * d.normalized() + Eigen::Vector3d(0, 0, 1.0)).unscanned);
  }
}

// fit_all() also finds each point's distance to the scan's boundary, and sample() then
// skips its wider look where no boundary point can be among the query's neighbours: the
// answers must be those of the lazily fitted model, near the open rim and far from it.
TEST(ScanSurface, FittingAllAtOnceGivesTheSameAnswers) {
  Rng rng(29);
  const CloudPoints pts = random_sphere(5.0, 0.0, 20000, rng);  // a dome, open at its rim
  const ScanSurface lazy(pts), all(pts);
  all.fit_all();
  std::size_t unscanned = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d q(rng.sym(7.0), rng.sym(7.0), rng.range(-1.5, 6.5));
    const ScanSample a = lazy.sample(q), b = all.sample(q);
    EXPECT_EQ(a.distance, b.distance) << q.transpose();
    EXPECT_EQ(a.unscanned, b.unscanned) << q.transpose();
    unscanned += a.unscanned ? 1 : 0;
  }
  EXPECT_GT(unscanned, 100u);  // the rim's openings were asked about too
}

TEST(ScanSurface, PastTheNoisyEdgeOfARandomPatchIsUnscanned) {
  // A square patch sampled at random, with noise across it as large as a tenth of the
  // spacing: past its edges, in its plane, nothing was scanned; over it, a sample is
  // measured.
  Rng rng(17);
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 4000; ++i) v.emplace_back(rng.sym(1.0), rng.sym(1.0), rng.sym(0.003));
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  for (int i = 0; i < 200; ++i) {
    const double t = rng.sym(0.8), out = 1.2 + 0.5 * rng.uniform(), z = rng.sym(0.05);
    const int side = static_cast<int>(rng.index(4));
    const Eigen::Vector3d q = side == 0 ? Eigen::Vector3d(out, t, z)
                              : side == 1 ? Eigen::Vector3d(-out, t, z)
                              : side == 2 ? Eigen::Vector3d(t, out, z)
                                          : Eigen::Vector3d(t, -out, z);
    EXPECT_TRUE(s.sample(q).unscanned) << q.transpose();
  }
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(rng.sym(0.8), rng.sym(0.8), rng.range(0.05, 0.5));
    EXPECT_FALSE(s.sample(q).unscanned) << q.transpose();
    EXPECT_NEAR(s.distance(q), q.z(), 0.005);
  }
}

TEST(ScanSurface, BesideTheBlurredBottomEdgeOfASteepFaceIsUnscanned) {
  // The thesis trihedron's faces: rows 0.01 mm apart up a steep face, points 0.03 mm
  // apart along them, noise of ±0.01 mm on x, y and z, so the face's bottom edge (z 1)
  // is blurred over its lowest few rows and only some of them are flagged. The cap that
  // closes the open ring beside that edge, level with it, faces no scan data; the same
  // distance in front of the face, above its edge, is measured.
  Rng rng(19);
  const Eigen::Vector3d up(0, -0.24, 0.97);  // up the face (unit, in y and z)
  std::vector<Eigen::Vector3d> v;
  for (int row = 0; row < 120; ++row)
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d on = Eigen::Vector3d(0.03 * k - 0.6, 0.866, 1.0) + 0.0103 * row * up.normalized();
      v.push_back(on + Eigen::Vector3d(rng.sym(0.01), rng.sym(0.01), rng.sym(0.01)));
    }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  std::size_t measured = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d q(rng.sym(0.3), 0.866 + rng.range(0.05, 0.3), 1.0 + rng.sym(0.015));
    const ScanSample m = s.sample(q);
    if (!m.unscanned && m.distance > 0.05) ++measured;
  }
  EXPECT_EQ(measured, 0u);  // beyond 0.05 mm of the edge, none is measured
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(0, 0.97, 0.24).normalized();
    const Eigen::Vector3d q = Eigen::Vector3d(rng.sym(0.3), 0.866, 1.0) + rng.range(0.2, 1.0) * up.normalized() +
                              rng.range(0.1, 0.3) * n;
    EXPECT_FALSE(s.sample(q).unscanned) << q.transpose();
  }
}

TEST(ScanSurface, AFoldIsNotAnEdge) {
  // A leg meeting a body, as the cow's do: a vertical cylinder (radius 3, z -3..0) under
  // a horizontal face (z 0, sampled outside the cylinder: the leg's top is inside the
  // body), both at random, 40 points per mm², noise ±0.05 mm (about 0.4 of the spacing,
  // the cow's). The centroid test flags points along the fold; but the other face is
  // there, so none of them is on an edge, and a sample in the fold's corner, off both
  // faces, is measured, not "unscanned".
  Rng rng(23);
  constexpr double R = 3.0;
  std::vector<Eigen::Vector3d> v;
  auto jitter = [&] { return Eigen::Vector3d(rng.sym(0.05), rng.sym(0.05), rng.sym(0.05)); };
  while (v.size() < 40 * 50) {  // the face: a ring of radii 3..5 (50 mm²)
    const Eigen::Vector3d q(rng.sym(5.0), rng.sym(5.0), 0.0);
    const double r = q.head<2>().norm();
    if (r >= R && r <= 5.0) v.push_back(q + jitter());
  }
  for (int i = 0; i < 40 * 57; ++i) {  // the leg: 2πR × 3 (57 mm²)
    const double a = 2 * std::numbers::pi * rng.uniform(), z = -3.0 * rng.uniform();
    v.push_back(Eigen::Vector3d(R * std::cos(a), R * std::sin(a), z) + jitter());
  }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  std::size_t at_fold = 0, flagged = 0, edge = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d p = pts.row(static_cast<Eigen::Index>(i)).transpose();
    if (std::fabs(p.head<2>().norm() - R) > 0.4 || std::fabs(p.z()) > 0.4) continue;
    ++at_fold;
    flagged += s.on_boundary(i) ? 1 : 0;
    edge += s.on_edge(i) ? 1 : 0;
  }
  ASSERT_GT(at_fold, 100u);
  EXPECT_GE(flagged, 4u) << "the fold must trip the centroid test for this to test anything";
  EXPECT_EQ(edge, 0u) << flagged << " flagged of " << at_fold;
  for (int i = 0; i < 100; ++i) {
    const double a = 2 * std::numbers::pi * rng.uniform();
    const double r = R + rng.range(0.1, 0.3), z = -rng.range(0.1, 0.3);
    EXPECT_FALSE(s.sample({r * std::cos(a), r * std::sin(a), z}).unscanned);
  }
}

}  // namespace
}  // namespace cloudrp
