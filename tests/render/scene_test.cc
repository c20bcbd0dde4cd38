// The scene stage without GL: which shapes a frame holds, their colours and pixel positions.
#include "render/scene/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lattice/lattice.h"
#include "render/samples/samples.h"
#include "render/scene/font.h"

namespace dmiasim {
namespace {

using ::testing::ElementsAre;

// 400 px wide: text pixels of 1, two lines in a 22 px strip, the 4 x 3 lattice in 400 x 300
// (100 px cells).
constexpr FrameSize kTinySize{400, 322};

std::vector<const Shape*> on(const Scene& s, Layer layer) {
  std::vector<const Shape*> out;
  for (const Shape& sh : s.shapes) {
    if (sh.layer == layer) out.push_back(&sh);
  }
  return out;
}

void expect_rect(const Shape& s, float x0, float y0, float x1, float y1) {
  ASSERT_EQ(s.kind, DrawKind::Polygon);
  ASSERT_EQ(s.points.size(), 4u);
  float lo_x = 1e9f, lo_y = 1e9f, hi_x = -1e9f, hi_y = -1e9f;
  for (Px p : s.points) {
    lo_x = std::min(lo_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_x = std::max(hi_x, p.x);
    hi_y = std::max(hi_y, p.y);
  }
  EXPECT_FLOAT_EQ(lo_x, x0);
  EXPECT_FLOAT_EQ(lo_y, y0);
  EXPECT_FLOAT_EQ(hi_x, x1);
  EXPECT_FLOAT_EQ(hi_y, y1);
}

TEST(RenderLayout, FrameSizeKeepsTheAspectRatioAndAddsTheStrip) {
  Model m;
  m.width = 64;
  m.height = 32;
  OutputSpec out;
  out.frame_width_px = 800;
  FrameSize s = frame_size(m, out);
  EXPECT_EQ(s.width_px, 800);
  EXPECT_EQ(s.height_px, 400 + text_strip_px(800));
  EXPECT_EQ(text_strip_px(800), 13);  // one line of 1 px font pixels
  EXPECT_EQ(text_strip_px(1600), 26);  // 2 px font pixels
  EXPECT_EQ(text_strip_px(400), 22);   // two lines

  out.pixels_per_cell = 10;  // overrides the width
  s = frame_size(m, out);
  EXPECT_EQ(s.width_px, 640);
  EXPECT_EQ(s.height_px, 320 + text_strip_px(640));

  m.width = 3;  // rounding: 100 * 2 / 3 = 66.67 -> 67
  m.height = 2;
  out.pixels_per_cell = 0;
  out.frame_width_px = 100;
  s = frame_size(m, out);
  EXPECT_EQ(s.height_px, 67 + 22);
}

TEST(RenderLayout, WorldYUpBecomesImageYDown) {
  const FrameLayout l = make_layout(kTinySize, 4, 3, 1.0);
  EXPECT_EQ(l.map_height_px, 300);
  EXPECT_EQ(l.strip_px, 22);
  EXPECT_DOUBLE_EQ(l.cell_w_px, 100.0);
  EXPECT_DOUBLE_EQ(l.cell_h_px, 100.0);
  const Px origin = l.to_px({0.0, 0.0});
  EXPECT_FLOAT_EQ(origin.x, 0.0f);
  EXPECT_FLOAT_EQ(origin.y, 300.0f);  // world (0,0) is the image's bottom-left of the map
  const Px top_right = l.to_px({4.0, 3.0});
  EXPECT_FLOAT_EQ(top_right.x, 400.0f);
  EXPECT_FLOAT_EQ(top_right.y, 0.0f);
}

TEST(RenderLayout, NiceLengths) {
  EXPECT_DOUBLE_EQ(nice_length_m(0.9), 1.0);
  EXPECT_DOUBLE_EQ(nice_length_m(2.6), 2.0);
  EXPECT_DOUBLE_EQ(nice_length_m(4.8), 5.0);
  EXPECT_DOUBLE_EQ(nice_length_m(8.0), 10.0);
  EXPECT_DOUBLE_EQ(nice_length_m(0.03), 0.02);
}

TEST(RenderScene, StatusLineMatchesTheDocumentedFormat) {
  Snapshot s;
  s.step = 16;
  s.time_s = 1.6;
  s.change_counter = 3;
  s.generations = 26;
  s.cost = {46.0, 7, 6, 59.0};
  s.danger.radius = 4;
  s.planner = "dmia";
  s.replan_ms = 3.2;
  EXPECT_EQ(status_line(s), "step 16  t=1.60s  c=3  g=26  F=59 (d=46 t=7 b=6)  R=4  dmia  3.2 ms");
  s.cost.distance = 46.97;  // octile distances are not integers
  s.cost.total = 59.97;
  EXPECT_EQ(status_line(s), "step 16  t=1.60s  c=3  g=26  F=60.0 (d=47.0 t=7 b=6)  R=4  dmia  3.2 ms");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(2.25), "2.2");
}

TEST(RenderScene, CellsBecomeRectanglesInPixelSpace) {
  const samples::SampleFrame f = samples::tiny();
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  EXPECT_EQ(s.width_px, 400);
  EXPECT_EQ(s.height_px, 322);
  EXPECT_EQ(s.background, pal.background);

  const auto stat = on(s, Layer::StaticCells);
  ASSERT_EQ(stat.size(), 1u);
  EXPECT_EQ(stat[0]->colour, pal.static_cell);
  expect_rect(*stat[0], 0, 200, 100, 300);  // cell (0,0): bottom-left

  const auto moving = on(s, Layer::MovingCells);
  ASSERT_EQ(moving.size(), 1u);
  EXPECT_EQ(moving[0]->colour, pal.moving_cell);
  EXPECT_LT(moving[0]->colour.a, 255);  // translucent
  expect_rect(*moving[0], 200, 0, 300, 100);  // cell (2,2): top row

  const auto ends = on(s, Layer::Endpoints);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(ends[0]->colour, pal.start);
  expect_rect(*ends[0], 100, 200, 200, 300);
  EXPECT_EQ(ends[1]->colour, pal.goal);
  expect_rect(*ends[1], 300, 100, 400, 200);
}

TEST(RenderScene, StaticRunsAreMergedPerRow) {
  samples::SampleFrame f = samples::tiny();
  f.lattice->set_static({1, 0}, true);  // (0,0) and (1,0): one run
  f.lattice->set_static({3, 0}, true);  // a second run in the same row
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto stat = on(s, Layer::StaticCells);
  ASSERT_EQ(stat.size(), 2u);
  expect_rect(*stat[0], 0, 200, 200, 300);
  expect_rect(*stat[1], 300, 200, 400, 300);
}

TEST(RenderScene, WithoutALatticeTheModelsStaticMapIsDrawn) {
  samples::SampleFrame f = samples::tiny();
  f.snap.lattice = nullptr;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  EXPECT_EQ(s.count(Layer::StaticCells), 1);
  EXPECT_EQ(s.count(Layer::MovingCells), 0);
}

TEST(RenderScene, GridLinesOnlyWhenCellsAreAtLeastSixPixels) {
  const samples::SampleFrame f = samples::tiny();
  const Scene big = build_scene(f.model, f.snap, kTinySize);
  const auto grid = on(big, Layer::Grid);
  ASSERT_EQ(grid.size(), 1u);
  EXPECT_EQ(grid[0]->kind, DrawKind::Grid);
  EXPECT_EQ(grid[0]->colour, Palette{}.grid);
  EXPECT_EQ(grid[0]->grid_cols, 4);
  EXPECT_EQ(grid[0]->grid_rows, 3);
  EXPECT_FLOAT_EQ(grid[0]->points[1].x, 400.0f);
  EXPECT_FLOAT_EQ(grid[0]->points[1].y, 300.0f);
  // 24 px wide: 6 px cells, still drawn; 20 px: 5 px cells, none.
  EXPECT_EQ(build_scene(f.model, f.snap, {24, 18 + 22}).count(Layer::Grid), 1);
  EXPECT_EQ(build_scene(f.model, f.snap, {20, 15 + 22}).count(Layer::Grid), 0);
}

TEST(RenderScene, GridEdgesAreWholePixelsSharedWithCells) {
  EXPECT_FLOAT_EQ(grid_edge_px(0.0f, 12.5, 1, 799.0f), 13.0f);  // 12.5 rounds up
  EXPECT_FLOAT_EQ(grid_edge_px(0.0f, 12.5, 2, 799.0f), 25.0f);
  EXPECT_FLOAT_EQ(grid_edge_px(0.0f, 12.5, 64, 799.0f), 799.0f);  // the last line stays inside
  // A 64-cell lattice at 800 px with a border wall: the wall cell (0,1) ends at column 13, where
  // grid line 1 is drawn.
  samples::SampleFrame f = samples::cluttered(64, 64, 0, 1);
  f.snap = Snapshot{};
  f.snap.lattice = f.lattice.get();
  const Scene s = build_scene(f.model, f.snap, {800, 813});
  const Shape* wall = on(s, Layer::StaticCells)[1];  // row 0 is one run; row 1 starts with (0,1)
  float max_x = 0;
  for (Px p : wall->points) max_x = std::max(max_x, p.x);
  EXPECT_FLOAT_EQ(max_x, 13.0f);
}

TEST(RenderScene, DangerAreaFollowsDefinition3) {
  samples::SampleFrame f = samples::handmade();  // 16 x 12
  f.snap.danger.points = {{5, 5}};
  f.snap.danger.radius = 3;
  const FrameSize size{320, 240 + text_strip_px(320)};  // 20 px cells
  const Scene s = build_scene(f.model, f.snap, size);
  // x0 - R < x < x0 + R: cells 3..7 in both axes, one 5-cell run per row.
  const auto area = on(s, Layer::DangerArea);
  ASSERT_EQ(area.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const float y_top = static_cast<float>(240 - (3 + i + 1) * 20);
    expect_rect(*area[static_cast<std::size_t>(i)], 3 * 20, y_top, 8 * 20, y_top + 20);
    EXPECT_EQ(area[static_cast<std::size_t>(i)]->colour, Palette{}.danger_area);
  }
  const auto points = on(s, Layer::DangerPoints);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0]->kind, DrawKind::Circle);
  // In their own colour, which stands out on the path and in the area they lie on.
  EXPECT_EQ(points[0]->colour, Palette{}.danger_point);
  EXPECT_NE(Palette{}.danger_point, Palette{}.path);
  EXPECT_NE(Palette{}.danger_point, Palette{}.danger_area);
  EXPECT_FLOAT_EQ(points[0]->points[0].x, 110.0f);
  EXPECT_FLOAT_EQ(points[0]->points[0].y, 130.0f);

  // Overlapping squares are drawn as their union: (5,5) and (6,5) with R = 1 are two cells, one run.
  f.snap.danger.points = {{5, 5}, {6, 5}};
  f.snap.danger.radius = 1;
  const Scene merged_scene = build_scene(f.model, f.snap, size);
  const auto merged = on(merged_scene, Layer::DangerArea);
  ASSERT_EQ(merged.size(), 1u);
  expect_rect(*merged[0], 100, 120, 140, 140);

  // Clipped at the lattice edge.
  f.snap.danger.points = {{0, 0}};
  f.snap.danger.radius = 2;
  EXPECT_EQ(build_scene(f.model, f.snap, size).count(Layer::DangerArea), 2);
}

TEST(RenderScene, PathsGoThroughCellCentres) {
  const samples::SampleFrame f = samples::tiny();
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto path = on(s, Layer::NewPath);
  ASSERT_EQ(path.size(), 1u);
  EXPECT_EQ(path[0]->kind, DrawKind::Polyline);
  EXPECT_EQ(path[0]->colour, pal.path);
  EXPECT_FLOAT_EQ(path[0]->width_px, 30.0f);  // 0.3 of a 100 px cell
  ASSERT_EQ(path[0]->points.size(), 4u);
  const float xs[] = {150, 150, 250, 350}, ys[] = {250, 150, 150, 150};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(path[0]->points[i].x, xs[i]);
    EXPECT_FLOAT_EQ(path[0]->points[i].y, ys[i]);
  }
  EXPECT_EQ(s.count(Layer::OldPath), 0);  // no old path in this snapshot
}

TEST(RenderScene, OldPathIsDashedAlongTheSameLine) {
  samples::SampleFrame f = samples::tiny();
  f.snap.old_path = {{0, 2}, {1, 2}, {2, 2}, {3, 2}};  // a straight line along y = 50 px
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto dashes = on(s, Layer::OldPath);
  // 300 px of line, 50 px dashes and 30 px gaps: dashes start at 0, 80, 160, 240 -> 4 dashes.
  ASSERT_EQ(dashes.size(), 4u);
  float ink_px = 0;
  for (const Shape* d : dashes) {
    EXPECT_EQ(d->colour, Palette{}.old_path);
    for (Px p : d->points) EXPECT_FLOAT_EQ(p.y, 50.0f);
    ink_px += d->points.back().x - d->points.front().x;
  }
  EXPECT_NEAR(ink_px, 4 * 50.0f, 1e-3f);
  EXPECT_FLOAT_EQ(dashes[1]->points.front().x, 50.0f + 80.0f);
}

TEST(RenderScene, BodiesByMotionKindAndOnlyWhenShown) {
  const samples::SampleFrame f = samples::handmade();
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, {320, 262});
  const auto bodies = on(s, Layer::Bodies);
  // mover: fill + stroke; ball: disc + ring; snake: 4 squares x (fill + stroke); the fixed and
  // the absent body are not drawn.
  ASSERT_EQ(bodies.size(), 2u + 2u + 8u);
  EXPECT_EQ(bodies[0]->colour.a, pal.body_fill_alpha);
  EXPECT_EQ(bodies[1]->colour, pal.body_moving);
  EXPECT_EQ(bodies[2]->kind, DrawKind::Circle);
  EXPECT_FLOAT_EQ(bodies[2]->radius_px, 0.55f * 40.0f);  // 40 px per metre
  EXPECT_EQ(bodies[3]->colour, pal.body_dynamic);
  EXPECT_TRUE(bodies[3]->closed);
  EXPECT_EQ(bodies[5]->colour, pal.body_crawler);
  // The four motion colours differ from each other.
  const Rgba kinds[] = {pal.body_static, pal.body_moving, pal.body_dynamic, pal.body_crawler};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_FALSE(kinds[i] == kinds[j]);
  EXPECT_EQ(body_colour(pal, MotionKind::Waypoints), body_colour(pal, MotionKind::Velocity));
}

TEST(RenderScene, RobotTrailAndStrip) {
  samples::SampleFrame f = samples::tiny();
  f.snap.trail_m = {{1.5, 0.5}, {1.5, 1.5}};
  f.snap.robot_m = {1.5, 1.5};
  f.snap.robot_radius_m = 0.3;
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto robot = on(s, Layer::Robot);
  ASSERT_EQ(robot.size(), 2u);  // rim, then body
  EXPECT_FLOAT_EQ(robot[0]->points[0].x, 150.0f);
  EXPECT_FLOAT_EQ(robot[0]->points[0].y, 150.0f);
  EXPECT_FLOAT_EQ(robot[0]->radius_px, 30.0f);
  EXPECT_EQ(robot[0]->colour, pal.robot_edge);
  EXPECT_EQ(robot[1]->colour, pal.robot);
  EXPECT_LT(robot[1]->radius_px, robot[0]->radius_px);

  const auto trail = on(s, Layer::Trail);
  ASSERT_EQ(trail.size(), 1u);
  EXPECT_EQ(trail[0]->points.size(), 2u);

  const auto strip = on(s, Layer::Strip);
  ASSERT_EQ(strip.size(), 1u);
  expect_rect(*strip[0], 0, 300, 400, 322);
  const auto overlay = on(s, Layer::Overlay);
  std::vector<std::string> texts;
  for (const Shape* o : overlay) {
    if (o->kind == DrawKind::Text) texts.push_back(o->text);
    for (Px p : o->points) EXPECT_GE(p.y, 300.0f);  // inside the strip
  }
  EXPECT_THAT(texts, ElementsAre("0.5 m", status_parts(f.snap).head, status_parts(f.snap).tail));
}

TEST(RenderScene, ScaleBarLengthIsInMetres) {
  const samples::SampleFrame f = samples::handmade();  // 8 m wide, 40 px per metre
  const Scene s = build_scene(f.model, f.snap, {320, 262});
  const auto overlay = on(s, Layer::Overlay);
  ASSERT_GE(overlay.size(), 3u);
  const Shape& bar = *overlay[0];  // the bar, then its two end ticks
  float lo = 1e9f, hi = -1e9f;
  for (Px p : bar.points) {
    lo = std::min(lo, p.x);
    hi = std::max(hi, p.x);
  }
  EXPECT_FLOAT_EQ(hi - lo, 1.0f * 40.0f);  // nice_length_m(0.15 * 8 m) = 1 m
  bool has_label = false;
  for (const Shape* o : overlay) has_label = has_label || o->text == "1 m";
  EXPECT_TRUE(has_label);
}

TEST(RenderScene, StatusTextFitsTheFrame) {
  const samples::SampleFrame f = samples::handmade();
  const auto rows = [](const Scene& s) {
    std::vector<const Shape*> out;
    for (const Shape& o : s.shapes)
      if (o.kind == DrawKind::Text && !o.text.ends_with(" m")) out.push_back(&o);  // not the bar label
    return out;
  };
  // Wide: one line with whole font pixels.
  const Scene wide = build_scene(f.model, f.snap, {1200, 900 + text_strip_px(1200)});
  ASSERT_EQ(rows(wide).size(), 1u);
  EXPECT_FLOAT_EQ(rows(wide)[0]->text_px, 2.0f);
  EXPECT_EQ(rows(wide)[0]->text, status_line(f.snap));
  // Narrow: two lines, still whole pixels.
  const Scene narrow = build_scene(f.model, f.snap, {240, 180 + text_strip_px(240)});
  ASSERT_EQ(rows(narrow).size(), 2u);
  EXPECT_FLOAT_EQ(rows(narrow)[0]->text_px, 1.0f);
  EXPECT_FLOAT_EQ(rows(narrow)[1]->points[0].y - rows(narrow)[0]->points[0].y, 9.0f);
  // Tiny: shrunk so that nothing runs off the frame.
  const Scene tiny = build_scene(f.model, f.snap, {120, 90 + text_strip_px(120)});
  for (const Shape* r : rows(tiny)) {
    EXPECT_LT(r->text_px, 1.0f);
    EXPECT_LE(r->points[0].x + r->text_px * static_cast<float>(font::text_width(r->text)), 120.0f);
  }
}

TEST(RenderScene, LayersAreSortedAndBuildingIsPure) {
  const samples::SampleFrame f = samples::handmade();
  const Scene a = build_scene(f.model, f.snap, {320, 262});
  EXPECT_TRUE(std::is_sorted(a.shapes.begin(), a.shapes.end(),
                             [](const Shape& x, const Shape& y) { return x.layer < y.layer; }));
  const Scene b = build_scene(f.model, f.snap, {320, 262});
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    EXPECT_EQ(a.shapes[i].layer, b.shapes[i].layer);
    EXPECT_EQ(a.shapes[i].points.size(), b.shapes[i].points.size());
  }
}

}  // namespace
}  // namespace dmiasim
