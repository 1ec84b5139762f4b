// outlier_options.h — the stray-point options shared by `slice`, `check` and `info`
// (slicer/cloud/outliers.h says what the rules are):
//   --outliers auto|off        leave out stray points before slicing / measuring (default auto)
//   --outlier-distance MM      isolated: the threshold on the mean distance to the k nearest
//                              points (default: from the cloud's own spread)
//   --outlier-link MM          small clusters: the link radius of the components (default:
//                              8 point spacings)
//   --outlier-cluster N        small clusters: components of at most N points (default:
//                              max(100, 0.1 % of the points))
// Bad values are usage errors (CLI11 checks them: exit 2, one line).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstddef>
#include <exception>
#include <string>

#include "slicer/cloud/outliers.h"

namespace cloudrp::app {

struct OutlierOptions {
  std::string mode = "auto";
  double distance_mm = 0;
  double link_mm = 0;
  std::size_t cluster_points = 0;

  OutlierParams params() const {
    OutlierParams p;
    p.enabled = mode == "auto";
    p.distance_mm = distance_mm;
    p.link_mm = link_mm;
    p.cluster_points = cluster_points;
    return p;
  }
};

// with_mode false: the thresholds only (`info` always reports what auto would do).
// A length in mm that must be > 0 and finite, with a message that says so.
inline CLI::Validator positive_mm() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        double x = 0;
        std::size_t used = 0;
        try {
          x = std::stod(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || !(x > 0) || !std::isfinite(x)) return "'" + v + "' is not a length > 0 mm";
        return {};
      },
      "MM > 0");
}

inline void add_outlier_options(CLI::App& sub, OutlierOptions& o, bool with_mode = true) {
  if (with_mode)
    sub.add_option("--outliers", o.mode,
                   "stray points: auto (default) leaves out isolated points and small detached "
                   "clusters, and reports them; off keeps every point")
        ->check(CLI::IsMember({"auto", "off"}));
  sub.add_option("--outlier-distance", o.distance_mm,
                 "isolated points: mean distance to the 8 nearest points beyond this, mm "
                 "(default: median + 8 robust sigmas, at least 3x the median)")
      ->check(positive_mm());
  sub.add_option("--outlier-link", o.link_mm,
                 "small clusters: link radius of the connected components, mm (default 8 point spacings)")
      ->check(positive_mm());
  sub.add_option("--outlier-cluster", o.cluster_points,
                 "small clusters: components of at most this many points, points "
                 "(default max(100, 0.1% of the cloud))")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000000}));
}

}  // namespace cloudrp::app
