// read_cli.h — read a CLI 2.0 (Common Layer Interface) layer file, ASCII or binary.
//
// Input: the bytes of a CLI file (from disk or memory) and a name for messages.
// Output: a LayerStack (mm, nm fixed point) and, optionally, a CliReadReport.
//
// The header (ASCII in both forms) runs from $$HEADERSTART to $$HEADEREND:
//   $$BINARY | $$ASCII, $$UNITS/u (mm per file unit; required), $$VERSION/200,
//   $$LABEL/id,text (any number), $$DATE/ddmmyy, $$DIMENSION/x1,y1,z1,x2,y2,z2 (mm),
//   $$LAYERS/n, $$ALIGN, $$USERDATA/uid,len,data. Unknown keys are skipped with a warning.
// Accepted as other writers produce it: "// comments //" anywhere in ASCII text (also
// before $$HEADERSTART; a comment without its closing "//" ends at the end of the line),
// a UTF-8 byte-order mark, CRLF, blanks, lower-case keys, zero-padded and leading-dot
// numbers ("00000000.005000", ".001"), missing optional keys, a $$LAYERS count that does
// not match (recorded as a warning, never used to allocate).
//
// ASCII geometry, $$GEOMETRYSTART .. $$GEOMETRYEND (the end marker is required: without it
// the file is taken as truncated): $$LAYER/z, $$POLYLINE/id,dir,n,x1,y1,..,xn,yn,
// $$HATCHES/id,n,x1s,y1s,x1e,y1e,... Parameters may wrap across lines and be separated by
// commas and/or blanks. Unknown geometry commands are skipped with a warning.
//
// Binary geometry, little-endian, straight after $$HEADEREND (blanks/CR/LF there are
// skipped: no command word starts with those bytes): uint16 command, then
//   127 layer long      float32 z
//   128 layer short     uint16 z
//   130 polyline long   int32 id, int32 dir, int32 n, n x (float32 x, float32 y)
//   129 polyline short  uint16 id, dir, n, n x (uint16 x, uint16 y)
//   132 hatches long    int32 id, int32 n, n x 4 float32
//   131 hatches short   uint16 id, n, n x 4 uint16
// With $$ALIGN the 16-bit command word is followed by 2 padding bytes so the parameters
// sit on 32-bit boundaries (our reading of the spec's alignment rule; our writer never
// sets $$ALIGN).
//
// Mapping: z_top = z * units (the TOP of the layer); x, y likewise, rounded to nm.
// dir 1 (counter-clockwise) is an outer loop, 0 (clockwise) a hole, 2 an open line
// (-> Layer::open_polylines). Closed polylines repeat their first point in the file: the
// repeat is dropped. A closed polyline whose declared dir contradicts the orientation of
// its points is kept as written (orientation is the outer/hole flag) and a warning is
// recorded. Every $$LAYER is kept, also a zero-thickness layer at the platform (z = 0)
// with no contours, so round trips preserve the layer count. z_platform = 0 (or the first
// z if that is negative, with a warning). Layer indices in messages are 0-based.
//
// Throws FormatError ("FILE: line N: WHAT" in ASCII parts, "FILE: byte N: WHAT" in binary
// geometry) for: empty file, no $$HEADERSTART / $$HEADEREND, missing or bad $$UNITS,
// non-numeric or empty fields, NaN/inf or out-of-range (|x| > 1e6 mm) values, a count
// larger than the data that follows, a truncated or unknown binary command, a layer below
// the previous one, geometry before the first layer, a polyline dir other than 0/1/2.
// Cost: O(file size); memory: the file plus the stack.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp {

struct CliReadReport {
  bool binary = false;                           // $$BINARY (else ASCII)
  double units = 1.0;                            // $$UNITS, mm per file unit
  int version = 0;                               // $$VERSION (200 = 2.0), 0 if absent
  std::string date;                              // $$DATE as written ("" if absent)
  std::optional<std::array<double, 6>> dimension;  // $$DIMENSION x1,y1,z1,x2,y2,z2, mm
  std::optional<std::int64_t> declared_layers;   // $$LAYERS as written
  bool aligned = false;                          // $$ALIGN present
  std::size_t layers = 0;                        // layers read
  std::size_t contours = 0;                      // closed polylines kept
  std::size_t open_polylines = 0;                // dir 2 polylines kept
  std::size_t hatch_segments = 0;                // hatch segments kept
  std::size_t vertices = 0;                      // contour + open polyline vertices
  std::vector<std::string> warnings;             // "line N: ..." / "byte N: ...", first 100
  std::size_t warning_count = 0;                 // all warnings, also those not stored
};

// Reads the file at `file`. Throws FormatError (also when it cannot be opened).
LayerStack read_cli(const std::filesystem::path& file, CliReadReport* report = nullptr);

// Reads a CLI file held in memory; `name` only labels messages.
LayerStack read_cli_from_memory(std::span<const std::uint8_t> bytes,
                                const std::filesystem::path& name,
                                CliReadReport* report = nullptr);

}  // namespace cloudrp
