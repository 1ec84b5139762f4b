#include "slicer/synth/synth_sphere.h"

#include <cmath>
#include <numbers>

#include "slicer/synth/param_steps.h"
#include "slicer/synth/uniform_random.h"

namespace cloudrp {

CloudPoints synth_sphere(const SphereParams& p) {
  using std::numbers::pi;
  const std::size_t nb = param_steps(-pi / 2, pi / 2, p.beta_step);
  const std::size_t na = param_steps(0.0, 2 * pi, p.alpha_step);
  UniformRandom rnd(p.seed);
  CloudPoints out(static_cast<Eigen::Index>(nb * na), 3);
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const double beta = -pi / 2 + static_cast<double>(i) * p.beta_step;
    for (std::size_t j = 0; j < na; ++j) {
      const double alpha = static_cast<double>(j) * p.alpha_step;
      const double tx = rnd.uniform(-p.noise, p.noise);
      const double ty = rnd.uniform(-p.noise, p.noise);
      out(k, 0) = p.radius * std::cos(beta) * std::cos(alpha) + tx;
      out(k, 1) = p.radius * std::cos(beta) * std::sin(alpha) + ty;
      out(k, 2) = p.radius * std::sin(beta);
      ++k;
    }
  }
  return out;
}

}  // namespace cloudrp
