#include "slicer/synth/synth_four_spheres.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/synth/param_steps.h"
#include "slicer/synth/uniform_random.h"

namespace cloudrp {

namespace {

Eigen::Matrix3d rot_y(double deg) {
  return Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY())
      .toRotationMatrix();
}

}  // namespace

CloudPoints synth_four_spheres(const FourSpheresParams& p) {
  using std::numbers::pi;
  UniformRandom rnd(p.seed);
  std::vector<Eigen::Vector3d> pts;
  std::vector<int> surface;  // 0 = big sphere, 1..3 = domes

  const std::size_t na = param_steps(0.0, 2 * pi, p.alpha_step);
  const std::size_t nb_big = param_steps(-pi / 2, pi / 2, p.beta_step);
  for (std::size_t i = 0; i < nb_big; ++i) {
    const double b = -pi / 2 + static_cast<double>(i) * p.beta_step;
    for (std::size_t j = 0; j < na; ++j) {
      const double a = static_cast<double>(j) * p.alpha_step;
      const double tx = rnd.uniform(-p.big_noise, p.big_noise);
      const double ty = rnd.uniform(-p.big_noise, p.big_noise);
      pts.emplace_back(2 * std::cos(b) * std::cos(a) + tx, 2 * std::cos(b) * std::sin(a) + ty,
                       2 * std::sin(b));
      surface.push_back(0);
    }
  }
  const std::array<Eigen::Matrix3d, 3> rot = {rot_y(0.0), rot_y(-60.0), rot_y(120.0)};
  std::array<Eigen::Vector3d, 3> centre, axis;
  const Eigen::Vector3d lift(0, 0, p.lift);
  const std::size_t nb_dome = param_steps(0.0, pi / 2, p.beta_step);
  for (int d = 0; d < 3; ++d) {
    centre[d] = rot[d] * lift;
    axis[d] = rot[d] * Eigen::Vector3d::UnitZ();
    for (std::size_t i = 0; i < nb_dome; ++i) {
      const double b = static_cast<double>(i) * p.beta_step;
      for (std::size_t j = 0; j < na; ++j) {
        const double a = static_cast<double>(j) * p.alpha_step;
        const double tx = rnd.uniform(-p.dome_noise, p.dome_noise);
        const double ty = rnd.uniform(-p.dome_noise, p.dome_noise);
        const Eigen::Vector3d basic(std::cos(b) * std::cos(a) + tx,
                                    std::cos(b) * std::sin(a) + ty, std::sin(b));
        pts.push_back(rot[d] * (basic + lift));
        surface.push_back(d + 1);
      }
    }
  }

  auto inside = [&](const Eigen::Vector3d& q, int solid) {
    if (solid == 0) return q.squaredNorm() < 4.0;
    const int d = solid - 1;
    const Eigen::Vector3d r = q - centre[d];
    return r.squaredNorm() < 1.0 && r.dot(axis[d]) > 0.0;
  };
  std::vector<Eigen::Index> keep;
  keep.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool hidden = false;
    for (int s = 0; s < 4 && !hidden; ++s)
      if (s != surface[i]) hidden = inside(pts[i], s);
    if (!hidden) keep.push_back(static_cast<Eigen::Index>(i));
  }
  CloudPoints out(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = pts[static_cast<std::size_t>(keep[k])].transpose();
  return out;
}

}  // namespace cloudrp
