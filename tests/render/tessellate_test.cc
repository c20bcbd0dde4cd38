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

TEST(RenderTessellate, ThinLineIsOneQuadPerSegment) {
  Shape s = shape(DrawKind::Polyline, {{0, 0}, {10, 0}, {10, 10}});
  s.width_px = 2;  // thin: no round joins
  std::vector<Vertex> v;
  tessellate(s, v);
  ASSERT_EQ(v.size(), 12u);
  EXPECT_NEAR(area(v), 2 * 10 * 2.0, 1e-4);
  s.closed = true;  // a third segment back to the start
  v.clear();
  tessellate(s, v);
  EXPECT_EQ(v.size(), 18u);
}

TEST(RenderTessellate, BoldLinesGetRoundJoins) {
  Shape s = shape(DrawKind::Polyline, {{0, 0}, {100, 0}, {100, 100}});
  s.width_px = 10;
  std::vector<Vertex> v;
  tessellate(s, v);
  const int fan = circle_segments(5.0f);
  EXPECT_EQ(v.size(), static_cast<std::size_t>(12 + 3 * fan));  // 2 quads, 1 join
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

TEST(RenderTessellate, TextCoversExactlyTheGlyphPixels) {
  Shape s = shape(DrawKind::Text, {{5, 7}});
  s.text = "Hi!";
  s.text_px = 3;
  std::vector<Vertex> v;
  tessellate(s, v);
  int ink = 0;
  for (char c : s.text)
    for (int row = 0; row < font::kGlyphH; ++row)
      for (int col = 0; col < font::kGlyphW; ++col) ink += font::glyph_pixel(c, col, row) ? 1 : 0;
  EXPECT_NEAR(area(v), ink * 9.0, 1e-3);
  for (const Vertex& x : v) {
    EXPECT_GE(x.x, 5.0f);
    EXPECT_LE(x.x, 5.0f + 3.0f * static_cast<float>(font::text_width(s.text)));
    EXPECT_GE(x.y, 7.0f);
    EXPECT_LE(x.y, 7.0f + 3.0f * font::kGlyphH);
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
