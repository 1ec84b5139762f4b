#include "slicer/geometry/region_ops.h"

#include <cmath>

#include <polyclipping/clipper.hpp>

#include <algorithm>

namespace cloudrp {

namespace {

ClipperLib::Paths to_clipper(const Paths& in) {
  ClipperLib::Paths out;
  out.reserve(in.size());
  for (const Path& p : in) {
    ClipperLib::Path cp;
    cp.reserve(p.size());
    for (const Point2& q : p) cp.emplace_back(q.x, q.y);
    out.push_back(std::move(cp));
  }
  return out;
}

Paths from_clipper(const ClipperLib::Paths& in) {
  Paths out;
  for (const ClipperLib::Path& cp : in) {
    if (cp.size() < 3) continue;
    Path p;
    p.reserve(cp.size());
    for (const ClipperLib::IntPoint& ip : cp) p.push_back({ip.X, ip.Y});
    if (signed_area2(p) != 0) out.push_back(std::move(p));
  }
  sort_contours(out);
  return out;
}

Paths run(ClipperLib::ClipType op, const Paths& a, const Paths& b) {
  ClipperLib::Clipper c;
  c.StrictlySimple(true);
  c.AddPaths(to_clipper(a), ClipperLib::ptSubject, true);
  c.AddPaths(to_clipper(b), ClipperLib::ptClip, true);
  ClipperLib::Paths sol;
  c.Execute(op, sol, ClipperLib::pftPositive, ClipperLib::pftPositive);
  return from_clipper(sol);
}

}  // namespace

Paths region_union(const Paths& a, const Paths& b) {
  if (b.empty() && a.empty()) return {};
  return run(ClipperLib::ctUnion, a, b);
}

Paths region_difference(const Paths& a, const Paths& b) {
  if (b.empty() || a.empty()) return a;
  return run(ClipperLib::ctDifference, a, b);
}

double loop_length_mm(const Path& loop) {
  double len = 0.0;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i) {
    const Point2& a = loop[i];
    const Point2& b = loop[(i + 1) % n];
    len += std::hypot(to_mm(b.x - a.x), to_mm(b.y - a.y));
  }
  return len;
}

double loops_length_mm(const Paths& loops) {
  double len = 0.0;
  for (const Path& p : loops) len += loop_length_mm(p);
  return len;
}

double region_area_mm2(const Paths& region) {
  double a = 0.0;
  for (const Path& p : region) a += signed_area_mm2(p);
  return a;
}

double mean_width_mm(const Path& loop) {
  const double perimeter = loop_length_mm(loop);
  return perimeter > 0 ? 2.0 * std::fabs(signed_area_mm2(loop)) / perimeter : 0.0;
}

Paths drop_slivers(const Paths& region, double width_mm) {
  Paths kept;
  bool dropped = false;
  for (const Path& p : region) {
    if (mean_width_mm(p) < width_mm) {
      dropped = true;
    } else {
      kept.push_back(p);
    }
  }
  return dropped ? region_union(kept, {}) : region;
}

Paths offset_region(const Paths& region, double delta_mm) {
  if (region.empty() || delta_mm == 0.0) return region;
  ClipperLib::ClipperOffset off(2.0, 1e-3 * kCoordPerMm);  // arcs to within 1 µm
  off.AddPaths(to_clipper(region), ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  ClipperLib::Paths out;
  off.Execute(out, delta_mm * kCoordPerMm);
  return region_union(from_clipper(out), {});
}

Paths separate_touching(const Paths& region, double delta_mm) {
  if (region.empty()) return region;
  const double d = delta_mm * kCoordPerMm;
  auto offset = [&](const ClipperLib::Paths& in, double by) {
    ClipperLib::ClipperOffset off(2.0, d / 4.0);
    off.AddPaths(in, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
    ClipperLib::Paths out;
    off.Execute(out, by);
    return out;
  };
  // Opening (shrink, grow) parts pieces that touch; closing (grow, shrink) parts holes
  // that touch. Round joins, so the corners that touched do not come back to a point.
  ClipperLib::Paths p = offset(offset(offset(offset(to_clipper(region), -d), d), d), -d);
  ClipperLib::Clipper c;
  c.StrictlySimple(true);
  c.AddPaths(p, ClipperLib::ptSubject, true);
  ClipperLib::Paths sol;
  c.Execute(ClipperLib::ctUnion, sol, ClipperLib::pftPositive, ClipperLib::pftPositive);
  return from_clipper(sol);
}

void sort_contours(Paths& out) {
  auto key = [](const Path& p) {
    const Point2 m = *std::min_element(p.begin(), p.end(), [](const Point2& u, const Point2& v) {
      return u.x != v.x ? u.x < v.x : u.y < v.y;
    });
    return std::pair(m.x, m.y);
  };
  std::vector<std::pair<std::pair<coord_t, coord_t>, std::size_t>> keys;
  keys.reserve(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) keys.push_back({key(out[i]), i});
  std::sort(keys.begin(), keys.end());
  Paths sorted;
  sorted.reserve(out.size());
  for (auto& k : keys) sorted.push_back(std::move(out[k.second]));
  out.swap(sorted);
}

}  // namespace cloudrp
