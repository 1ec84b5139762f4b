#include "drivers/protocol/layer_payload.h"

#include <gtest/gtest.h>

#include <random>

#include "drivers/protocol/crc32.h"
#include "drivers/protocol/register_map.h"

namespace cloudrp::protocol {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32(std::string_view("123456789")), 0xCBF43926u);
  EXPECT_EQ(crc32(std::string_view("")), 0u);
  // Words are checksummed high byte first.
  const std::uint16_t w[] = {0x3132, 0x3334};
  EXPECT_EQ(crc32_words(w), crc32(std::string_view("1234")));
}

LayerPayload sample() {
  LayerPayload p;
  p.z_top_nm = 1'250'000;
  p.thickness_nm = 50'000;
  p.loops = {{{0, 0}, {10'000'000, 0}, {10'000'000, 10'000'000}, {-5, 7}},
             {{1, 1}, {1, -2'000'000'000}, {2'000'000'000, 1}}};
  return p;
}

TEST(LayerPayload, EncodesTheDocumentedLayout) {
  const auto w = encode_payload(sample());
  ASSERT_EQ(w.size(), encoded_words(sample()));
  EXPECT_EQ(w.size(), 7u + (2 + 16) + (2 + 12));
  EXPECT_EQ(w[0], kPayloadFormat);
  EXPECT_EQ(get_u32(&w[1]), 1'250'000u);
  EXPECT_EQ(get_u32(&w[3]), 50'000u);
  EXPECT_EQ(get_u32(&w[5]), 2u);
  EXPECT_EQ(get_u32(&w[7]), 4u);  // vertices of loop 0
  EXPECT_EQ(static_cast<std::int32_t>(get_u32(&w[9 + 12 + 2])), 7);  // y of its 4th vertex
}

TEST(LayerPayload, RoundTrips) {
  const auto d = decode_payload(encode_payload(sample()));
  ASSERT_TRUE(d.payload) << d.error;
  EXPECT_EQ(*d.payload, sample());
}

TEST(LayerPayload, DecodeRejectsEveryTruncationAndTrailingWords) {
  const auto w = encode_payload(sample());
  for (std::size_t n = 0; n < w.size(); ++n) {
    const auto d = decode_payload(std::span(w.data(), n));
    EXPECT_FALSE(d.payload) << n;
    EXPECT_FALSE(d.error.empty());
  }
  auto longer = w;
  longer.push_back(0);
  EXPECT_FALSE(decode_payload(longer).payload);
}

TEST(LayerPayload, DecodeChecksClaimsBeforeAllocating) {
  std::vector<std::uint16_t> w = {kPayloadFormat, 0, 1, 0, 1, 0xFFFF, 0xFFFF};
  auto d = decode_payload(w);
  EXPECT_FALSE(d.payload);
  EXPECT_EQ(d.error_offset, 5u);
  w = {kPayloadFormat, 0, 1, 0, 1, 0, 1, 0x7FFF, 0xFFFF};  // one loop of 2^31 vertices
  w.resize(7 + 14, 0);
  d = decode_payload(w);
  EXPECT_FALSE(d.payload);
  EXPECT_EQ(d.error_offset, 7u);
  w = {kPayloadFormat, 0, 1, 0, 0, 0, 0};  // zero thickness
  EXPECT_FALSE(decode_payload(w).payload);
  w = {2, 0, 1, 0, 1, 0, 0};  // unknown format
  EXPECT_FALSE(decode_payload(w).payload);
}

TEST(LayerPayload, DecodeNeverCrashesOnRandomWords) {
  std::mt19937 rng(7);
  for (int t = 0; t < 2000; ++t) {
    std::vector<std::uint16_t> w(rng() % 64);
    for (auto& x : w) x = static_cast<std::uint16_t>(rng());
    if (!w.empty()) w[0] = kPayloadFormat;
    const auto d = decode_payload(w);
    if (d.payload) {
      EXPECT_EQ(encode_payload(*d.payload), w);
    }
  }
}

}  // namespace
}  // namespace cloudrp::protocol
