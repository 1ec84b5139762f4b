#include "slicer/report/outlier_table.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "slicer/error/layered_solid.h"
#include "slicer/report/layer_table.h"

namespace cloudrp {

nlohmann::json outliers_json(const OutlierResult& o, const OutlierParams& p, const CloudPoints& pts,
                             const std::vector<double>* dist, std::size_t max_listed) {
  nlohmann::json j;
  j["mode"] = p.enabled ? "auto" : "off";
  j["count"] = o.size();
  j["isolated"] = o.isolated_count;
  j["small_cluster"] = o.cluster_count;
  j["clusters"] = o.clusters;
  j["rules"] = {{"k", o.k},
                {"median_knn_mm", o.median_knn_mm},
                {"mad_knn_mm", o.mad_knn_mm},
                {"isolated_mm", o.isolated_mm},
                {"local_factor", p.local_factor},
                {"link_mm", o.link_mm},
                {"cluster_points", o.cluster_points}};
  const std::size_t listed = std::min(o.size(), max_listed);
  j["listed"] = listed;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t t = 0; t < listed; ++t) {
    const auto i = static_cast<Eigen::Index>(o.index[t]);
    nlohmann::json e = {{"index", o.index[t]},
                        {"xyz", {pts(i, 0), pts(i, 1), pts(i, 2)}},
                        {"rule", outlier_rule_name(o.rule[t])},
                        {"mean_knn_mm", o.mean_knn_mm[t]}};
    if (dist) e["distance_to_part_mm"] = t < dist->size() ? json_number((*dist)[t]) : nlohmann::json();
    list.push_back(std::move(e));
  }
  j["points"] = std::move(list);
  return j;
}

std::vector<double> outlier_distances(const LayerStack& stack, const CloudPoints& pts) {
  std::vector<double> d(static_cast<std::size_t>(pts.rows()), std::numeric_limits<double>::infinity());
  if (stack.empty() || pts.rows() == 0) return d;
  const LayeredSolid solid(stack);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, pts.rows(), 64), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i)
      d[static_cast<std::size_t>(i)] = solid.distance(pts.row(i).transpose());
  });
  return d;
}

std::string outliers_breakdown(const OutlierResult& o) {
  std::string parts;
  if (o.isolated_count) parts = fmt::format("{} isolated", o.isolated_count);
  if (o.cluster_count)
    parts += fmt::format("{}{} in {} small cluster{}", parts.empty() ? "" : ", ", o.cluster_count,
                         o.clusters, o.clusters == 1 ? "" : "s");
  return parts;
}

std::string outliers_line(const OutlierResult& o) {
  if (o.empty()) return "";
  return fmt::format("{} point{} left out as outliers ({})", o.size(), o.size() == 1 ? "" : "s",
                     outliers_breakdown(o));
}

}  // namespace cloudrp
