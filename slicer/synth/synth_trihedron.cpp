#include "slicer/synth/synth_trihedron.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/synth/param_steps.h"
#include "slicer/synth/uniform_random.h"

namespace cloudrp {

CloudPoints synth_trihedron(const TrihedronParams& p) {
  using std::numbers::pi;
  UniformRandom rnd(p.seed);
  std::vector<Eigen::Vector3d> pts;

  const std::size_t nb = param_steps(-pi / 2, pi / 6, p.beta_step);
  const std::size_t na = param_steps(0.0, 2 * pi, p.alpha_step);
  pts.reserve(nb * na);
  for (std::size_t i = 0; i < nb; ++i) {
    const double b = -pi / 2 + static_cast<double>(i) * p.beta_step;
    for (std::size_t j = 0; j < na; ++j) {
      const double a = static_cast<double>(j) * p.alpha_step;
      const double tx = rnd.uniform(-p.sphere_noise, p.sphere_noise);
      const double ty = rnd.uniform(-p.sphere_noise, p.sphere_noise);
      pts.emplace_back(2 * std::cos(b) * std::cos(a) + tx, 2 * std::cos(b) * std::sin(a) + ty,
                       2 * std::sin(b));
    }
  }

  const Eigen::Vector3d A(0, -1.732, 1), B(-1.5, 0.866, 1), C(1.5, 0.866, 1), D(0, 0, 4.464);
  const Eigen::Vector3d E(0, 0, 1);
  const double ed = (D - E).norm();
  const std::size_t planes = param_steps(0.0, ed, p.plane_step);
  const std::size_t ns = param_steps(0.0, 1.0, p.segment_step);
  for (std::size_t k = 0; k < planes; ++k) {
    // ABC is perpendicular to ED, so the plane at distance t from E cuts each edge from
    // the base towards D at the same fraction s = t / |ED|.
    const double s = static_cast<double>(k) * p.plane_step / ed;
    const Eigen::Vector3d O = A + s * (D - A), P = B + s * (D - B), Q = C + s * (D - C);
    const Eigen::Vector3d seg[3][2] = {{O, P}, {P, Q}, {Q, O}};
    for (const auto& sg : seg)
      for (std::size_t m = 0; m < ns; ++m) {
        const double al = std::min(1.0, static_cast<double>(m) * p.segment_step);
        Eigen::Vector3d q = al * sg[0] + (1 - al) * sg[1];
        for (int c = 0; c < 3; ++c) q[c] += rnd.uniform(-p.trihedron_noise, p.trihedron_noise);
        pts.push_back(q);
      }
  }
  CloudPoints out(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return out;
}

}  // namespace cloudrp
