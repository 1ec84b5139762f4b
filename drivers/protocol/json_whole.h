// json_whole.h — a whole number of an integer type read from a JSON object, or an error.
//
// Input: a JSON object, a key, an integer type T. Output: j[key] as T when it is an
// integer within T's range; std::invalid_argument ("\"key\" is not a whole number in
// range") otherwise, std::out_of_range (nlohmann's) when the key is absent — whole_or
// gives `def` then. Why: nlohmann's get<T>() of a float out of T's range is undefined
// behaviour and of 2.5 gives 2; the controller's journal and the machine's store must
// call such a record damaged (fuzz_send_journal found the first in a journal header's
// "version"). Shared by machine/ and sim/, which both keep state in JSON lines.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace cloudrp::protocol {

template <class T>
T json_whole(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return static_cast<T>(u);
  } else if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if constexpr (std::is_signed_v<T>) {
      if (i >= std::numeric_limits<T>::min() && i <= std::numeric_limits<T>::max()) return static_cast<T>(i);
    } else {
      if (i >= 0 && static_cast<std::uint64_t>(i) <= std::numeric_limits<T>::max()) return static_cast<T>(i);
    }
  }
  throw std::invalid_argument(std::string("\"") + key + "\" is not a whole number in range");
}

template <class T>
T json_whole_or(const nlohmann::json& j, const char* key, T def) {
  return j.contains(key) ? json_whole<T>(j, key) : def;
}

}  // namespace cloudrp::protocol
