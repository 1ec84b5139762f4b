// grid_components.h — connected components of the cells of a grid in a given state.
//
// Input: a row-major grid of nx × ny cells (`cells`, one state byte each), the state to
// label, and the connectivity (4: edge neighbours; 8: corner neighbours too — use 4 for
// one state and 8 for the other so that the two partitions nest properly). Output: per
// cell, its component's label (0, 1, … in scan order of each component's first cell) or
// -1 for a cell in another state; returns the number of components. Deterministic.
// O(nx·ny).
#pragma once

#include <cstdint>
#include <vector>

namespace cloudrp {

int label_grid_components(const std::vector<std::uint8_t>& cells, int nx, int ny, std::uint8_t state,
                          bool eight_connected, std::vector<int>& label);

}  // namespace cloudrp
