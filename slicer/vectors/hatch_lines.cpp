#include "slicer/vectors/hatch_lines.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace cloudrp {

namespace {

struct Crossing {
  double t;    // position along the line, nm
  int delta;   // winding change when passing it in +t
};

// A kept piece of line k from t0 to t1 (t0 < t1), nm along the direction.
struct Piece {
  long long k;
  double t0, t1;
};

}  // namespace

double layer_hatch_angle(const ScanSettings& s, std::size_t index) {
  const double a = std::fmod(s.start_angle_deg + static_cast<double>(index) * s.rotation_deg, 180.0);
  return a < 0 ? a + 180.0 : a;
}

std::vector<Point2> hatch_lines(const Paths& region, const HatchPattern& pat) {
  std::vector<Point2> ends;
  if (region.empty() || !(pat.spacing_mm > 0)) return ends;
  const double th = pat.angle_deg * std::numbers::pi / 180.0;
  const double dx = std::cos(th), dy = std::sin(th);  // direction d
  const double nx = -dy, ny = dx;                     // normal n
  const double h = pat.spacing_mm * kCoordPerMm;

  std::map<long long, std::vector<Crossing>> lines;
  for (const Path& p : region) {
    for (std::size_t i = 0, n = p.size(); i < n; ++i) {
      const Point2& a = p[i];
      const Point2& b = p[(i + 1) % n];
      const double ax = static_cast<double>(a.x), ay = static_cast<double>(a.y);
      const double bx = static_cast<double>(b.x), by = static_cast<double>(b.y);
      const double sa = nx * ax + ny * ay, sb = nx * bx + ny * by;
      if (sa == sb) continue;  // along the lines: no crossing (half-open rule)
      const double ta = dx * ax + dy * ay, tb = dx * bx + dy * by;
      const long long k0 = static_cast<long long>(std::floor(std::min(sa, sb) / h)) - 1;
      const long long k1 = static_cast<long long>(std::ceil(std::max(sa, sb) / h)) + 1;
      for (long long k = k0; k <= k1; ++k) {
        const double c = static_cast<double>(k) * h;
        if ((sa <= c) == (sb <= c)) continue;
        const double u = (c - sa) / (sb - sa);
        // Going +n, the inside (left of the edge) lies behind in t: leaving it.
        lines[k].push_back({ta + u * (tb - ta), sb > sa ? -1 : +1});
      }
    }
  }

  std::vector<Piece> pieces;
  for (auto& [k, xs] : lines) {
    std::sort(xs.begin(), xs.end(), [](const Crossing& a, const Crossing& b) {
      return a.t != b.t ? a.t < b.t : a.delta > b.delta;
    });
    int w = 0;
    double start = 0.0;
    for (const Crossing& x : xs) {
      const int before = w;
      w += x.delta;
      if (before <= 0 && w > 0) {
        start = x.t;
      } else if (before > 0 && w <= 0 && x.t > start) {
        if (!pieces.empty() && pieces.back().k == k && pieces.back().t1 == start)
          pieces.back().t1 = x.t;  // touching end to end: one piece
        else
          pieces.push_back({k, start, x.t});
      }
    }
  }

  // Stripes: cut at multiples of the stripe width along t and regroup by stripe.
  std::vector<std::pair<long long, Piece>> ordered;  // (stripe, piece), stable by k, t
  if (pat.strategy == HatchStrategy::stripes && pat.stripe_width_mm > 0) {
    const double wdt = pat.stripe_width_mm * kCoordPerMm;
    for (const Piece& pc : pieces) {
      const long long j0 = static_cast<long long>(std::floor(pc.t0 / wdt));
      const long long j1 = static_cast<long long>(std::floor(pc.t1 / wdt));
      for (long long j = j0; j <= j1; ++j) {
        const double lo = std::max(pc.t0, static_cast<double>(j) * wdt);
        const double hi = std::min(pc.t1, static_cast<double>(j + 1) * wdt);
        if (hi > lo) ordered.push_back({j, {pc.k, lo, hi}});
      }
    }
    std::stable_sort(ordered.begin(), ordered.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  } else {
    for (const Piece& pc : pieces) ordered.push_back({0, pc});
  }

  auto point = [&](long long k, double t) {
    const double c = static_cast<double>(k) * h;
    return Point2{static_cast<coord_t>(std::llround(c * nx + t * dx)),
                  static_cast<coord_t>(std::llround(c * ny + t * dy))};
  };
  ends.reserve(2 * ordered.size());
  // Meander within each stripe (the whole region is one stripe): one direction per line,
  // flipped from one line to the next; a line's pieces in that direction.
  std::size_t i = 0;
  while (i < ordered.size()) {
    std::size_t stripe_end = i;
    while (stripe_end < ordered.size() && ordered[stripe_end].first == ordered[i].first) ++stripe_end;
    bool forward = true;
    std::size_t a = i;
    while (a < stripe_end) {
      std::size_t b = a;
      while (b < stripe_end && ordered[b].second.k == ordered[a].second.k) ++b;
      for (std::size_t q = 0; q < b - a; ++q) {
        const Piece& pc = ordered[forward ? a + q : b - 1 - q].second;
        const Point2 p0 = point(pc.k, forward ? pc.t0 : pc.t1);
        const Point2 p1 = point(pc.k, forward ? pc.t1 : pc.t0);
        if (p0 == p1) continue;
        ends.push_back(p0);
        ends.push_back(p1);
      }
      forward = !forward;
      a = b;
    }
    i = stripe_end;
  }
  return ends;
}

}  // namespace cloudrp
