// parse_number.h — locale-free parsing of one numeric text token (std::from_chars).
//
// parse_double(token, out): the whole token must be a decimal floating-point number as
// written by printf/fmt ("1", "-2.5", "1e-3", ".5", "+3"; also "nan", "inf", which the
// caller rejects as non-finite coordinates with a better message). A decimal comma is
// accepted when decimal_comma is true ("1,5" == 1.5; semicolon-separated CSV).
// parse_uint64(token, out): a non-negative decimal integer, no sign, no exponent.
// No allocation, no iostream: about 20 ns a token. Never throws.
#pragma once

#include <cstdint>
#include <string_view>

namespace cloudrp {

enum class NumberStatus {
  ok,            // out holds the value
  not_a_number,  // the token is empty or not entirely a number
  out_of_range,  // a number, but it overflows (e.g. "1e999")
};

NumberStatus parse_double(std::string_view token, double& out, bool decimal_comma = false);
NumberStatus parse_uint64(std::string_view token, std::uint64_t& out);

}  // namespace cloudrp
