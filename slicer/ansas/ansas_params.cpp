#include "slicer/ansas/ansas_params.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "slicer/ansas/linearity.h"
#include "slicer/geometry/point_grid.h"

namespace cloudrp::ansas {
namespace {

constexpr int kMaxSamples = 256;
constexpr int kSpacingNeighbour = 10;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double bbox_diagonal(const std::vector<Vec2>& pts) {
  if (pts.empty()) return 0.0;
  Vec2 lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

std::size_t sample_stride(std::size_t n) {
  return std::max<std::size_t>(1, n / static_cast<std::size_t>(kMaxSamples));
}

// Spacing along the band: 2 r_k / k, r_k the median distance to the k-th neighbour.
double estimate_spacing(const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 2) return 0.0;
  const double diag = bbox_diagonal(pts);
  if (!(diag > 0.0)) return 0.0;
  const double guess = 4.0 * diag / static_cast<double>(n);
  const PointGrid grid(pts, guess * 4.0);
  const int k = std::min<int>(kSpacingNeighbour, static_cast<int>(n) - 1);
  std::vector<double> rk;
  std::vector<int> idx;
  std::vector<double> d;
  for (std::size_t s = 0; s < n; s += sample_stride(n)) {
    double r = guess;
    for (int tries = 0; tries < 40; ++tries, r *= 2.0) {
      idx.clear();
      grid.for_each_any(pts[s], r, [&](int i) { idx.push_back(i); });
      if (static_cast<int>(idx.size()) > k) break;
    }
    if (static_cast<int>(idx.size()) <= k) continue;
    d.clear();
    for (int i : idx) d.push_back((pts[static_cast<std::size_t>(i)] - pts[s]).norm());
    std::nth_element(d.begin(), d.begin() + k, d.end());
    rk.push_back(d[static_cast<std::size_t>(k)]);
  }
  return 2.0 * median(rk) / static_cast<double>(k);
}

bool finite_positive(const std::optional<double>& v) {
  return !v || (std::isfinite(*v) && *v > 0.0);
}

}  // namespace

double AnsasResolved::rho_low_at(double lambda1) const {
  if (fixed_bounds) return rho_low;
  return std::max(kRhoFloor, rho_bound_for_variance(lambda1, lambda2_low));
}

double AnsasResolved::rho_high_at(double lambda1) const {
  if (fixed_bounds) return rho_high;
  return std::max(rho_low_at(lambda1), rho_bound_for_variance(lambda1, lambda2_high));
}

double estimate_band_half_width(const std::vector<Vec2>& pts, double r) {
  const std::size_t n = pts.size();
  if (n < 6 || !(r > 0.0)) return 0.0;
  const PointGrid grid(pts, r);
  std::vector<double> h;
  std::vector<int> idx;
  for (std::size_t s = 0; s < n; s += sample_stride(n)) {
    idx.clear();
    grid.for_each_any(pts[s], r, [&](int i) { idx.push_back(i); });
    if (idx.size() < 6) continue;
    const Linearity lin = linearity(pts, idx);
    const Vec2 t = lin.direction, nrm(-t.y(), t.x());
    // Least squares v = a + b u + c u^2 in the principal frame, u scaled to [-1, 1].
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (int i : idx) {
      const Vec2 d = pts[static_cast<std::size_t>(i)] - lin.centroid;
      const double u = d.dot(t) / r, v = d.dot(nrm);
      const Eigen::Vector3d row(1.0, u, u * u);
      ata += row * row.transpose();
      atb += row * v;
    }
    const Eigen::Vector3d coef = ata.ldlt().solve(atb);
    double ss = 0.0;
    for (int i : idx) {
      const Vec2 d = pts[static_cast<std::size_t>(i)] - lin.centroid;
      const double u = d.dot(t) / r, v = d.dot(nrm);
      const double res = v - (coef[0] + coef[1] * u + coef[2] * u * u);
      ss += res * res;
    }
    const double dof = static_cast<double>(idx.size()) - 3.0;
    h.push_back(std::sqrt(3.0 * ss / dof));
  }
  return median(std::move(h));
}

AnsasResolved resolve_ansas_params(const std::vector<Vec2>& pts, double epsilon,
                                   double spacing, const AnsasParams& p) {
  if (!(std::isfinite(epsilon) && epsilon > 0.0))
    throw std::invalid_argument("ansas: tolerance eps must be positive and finite");
  if (!std::isfinite(spacing))
    throw std::invalid_argument("ansas: spacing must be finite (<= 0 means estimate)");
  if (!finite_positive(p.initial_radius) || !finite_positive(p.radius_increment) ||
      !finite_positive(p.min_radius) || !finite_positive(p.max_radius) ||
      !finite_positive(p.link_distance))
    throw std::invalid_argument("ansas: radii and distances must be positive and finite");
  if (p.noise_half_width && !(std::isfinite(*p.noise_half_width) && *p.noise_half_width >= 0.0))
    throw std::invalid_argument("ansas: noise_half_width must be >= 0 and finite");
  if (p.rho_low.has_value() != p.rho_high.has_value())
    throw std::invalid_argument("ansas: give both rho_low and rho_high, or neither");
  if (p.rho_low && !(*p.rho_low > 0.0 && *p.rho_low <= *p.rho_high && *p.rho_high < 1.0))
    throw std::invalid_argument("ansas: need 0 < rho_low <= rho_high < 1");
  if (p.min_points && *p.min_points < 2)
    throw std::invalid_argument("ansas: min_points must be >= 2");
  if (!(p.accept_fraction > 0.0 && p.accept_fraction <= 1.0) ||
      !(p.sweep_fraction > 0.0 && p.sweep_fraction <= p.accept_fraction))
    throw std::invalid_argument("ansas: need 0 < sweep_fraction <= accept_fraction <= 1");
  if (!(p.corner_angle_deg > 0.0 && p.corner_angle_deg < 180.0) || p.max_iterations < 1)
    throw std::invalid_argument("ansas: corner_angle_deg in (0, 180), max_iterations >= 1");

  AnsasResolved r;
  r.epsilon = epsilon;
  r.spacing = spacing > 0.0 ? spacing : estimate_spacing(pts);
  if (!(r.spacing > 0.0)) r.spacing = epsilon * 0.1;  // degenerate input: any scale works
  const double sp = r.spacing;
  if (p.noise_half_width) {
    r.noise_half_width = *p.noise_half_width;
  } else {
    // A second pass only if the band is wider than the first fit radius can see.
    const double r0 = std::max(3.0 * sp, 1.5 * epsilon);
    const double w0 = estimate_band_half_width(pts, r0);
    r.noise_half_width = 3.0 * w0 > r0 ? estimate_band_half_width(pts, 3.0 * w0) : w0;
  }
  const double w = r.noise_half_width;
  r.initial_radius = p.initial_radius ? *p.initial_radius
                                      : std::max({2.5 * w, 2.5 * sp, std::min(2.0 * epsilon, 15.0 * sp)});
  r.min_points = p.min_points ? *p.min_points
                              : std::clamp(static_cast<int>(r.initial_radius / sp), 5, 30);
  r.min_radius = p.min_radius ? *p.min_radius
                              : std::min(r.initial_radius, std::max(2.5 * w, 2.0 * sp));
  r.max_radius = p.max_radius ? *p.max_radius : std::max(0.5 * bbox_diagonal(pts), r.initial_radius);
  r.min_radius = std::min(r.min_radius, r.initial_radius);
  r.max_radius = std::max(r.max_radius, r.initial_radius);
  r.radius_increment = p.radius_increment ? *p.radius_increment : 0.0;
  r.link_distance = p.link_distance ? *p.link_distance : std::max(r.initial_radius, 4.0 * sp);
  r.accept_distance = p.accept_fraction * epsilon;
  r.sweep_radius = p.sweep_fraction * epsilon;
  r.cos_corner = std::cos(p.corner_angle_deg * std::numbers::pi / 180.0);
  r.max_iterations = p.max_iterations;
  r.seed = p.seed;
  if (p.rho_low) {
    r.fixed_bounds = true;
    r.rho_low = *p.rho_low;
    r.rho_high = *p.rho_high;
  }
  const double budget = std::max(0.85 * epsilon - w, 0.2 * epsilon);
  r.lambda2_low = w * w / 3.0 + budget * budget / 5.0;
  r.lambda2_high = w * w / 3.0 + budget * budget / 20.0;
  return r;
}

}  // namespace cloudrp::ansas
