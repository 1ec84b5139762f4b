// fuzz_xyz.cpp — libFuzzer target: the text readers (XYZ/TXT and CSV) on arbitrary bytes.
// Each input goes through both. A FormatError is the expected answer to bad input;
// anything else that escapes (another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slicer/cloud/read_cloud.h"
#include "core/format_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    cloudrp::read_cloud_from_memory(bytes, "fuzz.xyz", cloudrp::CloudFormat::xyz);
  } catch (const cloudrp::FormatError&) {
  }
  try {
    cloudrp::read_cloud_from_memory(bytes, "fuzz.csv", cloudrp::CloudFormat::csv);
  } catch (const cloudrp::FormatError&) {
  }
  return 0;
}
