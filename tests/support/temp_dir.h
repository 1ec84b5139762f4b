// temp_dir.h — a fresh, unique directory for one test, removed when it goes out of scope
// (kept when CLOUDRP_KEEP_TEST_DIRS is set, to look at what a failing test left).
// mkdtemp makes the name unique across processes: ctest runs several tests at once.
#pragma once

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace cloudrp::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag = "test") {
    std::string t = (std::filesystem::temp_directory_path() / ("cloudrp-" + tag + "-XXXXXX")).string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = t;
  }
  ~TempDir() {
    if (std::getenv("CLOUDRP_KEEP_TEST_DIRS")) return;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace cloudrp::test
