#include "render/scene/tessellate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "render/samples/samples.h"
#include "render/scene/font.h"

namespace dmiasim {
namespace {

double area(const std::vector<Vertex>& v) {
  double a = 0;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    a += std::abs((v[i + 1].x - v[i].x) * (v[i + 2].y - v[i].y) - (v[i + 2].x - v[i].x) * (v[i + 1].y - v[i].y)) / 2.0;
  }
  return a;
}

Shape shape(DrawKind kind, std::vector<Px> pts) {
  Shape s;
  s.kind = kind;
  s.colour = {1, 2, 3, 4};
  s.points = std::move(pts);
  return s;
}

TEST(RenderTessellate, RectangleIsTwoTriangles) {
  std::vector<Vertex> v;
  tessellate(shape(DrawKind::Polygon, {{10, 10}, {30, 10}, {30, 20}, {10, 20}}), v);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_DOUBLE_EQ(area(v), 200.0);
  for (const Vertex& x : v) EXPECT_EQ(x.colour, (Rgba{1, 2, 3, 4}));
}

TEST(RenderTessellate, LinesAreMitredStrips) {
  Shape s = shape(DrawKind::Polyline, {{0, 0}, {10, 0}, {10, 10}});
  s.width_px = 2;
  std::vector<Vertex> v;
  tessellate(s, v);
  ASSERT_EQ(v.size(), 12u);              // one quad per segment, the corner mitred
  EXPECT_NEAR(area(v), 2 * 10 * 2.0, 1e-4);
  s.points = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  s.closed = true;  // a square outline: four mitred quads
  v.clear();
  tessellate(s, v);
  EXPECT_EQ(v.size(), 24u);
  EXPECT_NEAR(area(v), 4 * 10 * 2.0, 1e-4);
  s.points = {{0, 0}, {5, 0}, {5, 0}, {10, 0}};  // repeated points are dropped
  s.closed = false;
  v.clear();
  tessellate(s, v);
  EXPECT_NEAR(area(v), 10 * 2.0, 1e-4);
}

TEST(RenderTessellate, StraightRunsAreOneSegment) {
  // A path through cell centres: points where it goes straight on make no triangles of their own.
  for (bool feather : {false, true}) {
    for (bool closed : {false, true}) {
      Shape with = shape(DrawKind::Polyline, {{0, 0}, {10, 10}, {20, 20}, {30, 30}, {30, 40}, {30, 50}, {0, 50}});
      Shape without = shape(DrawKind::Polyline, {{0, 0}, {30, 30}, {30, 50}, {0, 50}});
      with.width_px = without.width_px = 4;
      with.closed = without.closed = closed;
      std::vector<Vertex> a, b;
      tessellate(with, a, TessellateOptions{feather});
      tessellate(without, b, TessellateOptions{feather});
      ASSERT_EQ(a.size(), b.size()) << "feather " << feather << " closed " << closed;
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i].x, b[i].x, 1e-4);
        EXPECT_NEAR(a[i].y, b[i].y, 1e-4);
        EXPECT_EQ(a[i].colour, b[i].colour);
      }
    }
  }
  // Going back on itself is a turn, not a straight run.
  std::vector<Vertex> back, once;
  tessellate(shape(DrawKind::Polyline, {{0, 0}, {10, 0}, {5, 0}}), back);
  tessellate(shape(DrawKind::Polyline, {{0, 0}, {10, 0}}), once);
  EXPECT_GT(back.size(), once.size());
}

TEST(RenderTessellate, SharpTurnsGetARoundJoin) {
  Shape s = shape(DrawKind::Polyline, {{0, 0}, {100, 0}, {0, 5}});  // almost back on itself
  s.width_px = 10;
  std::vector<Vertex> v;
  tessellate(s, v);
  EXPECT_EQ(v.size(), static_cast<std::size_t>(12 + 3 * circle_segments(5.0f)));
  for (const Vertex& x : v) EXPECT_LT(x.x, 106.0f);  // no mitre spike
}

// Integral of alpha over the triangles, in pixels: alpha is linear on each triangle.
double coverage(const std::vector<Vertex>& v) {
  double c = 0;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    const double a = std::abs((v[i + 1].x - v[i].x) * (v[i + 2].y - v[i].y) - (v[i + 2].x - v[i].x) * (v[i + 1].y - v[i].y)) / 2.0;
    c += a * (v[i].colour.a + v[i + 1].colour.a + v[i + 2].colour.a) / (3.0 * 255.0);
  }
  return c;
}

TEST(RenderTessellate, FeatheringKeepsTheCoverage) {
  Shape line = shape(DrawKind::Polyline, {{10, 10}, {110, 10}, {110, 60}});
  line.colour.a = 255;
  line.width_px = 4;
  std::vector<Vertex> hard, soft;
  tessellate(line, hard);
  tessellate(line, soft, TessellateOptions{true});
  EXPECT_GT(soft.size(), hard.size());
  EXPECT_NEAR(coverage(soft), coverage(hard), 0.01 * coverage(hard));
  double lo_x = 1e9;
  for (const Vertex& x : soft) lo_x = std::min<double>(lo_x, x.x);
  EXPECT_FLOAT_EQ(static_cast<float>(lo_x), 10.0f);  // butt end, no cap

  Shape dot = shape(DrawKind::Circle, {{50, 50}});
  dot.colour.a = 255;
  dot.radius_px = 6;
  hard.clear();
  soft.clear();
  tessellate(dot, hard);
  tessellate(dot, soft, TessellateOptions{true});
  EXPECT_NEAR(coverage(soft), coverage(hard), 0.02 * coverage(hard));
  // Sub-pixel lines fade rather than vanish.
  line.width_px = 0.5f;
  soft.clear();
  tessellate(line, soft, TessellateOptions{true});
  EXPECT_NEAR(coverage(soft), 0.5 * 150.0, 0.05 * 75.0);
}

TEST(RenderTessellate, CircleAreaIsCloseToPiRSquared) {
  Shape s = shape(DrawKind::Circle, {{50, 50}});
  s.radius_px = 20;
  std::vector<Vertex> v;
  tessellate(s, v);
  EXPECT_EQ(v.size(), static_cast<std::size_t>(3 * circle_segments(20)));
  EXPECT_NEAR(area(v), std::numbers::pi * 400.0, 0.01 * std::numbers::pi * 400.0);
  EXPECT_EQ(circle_segments(0.5f), 12);
  EXPECT_EQ(circle_segments(1000.0f), 128);
}

// Text is antialiased coverage blended after readback (draw_texts), never triangles.
TEST(RenderTessellate, TextMakesNoTriangles) {
  Shape s = shape(DrawKind::Text, {{5, 7}});
  s.text = "Hi!";
  s.text_px = 13;
  std::vector<Vertex> v;
  tessellate(s, v);
  EXPECT_TRUE(v.empty());
}

TEST(RenderTessellate, GridFallsBackToOneQuadPerLine) {
  Shape g = shape(DrawKind::Grid, {{0, 0}, {40, 30}});
  g.grid_cols = 4;
  g.grid_rows = 3;
  std::vector<Vertex> v;
  tessellate(g, v);
  EXPECT_EQ(v.size(), 6u * (5 + 4));
  for (const Vertex& x : v) {
    EXPECT_LE(x.x, 40.0f);
    EXPECT_LE(x.y, 30.0f);
  }
}

TEST(RenderTessellate, AFullFrameStaysSmall) {
  const samples::SampleFrame f = samples::cluttered(64, 64, 20, 7);
  std::vector<Vertex> v;
  tessellate(build_scene(f.model, f.snap, {800, 813}), v);
  EXPECT_EQ(v.size() % 3, 0u);
  EXPECT_GT(v.size(), 1000u);
  EXPECT_LT(v.size(), 200000u);
}

}  // namespace
}  // namespace dmiasim
