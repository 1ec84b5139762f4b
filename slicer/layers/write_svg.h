// write_svg.h — SVG drawings of the layer stack: one file per layer and a contact sheet.
//
// Coordinates are mm (build x, y) with a viewBox; y is flipped (SVG y = -y) so +y is up.
// Every drawing of a stack uses the same box (the x/y box of all contours and overlay
// points, plus a margin), so the layers line up when flipped through.
//
// A layer: all its contours in one path filled with the even-odd rule (holes show as
// holes whatever their nesting), then the outlines stroked by kind — outer loops
// (counter-clockwise) in outer_stroke, holes (clockwise) in hole_stroke; open polylines and
// hatches as thin grey lines. Optionally the layer's projected cloud points as dots
// (SvgOptions::points, one list per layer), decimated evenly to at most max_dots, and the
// points left out as outliers (SvgOptions::outliers, one list per layer, never
// decimated) as larger rings in outlier_color, so a stray shows where it was.
// The contact sheet: a grid of all layers, or max_sheet_layers of them evenly spaced
// (first and last included), each labelled "#index  z Z  t THICKNESS" (mm).
//
// Throws std::invalid_argument when points or outliers is not empty and not one list per layer, or a
// layer index is out of range; FormatError (naming the file) when writing fails.
// Files go through AtomicFile. Cost: O(vertices + dots).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp {

struct SvgOptions {
  double margin_mm = 1.0;                 // blank border around the box
  std::string fill = "#a9c8ec";           // solid material
  std::string outer_stroke = "#1f4e99";   // counter-clockwise loops (outer)
  std::string hole_stroke = "#c0392b";    // clockwise loops (holes)
  double stroke_mm = 0.0;                 // outline width; 0: 0.2% of the box diagonal
  std::vector<std::vector<Eigen::Vector2d>> points;  // per layer, mm; empty: no dots
  std::size_t max_dots = 20000;           // per layer; more are decimated evenly
  double dot_mm = 0.0;                    // dot diameter; 0: 0.3% of the box diagonal
  std::string dot_color = "#202020";
  std::vector<std::vector<Eigen::Vector2d>> outliers;  // per layer, mm; empty: none drawn
  std::string outlier_color = "#d6249f";  // rings around left-out points
  std::size_t max_sheet_layers = 64;      // contact sheet: at most this many layers
};

// The SVG text of layer `layer`.
std::string layer_svg(const LayerStack& stack, std::size_t layer, const SvgOptions& options = {});

// The contact sheet's SVG text.
std::string contact_sheet_svg(const LayerStack& stack, const SvgOptions& options = {});

// Which layers the contact sheet shows: all if layers <= max, else max evenly spaced
// indices including 0 and layers - 1 (ascending, distinct).
std::vector<std::size_t> contact_sheet_layers(std::size_t layers, std::size_t max);

// Writes DIR/layer-NNNN.svg for every layer (NNNN zero-padded to at least 4 digits) and
// DIR/contact-sheet.svg, creating DIR. Returns the number of files written.
std::size_t write_layer_svgs(const LayerStack& stack, const std::filesystem::path& dir,
                             const SvgOptions& options = {});

void write_contact_sheet(const LayerStack& stack, const std::filesystem::path& file,
                         const SvgOptions& options = {});

}  // namespace cloudrp
