#include "drivers/protocol/layer_payload.h"

#include <fmt/format.h>

#include "drivers/protocol/register_map.h"

namespace cloudrp::protocol {

std::size_t LayerPayload::vertex_count() const {
  std::size_t n = 0;
  for (const auto& l : loops) n += l.size();
  return n;
}

std::size_t encoded_words(const LayerPayload& p) {
  std::size_t n = 7;
  for (const auto& l : p.loops) n += 2 + 4 * l.size();
  if (p.vectors) n += 12 + 8 * p.vectors->hatches.size();
  return n;
}

std::vector<std::uint16_t> encode_payload(const LayerPayload& p) {
  std::vector<std::uint16_t> w(encoded_words(p));
  w[0] = p.vectors ? kPayloadFormatVectors : kPayloadFormat;
  put_u32(&w[1], static_cast<std::uint32_t>(p.z_top_nm));
  put_u32(&w[3], p.thickness_nm);
  put_u32(&w[5], static_cast<std::uint32_t>(p.loops.size()));
  std::size_t at = 7;
  for (const auto& loop : p.loops) {
    put_u32(&w[at], static_cast<std::uint32_t>(loop.size()));
    at += 2;
    for (const Vertex& v : loop) {
      put_u32(&w[at], static_cast<std::uint32_t>(v.x_nm));
      put_u32(&w[at + 2], static_cast<std::uint32_t>(v.y_nm));
      at += 4;
    }
  }
  if (p.vectors) {
    const ScanVectors& v = *p.vectors;
    for (const std::uint32_t x : {v.hatch_spacing_nm, v.contour.power_mw, v.contour.speed_um_s,
                                  v.hatch.power_mw, v.hatch.speed_um_s,
                                  static_cast<std::uint32_t>(v.hatches.size())}) {
      put_u32(&w[at], x);
      at += 2;
    }
    for (const Hatch& h : v.hatches) {
      for (const std::int32_t x : {h.a.x_nm, h.a.y_nm, h.b.x_nm, h.b.y_nm}) {
        put_u32(&w[at], static_cast<std::uint32_t>(x));
        at += 2;
      }
    }
  }
  return w;
}

DecodeResult decode_payload(std::span<const std::uint16_t> w) {
  DecodeResult r;
  auto fail = [&](std::size_t at, std::string what) {
    r.error_offset = at;
    r.error = std::move(what);
    return r;
  };
  if (w.size() < 7) return fail(0, fmt::format("{} words, the header needs 7", w.size()));
  if (w[0] != kPayloadFormat && w[0] != kPayloadFormatVectors)
    return fail(0, fmt::format("unknown format {}", w[0]));
  LayerPayload p;
  p.z_top_nm = static_cast<std::int32_t>(get_u32(&w[1]));
  p.thickness_nm = get_u32(&w[3]);
  if (p.thickness_nm == 0) return fail(3, "zero thickness");
  const std::uint32_t loops = get_u32(&w[5]);
  // Each loop takes at least 2 + 4*3 words: check before reserving.
  if (loops > (w.size() - 7) / 14)
    return fail(5, fmt::format("{} loops claimed, {} words remain", loops, w.size() - 7));
  p.loops.reserve(loops);
  std::size_t at = 7;
  for (std::uint32_t i = 0; i < loops; ++i) {
    if (w.size() - at < 2) return fail(at, fmt::format("loop {}: truncated count", i));
    const std::uint32_t n = get_u32(&w[at]);
    if (n < 3) return fail(at, fmt::format("loop {}: {} vertices, a loop needs 3", i, n));
    if (n > (w.size() - at - 2) / 4)
      return fail(at, fmt::format("loop {}: {} vertices claimed, {} words remain", i, n,
                                  w.size() - at - 2));
    at += 2;
    std::vector<Vertex> loop(n);
    for (auto& v : loop) {
      v.x_nm = static_cast<std::int32_t>(get_u32(&w[at]));
      v.y_nm = static_cast<std::int32_t>(get_u32(&w[at + 2]));
      at += 4;
    }
    p.loops.push_back(std::move(loop));
  }
  if (w[0] == kPayloadFormatVectors) {
    if (w.size() - at < 12) return fail(at, "truncated scan vector header");
    ScanVectors v;
    v.hatch_spacing_nm = get_u32(&w[at]);
    v.contour = {get_u32(&w[at + 2]), get_u32(&w[at + 4])};
    v.hatch = {get_u32(&w[at + 6]), get_u32(&w[at + 8])};
    const std::uint32_t n = get_u32(&w[at + 10]);
    if (v.hatch_spacing_nm == 0) return fail(at, "zero hatch spacing");
    if (v.contour.speed_um_s == 0) return fail(at + 4, "zero contour speed");
    if (v.hatch.speed_um_s == 0) return fail(at + 8, "zero hatch speed");
    at += 12;
    if (n > (w.size() - at) / 8)
      return fail(at - 2, fmt::format("{} hatches claimed, {} words remain", n, w.size() - at));
    v.hatches.resize(n);
    for (Hatch& h : v.hatches) {
      h.a = {static_cast<std::int32_t>(get_u32(&w[at])), static_cast<std::int32_t>(get_u32(&w[at + 2]))};
      h.b = {static_cast<std::int32_t>(get_u32(&w[at + 4])), static_cast<std::int32_t>(get_u32(&w[at + 6]))};
      at += 8;
    }
    p.vectors = std::move(v);
  }
  if (at != w.size()) return fail(at, fmt::format("{} trailing words", w.size() - at));
  r.payload = std::move(p);
  return r;
}

}  // namespace cloudrp::protocol
