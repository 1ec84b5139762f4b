#include "slicer/geometry/grid_components.h"

#include <cstddef>

namespace cloudrp {

int label_grid_components(const std::vector<std::uint8_t>& cells, int nx, int ny, std::uint8_t state,
                          bool eight_connected, std::vector<int>& label) {
  label.assign(cells.size(), -1);
  int count = 0;
  std::vector<std::size_t> stack;
  const std::size_t w = static_cast<std::size_t>(nx);
  for (std::size_t s = 0; s < cells.size(); ++s) {
    if (cells[s] != state || label[s] != -1) continue;
    label[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || (!eight_connected && dx != 0 && dy != 0)) continue;
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= nx || yy >= ny) continue;
          const std::size_t j = static_cast<std::size_t>(yy) * w + static_cast<std::size_t>(xx);
          if (cells[j] == state && label[j] == -1) {
            label[j] = count;
            stack.push_back(j);
          }
        }
    }
    ++count;
  }
  return count;
}

}  // namespace cloudrp
