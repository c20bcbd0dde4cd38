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


// 400 px wide: 7 px text, a 40 px strip (4 lines of 9 px, 2 px margins), the 4 x 3 lattice in
// 400 x 300 (100 px cells).
constexpr FrameSize kTinySize{400, 340};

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
  EXPECT_EQ(text_size_px(800), 13);   // the text follows the frame width
  EXPECT_EQ(text_strip_px(800), 76);  // 4 lines of 17 px and 4 px margins
  EXPECT_EQ(text_size_px(1600), 26);
  EXPECT_EQ(text_strip_px(1600), 148);
  EXPECT_EQ(text_strip_px(400), 40);  // 7 px text at least

  out.pixels_per_cell = 10;  // overrides the width
  s = frame_size(m, out);
  EXPECT_EQ(s.width_px, 640);
  EXPECT_EQ(s.height_px, 320 + text_strip_px(640));

  m.width = 3;  // rounding: 100 * 2 / 3 = 66.67 -> 67
  m.height = 2;
  out.pixels_per_cell = 0;
  out.frame_width_px = 100;
  s = frame_size(m, out);
  EXPECT_EQ(s.height_px, 67 + 40);
}

// A valid 10 x 1000 lattice at the default 800 px would be 80,000 rows; the
// frame gets narrower (aspect ratio kept) so that both sides fit the GL limit.
TEST(RenderLayout, TallLatticesGetANarrowerFrameWithinTheGlLimit) {
  Model m;
  m.width = 10;
  m.height = 1000;
  OutputSpec out;  // 800 px
  const FrameSize s = frame_size(m, out);
  EXPECT_LE(s.height_px, kMaxFrameSidePx);
  EXPECT_LE(s.width_px, kMaxFrameSidePx);
  EXPECT_EQ(s.height_px - text_strip_px(s.width_px), 100 * s.width_px);  // 1 : 100 kept exactly
  EXPECT_GE(s.width_px, 160);  // as wide as still fits
  // A square lattice at the widest allowed width: narrowed by the strip's rows.
  m.width = m.height = 32;
  out.frame_width_px = 16384;
  const FrameSize sq = frame_size(m, out);
  EXPECT_LE(sq.height_px, kMaxFrameSidePx);
  EXPECT_GT(sq.height_px, 16000);
  EXPECT_EQ(sq.height_px - text_strip_px(sq.width_px), sq.width_px);
}

TEST(RenderLayout, WorldYUpBecomesImageYDown) {
  const FrameLayout l = make_layout(kTinySize, 4, 3, 1.0);
  EXPECT_EQ(l.map_height_px, 300);
  EXPECT_EQ(l.strip_px, 40);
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

TEST(RenderScene, StatusAndCostLinesAreSpelledOut) {
  Snapshot s;
  s.step = 16;
  s.time_s = 1.6;
  s.danger_signals = 2;
  s.generations = 26;
  s.cost = {46.0, 7, 6, 59.0};
  s.has_path = true;
  s.event_step = 16;
  s.danger.radius = 4;
  s.planner = "dmia";
  s.replan_ms = 3.2;
  EXPECT_EQ(status_line(s), "step 16   time 1.60 s   danger signals 2   generations 26   planner dmia   R = 4");
  s.executed = {12.0, 3, 2, 17.0};
  EXPECT_EQ(cost_line(s), "plan F = w_d*distance + w_t*turns + w_c*clearance = 1*46 + 1*7 + 1*6 = 59   executed F so far = 17");
  // The weighted terms add up to F.
  s.weights = {2.0, 0.5, 3.0};
  s.cost = {46.97, 7, 6, 2.0 * 46.97 + 0.5 * 7 + 3.0 * 6};  // octile distances are not integers
  EXPECT_EQ(cost_line(s), "plan F = w_d*distance + w_t*turns + w_c*clearance = 2*47.0 + 0.5*7 + 3*6 = 115.4   executed F so far = 17");
  // Wall time only when asked (output.frame_wall_time): it differs between runs.
  s.show_wall_time = true;
  EXPECT_EQ(status_line(s), "step 16   time 1.60 s   danger signals 2   generations 26   planner dmia   R = 4   replan 3.2 ms");
  // R only for planners that have one; ais has a mutation reach instead.
  s.planner = "astar";
  EXPECT_EQ(radius_label(s), "");
  s.planner = "dstar-lite";
  EXPECT_EQ(radius_label(s), "");
  s.planner = "dmia-repair";
  EXPECT_EQ(radius_label(s), "R = 4");
  s.radius_used = 6;  // widened by the planner to find a path
  EXPECT_EQ(radius_label(s), "R = 4 (widened to 6)");
  s.planner = "ais";  // the same R for its cut range and via cell
  EXPECT_EQ(radius_label(s), "R = 4 (widened to 6)");
  // No path is said as such, never "F = 0"; a waiting robot is told.
  s.has_path = false;
  s.cost = {};
  s.waiting = true;
  s.wait_steps = 5;
  EXPECT_EQ(cost_line(s), "no path (the latest plan found none)   executed F so far = 17   robot waiting (5 steps)");
  EXPECT_EQ(cost_line(s).find("plan F ="), std::string::npos);
  s.plan_status = "infeasible";  // dmia's best antibody, not a path the robot may drive
  EXPECT_EQ(cost_line(s), "no feasible path (the latest plan's best is infeasible)   executed F so far = 17   robot waiting (5 steps)");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(2.25), "2.2");
}

TEST(RenderScene, ConcaveOutlinesDropTheInnerEdgesOfTheirPieces) {
  // An L of three unit squares (one counter-clockwise, two clockwise): one loop of 8 corners.
  const std::vector<std::vector<Vec2>> pieces = {
      {{0, 0}, {1, 0}, {1, 1}, {0, 1}},
      {{1, 0}, {1, 1}, {2, 1}, {2, 0}},
      {{0, 1}, {0, 2}, {1, 2}, {1, 1}},
  };
  const auto loops = outline_loops(pieces);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 8u);
  // The inner edges (1,0)-(1,1) and (0,1)-(1,1) are not edges of the loop.
  const auto has_edge = [&](Vec2 p, Vec2 q) {
    for (std::size_t i = 0; i < loops[0].size(); ++i) {
      const Vec2 a = loops[0][i], b = loops[0][(i + 1) % loops[0].size()];
      if (((a - p).norm() < 1e-9 && (b - q).norm() < 1e-9) || ((a - q).norm() < 1e-9 && (b - p).norm() < 1e-9)) return true;
    }
    return false;
  };
  EXPECT_FALSE(has_edge({1, 0}, {1, 1}));
  EXPECT_FALSE(has_edge({0, 1}, {1, 1}));
  EXPECT_TRUE(has_edge({2, 0}, {2, 1}));
  EXPECT_TRUE(has_edge({1, 1}, {2, 1}));
  // Two pieces that do not touch stay two loops.
  EXPECT_EQ(outline_loops({pieces[1], {{5, 5}, {6, 5}, {6, 6}}}).size(), 2u);
}

TEST(RenderScene, StepFramesCarryTheLatestEventFading) {
  samples::SampleFrame f = samples::handmade();
  f.snap.danger.points = {{5, 5}};
  f.snap.danger.radius = 2;
  const FrameSize size{320, 240 + text_strip_px(320)};
  const Palette pal;
  f.snap.event_age_steps = 0;  // the event's own frame
  const Scene now = build_scene(f.model, f.snap, size);
  EXPECT_EQ(on(now, Layer::DangerArea)[0]->colour, pal.danger_area);
  f.snap.event_age_steps = 10;
  const Scene later = build_scene(f.model, f.snap, size);
  ASSERT_GT(later.count(Layer::DangerArea), 0);
  ASSERT_GT(later.count(Layer::DangerPoints), 0);
  ASSERT_GT(later.count(Layer::OldPath), 0);
  EXPECT_LT(on(later, Layer::DangerArea)[0]->colour.a, pal.danger_area.a);
  EXPECT_LT(on(later, Layer::DangerPoints)[0]->colour.a, pal.danger_point.a);
  EXPECT_LT(on(later, Layer::OldPath)[0]->colour.a, pal.old_path.a);
  f.snap.event_age_steps = 1000;  // never gone until the next event
  const Scene much_later = build_scene(f.model, f.snap, size);
  EXPECT_EQ(on(much_later, Layer::DangerArea)[0]->colour.a,
            static_cast<std::uint8_t>(std::lround(pal.danger_area.a * kFadeFloor)));
  EXPECT_DOUBLE_EQ(fade_factor(0), 1.0);
  EXPECT_GT(fade_factor(5), fade_factor(10));
}

TEST(RenderScene, SensorRangeAndUnseenObstacles) {
  samples::SampleFrame f = samples::tiny();  // a moving body on cell (2,2)
  Lattice perceived(4, 3, 1.0);               // the robot sees nothing of it
  perceived.set_static({0, 0}, true);
  f.snap.perceived = &perceived;
  f.snap.sensor_range_m = 1.5;
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto cells = on(s, Layer::MovingCells);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0]->colour, pal.unseen_cell);
  const auto sensor = on(s, Layer::Sensor);
  ASSERT_EQ(sensor.size(), 1u);
  EXPECT_TRUE(sensor[0]->closed);
  float max_x = -1e9f;
  for (Px p : sensor[0]->points) max_x = std::max(max_x, p.x);
  EXPECT_NEAR(max_x, 150.0f + 150.0f, 1.0f);  // the robot at x = 150 px, 1.5 m at 100 px per metre
  bool legend = false;
  for (const Shape& o : s.shapes) legend = legend || (o.kind == DrawKind::Text && o.text == "unseen obstacle");
  EXPECT_TRUE(legend);
  // Seen: the usual orange.
  perceived.add_dynamic(perceived.index({2, 2}));
  EXPECT_EQ(on(build_scene(f.model, f.snap, kTinySize), Layer::MovingCells)[0]->colour, pal.moving_cell);
}

// A real map as rviz shows it: the map's unknown cells in their own grey (apart from the static
// cells), the cells the robot's radius keeps it out of, the inflation band, and a robot drawn at
// its true size but never smaller than kMinRobotRadiusPx.
TEST(RenderScene, UnknownCellsFootprintBandAndInflationAreDrawnApart) {
  samples::SampleFrame f = samples::tiny();  // static (0, 0), a moving body on (2, 2); 100 px cells
  f.model.unknown.assign(12, 0);
  f.model.unknown[3] = 1;  // cell (3, 0): unknown and blocked
  f.lattice->set_static({3, 0}, true);
  const Palette pal;
  auto count_colour = [](const std::vector<const Shape*>& shapes, Rgba c) {
    return std::count_if(shapes.begin(), shapes.end(), [c](const Shape* s) { return s->colour == c; });
  };
  {
    const Scene s = build_scene(f.model, f.snap, kTinySize);
    const auto cells = on(s, Layer::StaticCells);
    ASSERT_EQ(count_colour(cells, pal.unknown_cell), 1);
    ASSERT_EQ(count_colour(cells, pal.static_cell), 1);  // (0, 0) only
    for (const Shape* c : cells) {
      if (c->colour == pal.unknown_cell) expect_rect(*c, 300.0f, 200.0f, 400.0f, 300.0f);
    }
    EXPECT_EQ(count_colour(cells, pal.footprint_band), 0);  // no footprint yet
  }
  // A robot of radius 0.6 cells: the 4-neighbours of every obstacle cell are banned to its centre.
  f.lattice->set_footprint(0.6);
  f.snap.robot_radius_m = 0.6;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto cells = on(s, Layer::StaticCells);
  // Band cells: (1,0), (0,1) around (0,0); (2,0), (3,1) around (3,0); (2,1), (1,2), (3,2) around
  // (2,2): rows y = 0: x 1-2 (one run), y = 1: x 0, x 2-3; y = 2: x 1, x 3.
  EXPECT_EQ(count_colour(cells, pal.footprint_band), 5);
  const auto moving = on(s, Layer::MovingCells);
  ASSERT_EQ(moving.size(), 1u);  // the body's own cell, not its band
  bool legend_unknown = false, legend_band = false;
  for (const Shape& o : s.shapes) {
    legend_unknown = legend_unknown || (o.kind == DrawKind::Text && o.text == "unknown");
    legend_band = legend_band || (o.kind == DrawKind::Text && o.text == "robot radius");
  }
  EXPECT_TRUE(legend_unknown);
  EXPECT_TRUE(legend_band);
  // nav2's inflation band in three shades of one colour.
  f.model.inflation.assign(12, 0);
  f.model.inflation[static_cast<std::size_t>(f.lattice->index({1, 1}))] = 200;
  f.model.inflation[static_cast<std::size_t>(f.lattice->index({2, 1}))] = 100;  // banned: not drawn
  // (on() points into its scene: each scene is kept while its shapes are read.)
  const Scene banded = build_scene(f.model, f.snap, kTinySize);
  EXPECT_EQ(count_colour(on(banded, Layer::StaticCells), pal.inflation_band), 1);
  // A robot far smaller than a pixel is still a visible disc.
  f.snap.robot_radius_m = 0.001;
  const Scene tiny_robot = build_scene(f.model, f.snap, kTinySize);
  const auto robot = on(tiny_robot, Layer::Robot);
  ASSERT_EQ(robot.size(), 2u);
  EXPECT_FLOAT_EQ(robot[0]->radius_px, kMinRobotRadiusPx);
  f.snap.robot_radius_m = 0.25;  // 25 px at 100 px per metre: its true size
  const Scene true_size = build_scene(f.model, f.snap, kTinySize);
  EXPECT_FLOAT_EQ(on(true_size, Layer::Robot)[0]->radius_px, 25.0f);
}

TEST(RenderScene, WaitingRobotHasARing) {
  samples::SampleFrame f = samples::tiny();
  EXPECT_EQ(on(build_scene(f.model, f.snap, kTinySize), Layer::Robot).size(), 2u);
  f.snap.waiting = true;
  f.snap.wait_steps = 3;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto robot = on(s, Layer::Robot);
  ASSERT_EQ(robot.size(), 3u);
  EXPECT_EQ(robot[0]->colour, Palette{}.waiting);
  EXPECT_GT(robot[0]->radius_px, robot[1]->radius_px);
  bool told = false;
  for (const Shape& o : s.shapes) told = told || (o.kind == DrawKind::Text && o.text == "robot waiting (3 steps)");
  EXPECT_TRUE(told);
}

TEST(RenderScene, CellsBecomeRectanglesInPixelSpace) {
  const samples::SampleFrame f = samples::tiny();
  const Palette pal;
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  EXPECT_EQ(s.width_px, 400);
  EXPECT_EQ(s.height_px, 340);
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

// On a map whose cells are about a pixel (a real map), the start and goal are squares of
// kMinEndpointPx centred on their cells, not specks the legend names but nobody can see.
TEST(RenderScene, EndpointsOnPixelSizedCellsAreDrawnAtTheirLeastSize) {
  const samples::SampleFrame f = samples::cluttered(150, 150, 0, 3);
  const FrameLayout l = make_layout(kTinySize, 150, 150, f.lattice->cell_m());
  ASSERT_LT(std::min(l.cell_w_px, l.cell_h_px), kMinEndpointPx);
  const Scene s = build_scene(f.model, f.snap, kTinySize);
  const auto ends = on(s, Layer::Endpoints);
  ASSERT_EQ(ends.size(), 2u);
  const Palette pal;
  EXPECT_EQ(ends[0]->colour, pal.start);
  EXPECT_EQ(ends[1]->colour, pal.goal);
  const Cell cells[2] = {f.snap.start, f.snap.goal};
  for (int i = 0; i < 2; ++i) {
    const Px m{static_cast<float>((cells[i].x + 0.5) * l.cell_w_px),
               static_cast<float>(l.map_height_px - (cells[i].y + 0.5) * l.cell_h_px)};
    const float h = 0.5f * kMinEndpointPx;
    expect_rect(*ends[static_cast<std::size_t>(i)], m.x - h, m.y - h, m.x + h, m.y + h);
  }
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
  EXPECT_EQ(build_scene(f.model, f.snap, {24, 18 + 40}).count(Layer::Grid), 1);
  EXPECT_EQ(build_scene(f.model, f.snap, {20, 15 + 40}).count(Layer::Grid), 0);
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
  const Scene s = build_scene(f.model, f.snap, {800, 800 + text_strip_px(800)});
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
  const Scene s = build_scene(f.model, f.snap, {320, 280});
  const auto bodies = on(s, Layer::Bodies);
  // mover: fill + stroke; ball: disc + ring; snake: 4 square fills and one outline around them
  // all (no inner edges); the absent body is not drawn.
  ASSERT_EQ(bodies.size(), 2u + 2u + 5u);
  EXPECT_EQ(bodies[0]->colour.a, pal.body_fill_alpha);
  EXPECT_EQ(bodies[1]->colour, body_colour(pal, MotionKind::Velocity));
  EXPECT_EQ(bodies[2]->kind, DrawKind::Circle);
  EXPECT_FLOAT_EQ(bodies[2]->radius_px, 0.55f * 40.0f);  // 40 px per metre
  EXPECT_EQ(bodies[3]->colour, body_colour(pal, MotionKind::Dynamic));
  EXPECT_TRUE(bodies[3]->closed);
  EXPECT_EQ(bodies[8]->colour, body_colour(pal, MotionKind::Crawler));
  EXPECT_EQ(bodies[8]->kind, DrawKind::Polyline);
  EXPECT_TRUE(bodies[8]->closed);
  EXPECT_EQ(bodies[8]->points.size(), 10u);  // the L of 4 squares: 10 corners on its boundary
  // The fixed body: its true outline over its static cells, no fill.
  const auto stat = on(s, Layer::StaticCells);
  ASSERT_FALSE(stat.empty());
  EXPECT_EQ(stat.back()->kind, DrawKind::Polyline);
  EXPECT_EQ(stat.back()->colour, pal.static_outline);
  EXPECT_TRUE(stat.back()->closed);
  // The four motion colours differ from each other.
  const Rgba kinds[] = {body_colour(pal, MotionKind::Static), body_colour(pal, MotionKind::Velocity),
                        body_colour(pal, MotionKind::Dynamic), body_colour(pal, MotionKind::Crawler)};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_FALSE(kinds[i] == kinds[j]);
  EXPECT_EQ(body_colour(pal, MotionKind::Waypoints), body_colour(pal, MotionKind::Velocity));
  // A palette entry for a kind's name wins over the kind's own colour.
  Palette mine;
  mine.body_kinds["dynamic"] = Rgba{1, 2, 3, 255};
  EXPECT_EQ(body_colour(mine, MotionKind::Dynamic), (Rgba{1, 2, 3, 255}));
  EXPECT_EQ(body_colour(mine, MotionKind::Crawler), body_colour(pal, MotionKind::Crawler));
  EXPECT_EQ(body_colour(pal, MotionKind::Dynamic), (Rgba{150, 50, 200, 255}));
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
  expect_rect(*strip[0], 0, 300, 400, 340);
  const auto overlay = on(s, Layer::Overlay);
  std::vector<std::string> texts;
  for (const Shape* o : overlay) {
    if (o->kind == DrawKind::Text) texts.push_back(o->text);
    for (Px p : o->points) EXPECT_GE(p.y, 300.0f);  // inside the strip
  }
  // The scale bar's label, the status items, the cost items, the legend.
  ASSERT_FALSE(texts.empty());
  EXPECT_EQ(texts[0], "0.5 m");
  for (const std::string& item : status_items(f.snap)) EXPECT_THAT(texts, ::testing::Contains(item));
  for (const std::string& item : cost_items(f.snap)) EXPECT_THAT(texts, ::testing::Contains(item));
  for (const char* entry : {"robot", "waiting", "path (memory cell)", "old path", "trail", "danger area",
                            "danger point", "moving obstacle", "static map", "start", "goal"}) {
    EXPECT_THAT(texts, ::testing::Contains(std::string(entry)));
  }
  EXPECT_THAT(texts, ::testing::Not(::testing::Contains(std::string("sensor range"))));  // no range here
}

TEST(RenderScene, ScaleBarLengthIsInMetres) {
  const samples::SampleFrame f = samples::handmade();  // 8 m wide, 40 px per metre
  const Scene s = build_scene(f.model, f.snap, {320, 280});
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

TEST(RenderScene, StripTextFitsTheFrameAndFollowsItsSize) {
  samples::SampleFrame f = samples::handmade();
  // From 240 px up every item fits (smaller text where needed); a 120 px frame cannot hold the
  // formula at the smallest size (5 px): its text is clipped, not a failure. A moving robot's
  // caption fits at the full size from 640 px; a waiting robot's, one item longer (the plan's F,
  // the executed F and the wait on one line), at most a tenth smaller.
  EXPECT_NO_THROW(build_scene(f.model, f.snap, {120, 90 + text_strip_px(120)}));
  for (const bool waiting : {false, true}) {
    f.snap.waiting = waiting;
    f.snap.wait_steps = waiting ? 12 : 0;
    for (const int width : {1600, 1200, 800, 640, 320, 240}) {
      const FrameSize size{width, width * 3 / 4 + text_strip_px(width)};
      const Scene s = build_scene(f.model, f.snap, size);
      int texts = 0;
      for (const Shape& o : s.shapes) {
        if (o.kind != DrawKind::Text) continue;
        ++texts;
        const int sz = static_cast<int>(o.text_px);
        EXPECT_LE(sz, text_size_px(width));
        if (width >= 640) {
          // No shrinking needed; a waiting robot's caption shrinks by at most a tenth.
          EXPECT_GE(sz, waiting ? text_size_px(width) * 9 / 10 : text_size_px(width)) << width << ": " << o.text;
        }
        EXPECT_LE(o.points[0].x + static_cast<float>(font::measure_px(o.text, sz)), static_cast<float>(width) + 0.5f)
            << width << ": " << o.text;
        EXPECT_LE(o.points[0].y + static_cast<float>(font::line_px(sz)), static_cast<float>(size.height_px) + 0.5f)
            << width << ": " << o.text;
      }
      EXPECT_GT(texts, 10) << width;
    }
  }
}

TEST(RenderScene, LayersAreSortedAndBuildingIsPure) {
  const samples::SampleFrame f = samples::handmade();
  const Scene a = build_scene(f.model, f.snap, {320, 280});
  EXPECT_TRUE(std::is_sorted(a.shapes.begin(), a.shapes.end(),
                             [](const Shape& x, const Shape& y) { return x.layer < y.layer; }));
  const Scene b = build_scene(f.model, f.snap, {320, 280});
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    EXPECT_EQ(a.shapes[i].layer, b.shapes[i].layer);
    EXPECT_EQ(a.shapes[i].points.size(), b.shapes[i].points.size());
  }
}

// The benchmark sample on lattices of any shape: its paths end (a wide or tall lattice once made
// the staircase step past the goal forever), step by one cell inside the lattice, and on a square
// lattice the old path is the new one mirrored about the diagonal.
TEST(RenderSamples, ClutteredPathsStayInsideLatticesOfAnyShape) {
  for (const auto& [w, h] : {std::pair{7, 7}, {40, 12}, {12, 40}, {64, 64}, {150, 7}}) {
    SCOPED_TRACE(testing::Message() << w << " x " << h);
    const samples::SampleFrame f = samples::cluttered(w, h, 6, 2);
    for (const Path* p : {&f.snap.path, &f.snap.old_path}) {
      ASSERT_FALSE(p->empty());
      EXPECT_EQ(p->front(), f.snap.start);
      EXPECT_EQ(p->back(), f.snap.goal);
      EXPECT_EQ(static_cast<int>(p->size()), (w - 5) + (h - 5) + 1);
      for (std::size_t i = 0; i < p->size(); ++i) {
        EXPECT_TRUE(f.lattice->inside((*p)[i]));
        if (i > 0) {
          EXPECT_EQ(std::abs((*p)[i].x - (*p)[i - 1].x) + std::abs((*p)[i].y - (*p)[i - 1].y), 1);
        }
      }
    }
    if (w == h) {
      ASSERT_EQ(f.snap.old_path.size(), f.snap.path.size());
      for (std::size_t i = 0; i < f.snap.path.size(); ++i) {
        EXPECT_EQ(f.snap.old_path[i], (Cell{f.snap.path[i].y, f.snap.path[i].x}));
      }
    }
  }
}

}  // namespace
}  // namespace dmiasim
