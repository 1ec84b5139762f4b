// fuzz_pcd.cpp — libFuzzer target: the PCD reader on arbitrary bytes.
// A FormatError is the expected answer to bad input; anything else that escapes (another
// exception, a sanitizer report, an allocation beyond -rss_limit_mb) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slicer/cloud/read_cloud.h"
#include "core/format_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    cloudrp::read_cloud_from_memory(bytes, "fuzz.pcd", cloudrp::CloudFormat::pcd);
  } catch (const cloudrp::FormatError&) {
  }
  return 0;
}
