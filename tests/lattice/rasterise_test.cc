#include "lattice/rasterise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "core/rng.h"

namespace dmiasim {
namespace {

using Poly = std::vector<Vec2>;

double area(const Poly& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

// Sutherland-Hodgman: keeps the part of `poly` on the side of axis `axis` where
// sign * coord >= sign * bound.
Poly clip(const Poly& poly, int axis, double bound, double sign) {
  Poly out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}

// The reference: every lattice cell whose square overlaps the polygon with positive area.
std::set<int> brute_polygon(const Poly& poly, int w, int h, double cell_m) {
  std::set<int> cells;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Poly p = poly;
      p = clip(p, 0, x * cell_m, 1.0);
      if (p.size() >= 3) p = clip(p, 0, (x + 1) * cell_m, -1.0);
      if (p.size() >= 3) p = clip(p, 1, y * cell_m, 1.0);
      if (p.size() >= 3) p = clip(p, 1, (y + 1) * cell_m, -1.0);
      if (p.size() >= 3 && std::abs(area(p)) > 1e-12 * cell_m * cell_m) cells.insert(y * w + x);
    }
  }
  return cells;
}

std::set<int> brute_circle(const Vec2& c, double r, int w, int h, double cell_m) {
  std::set<int> cells;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double qx = std::clamp(c.x(), x * cell_m, (x + 1) * cell_m);
      const double qy = std::clamp(c.y(), y * cell_m, (y + 1) * cell_m);
      if (std::hypot(c.x() - qx, c.y() - qy) < r) cells.insert(y * w + x);
    }
  }
  return cells;
}

std::set<int> fast_polygon(const Poly& poly, int w, int h, double cell_m) {
  std::vector<int> out;
  rasterise_convex(poly, w, h, cell_m, out);
  const std::set<int> s(out.begin(), out.end());
  EXPECT_EQ(s.size(), out.size()) << "duplicate cells";
  return s;
}

std::set<int> fast_circle(const Vec2& c, double r, int w, int h, double cell_m) {
  std::vector<int> out;
  rasterise_circle(c, r, w, h, cell_m, out);
  const std::set<int> s(out.begin(), out.end());
  EXPECT_EQ(s.size(), out.size()) << "duplicate cells";
  return s;
}

// Counter-clockwise convex hull (Andrew's monotone chain).
Poly hull(Poly pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Poly h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Poly regular(int n, double radius_m) {
  Poly p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    p.push_back({radius_m * std::cos(a), radius_m * std::sin(a)});
  }
  return p;
}

Poly box(double hw, double hh) { return {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}}; }

Poly posed(const Poly& local, const Vec2& pos, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Poly out;
  for (const Vec2& v : local) out.push_back({pos.x() + c * v.x() - s * v.y(), pos.y() + s * v.x() + c * v.y()});
  return out;
}

TEST(Rasterise, UnitBoxOnIntegerCoordinatesCoversOneCell) {
  const Poly p = {{3, 2}, {4, 2}, {4, 3}, {3, 3}};
  const std::set<int> got = fast_polygon(p, 10, 10, 1.0);
  EXPECT_EQ(got, std::set<int>{2 * 10 + 3});
}

TEST(Rasterise, AlignedBoxesAtSeveralCellSizes) {
  for (double cell_m : {0.25, 0.5, 1.0, 2.0}) {
    // A box exactly 3 x 2 cells with its corner on the lattice point (1, 4).
    const double x0 = 1 * cell_m, y0 = 4 * cell_m;
    const Poly p = {{x0, y0}, {x0 + 3 * cell_m, y0}, {x0 + 3 * cell_m, y0 + 2 * cell_m}, {x0, y0 + 2 * cell_m}};
    std::set<int> want;
    for (int y = 4; y < 6; ++y) {
      for (int x = 1; x < 4; ++x) want.insert(y * 12 + x);
    }
    EXPECT_EQ(fast_polygon(p, 12, 12, cell_m), want) << "cell_m " << cell_m;
    EXPECT_EQ(brute_polygon(p, 12, 12, cell_m), want) << "cell_m " << cell_m;
  }
}

TEST(Rasterise, TouchingCornersAndEdgesDoNotCount) {
  // A diamond with vertices on the lattice points (5,3), (7,5), (5,7), (3,5): rows of 2, 4, 4, 2
  // cells; the cells that only touch a vertex, such as (2,4) or (7,4), are not covered.
  const Poly d = {{5, 3}, {7, 5}, {5, 7}, {3, 5}};
  const std::set<int> got = fast_polygon(d, 10, 10, 1.0);
  EXPECT_EQ(got, brute_polygon(d, 10, 10, 1.0));
  EXPECT_EQ(got.size(), 12u);
  EXPECT_FALSE(got.count(4 * 10 + 7));
  EXPECT_FALSE(got.count(4 * 10 + 2));
  EXPECT_TRUE(got.count(3 * 10 + 4));
  EXPECT_FALSE(got.count(3 * 10 + 3));
  // A triangle with a vertex exactly on a lattice point and edges along cell edges.
  const Poly t = {{2, 2}, {4, 2}, {2, 4}};
  EXPECT_EQ(fast_polygon(t, 10, 10, 1.0), (std::set<int>{22, 23, 32}));
  // A disc of radius 1 centred on a lattice point: the 4 cells around it, not the diagonal ones.
  EXPECT_EQ(fast_circle({5, 5}, 1.0, 10, 10, 1.0), (std::set<int>{44, 45, 54, 55}));
  // A disc of radius 0.5 centred in a cell touches its 4 neighbours' edges only.
  EXPECT_EQ(fast_circle({5.5, 5.5}, 0.5, 10, 10, 1.0), (std::set<int>{55}));
}

TEST(Rasterise, ClipsToTheLattice) {
  const Poly p = {{-3, -3}, {2.5, -3}, {2.5, 1.5}, {-3, 1.5}};
  EXPECT_EQ(fast_polygon(p, 4, 4, 1.0), (std::set<int>{0, 1, 2, 4, 5, 6}));
  const Poly outside = {{-5, -5}, {-1, -5}, {-1, -1}};
  EXPECT_TRUE(fast_polygon(outside, 4, 4, 1.0).empty());
  const Poly above = {{0, 4}, {4, 4}, {4, 6}, {0, 6}};  // touches the top edge only
  EXPECT_TRUE(fast_polygon(above, 4, 4, 1.0).empty());
  EXPECT_EQ(fast_circle({4.5, 1.5}, 1.2, 4, 4, 1.0), (std::set<int>{3, 7, 11}));
  EXPECT_TRUE(fast_circle({10, 10}, 1.0, 4, 4, 1.0).empty());
}

TEST(Rasterise, RandomConvexPolygonsMatchBruteForce) {
  Rng rng(7, "test.rasterise.polygons");
  const int w = 14, h = 11;
  int covered_total = 0;
  for (double cell_m : {1.0, 0.5, 0.37, 0.1, 2.0}) {
    for (int trial = 0; trial < 300; ++trial) {
      Poly local;
      const int kind = trial % 3;
      const double size_m = cell_m * (0.2 + 4.0 * rng.uniform());
      if (kind == 0) {
        local = box(size_m * (0.2 + rng.uniform()), size_m * (0.2 + rng.uniform()));
      } else if (kind == 1) {
        local = regular(6, size_m);
      } else {
        Poly pts;
        const int n = rng.uniform_int(3, 12);
        for (int i = 0; i < n; ++i) pts.push_back({size_m * (2 * rng.uniform() - 1), size_m * (2 * rng.uniform() - 1)});
        local = hull(pts);
        if (local.size() < 3 || area(local) < 1e-6 * cell_m * cell_m) continue;
      }
      // Poses reach past every side of the lattice, so clipping is exercised too.
      const Vec2 pos{(-2 + (w + 4) * rng.uniform()) * cell_m, (-2 + (h + 4) * rng.uniform()) * cell_m};
      const double angle = (trial % 5 == 0) ? 0.0 : 2 * std::numbers::pi * rng.uniform();
      const Poly p = posed(local, pos, angle);
      const std::set<int> want = brute_polygon(p, w, h, cell_m);
      ASSERT_EQ(fast_polygon(p, w, h, cell_m), want) << "cell_m " << cell_m << " trial " << trial;
      covered_total += static_cast<int>(want.size());
    }
  }
  EXPECT_GT(covered_total, 1000);  // the shapes did land on the lattice
}

TEST(Rasterise, RandomLatticeAlignedPolygonsMatchBruteForce) {
  // Vertices on lattice points (and half points): edges and vertices fall exactly on cell edges.
  Rng rng(11, "test.rasterise.aligned");
  for (double cell_m : {1.0, 0.5, 0.25}) {
    for (int trial = 0; trial < 300; ++trial) {
      Poly pts;
      const int n = rng.uniform_int(3, 8);
      for (int i = 0; i < n; ++i) {
        pts.push_back({0.5 * rng.uniform_int(-2, 22) * cell_m, 0.5 * rng.uniform_int(-2, 22) * cell_m});
      }
      const Poly p = hull(pts);
      if (p.size() < 3) continue;
      ASSERT_EQ(fast_polygon(p, 10, 10, cell_m), brute_polygon(p, 10, 10, cell_m))
          << "cell_m " << cell_m << " trial " << trial;
    }
  }
}

TEST(Rasterise, ManyVerticesAndEitherOrientation) {
  // More vertices than the rasteriser keeps on the stack, and a clockwise copy of each shape.
  Rng rng(5, "test.rasterise.many");
  for (int trial = 0; trial < 100; ++trial) {
    const int n = rng.uniform_int(17, 60);
    const Poly p = posed(regular(n, 0.5 + 4.0 * rng.uniform()), {12 * rng.uniform(), 9 * rng.uniform()},
                         rng.uniform());
    const std::set<int> want = brute_polygon(p, 12, 9, 1.0);
    ASSERT_EQ(fast_polygon(p, 12, 9, 1.0), want) << "trial " << trial;
    const Poly cw(p.rbegin(), p.rend());
    ASSERT_EQ(fast_polygon(cw, 12, 9, 1.0), want) << "trial " << trial;
  }
}

TEST(Rasterise, RandomCirclesMatchBruteForce) {
  Rng rng(3, "test.rasterise.circles");
  for (double cell_m : {1.0, 0.5, 0.37, 0.1}) {
    for (int trial = 0; trial < 400; ++trial) {
      const Vec2 c{(-2 + 16 * rng.uniform()) * cell_m, (-2 + 13 * rng.uniform()) * cell_m};
      const double r = cell_m * (0.05 + 4.0 * rng.uniform());
      ASSERT_EQ(fast_circle(c, r, 12, 9, cell_m), brute_circle(c, r, 12, 9, cell_m))
          << "cell_m " << cell_m << " trial " << trial;
    }
  }
  // Centres and radii on the half-lattice: the distance ties are exact.
  for (int cx = -2; cx <= 24; ++cx) {
    for (int cy = -2; cy <= 20; cy += 3) {
      for (int r2 = 1; r2 <= 6; ++r2) {
        const Vec2 c{0.5 * cx, 0.5 * cy};
        ASSERT_EQ(fast_circle(c, 0.5 * r2, 12, 9, 1.0), brute_circle(c, 0.5 * r2, 12, 9, 1.0));
      }
    }
  }
}

// The row spans of a shape are its cells: one span per covered row, rows increasing, each span
// inside the lattice and non-empty, and span_cells() of them the very list rasterise_*() gives
// (so two equal span lists are two equal cell lists, the rule the simulation's loop relies on to
// leave a body that stayed on its cells alone).
void expect_spans_are_cells(const std::vector<CellSpan>& spans, const std::vector<int>& cells, int w, int h) {
  for (std::size_t i = 0; i < spans.size(); ++i) {
    EXPECT_GE(spans[i].row, 0);
    EXPECT_LT(spans[i].row, h);
    EXPECT_GE(spans[i].x_lo, 0);
    EXPECT_LE(spans[i].x_lo, spans[i].x_hi);
    EXPECT_LT(spans[i].x_hi, w);
    if (i > 0) {
      EXPECT_GT(spans[i].row, spans[i - 1].row);
    }
  }
  std::vector<int> from_spans{-5};  // span_cells() appends
  span_cells(spans, w, from_spans);
  std::vector<int> want{-5};
  want.insert(want.end(), cells.begin(), cells.end());
  EXPECT_EQ(from_spans, want);
}

TEST(RasteriseSpans, PolygonAndCircleSpansAreTheirCells) {
  Rng rng(13, "test.rasterise.spans");
  const int w = 14, h = 11;
  int rows = 0;
  for (double cell_m : {1.0, 0.5, 0.37, 0.1}) {
    for (int trial = 0; trial < 300; ++trial) {
      const double size_m = cell_m * (0.2 + 4.0 * rng.uniform());
      const Poly local = trial % 2 == 0 ? box(size_m * (0.2 + rng.uniform()), size_m * (0.2 + rng.uniform()))
                                        : regular(rng.uniform_int(3, 20), size_m);
      const Vec2 pos{(-3 + (w + 6) * rng.uniform()) * cell_m, (-3 + (h + 6) * rng.uniform()) * cell_m};
      const Poly p = posed(local, pos, 2 * std::numbers::pi * rng.uniform());
      std::vector<CellSpan> spans;
      std::vector<int> cells;
      rasterise_convex_spans(p, w, h, cell_m, spans);
      rasterise_convex(p, w, h, cell_m, cells);
      expect_spans_are_cells(spans, cells, w, h);
      rows += static_cast<int>(spans.size());

      spans.clear();
      cells.clear();
      rasterise_circle_spans(pos, size_m, w, h, cell_m, spans);
      rasterise_circle(pos, size_m, w, h, cell_m, cells);
      expect_spans_are_cells(spans, cells, w, h);
      ASSERT_FALSE(HasFailure()) << "cell_m " << cell_m << " trial " << trial;
    }
  }
  EXPECT_GT(rows, 1000);
}

// The row and column ends are rounded by integer conversion after clamping, not by std::floor and
// std::ceil: shapes far outside the lattice (past int's range once in cell units), on exact cell
// edges, at negative coordinates and across one or both sides cover what the brute force says.
TEST(RasteriseSpans, FarAwayAndEdgeAlignedShapesAreClippedExactly) {
  const int w = 6, h = 5;
  for (const double far_m : {-1e15, -3e9, -7.5, 9.0, 4e9, 1e15}) {
    for (const Vec2& pos : {Vec2(far_m, 2.5), Vec2(2.5, far_m), Vec2(far_m, far_m)}) {
      std::vector<int> cells;
      rasterise_convex(posed(box(1.3, 0.7), pos, 0.4), w, h, 1.0, cells);
      rasterise_circle(pos, 1.7, w, h, 1.0, cells);
      EXPECT_TRUE(cells.empty()) << pos.transpose();
    }
  }
  // A box wider than the lattice, far beyond both sides: every cell of the rows it covers.
  const Poly wide = {{-1e12, 1.0}, {1e12, 1.0}, {1e12, 3.0}, {-1e12, 3.0}};
  EXPECT_EQ(fast_polygon(wide, w, h, 1.0), brute_polygon(wide, w, h, 1.0));
  EXPECT_EQ(fast_polygon(wide, w, h, 1.0).size(), 12u);
  // Edges on integer and negative integer coordinates, and a circle centred on a lattice corner.
  for (int x0 = -3; x0 <= 5; ++x0) {
    for (int y0 = -3; y0 <= 4; ++y0) {
      const Poly p = {{double(x0), double(y0)}, {x0 + 2.0, double(y0)}, {x0 + 2.0, y0 + 1.0}, {double(x0), y0 + 1.0}};
      ASSERT_EQ(fast_polygon(p, w, h, 1.0), brute_polygon(p, w, h, 1.0)) << x0 << " " << y0;
      ASSERT_EQ(fast_circle({double(x0), double(y0)}, 1.0, w, h, 1.0),
                brute_circle({double(x0), double(y0)}, 1.0, w, h, 1.0))
          << x0 << " " << y0;
    }
  }
}

// A disc a cell or more inside the lattice's columns is scanned without the clamps and clips;
// one near or past a side is scanned with them. The two must agree: the same disc moved 16 cells
// right (exact on a dyadic grid, so the chords are the same numbers) gives the same spans moved
// 16 cells, once the clipping at column 0 is applied to them; and a disc whose right side lies in
// the last column gives the spans of a wide lattice clipped to the narrow one.
TEST(RasteriseSpans, DiscsInsideAndAtTheSidesAgree) {
  Rng rng(19, "test.rasterise.disc-sides");
  auto clip = [](std::vector<CellSpan> spans, int x_min, int x_max, int shift) {
    std::vector<CellSpan> out;
    for (CellSpan s : spans) {
      s.x_lo = std::max(s.x_lo - shift, x_min);
      s.x_hi = std::min(s.x_hi - shift, x_max);
      if (s.x_lo <= s.x_hi) out.push_back(s);
    }
    return out;
  };
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double r = rng.uniform_int(16, 2048) / 1024.0;
    const double cy = rng.uniform_int(0, 16 * 1024) / 1024.0;
    const double cx = (trial % 4 == 0 ? rng.uniform_int(-4, 8) / 2.0 : rng.uniform_int(-2048, 4096) / 1024.0);
    std::vector<CellSpan> near_side, inside;
    rasterise_circle_spans({cx, cy}, r, 40, 16, 1.0, near_side);
    rasterise_circle_spans({cx + 16, cy}, r, 40, 16, 1.0, inside);
    ASSERT_EQ(near_side, clip(inside, 0, 39, 16)) << cx << " " << cy << " " << r;
    // The right side: in a lattice whose last column the disc reaches, and in a wide one.
    const int narrow = std::max(1, static_cast<int>(std::floor(cx + 16 + r)));
    std::vector<CellSpan> at_right;
    rasterise_circle_spans({cx + 16, cy}, r, narrow, 16, 1.0, at_right);
    ASSERT_EQ(at_right, clip(inside, 0, narrow - 1, 0)) << cx << " " << cy << " " << r;
    compared += static_cast<int>(inside.size());
  }
  EXPECT_GT(compared, 20000);
}

TEST(RasteriseSpans, OverlappingSpansGiveEachCellOnceInOrder) {
  // Two pieces of one body: spans that overlap, come out of row order and repeat a row.
  const std::vector<CellSpan> spans{{2, 1, 4}, {1, 0, 0}, {2, 3, 6}, {0, 5, 5}, {2, 0, 1}};
  std::vector<int> out{99};
  span_cells(spans, 10, out);
  EXPECT_EQ(out, (std::vector<int>{99, 5, 10, 20, 21, 22, 23, 24, 25, 26}));
  // Sorted, disjoint spans are appended as they are.
  out.clear();
  span_cells(std::vector<CellSpan>{{0, 1, 2}, {0, 4, 4}, {3, 0, 1}}, 10, out);
  EXPECT_EQ(out, (std::vector<int>{1, 2, 4, 30, 31}));
}

}  // namespace
}  // namespace dmiasim
