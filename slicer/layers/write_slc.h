// write_slc.h — write a LayerStack as an SLC 2.0 file (3D Systems "SLiCe" format).
//
// Layout (all binary values little-endian; float = IEEE float32, uint = uint32):
//  1. Header: ASCII keywords
//       -SLCVER 2.0 -UNIT MM -TYPE PART -PACKAGE cloudrp -EXTENTS x1,x2 y1,y2 z1,z2
//     terminated by 0x0d 0x0a 0x1a (the spec allows at most 2048 header bytes; -PACKAGE
//     at most 32 characters). Extents in mm: the contours' x/y box, z from z_platform to
//     the top layer.
//  2. 3D reserved section: 256 zero bytes.
//  3. Sampling table: one byte, the number of entries (here 1), then per entry four
//     floats: minimum z (z_platform), layer thickness (the thinnest non-zero layer:
//     cloudrp layers vary, the per-layer z values below carry the real thicknesses),
//     line width compensation (options), reserved (0).
//  4. Contour data, per layer: float z, uint number of boundaries; per boundary: uint
//     number of vertices, uint number of gaps (0), then the vertices as float x,y pairs,
//     closed (the first vertex repeated last). Exterior boundaries are counter-clockwise,
//     interior ones clockwise, as in the LayerStack, so they are written as they are.
//     The spec's contour-layer z is the layer's MINIMUM z: we write z_bottom(i), and the
//     termination z is the top of the last layer, so z_top(i) is the next z written.
//  5. Termination: float z (top of the stack), uint 0xFFFFFFFF.
// Not written: zero-thickness layers (no material: the CLI platform layer), open
// polylines and hatches (SLC holds closed boundaries only), contours with fewer than 3
// distinct vertices; consecutive duplicate vertices are merged (a repeated vertex would
// read as a gap).
//
// Throws FormatError naming the file for a stack not in ascending z, a -PACKAGE that is
// too long or not plain text, or a failed write. Writes through AtomicFile.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "core/layer_stack.h"

namespace cloudrp {

struct SlcWriteOptions {
  std::string package = "cloudrp";       // -PACKAGE, vendor text, <= 32 chars, no blanks
  double line_width_compensation = 0.0;  // mm, sampling table entry
};

void write_slc(const LayerStack& stack, const std::filesystem::path& file,
               const SlcWriteOptions& options = {});

// The same bytes to a stream; `name` labels messages.
void write_slc(const LayerStack& stack, std::ostream& out, const SlcWriteOptions& options,
               const std::filesystem::path& name);

}  // namespace cloudrp
