#include "lattice/rasterise.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dmiasim {
namespace {

// The rasteriser's small helpers are inlined into its loops (GCC would call them).
#define DMIASIM_INLINE [[gnu::always_inline]] inline

// Branch-free double arithmetic for the loops below: which side of a cell row a body's edge falls
// changes with every pose, so a branch on it is mispredicted often, and GCC compiles a double ?:
// (and a clamp) to a branch. Each helper gives exactly the value of the expression it names.
#if defined(__SSE2__)
struct Mask {
  __m128d m;
};
DMIASIM_INLINE __m128d sd(double v) { return _mm_set_sd(v); }
DMIASIM_INLINE Mask ge(double a, double b) { return {_mm_cmpge_sd(sd(a), sd(b))}; }  // a >= b
DMIASIM_INLINE Mask le(double a, double b) { return {_mm_cmple_sd(sd(a), sd(b))}; }  // a <= b
DMIASIM_INLINE Mask gt(double a, double b) { return {_mm_cmpgt_sd(sd(a), sd(b))}; }  // a > b
DMIASIM_INLINE Mask operator&(Mask a, Mask b) { return {_mm_and_pd(a.m, b.m)}; }
DMIASIM_INLINE double select(Mask c, double x, double y) {  // c ? x : y
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(c.m, sd(x)), _mm_andnot_pd(c.m, sd(y))));
}
// std::min(a, b) is (b < a) ? b : a, which MINSD computes with b first; std::max likewise.
DMIASIM_INLINE double min_of(double a, double b) { return _mm_cvtsd_f64(_mm_min_sd(sd(b), sd(a))); }
DMIASIM_INLINE double max_of(double a, double b) { return _mm_cvtsd_f64(_mm_max_sd(sd(b), sd(a))); }
#else
struct Mask {
  bool m;
};
DMIASIM_INLINE Mask ge(double a, double b) { return {a >= b}; }
DMIASIM_INLINE Mask le(double a, double b) { return {a <= b}; }
DMIASIM_INLINE Mask gt(double a, double b) { return {a > b}; }
DMIASIM_INLINE Mask operator&(Mask a, Mask b) { return {a.m && b.m}; }
DMIASIM_INLINE double select(Mask c, double x, double y) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(c.m);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(x) & mask) | (std::bit_cast<std::uint64_t>(y) & ~mask));
}
DMIASIM_INLINE double min_of(double a, double b) { return std::min(a, b); }
DMIASIM_INLINE double max_of(double a, double b) { return std::max(a, b); }
#endif

// floor(v) and ceil(v) - 1 of v clamped to [lo, hi] (small integers, so that the conversion to
// int is exact and defined): the same integers std::floor and std::ceil give there, without a
// call into libm (x86-64's baseline has no rounding instruction). A NaN v counts as lo.
DMIASIM_INLINE int floor_in(double v, int lo, int hi) {
  const double c = max_of(static_cast<double>(lo), min_of(v, static_cast<double>(hi)));
  const int t = static_cast<int>(c);  // towards zero
  return t - static_cast<int>(c < static_cast<double>(t));
}
DMIASIM_INLINE int ceil_minus_one_in(double v, int lo, int hi) {
  const double c = max_of(static_cast<double>(lo), min_of(v, static_cast<double>(hi)));
  const int t = static_cast<int>(c);
  return t - static_cast<int>(!(c > static_cast<double>(t)));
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
    const Mask down = gt(py, qy);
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
  // The rows, for `count` edges: a compile-time 4 for the common box (the edge loop then unrolls
  // and its values stay in registers), else n. The same operations either way.
  auto scan_rows = [&](auto count) {
    for (int r = r_lo; r <= r_hi; ++r) {
      const double s0 = r, s1 = r + 1.0;
      constexpr double kInf = std::numeric_limits<double>::infinity();
      double a = kInf, b = -kInf;
      // Selects rather than branches (which edges meet which strip is different for every pose, so
      // a branch here would be mispredicted often). For each edge: the part inside the closed
      // strip, each end clipped to [s0, s1] (a horizontal edge inside the strip keeps both ends, its
      // slope unused); an edge outside the strip adds nothing.
#if defined(__SSE2__)
      // The same expressions in SSE2 registers (scalar lanes), so no value leaves them per edge.
      const __m128d v_s0 = _mm_set_sd(s0), v_s1 = _mm_set_sd(s1);
      const __m128d v_inf = _mm_set_sd(kInf), v_ninf = _mm_set_sd(-kInf);
      __m128d va = v_inf, vb = v_ninf;
      auto pick = [](__m128d mask, __m128d x, __m128d y) {
        return _mm_or_pd(_mm_and_pd(mask, x), _mm_andnot_pd(mask, y));
      };
      for (std::size_t i = 0; i < count; ++i) {
        const Edge& e = edges[i];
        const __m128d epx = _mm_load_sd(&e.px), epy = _mm_load_sd(&e.py), eqx = _mm_load_sd(&e.qx);
        const __m128d eqy = _mm_load_sd(&e.qy), slope = _mm_load_sd(&e.slope);
        const __m128d xa =
            pick(_mm_cmpge_sd(epy, v_s0), epx, _mm_add_sd(epx, _mm_mul_sd(_mm_sub_sd(v_s0, epy), slope)));
        const __m128d xb =
            pick(_mm_cmple_sd(eqy, v_s1), eqx, _mm_add_sd(epx, _mm_mul_sd(_mm_sub_sd(v_s1, epy), slope)));
        const __m128d meets = _mm_and_pd(_mm_cmpge_sd(eqy, v_s0), _mm_cmple_sd(epy, v_s1));
        // std::min(x, y) is (y < x) ? y : x, which MINSD computes with y first; std::max likewise.
        va = _mm_min_sd(pick(meets, _mm_min_sd(xb, xa), v_inf), va);
        vb = _mm_max_sd(pick(meets, _mm_max_sd(xb, xa), v_ninf), vb);
      }
      a = _mm_cvtsd_f64(va);
      b = _mm_cvtsd_f64(vb);
#else
      for (std::size_t i = 0; i < count; ++i) {
        const Edge& e = edges[i];
        const double xa = select(ge(e.py, s0), e.px, e.px + (s0 - e.py) * e.slope);
        const double xb = select(le(e.qy, s1), e.qx, e.px + (s1 - e.py) * e.slope);
        const Mask meets = ge(e.qy, s0) & le(e.py, s1);
        a = min_of(a, select(meets, min_of(xa, xb), kInf));
        b = max_of(b, select(meets, max_of(xa, xb), -kInf));
      }
#endif
      if (b > a) row_span(r, a, b, width, emit);
    }
  };
  if (n == 4)
    scan_rows(std::integral_constant<std::size_t, 4>{});
  else
    scan_rows(n);
}

// The distance from cy to the row strip [row, row + 1] (cell units).
DMIASIM_INLINE double row_gap(int row, double cy) {
  const double y0 = row, y1 = row + 1.0;
  // At most one of the two differences is positive.
  const double d = max_of(y0 - cy, cy - y1);
  return select(gt(d, 0.0), d, 0.0);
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
  if (cx - r >= 1.0 && cx + r <= width - 1.0) {
    // The usual case, a disc a cell or more inside the lattice's columns: every chord end cx -+ h
    // (h <= r but for a rounding) lies inside (0, width), where the clamps and clips of row_span()
    // change nothing and truncation is floor, so the ends are the same with less work.
    for (int row = r_lo; row <= r_hi; ++row) {
      const double dy = row_gap(row, cy);
      const double rest = r2 - dy * dy;
      if (!(rest > 0.0)) continue;
      const double h = std::sqrt(rest);
      const double a = cx - h, b = cx + h;
      const int ta = static_cast<int>(a), tb = static_cast<int>(b);  // floor(a), floor(b)
      emit(row, ta, tb - static_cast<int>(!(b > static_cast<double>(tb))));
    }
    return;
  }
  for (int row = r_lo; row <= r_hi; ++row) {
    const double dy = row_gap(row, cy);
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
