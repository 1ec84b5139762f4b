// write_stl.h — the layer stack as a solid: every layer extruded into closed prisms, as
// binary STL (or ASCII on request).
//
// extrude_layers: input a LayerStack; output triangles (mm, build coordinates), each
// listed counter-clockwise seen from outside the solid. Layer i spans [z_bottom(i),
// z_top]; its contours are grouped into polygons with holes (triangulate_contours.h) and
// each polygon becomes one closed prism: side walls from every ring edge (two triangles
// per edge; outward normals follow from the orientation: CCW outer loops face out, CW
// holes face into the hole), a top cap at z_top and a bottom cap at z_bottom triangulated
// by ear clipping. Each prism is watertight: every edge is shared by exactly two of its
// triangles, once in each direction. Skipped: zero-thickness layers (no volume), open
// polylines and hatches, rings with < 3 distinct vertices or no area, holes inside no
// outer loop. Cost: O(n^2) per polygon for the caps (ear clipping), O(n) for the walls.
//
// write_stl: binary STL is an 80-byte header ("cloudrp layer stack ..."), uint32 triangle
// count, then per triangle the unit normal and 3 vertices as float32 x,y,z and a zero
// uint16; ASCII is "solid NAME ... endsolid NAME". Throws FormatError naming the file when
// the write fails or the binary triangle count does not fit uint32. Through AtomicFile.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp {

using Triangle3 = std::array<Eigen::Vector3d, 3>;  // mm, counter-clockwise from outside

std::vector<Triangle3> extrude_layers(const LayerStack& stack);

struct StlWriteOptions {
  bool binary = true;                 // binary STL; false: ASCII
  std::string solid_name = "cloudrp"; // ASCII "solid NAME"; also in the binary header
};

void write_stl(const LayerStack& stack, const std::filesystem::path& file,
               const StlWriteOptions& options = {});

// The same bytes to a stream; `name` labels messages.
void write_stl(const LayerStack& stack, std::ostream& out, const StlWriteOptions& options,
               const std::filesystem::path& name);

}  // namespace cloudrp
