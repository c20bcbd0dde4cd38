// Exact rasterisation of body shapes onto the lattice: a cell is covered when the shape and the
// cell's square overlap with positive area (touching edges or corners do not count).
#pragma once

#include <span>
#include <vector>

#include "core/cell.h"

namespace dmiasim {

class Lattice;

/// The covered cells x_lo..x_hi (inclusive, x_lo <= x_hi) of lattice row `row`.
struct CellSpan {
  int row = 0;
  int x_lo = 0;
  int x_hi = 0;
  friend bool operator==(const CellSpan&, const CellSpan&) = default;
};

/// The cells x0..x1 by y0..y1 (inclusive).
struct CellBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};

/// Appends to `out` the in-lattice cells a convex polygon (world metres, counter-clockwise,
/// >= 3 vertices, non-degenerate) overlaps with positive area. No duplicates for one call.
void rasterise_convex(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices);

/// The same for a disc of radius_m > 0 centred at centre_m.
void rasterise_circle(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices);

/// The same cells as rasterise_convex() gives, as row spans appended to `out` in increasing row
/// order (rows without a covered cell left out): a few numbers per row instead of one per cell,
/// so a caller can tell cheaply whether a shape's cells changed.
void rasterise_convex_spans(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                            std::vector<CellSpan>& out);

/// The same cells as rasterise_circle() gives, as row spans (see rasterise_convex_spans()).
void rasterise_circle_spans(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                            std::vector<CellSpan>& out);

/// Appends the cells of `spans` (row-major indices, `width` cells a row) to `out`; the appended
/// part is sorted and each cell appears once, also when the spans overlap (several pieces).
void span_cells(std::span<const CellSpan> spans, int width, std::vector<int>& out);

}  // namespace dmiasim
