#include "lattice/rasterise.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dmiasim {
namespace {

// The rasteriser's small helpers are inlined into its loops (GCC would call them).
#define DMIASIM_INLINE [[gnu::always_inline]] inline

// c ? x : y without a branch: which side a body's edge falls for a given cell row changes with
// every pose, so a branch on it is mispredicted often (GCC compiles a double ?: to a branch).
DMIASIM_INLINE double select(bool c, double x, double y) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(x) & mask) | (std::bit_cast<std::uint64_t>(y) & ~mask));
}

// floor(v) and ceil(v) - 1 of v clamped to [lo, hi] (small integers, so that the conversion to
// int is exact and defined): the same integers std::floor and std::ceil give there, without a
// call into libm (x86-64's baseline has no rounding instruction). A NaN v counts as lo.
DMIASIM_INLINE int floor_in(double v, int lo, int hi) {
  const double c = std::max(static_cast<double>(lo), std::min(v, static_cast<double>(hi)));
  const int t = static_cast<int>(c);  // towards zero
  return c < static_cast<double>(t) ? t - 1 : t;
}
DMIASIM_INLINE int ceil_minus_one_in(double v, int lo, int hi) {
  const double c = std::max(static_cast<double>(lo), std::min(v, static_cast<double>(hi)));
  const int t = static_cast<int>(c);
  return c > static_cast<double>(t) ? t : t - 1;
}

// Calls emit(y, x_lo, x_hi) for the cells of row y that overlap the open interval (a, b) (cell
// units), clipped to the lattice; nothing when no cell does.
template <class Emit>
DMIASIM_INLINE void row_span(int y, double a_cells, double b_cells, int width, Emit& emit) {
  // Cell x overlaps the open interval (a, b) iff x < b and x + 1 > a: x from floor(a) to
  // ceil(b) - 1, clipped to [0, width - 1]. Clamping a and b to [-1, width + 1] first changes
  // neither clipped end.
  const int x_lo = std::max(floor_in(a_cells, -1, width + 1), 0);
  const int x_hi = std::min(ceil_minus_one_in(b_cells, -1, width + 1), width - 1);
  if (x_lo <= x_hi) emit(y, x_lo, x_hi);
}

// Rows r (in cell units) whose open strip (r, r+1) meets the open interval (lo, hi), clipped.
DMIASIM_INLINE void row_range(double lo, double hi, int height, int& r_lo, int& r_hi) {
  r_lo = std::max(floor_in(lo, -1, height + 1), 0);
  r_hi = std::min(ceil_minus_one_in(hi, -1, height + 1), height - 1);
}

// Row-strip scanline: for a convex polygon P and the closed strip S = [r, r+1] (cell units),
// P n S is convex with interior iff ymin < r+1 and ymax > r; its x-extent [a, b] closes the
// x-projection of the interior, so cell x is covered iff (x, x+1) meets (a, b).
template <class Emit>
void scan_convex(std::span<const Vec2> polygon_m, int width, int height, double cell_m, Emit&& emit) {
  assert(polygon_m.size() >= 3 && cell_m > 0.0);
  const std::size_t n = polygon_m.size();
  // Each edge in cell units (so that cell edges are integers, exact for power-of-two cell sizes),
  // its lower end first, with its slope dx/dy: computed once, not once per row.
  struct Edge {
    double px, py, qx, qy, slope;
  };
  constexpr std::size_t kSmall = 16;
  Edge edges_small[kSmall];
  std::vector<Edge> edges_big;
  Edge* edges = edges_small;
  if (n > kSmall) {
    edges_big.resize(n);
    edges = edges_big.data();
  }
  const double x0 = polygon_m[0].x() / cell_m, y0 = polygon_m[0].y() / cell_m;
  double ymin = y0, ymax = y0;
  double px = x0, py = y0;
  for (std::size_t i = 0; i < n; ++i) {
    double qx = x0, qy = y0;
    if (i + 1 < n) {
      qx = polygon_m[i + 1].x() / cell_m;
      qy = polygon_m[i + 1].y() / cell_m;
      ymin = std::min(ymin, qy);
      ymax = std::max(ymax, qy);
    }
    Edge& e = edges[i];
    const bool down = py > qy;
    e.px = select(down, qx, px);
    e.py = select(down, qy, py);
    e.qx = select(down, px, qx);
    e.qy = select(down, py, qy);
    // A horizontal edge has no slope (0 here; the strip clipping never uses it).
    e.slope = e.py != e.qy ? (e.qx - e.px) / (e.qy - e.py) : 0.0;
    px = qx;
    py = qy;
  }
  if (!(ymax > ymin)) return;  // degenerate: no interior
  int r_lo, r_hi;
  row_range(ymin, ymax, height, r_lo, r_hi);
  for (int r = r_lo; r <= r_hi; ++r) {
    const double s0 = r, s1 = r + 1.0;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double a = kInf, b = -kInf;
    // Selects rather than branches (which edges meet which strip is different for every pose, so
    // a branch here would be mispredicted often).
    for (std::size_t i = 0; i < n; ++i) {
      const Edge& e = edges[i];
      // The part of the edge inside the closed strip: each end clipped to [s0, s1]. A horizontal
      // edge inside the strip keeps both its ends (slope unused).
      const double xa = select(e.py >= s0, e.px, e.px + (s0 - e.py) * e.slope);
      const double xb = select(e.qy <= s1, e.qx, e.px + (s1 - e.py) * e.slope);
      const bool meets = (e.qy >= s0) & (e.py <= s1);  // else the edge lies outside the strip
      a = std::min(a, select(meets, std::min(xa, xb), kInf));
      b = std::max(b, select(meets, std::max(xa, xb), -kInf));
    }
    if (b > a) row_span(r, a, b, width, emit);
  }
}

// A cell is covered iff the disc's centre is strictly closer than the radius to the closed
// square; per row that is |x-distance| < sqrt(R^2 - dy^2), the same open-interval test.
template <class Emit>
void scan_circle(const Vec2& centre_m, double radius_m, int width, int height, double cell_m, Emit&& emit) {
  assert(radius_m > 0.0 && cell_m > 0.0);
  const double cx = centre_m.x() / cell_m, cy = centre_m.y() / cell_m, r = radius_m / cell_m;
  const double r2 = r * r;
  int r_lo, r_hi;
  row_range(cy - r, cy + r, height, r_lo, r_hi);
  for (int row = r_lo; row <= r_hi; ++row) {
    const double y0 = row, y1 = row + 1.0;
    // The distance from cy to [y0, y1]: at most one of the two differences is positive.
    const double d = std::max(y0 - cy, cy - y1);
    const double dy = select(d > 0.0, d, 0.0);
    const double rest = r2 - dy * dy;
    if (!(rest > 0.0)) continue;
    const double h = std::sqrt(rest);
    row_span(row, cx - h, cx + h, width, emit);
  }
}

struct CellSink {
  int width;
  std::vector<int>& out;
  void operator()(int y, int x_lo, int x_hi) const {
    const int row = y * width;
    for (int x = x_lo; x <= x_hi; ++x) out.push_back(row + x);
  }
};

struct SpanSink {
  std::vector<CellSpan>& out;
  void operator()(int y, int x_lo, int x_hi) const { out.push_back(CellSpan{y, x_lo, x_hi}); }
};

}  // namespace

void rasterise_convex(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices) {
  scan_convex(polygon_m, width, height, cell_m, CellSink{width, out_indices});
}

void rasterise_circle(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                      std::vector<int>& out_indices) {
  scan_circle(centre_m, radius_m, width, height, cell_m, CellSink{width, out_indices});
}

void rasterise_convex_spans(std::span<const Vec2> polygon_m, int width, int height, double cell_m,
                            std::vector<CellSpan>& out) {
  scan_convex(polygon_m, width, height, cell_m, SpanSink{out});
}

void rasterise_circle_spans(const Vec2& centre_m, double radius_m, int width, int height, double cell_m,
                            std::vector<CellSpan>& out) {
  scan_circle(centre_m, radius_m, width, height, cell_m, SpanSink{out});
}

void span_cells(std::span<const CellSpan> spans, int width, std::vector<int>& out) {
  const std::size_t first = out.size();
  const CellSink sink{width, out};
  bool sorted = true;  // spans of one shape come row by row: already in increasing cell order
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const CellSpan& s = spans[i];
    if (i > 0) {
      const CellSpan& p = spans[i - 1];
      sorted = sorted && (s.row > p.row || (s.row == p.row && s.x_lo > p.x_hi));
    }
    sink(s.row, s.x_lo, s.x_hi);
  }
  if (sorted) return;
  const auto from = out.begin() + static_cast<std::ptrdiff_t>(first);
  std::sort(from, out.end());
  out.erase(std::unique(from, out.end()), out.end());
}

}  // namespace dmiasim
