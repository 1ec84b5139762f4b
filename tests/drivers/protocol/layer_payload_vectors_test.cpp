// Layer payload format 2 (docs/protocol.md 1.3): a layer's hatches and exposure after its
// loops, in the documented words; round trip; a payload without vectors is still format
// 1 word for word; every truncated or zero field is a decode error at its offset.
#include <gtest/gtest.h>

#include "drivers/protocol/layer_payload.h"
#include "drivers/protocol/register_map.h"

namespace cloudrp::protocol {
namespace {

LayerPayload laser() {
  LayerPayload p;
  p.z_top_nm = 80'000;
  p.thickness_nm = 40'000;
  p.loops = {{{0, 0}, {10'000'000, 0}, {10'000'000, 10'000'000}, {0, 10'000'000}}};
  ScanVectors v;
  v.hatch_spacing_nm = 100'000;
  v.contour = {150'000, 800'000};
  v.hatch = {200'000, 1'000'000};
  v.hatches = {{{50'000, 50'000}, {9'950'000, 50'000}}, {{9'950'000, 150'000}, {50'000, 150'000}}};
  p.vectors = v;
  return p;
}

TEST(LayerPayloadVectors, EncodesTheDocumentedLayout) {
  const auto w = encode_payload(laser());
  ASSERT_EQ(w.size(), 7u + (2 + 16) + 12 + 2 * 8);
  EXPECT_EQ(w.size(), encoded_words(laser()));
  EXPECT_EQ(w[0], kPayloadFormatVectors);
  const std::size_t at = 7 + 18;
  EXPECT_EQ(get_u32(&w[at]), 100'000u);
  EXPECT_EQ(get_u32(&w[at + 2]), 150'000u);
  EXPECT_EQ(get_u32(&w[at + 4]), 800'000u);
  EXPECT_EQ(get_u32(&w[at + 6]), 200'000u);
  EXPECT_EQ(get_u32(&w[at + 8]), 1'000'000u);
  EXPECT_EQ(get_u32(&w[at + 10]), 2u);
  EXPECT_EQ(static_cast<std::int32_t>(get_u32(&w[at + 12])), 50'000);
  EXPECT_EQ(static_cast<std::int32_t>(get_u32(&w[at + 18])), 50'000);  // y1 of hatch 0
  const DecodeResult d = decode_payload(w);
  ASSERT_TRUE(d.payload) << d.error;
  EXPECT_EQ(*d.payload, laser());
}

TEST(LayerPayloadVectors, WithoutVectorsItIsFormatOneWordForWord) {
  LayerPayload p = laser();
  p.vectors.reset();
  const auto w = encode_payload(p);
  EXPECT_EQ(w[0], kPayloadFormat);
  EXPECT_EQ(w.size(), 7u + 18);
  const DecodeResult d = decode_payload(w);
  ASSERT_TRUE(d.payload);
  EXPECT_FALSE(d.payload->vectors.has_value());
}

TEST(LayerPayloadVectors, BadVectorFieldsFailAtTheirOffset) {
  const auto good = encode_payload(laser());
  const std::size_t at = 7 + 18;
  {
    std::vector<std::uint16_t> w(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(at + 6));
    const DecodeResult d = decode_payload(w);
    EXPECT_FALSE(d.payload);
    EXPECT_EQ(d.error_offset, at);
  }
  for (const std::size_t field : {std::size_t{0}, std::size_t{4}, std::size_t{8}}) {  // spacing, speeds
    auto w = good;
    put_u32(&w[at + field], 0);
    const DecodeResult d = decode_payload(w);
    EXPECT_FALSE(d.payload) << field;
  }
  {
    auto w = good;
    put_u32(&w[at + 10], 3);  // three hatches claimed, two present
    const DecodeResult d = decode_payload(w);
    EXPECT_FALSE(d.payload);
    EXPECT_NE(d.error.find("3 hatches claimed"), std::string::npos) << d.error;
  }
  {
    auto w = good;
    w.push_back(0);
    EXPECT_FALSE(decode_payload(w).payload);
  }
  {
    auto w = good;
    w[0] = 3;
    EXPECT_NE(decode_payload(w).error.find("unknown format 3"), std::string::npos);
  }
}

}  // namespace
}  // namespace cloudrp::protocol
