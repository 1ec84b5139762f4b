// write_cli.h — write a LayerStack as a CLI 2.0 (Common Layer Interface) file.
//
// Header: $$HEADERSTART, $$ASCII or $$BINARY, $$UNITS/u, $$VERSION/200, one $$LABEL/id,text
// per LayerStack::labels entry, $$DATE/ddmmyy, $$DIMENSION/x1,y1,z1,x2,y2,z2 (mm: the
// bounding box of all contours, open polylines and hatches; z from z_platform to the top
// layer), $$LAYERS/n, $$HEADEREND. CLI has no platform height: z_platform is not written
// (read_cli sets it to 0).
// Geometry, per layer in order: $$LAYER/z_top, its contours ($$POLYLINE dir 1 for a
// counter-clockwise loop, 0 for a clockwise one, decided by the orientation; the first
// point repeated at the end), its open polylines (dir 2, not closed), its hatches.
// ASCII: $$GEOMETRYSTART .. $$GEOMETRYEND, one command per line, LF line ends.
// Binary: long form only (127 layer float32 z, 130 polyline int32 id,dir,n + float32
// pairs, 132 hatches int32 id,n + 4 float32 each), little-endian, straight after
// $$HEADEREND.
//
// Numbers: every value in file units is rounded to float32 first, in both forms, and
// ASCII prints that float32 in the shortest fixed-point text that reads back to it (no
// exponent), so an ASCII file and its binary twin hold the same values. Default units
// 0.001 mm (um): coordinates on a um grid print as integers and are exact in float32 up
// to 16.7 m; float32 keeps ~7 significant digits (about 8 nm at 100 mm).
//
// Throws FormatError naming the output for: units not positive and finite, a date that is
// not 6 digits, layers not in ascending z, a value not representable as float32 in the
// chosen units, and any write failure. Writes through AtomicFile: no partial output.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "core/layer_stack.h"

namespace cloudrp {

struct CliWriteOptions {
  bool binary = false;    // binary (long form) geometry; false: ASCII
  double units = 0.001;   // mm per file unit ($$UNITS); 0.001 = micrometres
  std::string label;      // $$LABEL text used when the stack has no labels ("" -> "cloudrp")
  std::string date;       // $$DATE as ddmmyy for reproducible output; "" -> today (UTC)
};

void write_cli(const LayerStack& stack, const std::filesystem::path& file,
               const CliWriteOptions& options = {});

// The same bytes to a stream; `name` labels messages.
void write_cli(const LayerStack& stack, std::ostream& out, const CliWriteOptions& options,
               const std::filesystem::path& name);

// The same bytes as a string (tests, fuzzing).
std::string write_cli_to_string(const LayerStack& stack, const CliWriteOptions& options = {});

}  // namespace cloudrp
