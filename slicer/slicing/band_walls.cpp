#include "slicer/slicing/band_walls.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "slicer/geometry/clean_contours.h"
#include "slicer/geometry/distance_transform.h"
#include "slicer/geometry/grid_components.h"
#include "slicer/geometry/raster_region.h"
#include "slicer/geometry/region_ops.h"
#include "slicer/slicing/sort_loops.h"

namespace cloudrp {

namespace {

constexpr int kNone = -1;

// A grid of cells over the wall points (ε/4, at most ~4M cells, as raster_region), the
// cells holding a point as seeds.
class BandGrid {
 public:
  BandGrid(const std::vector<Eigen::Vector2d>& pts, double cell, double max_radius) : cell_(cell) {
    Eigen::Vector2d lo = pts[0], hi = pts[0];
    for (const auto& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (;;) {
      margin_ = static_cast<int>(std::ceil(max_radius / cell_)) + 2;
      nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_)) + 1 + 2 * margin_;
      ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_)) + 1 + 2 * margin_;
      if (static_cast<double>(nx_) * ny_ <= 4.0e6) break;
      cell_ *= 1.5;
    }
    origin_ = lo - Eigen::Vector2d::Constant(margin_ * cell_);
    std::vector<std::uint8_t> seen(size(), 0);
    for (const auto& p : pts) {
      const int x = std::clamp(static_cast<int>((p.x() - origin_.x()) / cell_), 0, nx_ - 1);
      const int y = std::clamp(static_cast<int>((p.y() - origin_.y()) / cell_), 0, ny_ - 1);
      std::uint8_t& s = seen[at(x, y)];
      if (!s) seeds_.push_back({x, y});
      s = 1;
    }
  }
  double cell() const { return cell_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t size() const { return static_cast<std::size_t>(nx_) * ny_; }
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }
  const Eigen::Vector2d& origin() const { return origin_; }

  // Step 1: the cells within r cells of a seed (a disc: a square's closing would not
  // join the points of a diagonal band at all). From the seeds' distance transform, which
  // is computed once for all radii.
  std::vector<std::uint8_t> dilate(int r) const {
    if (seed_distance_.empty()) {
      std::vector<std::uint8_t> seeds(size(), 0);
      for (const auto& [x, y] : seeds_) seeds[at(x, y)] = 1;
      seed_distance_ = squared_distance_cells(seeds, nx_, ny_);
    }
    std::vector<std::uint8_t> on(size(), 0);
    const double r2 = static_cast<double>(r) * r;
    for (std::size_t i = 0; i < size(); ++i) on[i] = seed_distance_[i] <= r2;
    return on;
  }

  // The cells whose disc of r cells lies inside `region` (the erosion matching dilate).
  std::vector<std::uint8_t> erode(const std::vector<std::uint8_t>& region, int r) const {
    std::vector<std::uint8_t> outside(size());
    for (std::size_t i = 0; i < size(); ++i) outside[i] = !region[i];
    const std::vector<double> d = squared_distance_cells(outside, nx_, ny_);
    std::vector<std::uint8_t> out(size());
    const double r2 = static_cast<double>(r) * r;
    for (std::size_t i = 0; i < size(); ++i) out[i] = d[i] > r2;
    return out;
  }

  // Connected components of the cells whose state is `state` (4-connected for empty
  // cells, 8-connected for band cells, so that the two partitions nest properly).
  // Returns the label per cell (kNone for the other state) and the count.
  int label(const std::vector<std::uint8_t>& on, std::uint8_t state, std::vector<int>& lab) const {
    return label_grid_components(on, nx_, ny_, state, state != 0, lab);
  }

 private:
  double cell_;
  Eigen::Vector2d origin_;
  int margin_ = 0, nx_ = 0, ny_ = 0;
  std::vector<std::pair<int, int>> seeds_;
  mutable std::vector<double> seed_distance_;  // squared, cells²; filled on first use
};

// Steps 2 and 3 for one dilation radius: the material the band encloses, at the band's
// middle. Empty when the band encloses nothing.
Paths material_at_radius(const BandGrid& g, int r, double tol) {
  std::vector<std::uint8_t> on = g.dilate(r);
  const double cell = g.cell();
  // The band's mean width, 2·area / boundary length.
  std::size_t band_cells = 0, band_edges = 0;
  for (int y = 0; y < g.ny(); ++y)
    for (int x = 0; x < g.nx(); ++x) {
      if (!on[g.at(x, y)]) continue;
      ++band_cells;
      band_edges += (x == 0 || !on[g.at(x - 1, y)]) + (x + 1 == g.nx() || !on[g.at(x + 1, y)]) +
                    (y == 0 || !on[g.at(x, y - 1)]) + (y + 1 == g.ny() || !on[g.at(x, y + 1)]);
    }
  if (band_edges == 0) return {};
  const double width = 2.0 * static_cast<double>(band_cells) * cell / static_cast<double>(band_edges);

  // Openings smaller than the band is wide (pockets between rows of points) are band.
  std::vector<int> off;
  const int n_off = g.label(on, 0, off);
  {
    std::vector<std::size_t> area(n_off, 0), edges(n_off, 0);
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const int l = off[g.at(x, y)];
        if (l == kNone) continue;
        ++area[l];
        edges[l] += (x > 0 && on[g.at(x - 1, y)]) + (x + 1 < g.nx() && on[g.at(x + 1, y)]) +
                    (y > 0 && on[g.at(x, y - 1)]) + (y + 1 < g.ny() && on[g.at(x, y + 1)]);
      }
    const int outside = off[0];  // the grid's margin is empty
    for (std::size_t i = 0; i < g.size(); ++i) {
      const int l = off[i];
      if (l == kNone || l == outside) continue;
      const double a = static_cast<double>(area[l]) * cell * cell;
      const double w = edges[l] ? 2.0 * a / (static_cast<double>(edges[l]) * cell) : 0.0;
      if (a < width * width || w < 0.5 * width) on[i] = 1;
    }
  }
  const int n_off2 = g.label(on, 0, off);
  std::vector<int> band;
  const int n_band = g.label(on, 1, band);
  if (n_band == 0 || n_off2 < 2) return {};

  // The nesting as a tree of components: empty (outside) – band – material – band – void …
  // Neighbours across each cell edge.
  std::vector<std::vector<int>> band_next(n_band), off_next(n_off2);
  auto link = [&](int b, int o) {
    if (band_next[b].empty() || band_next[b].back() != o) band_next[b].push_back(o);
    if (off_next[o].empty() || off_next[o].back() != b) off_next[o].push_back(b);
  };
  for (int y = 0; y < g.ny(); ++y)
    for (int x = 0; x + 1 < g.nx(); ++x) {
      const std::size_t i = g.at(x, y), j = g.at(x + 1, y);
      if (band[i] != kNone && off[j] != kNone) link(band[i], off[j]);
      if (off[i] != kNone && band[j] != kNone) link(band[j], off[i]);
    }
  for (int y = 0; y + 1 < g.ny(); ++y)
    for (int x = 0; x < g.nx(); ++x) {
      const std::size_t i = g.at(x, y), j = g.at(x, y + 1);
      if (band[i] != kNone && off[j] != kNone) link(band[i], off[j]);
      if (off[i] != kNone && band[j] != kNone) link(band[j], off[i]);
    }
  for (auto& v : band_next) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  for (auto& v : off_next) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  // Levels by breadth-first search from the outside: band pieces odd, empty parts even;
  // an empty part at level 2 (mod 4) is material, at 0 (mod 4) void.
  std::vector<int> off_level(n_off2, kNone), band_level(n_band, kNone);
  std::vector<int> queue{off[0]};
  off_level[off[0]] = 0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int o = queue[q];
    for (const int b : off_next[o]) {
      if (band_level[b] != kNone) continue;
      band_level[b] = off_level[o] + 1;
      for (const int o2 : band_next[b])
        if (off_level[o2] == kNone) {
          off_level[o2] = band_level[b] + 1;
          queue.push_back(o2);
        }
    }
  }
  std::vector<char> material(n_off2, 0), kept_band(n_band, 0);
  bool any = false;
  for (int o = 0; o < n_off2; ++o)
    if (off_level[o] != kNone && off_level[o] % 4 == 2) {
      material[o] = 1;
      any = true;
      for (const int b : off_next[o]) kept_band[b] = 1;
    }
  if (!any) return {};
  std::vector<std::uint8_t> filled(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i)
    filled[i] = (off[i] != kNone && material[off[i]]) || (band[i] != kNone && kept_band[band[i]]);
  // Step 3: eroded by the same disc that dilated the points. The result is the material
  // closed over the points (it keeps every point's cell, and so a sampled corner); its
  // boundary lies at the points' outer spread, the band's noise left to the centring.
  CellGrid eroded{g.nx(), g.ny(), g.origin(), cell, g.erode(filled, r)};
  // The traced boundary is oriented (raster_region.h); a positive union makes it valid
  // in O(n log n) (clean_contours' nesting test is quadratic in the loop count).
  return drop_slivers(region_union(to_paths(trace_cells(std::move(eroded))), {}), 0.5 * tol);
}

}  // namespace

Paths band_walls(const std::vector<Eigen::Vector2d>& fit, const BandWallsParams& p) {
  if (fit.size() < 8 || !(p.tol > 0) || p.attempts < 1) return {};
  const double r0 = std::max(0.25 * p.tol, 2.7 * typical_spacing(fit, p.tol));
  const double r_max = std::min(r0 * std::ldexp(1.0, p.attempts - 1), 8.0 * p.tol);
  const BandGrid grid(fit, 0.25 * p.tol, r_max);
  // The smallest radius that closes the bands gives material; the next may close the band
  // of a hole as well (one loop more), or join two walls (fewer).
  Paths best;
  bool found = false;  // a radius gave material: the next one is the last tried
  for (double radius = r0; radius <= r_max * (1 + 1e-9); radius *= 2.0) {
    const int r = std::max(1, static_cast<int>(std::lround(radius / grid.cell())));
    Paths material = material_at_radius(grid, r, p.tol);
    const bool has_material = region_area_mm2(material) > p.tol * p.tol;
    if (has_material && material.size() > best.size()) best = std::move(material);
    if (found) break;
    found = has_material;
  }
  return best;
}

}  // namespace cloudrp
