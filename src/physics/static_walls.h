// Merging blocked lattice cells into few rectangles, so a large map becomes few Box2D fixtures.
#pragma once

#include <cstdint>
#include <vector>

namespace dmiasim {

/// Cells [x0, x1) x [y0, y1).
struct CellRect {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

/// Disjoint rectangles covering exactly the blocked cells (row-major from the bottom row):
/// horizontal runs per row, then runs with the same extent in consecutive rows stacked.
std::vector<CellRect> merge_blocked_cells(const std::vector<std::uint8_t>& blocked, int width, int height);

}  // namespace dmiasim
