// upload_store.h — uploaded files kept under STATE/uploads by content hash.
//
// Input: the bytes of an upload and the kind of file it is (its extension, from the
// operator's file name, checked against a short list). Output: the stored file's name,
// "<16 hex FNV-1a 64 of the bytes>-<size>.<ext>", written atomically (temporary file,
// fsync, rename); the same bytes uploaded twice are stored once. The operator's file
// name never reaches a path: only the extension picks the reader, and it must be one
// of cli, ply, xyz, txt, csv, pcd. Errors: std::invalid_argument (unknown extension),
// FormatError (cannot write), one line naming the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cloudrp::console {

// "cli" for a layer file, "ply"/"xyz"/"txt"/"csv"/"pcd" for a cloud, from the operator's
// file name (case-insensitive); nullopt when none of these.
std::optional<std::string> upload_kind(std::string_view file_name);

class UploadStore {
 public:
  explicit UploadStore(std::filesystem::path dir);
  // Stores the bytes; returns the stored name (a name inside dir()).
  std::string put(std::string_view bytes, const std::string& ext);
  // The path of a stored name; std::invalid_argument if it is not one put() makes.
  std::filesystem::path path(const std::string& stored) const;
  std::string read(const std::string& stored) const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace cloudrp::console
