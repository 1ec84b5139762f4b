// layer_payload.h — one layer as the machine receives it, and its wire encoding.
//
// A payload is the layer's top z, its thickness and its closed loops (contours), each a
// list of vertices. On the wire every length is a signed 32-bit count of nanometres
// (range +-2147.483647 mm, beyond any build envelope; the layer stack's int64 nm
// coordinates pass unchanged). The encoding, in 16-bit words, 32-bit values high
// word first:
//
//   word 0        format (kPayloadFormat = 1)
//   words 1-2     z_top_nm       i32   top of the layer
//   words 3-4     thickness_nm   u32   > 0
//   words 5-6     loop count     u32
//   per loop:     vertex count   u32   >= 3, closing vertex not repeated
//                 vertices       i32 x_nm, i32 y_nm each (4 words per vertex)
//
// Size: 7 + sum(2 + 4 * vertices) words. The layer's CRC is crc32_words() over them.
//
// Format 2 (since protocol 1.3, only to a machine with capability bit 4, scan_vectors):
// the same, word 0 = 2, followed by the layer's scan vectors and exposure:
//   hatch_spacing_nm u32 > 0, contour power mW u32, contour speed um/s u32 > 0,
//   hatch power mW u32, hatch speed um/s u32 > 0, hatch count u32,
//   per hatch: i32 x0, y0, x1, y1 nm (8 words)
// Size: format 1's + 12 + 8 * hatches. The loops are then the beam's contour passes.
// A payload without vectors is always encoded as format 1 (what a 1.2 machine takes).
// decode_payload() checks every count against the words actually present before it
// allocates, and rejects trailing words.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cloudrp::protocol {

// The allowance a machine gives a payload's thickness and z for the rounding of mm
// doubles to nm on the way (docs/protocol.md): the simulator checks with it, and so does
// the controller's own wire check before sending.
inline constexpr std::int64_t kRoundingAllowance_nm = 10;
inline constexpr std::uint16_t kPayloadFormat = 1;         // loops only
inline constexpr std::uint16_t kPayloadFormatVectors = 2;  // loops, hatches, exposure (1.3)

struct Vertex {
  std::int32_t x_nm = 0;
  std::int32_t y_nm = 0;
  friend bool operator==(const Vertex&, const Vertex&) = default;
};

struct Hatch {
  Vertex a, b;  // one scan line, from a to b
  friend bool operator==(const Hatch&, const Hatch&) = default;
};

// The laser's settings for one kind of vector, as the wire carries them.
struct WireExposure {
  std::uint32_t power_mw = 0;    // milliwatts
  std::uint32_t speed_um_s = 0;  // micrometres per second, > 0
  friend bool operator==(const WireExposure&, const WireExposure&) = default;
};

struct ScanVectors {
  std::uint32_t hatch_spacing_nm = 0;  // > 0
  WireExposure contour, hatch;
  std::vector<Hatch> hatches;
  friend bool operator==(const ScanVectors&, const ScanVectors&) = default;
};

struct LayerPayload {
  std::int32_t z_top_nm = 0;               // top of the layer, build coordinates
  std::uint32_t thickness_nm = 0;          // z_top - z_bottom
  std::vector<std::vector<Vertex>> loops;  // closed loops, CCW outer, CW holes
  std::optional<ScanVectors> vectors;      // format 2 when set
  friend bool operator==(const LayerPayload&, const LayerPayload&) = default;

  std::size_t vertex_count() const;
};

// Words the encoding takes (see above).
std::size_t encoded_words(const LayerPayload& p);
std::vector<std::uint16_t> encode_payload(const LayerPayload& p);

struct DecodeResult {
  std::optional<LayerPayload> payload;  // set on success
  std::size_t error_offset = 0;         // word offset of the problem otherwise
  std::string error;                    // what is wrong, in words
};
DecodeResult decode_payload(std::span<const std::uint16_t> words);

}  // namespace cloudrp::protocol
