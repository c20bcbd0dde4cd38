// Exact rasterisation of body shapes onto the lattice: a cell is covered when the shape and the
// cell's square overlap with positive area (touching edges or corners do not count).
#pragma once

#include <span>
#include <vector>

#include "core/cell.h"

namespace dmiasim {

class Lattice;

/// Appends to `out` the in-lattice cells a convex polygon (world metres, counter-clockwise,
/// >= 3 vertices, non-degenerate) overlaps with positive area. No duplicates for one call.
void rasterise_convex(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices);

/// The same for a disc of radius_m > 0 centred at centre_m.
void rasterise_circle(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices);

}  // namespace dmiasim
