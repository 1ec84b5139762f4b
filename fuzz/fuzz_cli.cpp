// fuzz_cli — libFuzzer target for the CLI 2.0 reader (slicer/layers/read_cli.h).
//
// Any input must end in a LayerStack or a FormatError: nothing else may escape (an
// uncaught exception, a crash or a sanitizer report is a finding). A stack that reads must
// also survive the writer: written as ASCII and as binary in the units it came in, both
// read back with the same layers, contours, open polylines and hatch counts, and the two
// forms read back to the same values within the float32 they both carry. The STL
// extrusion (triangulation), SLC and SVG writers then run on the stack as well.
// Seeds: fuzz/corpus/cli/.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "core/format_error.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "slicer/layers/write_slc.h"
#include "slicer/layers/write_stl.h"
#include "slicer/layers/write_svg.h"
#include <sstream>

namespace {

using cloudrp::LayerStack;

void check_same_shape(const LayerStack& a, const LayerStack& b) {
  if (a.size() != b.size()) std::abort();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& la = a.layers[i];
    const auto& lb = b.layers[i];
    if (la.contours.size() != lb.contours.size() ||
        la.open_polylines.size() != lb.open_polylines.size() ||
        la.hatches.size() != lb.hatches.size())
      std::abort();
    for (std::size_t k = 0; k < la.contours.size(); ++k)
      if (la.contours[k].points.size() != lb.contours[k].points.size()) std::abort();
  }
}

// ASCII prints the float32 the binary form stores; parsed as double it may differ from
// that float32 by under half an ulp (2^-24 relative), then both round to nm.
bool close(cloudrp::coord_t a, cloudrp::coord_t b) {
  const double bound = 1.0 + 1.2e-7 * std::fabs(static_cast<double>(a));
  return std::fabs(static_cast<double>(a) - static_cast<double>(b)) <= bound;
}

void check_same_values(const LayerStack& a, const LayerStack& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double za = a.layers[i].z_top, zb = b.layers[i].z_top;
    if (std::fabs(za - zb) > 1.2e-7 * std::fabs(za) + 1e-12) std::abort();
    for (std::size_t k = 0; k < a.layers[i].contours.size(); ++k) {
      const auto& pa = a.layers[i].contours[k].points;
      const auto& pb = b.layers[i].contours[k].points;
      for (std::size_t j = 0; j < pa.size(); ++j)
        if (!close(pa[j].x, pb[j].x) || !close(pa[j].y, pb[j].y)) std::abort();
    }
  }
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cloudrp::CliReadReport report;
  LayerStack stack;
  try {
    stack = cloudrp::read_cli_from_memory({data, size}, "fuzz.cli", &report);
  } catch (const cloudrp::FormatError&) {
    return 0;
  }
  if (report.layers != stack.size()) std::abort();

  cloudrp::CliWriteOptions o;
  o.units = report.units;
  o.date = "010101";
  std::string ascii, binary;
  try {
    ascii = cloudrp::write_cli_to_string(stack, o);
    o.binary = true;
    binary = cloudrp::write_cli_to_string(stack, o);
  } catch (const cloudrp::FormatError&) {
    return 0;  // a value with no float32 in these units: refused, not mangled
  }
  // What we wrote must read back, in the same shape, ASCII and binary alike.
  const LayerStack from_ascii = cloudrp::read_cli_from_memory(as_bytes(ascii), "a.cli");
  const LayerStack from_binary = cloudrp::read_cli_from_memory(as_bytes(binary), "b.cli");
  check_same_shape(stack, from_ascii);
  check_same_shape(stack, from_binary);
  check_same_values(from_binary, from_ascii);

  // The other writers take whatever the reader accepts: self-intersecting, degenerate or
  // misoriented contours must not crash or hang the triangulation.
  (void)cloudrp::extrude_layers(stack);
  std::ostringstream slc(std::ios::binary);
  try {
    cloudrp::write_slc(stack, slc, {}, "f.slc");
  } catch (const cloudrp::FormatError&) {
  }
  if (!stack.empty()) (void)cloudrp::layer_svg(stack, stack.size() - 1);
  return 0;
}
