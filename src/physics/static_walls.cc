#include "physics/static_walls.h"

#include <cassert>
#include <map>
#include <utility>

namespace dmiasim {

std::vector<CellRect> merge_blocked_cells(const std::vector<std::uint8_t>& blocked, int width, int height) {
  assert(blocked.size() == static_cast<std::size_t>(width) * height);
  std::vector<CellRect> done;
  std::map<std::pair<int, int>, int> open;  // run (x0, x1) -> the row where its stack began
  for (int y = 0; y <= height; ++y) {
    std::map<std::pair<int, int>, int> next;
    if (y < height) {
      const std::uint8_t* row = blocked.data() + static_cast<std::size_t>(y) * width;
      for (int x = 0; x < width;) {
        if (!row[x]) {
          ++x;
          continue;
        }
        int x1 = x;
        while (x1 < width && row[x1]) ++x1;
        auto it = open.find({x, x1});
        next[{x, x1}] = it != open.end() ? it->second : y;
        x = x1;
      }
    }
    for (const auto& [run, y0] : open)
      if (!next.count(run)) done.push_back({run.first, run.second, y0, y});
    open = std::move(next);
  }
  return done;
}

}  // namespace dmiasim
