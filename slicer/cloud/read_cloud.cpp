#include "slicer/cloud/read_cloud.h"

#include "slicer/cloud/mapped_file.h"
#include "slicer/cloud/read_csv.h"
#include "slicer/cloud/read_pcd.h"
#include "slicer/cloud/read_ply.h"
#include "slicer/cloud/read_xyz.h"
#include "core/text_lines.h"
#include "core/format_error.h"

namespace cloudrp {

PointCloud read_cloud_from_memory(std::string_view bytes, const std::string& name,
                                  CloudFormat format) {
  if (format == CloudFormat::automatic) {
    if (bytes.empty()) throw FormatError(name, "empty file");
    if (auto f = detect_cloud_format(bytes)) format = *f;
    else if (auto e = cloud_format_from_extension(name)) format = *e;
    else
      throw FormatError(name, "unknown cloud format: not PLY, PCD, XYZ or CSV (starts with " +
                                  excerpt(bytes.substr(0, 16), 16) + ")");
  }
  switch (format) {
    case CloudFormat::ply: return read_ply(bytes, name);
    case CloudFormat::pcd: return read_pcd(bytes, name);
    case CloudFormat::csv: return read_csv(bytes, name);
    case CloudFormat::xyz: return read_xyz(bytes, name);
    case CloudFormat::automatic: break;
  }
  throw FormatError(name, "unknown cloud format");
}

PointCloud read_cloud(const std::filesystem::path& path, CloudFormat format) {
  const MappedFile file(path);
  return read_cloud_from_memory(file.bytes(), path.string(), format);
}

}  // namespace cloudrp
