#include "lattice/rasterise.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace dmiasim {
namespace {

// Appends cells x in [x_lo, x_hi] of row y, clipped to the lattice.
void append_row(int y, double a_cells, double b_cells, int width, std::vector<int>& out) {
  // Cell x overlaps the open interval (a, b) iff x < b and x + 1 > a.
  const double lo = std::floor(a_cells);
  const double hi = std::ceil(b_cells) - 1.0;
  const int x_lo = lo < 0.0 ? 0 : static_cast<int>(std::min(lo, double(width)));
  const int x_hi = hi >= double(width) ? width - 1 : static_cast<int>(std::max(hi, -1.0));
  const int row = y * width;
  for (int x = x_lo; x <= x_hi; ++x) out.push_back(row + x);
}

// Rows r (in cell units) whose open strip (r, r+1) meets the open interval (lo, hi), clipped.
void row_range(double lo, double hi, int height, int& r_lo, int& r_hi) {
  const double a = std::floor(lo), b = std::ceil(hi) - 1.0;
  r_lo = a < 0.0 ? 0 : static_cast<int>(std::min(a, double(height)));
  r_hi = b >= double(height) ? height - 1 : static_cast<int>(std::max(b, -1.0));
}

}  // namespace

// Row-strip scanline: for a convex polygon P and the closed strip S = [r, r+1] (cell units),
// P n S is convex with interior iff ymin < r+1 and ymax > r; its x-extent [a, b] closes the
// x-projection of the interior, so cell x is covered iff (x, x+1) meets (a, b).
void rasterise_convex(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices) {
  assert(polygon_m.size() >= 3 && cell_m > 0.0);
  const std::size_t n = polygon_m.size();
  // Work in cell units so that cell edges are integers (exact for power-of-two cell sizes).
  constexpr int kSmall = 16;
  double xs_small[kSmall], ys_small[kSmall];
  std::vector<double> xs_big, ys_big;
  double* xs = xs_small;
  double* ys = ys_small;
  if (n > kSmall) {
    xs_big.resize(n);
    ys_big.resize(n);
    xs = xs_big.data();
    ys = ys_big.data();
  }
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = polygon_m[i].x() / cell_m;
    ys[i] = polygon_m[i].y() / cell_m;
    ymin = std::min(ymin, ys[i]);
    ymax = std::max(ymax, ys[i]);
  }
  if (!(ymax > ymin)) return;  // degenerate: no interior
  int r_lo, r_hi;
  row_range(ymin, ymax, height, r_lo, r_hi);
  for (int r = r_lo; r <= r_hi; ++r) {
    const double y0 = r, y1 = r + 1.0;
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1 == n) ? 0 : i + 1;
      double px = xs[i], py = ys[i], qx = xs[j], qy = ys[j];
      if (py > qy) {
        std::swap(px, qx);
        std::swap(py, qy);
      }
      if (qy < y0 || py > y1) continue;  // edge entirely outside the closed strip
      // The part of the edge inside the strip: clip each end to [y0, y1].
      if (py == qy) {
        a = std::min(a, std::min(px, qx));
        b = std::max(b, std::max(px, qx));
        continue;
      }
      const double slope = (qx - px) / (qy - py);
      const double xa = py >= y0 ? px : px + (y0 - py) * slope;
      const double xb = qy <= y1 ? qx : px + (y1 - py) * slope;
      a = std::min(a, std::min(xa, xb));
      b = std::max(b, std::max(xa, xb));
    }
    if (b > a) append_row(r, a, b, width, out_indices);
  }
}

// A cell is covered iff the disc's centre is strictly closer than the radius to the closed
// square; per row that is |x-distance| < sqrt(R^2 - dy^2), the same open-interval test.
void rasterise_circle(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices) {
  assert(radius_m > 0.0 && cell_m > 0.0);
  const double cx = centre_m.x() / cell_m, cy = centre_m.y() / cell_m, r = radius_m / cell_m;
  const double r2 = r * r;
  int r_lo, r_hi;
  row_range(cy - r, cy + r, height, r_lo, r_hi);
  for (int row = r_lo; row <= r_hi; ++row) {
    const double y0 = row, y1 = row + 1.0;
    const double dy = cy < y0 ? y0 - cy : (cy > y1 ? cy - y1 : 0.0);
    const double rest = r2 - dy * dy;
    if (!(rest > 0.0)) continue;
    const double h = std::sqrt(rest);
    append_row(row, cx - h, cx + h, width, out_indices);
  }
}

}  // namespace dmiasim
