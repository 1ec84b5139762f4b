// cloud_test_support.h — small helpers for the cloud reader/writer tests: the message
// of the FormatError a call throws, and byte appenders for hand-built binary files.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "core/format_error.h"

namespace cloudrp::test {

// The what() of the FormatError that f() throws, or "<no error>" / "<other: ...>".
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<other: ") + e.what() + ">";
  }
  return "<no error>";
}

template <class T>
void put(std::string& s, T v, bool big_endian = false) {
  static_assert(std::is_arithmetic_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  s.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace cloudrp::test
