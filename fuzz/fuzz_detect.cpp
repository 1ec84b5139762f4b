// fuzz_detect.cpp — libFuzzer target: format detection and the reader it picks, on
// arbitrary bytes under a name without an extension (content alone decides).
// A FormatError is the expected answer to bad input; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slicer/cloud/cloud_format.h"
#include "slicer/cloud/read_cloud.h"
#include "core/format_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  (void)cloudrp::detect_cloud_format(bytes);
  try {
    cloudrp::read_cloud_from_memory(bytes, "fuzz-input", cloudrp::CloudFormat::automatic);
  } catch (const cloudrp::FormatError&) {
  }
  return 0;
}
