#include "console/upload_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"

namespace cloudrp::console {
namespace fs = std::filesystem;
namespace {

constexpr std::array<const char*, 6> kKinds{"cli", "ply", "xyz", "txt", "csv", "pcd"};

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool is_stored_name(const std::string& s) {
  // 16 hex, '-', digits, '.', a known extension: nothing that can leave the directory.
  const auto dash = s.find('-');
  const auto dot = s.rfind('.');
  if (dash != 16 || dot == std::string::npos || dot <= dash + 1) return false;
  for (std::size_t i = 0; i < 16; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  for (std::size_t i = dash + 1; i < dot; ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  const std::string ext = s.substr(dot + 1);
  return std::find(kKinds.begin(), kKinds.end(), ext) != kKinds.end();
}

}  // namespace

std::optional<std::string> upload_kind(std::string_view file_name) {
  const auto dot = file_name.rfind('.');
  if (dot == std::string_view::npos) return std::nullopt;
  std::string ext(file_name.substr(dot + 1));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (std::find(kKinds.begin(), kKinds.end(), ext) == kKinds.end()) return std::nullopt;
  return ext;
}

UploadStore::UploadStore(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }

std::string UploadStore::put(std::string_view bytes, const std::string& ext) {
  if (std::find(kKinds.begin(), kKinds.end(), ext) == kKinds.end())
    throw std::invalid_argument(fmt::format("uploads: '{}' is not a file kind the console reads", ext));
  const std::string name = fmt::format("{:016x}-{}.{}", fnv1a64(bytes), bytes.size(), ext);
  const fs::path p = dir_ / name;
  if (fs::exists(p) && read(name) == bytes) return name;
  AtomicFile f(p, true);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
  return name;
}

fs::path UploadStore::path(const std::string& stored) const {
  if (!is_stored_name(stored))
    throw std::invalid_argument(fmt::format("uploads: '{}' is not a stored upload's name", stored));
  return dir_ / stored;
}

std::string UploadStore::read(const std::string& stored) const {
  const fs::path p = path(stored);
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the stored upload", p.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cloudrp::console
