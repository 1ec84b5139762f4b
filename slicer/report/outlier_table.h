// outlier_table.h — the stray points a command left out, for the operator: the report's
// `outliers` object, shared by `cloudrp slice --report` and `cloudrp check --json` (the
// same function, so the two agree by construction), and their distances to the part.
//
// outliers_json(outliers, params, points_as_read, distance_to_part, max_listed):
//   mode ("auto" | "off"), count, isolated, small_cluster (points caught by each rule),
//   clusters (small components), rules {k, median_knn_mm, mad_knn_mm, isolated_mm,
//   local_factor, link_mm, cluster_points} as applied (outliers.h), listed (how many
//   points follow), and points: the first max_listed outliers, each {index (row in the
//   cloud file, from 0), xyz (mm, cloud coordinates as in the file), rule, mean_knn_mm,
//   distance_to_part_mm (when distances are given; null when unknown)}.
// outlier_distances(stack, build_points): the true 3D distance (mm) of each point (build
// coordinates, #N by 3) to the layered solid (layered_solid.h) — how far the part stays
// from each stray. Parallel over points, deterministic.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "slicer/cloud/outliers.h"
#include "slicer/cloud/point_cloud.h"
#include "core/layer_stack.h"

namespace cloudrp {

inline constexpr std::size_t kOutliersListed = 5000;  // points listed in a report, at most

nlohmann::json outliers_json(const OutlierResult& outliers, const OutlierParams& params,
                             const CloudPoints& points_as_read,
                             const std::vector<double>* distance_to_part = nullptr,
                             std::size_t max_listed = kOutliersListed);

std::vector<double> outlier_distances(const LayerStack& stack, const CloudPoints& build_points);

// One line for the terminal: "14 points left out as outliers (14 isolated)" /
// "44 points left out as outliers (14 isolated, 30 in 1 small cluster)"; "" for none.
std::string outliers_line(const OutlierResult& outliers);
// The part in parentheses: "14 isolated, 30 in 1 small cluster".
std::string outliers_breakdown(const OutlierResult& outliers);

}  // namespace cloudrp
