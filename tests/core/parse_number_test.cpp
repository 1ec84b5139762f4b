#include "core/parse_number.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cloudrp {
namespace {

TEST(ParseDouble, AcceptsWhatWritersWrite) {
  double v = 0;
  for (const auto& [s, want] : std::vector<std::pair<const char*, double>>{
           {"1", 1}, {"-2.5", -2.5}, {"+3", 3}, {".5", 0.5}, {"1.", 1}, {"1e-3", 1e-3},
           {"-1.25E+2", -125}, {"0.1", 0.1}}) {
    ASSERT_EQ(parse_double(s, v), NumberStatus::ok) << s;
    EXPECT_EQ(v, want) << s;
  }
  ASSERT_EQ(parse_double("1,5", v, true), NumberStatus::ok);
  EXPECT_EQ(v, 1.5);
}

TEST(ParseDouble, RejectsPartialAndEmptyTokens) {
  double v = 0;
  for (const char* s : {"", "+", "-", "1x", "x1", "1,5", "++1", "+-1", "0x10", " 1", "1 "})
    EXPECT_EQ(parse_double(s, v), NumberStatus::not_a_number) << '\'' << s << '\'';
  EXPECT_EQ(parse_double("1e999", v), NumberStatus::out_of_range);
}

TEST(ParseDouble, NanAndInfinityParseSoTheCallerCanNameThem) {
  double v = 0;
  ASSERT_EQ(parse_double("nan", v), NumberStatus::ok);
  EXPECT_TRUE(std::isnan(v));
  ASSERT_EQ(parse_double("-inf", v), NumberStatus::ok);
  EXPECT_TRUE(std::isinf(v));
}

TEST(ParseUint64, DecimalOnly) {
  std::uint64_t v = 0;
  ASSERT_EQ(parse_uint64("18446744073709551615", v), NumberStatus::ok);
  EXPECT_EQ(v, UINT64_MAX);
  EXPECT_EQ(parse_uint64("18446744073709551616", v), NumberStatus::out_of_range);
  for (const char* s : {"", "-1", "+1", "1.0", "1e3", "abc"})
    EXPECT_EQ(parse_uint64(s, v), NumberStatus::not_a_number) << s;
}

}  // namespace
}  // namespace cloudrp
