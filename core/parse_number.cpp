#include "core/parse_number.h"

#include <charconv>
#include <cstring>
#include <system_error>

namespace cloudrp {

NumberStatus parse_double(std::string_view token, double& out, bool decimal_comma) {
  if (token.empty()) return NumberStatus::not_a_number;
  // from_chars rejects a leading '+', which C's strtod and many writers accept.
  if (token.front() == '+') {
    token.remove_prefix(1);
    if (token.empty() || token.front() == '-' || token.front() == '+')
      return NumberStatus::not_a_number;
  }
  char buf[64];
  if (decimal_comma && token.find(',') != std::string_view::npos) {
    if (token.size() >= sizeof buf) return NumberStatus::not_a_number;
    std::memcpy(buf, token.data(), token.size());
    for (std::size_t i = 0; i < token.size(); ++i)
      if (buf[i] == ',') buf[i] = '.';
    token = std::string_view(buf, token.size());
  }
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  if (ptr != end) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc()) return NumberStatus::not_a_number;
  return NumberStatus::ok;
}

NumberStatus parse_uint64(std::string_view token, std::uint64_t& out) {
  if (token.empty() || token.front() == '-' || token.front() == '+')
    return NumberStatus::not_a_number;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out, 10);
  if (ptr != end) return NumberStatus::not_a_number;
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc()) return NumberStatus::not_a_number;
  return NumberStatus::ok;
}

}  // namespace cloudrp
