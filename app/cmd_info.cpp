// cloudrp info FILE [--json] — what is in a cloud file: point count, bounding box (mm),
// typical point spacing, the format it was read as, how long loading took, and how many
// points `slice --outliers auto` would leave out as strays (slicer/cloud/outliers.h; the
// same thresholds options as slice and check).
// Exits 1 with one line on stderr for a file that cannot be read, and for a readable
// cloud that cannot be sliced (validate_for_slicing: one point, no height along z).
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/command_registry.h"
#include "app/outlier_options.h"
#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/outliers.h"
#include "slicer/cloud/point_spacing.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/validate_for_slicing.h"
#include "slicer/report/outlier_table.h"

namespace cloudrp::app {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  OutlierOptions outliers;
};

int run_info(const InfoOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const PointCloud cloud = read_cloud(o.file);
  const double load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  validate_for_slicing(cloud);
  const BoundingBox box = bounding_box(cloud.points);
  const CloudKdTree tree(cloud.points);
  const double spacing = point_spacing(cloud.points, tree, nullptr);
  const OutlierResult out = detect_outliers(cloud.points, tree, spacing, o.outliers.params());
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["format"] = cloud.format;
    j["points"] = cloud.size();
    j["bbox"] = {{box.min.x(), box.min.y(), box.min.z()}, {box.max.x(), box.max.y(), box.max.z()}};
    j["spacing_mm"] = spacing;
    j["load_ms"] = load_ms;
    j["outliers"] = {{"count", out.size()}, {"isolated", out.isolated_count},
                     {"small_cluster", out.cluster_count}, {"clusters", out.clusters}};
    std::puts(j.dump().c_str());
    return 0;
  }
  const Eigen::Vector3d size = box.max - box.min;
  fmt::print("file:     {}\n", o.file);
  fmt::print("format:   {}\n", cloud.format);
  fmt::print("points:   {}\n", cloud.size());
  fmt::print("bbox:     [{:.4f}, {:.4f}, {:.4f}] .. [{:.4f}, {:.4f}, {:.4f}] mm\n", box.min.x(),
             box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z());
  fmt::print("size:     {:.4f} x {:.4f} x {:.4f} mm\n", size.x(), size.y(), size.z());
  fmt::print("spacing:  {:.4g} mm (median nearest-neighbour distance)\n", spacing);
  fmt::print("load:     {:.1f} ms\n", load_ms);
  if (out.empty())
    fmt::print("outliers: none (--outliers auto leaves out no point)\n");
  else
    fmt::print("outliers: {} point{} ({}): --outliers auto leaves them out\n", out.size(),
               out.size() == 1 ? "" : "s", outliers_breakdown(out));
  return 0;
}

}  // namespace
}  // namespace cloudrp::app

CLOUDRP_COMMAND(info, 10, "Print point count, bounding box and spacing of a cloud",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<cloudrp::app::InfoOptions>();
                  sub.add_option("file", o->file, "cloud file: PLY, XYZ/TXT, CSV or PCD")
                      ->required();
                  sub.add_flag("--json", o->json, "print one JSON object");
                  cloudrp::app::add_outlier_options(sub, o->outliers, false);
                  return [o] { return cloudrp::app::run_info(*o); };
                });
