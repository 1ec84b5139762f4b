// distance_transform.h — the exact squared Euclidean distance transform of a grid.
//
// Input: a row-major grid of nx × ny cells, non-zero where a cell is a seed. Output: for
// every cell, the squared distance (in cells², between cell centres) to the nearest seed;
// 1e20 where the grid has none. Felzenszwalb & Huttenlocher (2012), "Distance transforms
// of sampled functions": separable, one exact 1D lower-envelope pass per row, then per
// column. O(nx·ny). Deterministic.
#pragma once

#include <cstdint>
#include <vector>

namespace cloudrp {

std::vector<double> squared_distance_cells(const std::vector<std::uint8_t>& seeds, int nx, int ny);

}  // namespace cloudrp
