#include "slicer/report/layer_table.h"

#include <algorithm>
#include <cmath>

namespace cloudrp {

nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json patch_json(const SurfacePatchError& e) {
  nlohmann::json where = nullptr;
  if (e.samples > 0 && std::isfinite(e.where.x())) where = {e.where.x(), e.where.y(), e.where.z()};
  return {{"worst", e.samples ? json_number(e.worst) : nlohmann::json(nullptr)},
          {"where", where},
          {"area", e.area},
          {"area_over", e.area_over},
          {"area_unscanned", e.area_unscanned},
          {"over_fraction", e.area > 0 ? e.area_over / e.area : 0.0}};
}

nlohmann::json layer_table_json(const LayerStack& stack, const ShapeError& error,
                                const std::vector<double>* stray, const PartSurfaceError* part) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < stack.size(); ++k) {
    const Layer& l = stack.layers[k];
    std::size_t vertices = 0;
    for (const Contour& c : l.contours) vertices += c.points.size();
    const LayerShapeError e = k < error.layers.size() ? error.layers[k] : LayerShapeError{};
    rows.push_back({{"index", k},
                    {"z_bottom", stack.z_bottom(k)},
                    {"z_top", l.z_top},
                    {"thickness", stack.thickness(k)},
                    {"loops", l.contours.size()},
                    {"vertices", vertices},
                    {"points", e.points},
                    {"err_3d", e.points ? json_number(e.err_3d) : nlohmann::json(nullptr)},
                    {"err_2d", e.points ? json_number(e.err_2d) : nlohmann::json(nullptr)}});
    if (stray && k < stray->size()) rows.back()["stray"] = json_number((*stray)[k]);
    if (part && k < part->layers.size()) {
      const LayerSurfaceError& pe = part->layers[k];
      const nlohmann::json all = patch_json(pe.all());
      nlohmann::json& row = rows.back();
      row["part_err"] = all["worst"];
      row["part_over_fraction"] = all["over_fraction"];
      row["part_where"] = all["where"];
      row["walls"] = patch_json(pe.walls);
      row["bottom_cap"] = patch_json(pe.bottom_cap);
      if (k + 1 == stack.size()) row["top_cap"] = patch_json(pe.top_cap);
    }
  }
  return rows;
}

nlohmann::json shape_error_totals_json(const LayerStack& stack, const ShapeError& error,
                                       double tol, const std::vector<double>* stray,
                                       const PartSurfaceError* part) {
  std::size_t loops = 0, vertices = 0;
  double tmin = stack.empty() ? 0.0 : 1e300, tmax = 0.0;
  for (std::size_t k = 0; k < stack.size(); ++k) {
    loops += stack.layers[k].contours.size();
    for (const Contour& c : stack.layers[k].contours) vertices += c.points.size();
    tmin = std::min(tmin, stack.thickness(k));
    tmax = std::max(tmax, stack.thickness(k));
  }
  nlohmann::json t = {{"layers", stack.size()},
          {"loops", loops},
          {"vertices", vertices},
          {"points", error.points},
          {"points_outside", error.outside},
          {"max_err_3d", json_number(error.max_3d)},
          {"max_err_2d", json_number(error.max_2d)},
          {"points_over_tol", error.over_tol},
          {"tol", tol},
          {"within_tol", error.over_tol == 0 && std::isfinite(error.max_3d)},
          {"height", stack.height()},
          {"min_thickness", tmin},
          {"max_thickness", tmax},
          {"worst_point", error.worst_point}};
  if (stray) {
    double m = 0.0;
    for (double v : *stray) m = std::max(m, v);
    t["max_stray"] = json_number(m);
  }
  if (part) {
    const nlohmann::json all = patch_json(part->total);
    const bool part_ok = part->total.samples == 0 || part->total.worst <= tol;
    t["part_err_max"] = all["worst"];
    t["part_area_over"] = part->total.area_over;
    t["part_area_unscanned"] = part->total.area_unscanned;
    t["part_over_fraction"] = all["over_fraction"];
    t["part_where"] = all["where"];
    t["part_worst_layer"] = part->worst_layer;
    t["part_layers_over"] = part->layers_over;
    t["scan_to_part_within_tol"] = t["within_tol"];
    t["part_to_scan_within_tol"] = part_ok;
    t["within_tol"] = t["within_tol"].get<bool>() && part_ok;
  }
  return t;
}

}  // namespace cloudrp
