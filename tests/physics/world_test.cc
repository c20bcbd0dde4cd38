#include "physics/world.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <set>

#include "../sanitizer.h"
#include "core/rng.h"
#include "lattice/rasterise.h"
#include "physics/static_walls.h"

namespace dmiasim {
namespace {

ScenarioSpec empty_spec(int w, int h, double dt_s = 0.1) {
  ScenarioSpec s;
  s.width = w;
  s.height = h;
  s.dt_s = dt_s;
  s.robot.start = {0, 0};
  s.robot.goal = {w - 1, h - 1};
  return s;
}

ObstacleSpec box_at(const std::string& id, MotionKind motion, Vec2 pos_m, double half_m = 0.5) {
  ObstacleSpec o;
  o.id = id;
  o.motion = motion;
  o.shape.kind = ShapeKind::Box;
  o.shape.half_width_m = half_m;
  o.shape.half_height_m = half_m;
  o.pose.position_m = pos_m;
  return o;
}

ObstacleSpec ball_at(const std::string& id, Vec2 pos_m, Vec2 v_mps, double r_m) {
  ObstacleSpec o;
  o.id = id;
  o.motion = MotionKind::Dynamic;
  o.shape.kind = ShapeKind::Circle;
  o.shape.radius_m = r_m;
  o.pose.position_m = pos_m;
  o.dynamic.velocity_mps = v_mps;
  return o;
}

// Robot parked in the start cell's centre.
Vec2 park(const Model& m) {
  return {(m.spec.robot.start.x + 0.5) * m.cell_m, (m.spec.robot.start.y + 0.5) * m.cell_m};
}

TEST(PhysicsWorld, VelocityMoverPoseIsExact) {
  ScenarioSpec s = empty_spec(40, 40);
  ObstacleSpec o = box_at("mover", MotionKind::Velocity, {2.0, 3.0});
  o.velocity_mps = {0.37, 0.21};
  o.angular_velocity_dps = 30;
  s.obstacles.push_back(o);
  const Model m = compile(s);
  PhysicsWorld w(m);
  for (long k = 1; k <= 500; ++k) {
    w.step(k, park(m));
    const double t_s = static_cast<double>(k) * 0.1;
    ASSERT_EQ(w.body(0).position_m, Vec2(2.0, 3.0) + Vec2(0.37, 0.21) * t_s) << k;
    ASSERT_EQ(w.body(0).angle_rad, 30 * M_PI / 180 * t_s) << k;
    ASSERT_TRUE(w.body(0).moved);
  }
}

TEST(PhysicsWorld, FastMoverIsNotClampedToTwoMetresPerStep) {
  ScenarioSpec s = empty_spec(200, 5);
  ObstacleSpec o = box_at("bullet", MotionKind::Velocity, {2.5, 2.5}, 0.4);
  o.velocity_mps = {30.0, 0.0};  // 3 m per step at dt 0.1
  s.obstacles.push_back(o);
  const Model m = compile(s);
  PhysicsWorld w(m);
  for (long k = 1; k <= 50; ++k) w.step(k, park(m));
  EXPECT_DOUBLE_EQ(w.body(0).position_m.x(), 152.5);
  std::vector<int> cells;
  w.cells(0, cells);
  EXPECT_EQ(cells, (std::vector<int>{2 * 200 + 152}));
  // The Box2D body is there too: the robot placed on it overlaps it.
  w.step(51, {155.5, 2.5});
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{0});
}

Model waypoint_model(WaypointMode mode) {
  ScenarioSpec s = empty_spec(10, 10, 0.5);
  ObstacleSpec o = box_at("wp", MotionKind::Waypoints, {0, 0}, 0.2);
  o.pose.angle_deg = 15;
  o.waypoints.points_m = {{2, 2}, {6, 2}, {6, 5}};  // legs of 4 m and 3 m, closing leg 5 m
  o.waypoints.speed_mps = 1.0;
  o.waypoints.mode = mode;
  s.obstacles.push_back(o);
  return compile(s);
}

std::vector<Vec2> run_waypoints(WaypointMode mode, std::vector<long> at) {
  const Model m = waypoint_model(mode);
  PhysicsWorld w(m);
  std::vector<Vec2> out;
  EXPECT_EQ(w.body(0).position_m, Vec2(2, 2));
  for (long k = 1; k <= at.back(); ++k) {
    w.step(k, park(m));
    EXPECT_DOUBLE_EQ(w.body(0).angle_rad, 15 * M_PI / 180);
    if (std::find(at.begin(), at.end(), k) != at.end()) out.push_back(w.body(0).position_m);
  }
  return out;
}

void expect_near(const Vec2& a, const Vec2& b) {
  EXPECT_NEAR(a.x(), b.x(), 1e-9);
  EXPECT_NEAR(a.y(), b.y(), 1e-9);
}

TEST(PhysicsWorld, WaypointsLoop) {
  // 0.5 m per step.
  const auto p = run_waypoints(WaypointMode::Loop, {3, 14, 20, 24, 26});
  expect_near(p[0], {3.5, 2});
  expect_near(p[1], {6, 5});
  expect_near(p[2], {3.6, 3.2});  // 3 m along the closing leg back to the first point
  expect_near(p[3], {2, 2});
  expect_near(p[4], {3, 2});
}

TEST(PhysicsWorld, WaypointsPingPong) {
  const auto p = run_waypoints(WaypointMode::PingPong, {14, 16, 24, 28, 30});
  expect_near(p[0], {6, 5});
  expect_near(p[1], {6, 4});
  expect_near(p[2], {4, 2});
  expect_near(p[3], {2, 2});
  expect_near(p[4], {3, 2});
}

TEST(PhysicsWorld, WaypointsOnce) {
  const auto p = run_waypoints(WaypointMode::Once, {10, 14, 15, 100});
  expect_near(p[0], {6, 3});
  expect_near(p[1], {6, 5});
  expect_near(p[2], {6, 5});
  expect_near(p[3], {6, 5});
}

TEST(PhysicsWorld, WaypointMoverStopsBeingMovedAtTheEnd) {
  const Model m = waypoint_model(WaypointMode::Once);
  PhysicsWorld w(m);
  for (long k = 1; k <= 13; ++k) w.step(k, park(m));
  EXPECT_TRUE(w.body(0).moved);
  w.step(14, park(m));
  EXPECT_TRUE(w.body(0).moved);
  w.step(15, park(m));
  EXPECT_FALSE(w.body(0).moved);
}

TEST(PhysicsWorld, DynamicBallBouncesBetweenWallsAndStaysInside) {
  ScenarioSpec s = empty_spec(0, 0);
  s.map.rows = {"#..........#", "#..........#", "#....#.....#", "#..........#"};
  s.robot.start = {1, 0};
  s.robot.goal = {10, 3};
  const double r_m = 0.3;
  s.obstacles.push_back(ball_at("ball", {3.5, 1.5}, {4.0, 1.3}, r_m));
  const Model m = compile(s);
  PhysicsWorld w(m);
  int x_reversals = 0, y_reversals = 0;
  double late_max_step_m = 0;
  Vec2 prev = w.body(0).position_m, prev_d = Vec2::Zero();
  for (long k = 1; k <= 10000; ++k) {
    w.step(k, park(m));
    const Vec2 p = w.body(0).position_m;
    // Inside the two wall columns and the lattice, up to Box2D's slop (0.005 m) and skin (0.01 m).
    ASSERT_GT(p.x(), 1.0 + r_m - 0.03) << k;
    ASSERT_LT(p.x(), 11.0 - r_m + 0.03) << k;
    ASSERT_GT(p.y(), r_m - 0.03) << k;
    ASSERT_LT(p.y(), 4.0 - r_m + 0.03) << k;
    const Vec2 d = p - prev;
    if (d.x() * prev_d.x() < 0) ++x_reversals;
    if (d.y() * prev_d.y() < 0) ++y_reversals;
    prev = p;
    prev_d = d;
    if (k > 9900) late_max_step_m = std::max(late_max_step_m, d.norm());
  }
  // About 4 km in 1000 s across a room 9.4 m wide and 3.4 m high.
  EXPECT_GT(x_reversals, 100);
  EXPECT_GT(y_reversals, 100);
  // Elastic and frictionless: it keeps its speed (the longest of the last 100 steps).
  EXPECT_NEAR(late_max_step_m / 0.1, Vec2(4.0, 1.3).norm(), 0.2);
}

TEST(PhysicsWorld, TwoDynamicBallsCollide) {
  ScenarioSpec s = empty_spec(20, 10);
  s.obstacles.push_back(ball_at("a", {5, 5}, {2, 0}, 0.5));
  s.obstacles.push_back(ball_at("b", {12, 5}, {-2, 0}, 0.5));
  const Model m = compile(s);
  PhysicsWorld w(m);
  for (long k = 1; k <= 40; ++k) {
    w.step(k, park(m));
    ASSERT_GE(w.body(1).position_m.x() - w.body(0).position_m.x(), 1.0 - 0.03)
        << "balls passed through each other";
  }
  // Equal masses, elastic head-on impact after 1.5 s: they swap velocities.
  const Vec2 a0 = w.body(0).position_m, b0 = w.body(1).position_m;
  w.step(41, park(m));
  EXPECT_NEAR((w.body(0).position_m - a0).x() / 0.1, -2.0, 0.05);
  EXPECT_NEAR((w.body(1).position_m - b0).x() / 0.1, 2.0, 0.05);
  EXPECT_NEAR(w.body(0).position_m.y(), 5.0, 1e-4);
}

TEST(PhysicsWorld, KinematicMoverPushesDynamicBody) {
  ScenarioSpec s = empty_spec(30, 10);
  ObstacleSpec pusher = box_at("pusher", MotionKind::Velocity, {3, 5}, 1.0);
  pusher.velocity_mps = {2, 0};
  s.obstacles.push_back(pusher);
  ObstacleSpec ball = ball_at("ball", {6, 5}, {0, 0}, 0.5);
  ball.dynamic.restitution = 0;
  s.obstacles.push_back(ball);
  const Model m = compile(s);
  PhysicsWorld w(m);
  EXPECT_FALSE([&] {
    w.step(1, park(m));
    return w.body(1).moved;
  }());  // a dynamic body at rest has not moved
  for (long k = 2; k <= 60; ++k) w.step(k, park(m));
  // The pusher's front face is at 3 + 12 + 1 = 16 m: the ball is ahead of it.
  EXPECT_GE(w.body(1).position_m.x(), 16.0 + 0.5 - 0.05);
}

struct CrawlerRun {
  std::vector<std::vector<Cell>> cells;  // per step, from step 0
};

Model crawler_model(std::uint64_t seed, double p) {
  ScenarioSpec s = empty_spec(0, 0);
  s.seed = seed;
  // 15 x 15 with walls inside; the crawler starts on the free bottom-left row.
  s.map.rows = {"...............", "..#.......#....", "..#..###..#....", "..#.......#....",
                ".......#.......", "...##..#..###..", "...............", "#####...#####..",
                "...............", "..#....#....#..", "..#....#....#..", "..######.......",
                "...............", "...#.....#.....", "..............."};
  s.robot.start = {14, 14};
  s.robot.goal = {14, 13};
  ObstacleSpec c;
  c.id = "worm";
  c.motion = MotionKind::Crawler;
  for (int x = 7; x >= 0; --x) c.crawler.cells.push_back({x, 0});  // O1..O8, head at (7, 0)
  c.crawler.move_probability = p;
  s.obstacles.push_back(c);
  return compile(s);
}

CrawlerRun run_crawler(const Model& m, long steps) {
  PhysicsWorld w(m);
  CrawlerRun run;
  run.cells.push_back(w.body(0).crawler_cells);
  for (long k = 1; k <= steps; ++k) {
    w.step(k, park(m));
    run.cells.push_back(w.body(0).crawler_cells);
  }
  return run;
}

TEST(PhysicsWorld, CrawlerStaysAValidChainAndMovesWithItsProbability) {
  // A crawler can box its own head in for good (walls and its body on every side), so the
  // statistics pool 30 seeds and count only the steps where the head had somewhere to go.
  const double p = 0.3;
  long could_move = 0, moved = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Model m = crawler_model(seed, p);
    const CrawlerRun run = run_crawler(m, 1000);
    for (std::size_t k = 0; k < run.cells.size(); ++k) {
      const auto& cells = run.cells[k];
      ASSERT_EQ(cells.size(), 8u);
      std::set<Cell> seen;
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const Cell c = cells[j];
        ASSERT_TRUE(c.x >= 0 && c.y >= 0 && c.x < 15 && c.y < 15) << k;
        ASSERT_EQ(m.static_blocked[c.y * 15 + c.x], 0) << "crawler on a static cell at step " << k;
        ASSERT_TRUE(seen.insert(c).second) << "repeated cell at step " << k;
        if (j > 0) {
          ASSERT_EQ(std::abs(c.x - cells[j - 1].x) + std::abs(c.y - cells[j - 1].y), 1) << k;
        }
      }
      if (k == 0) continue;
      const auto& before = run.cells[k - 1];
      // Did the head have an allowed neighbour before this step?
      bool option = false;
      for (int d = 0; d < 8; d += 2) {
        const Cell n{before[0].x + kDirX[d], before[0].y + kDirY[d]};
        if (n.x < 0 || n.y < 0 || n.x >= 15 || n.y >= 15 || m.static_blocked[n.y * 15 + n.x]) continue;
        if (std::find(before.begin(), before.end() - 1, n) != before.end() - 1) continue;
        option = true;
      }
      could_move += option;
      if (cells != before) {
        ++moved;
        ASSERT_TRUE(option);
        ASSERT_EQ(std::abs(cells[0].x - before[0].x) + std::abs(cells[0].y - before[0].y), 1);
        for (std::size_t j = 1; j < cells.size(); ++j)
          ASSERT_EQ(cells[j], before[j - 1]) << "body must follow";
      }
    }
  }
  ASSERT_GT(could_move, 5000);
  // Binomial(could_move, p): within 5 standard deviations.
  const double n = static_cast<double>(could_move);
  EXPECT_NEAR(static_cast<double>(moved), p * n, 5 * std::sqrt(n * p * (1 - p)));
}

TEST(PhysicsWorld, CrawlerIsDeterministicPerSeed) {
  const CrawlerRun a = run_crawler(crawler_model(42, 0.5), 300);
  const CrawlerRun b = run_crawler(crawler_model(42, 0.5), 300);
  const CrawlerRun c = run_crawler(crawler_model(43, 0.5), 300);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_NE(a.cells, c.cells);
}

// cells() without building the outline: the cells of rasterising every piece of outline() (each
// cell once, in increasing order), for rotating boxes, a concave polygon (several convex pieces
// that share cells), bouncing discs and a crawler, step after step and across the lattice's edge.
TEST(PhysicsWorld, CellsAreTheRasterisedOutline) {
  ScenarioSpec s = empty_spec(30, 24);
  ObstacleSpec spin = box_at("spin", MotionKind::Velocity, {4.0, 5.0}, 0.9);
  spin.velocity_mps = {0.61, 0.33};
  spin.angular_velocity_dps = 47;
  s.obstacles.push_back(spin);
  ObstacleSpec ell = box_at("ell", MotionKind::Velocity, {20.0, 6.0});
  ell.shape.kind = ShapeKind::Polygon;
  ell.shape.vertices_m = {{-1.5, -1.5}, {1.5, -1.5}, {1.5, -0.4}, {-0.4, -0.4}, {-0.4, 1.5}, {-1.5, 1.5}};
  ell.velocity_mps = {-0.2, 0.45};
  ell.angular_velocity_dps = -23;
  s.obstacles.push_back(ell);
  s.obstacles.push_back(ball_at("ball1", {10.3, 12.2}, {2.1, -1.3}, 0.7));
  s.obstacles.push_back(ball_at("ball2", {15.6, 8.1}, {-1.7, 2.4}, 1.3));
  const Model m = compile(s);
  ASSERT_GT(m.obstacles[1].pieces_m.size(), 1u);
  PhysicsWorld w(m);
  auto from_outline = [&](int i) {
    BodyOutline o;
    w.outline(i, o);
    std::vector<int> v;
    for (const auto& poly : o.polygons_m) rasterise_convex(poly, m.width, m.height, m.cell_m, v);
    for (std::size_t c = 0; c < o.circle_centres_m.size(); ++c) {
      rasterise_circle(o.circle_centres_m[c], o.circle_radii_m[c], m.width, m.height, m.cell_m, v);
    }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  std::vector<int> cells;
  int nonempty = 0;
  for (long k = 1; k <= 300; ++k) {
    w.step(k, park(m));
    for (int i = 0; i < w.body_count(); ++i) {
      cells.assign(3, -7);  // cells() appends
      w.cells(i, cells);
      std::vector<int> want{-7, -7, -7};
      const std::vector<int> o = from_outline(i);
      want.insert(want.end(), o.begin(), o.end());
      ASSERT_EQ(cells, want) << "step " << k << " body " << i;
      // spans() describes the same cells (several pieces may give overlapping spans).
      std::vector<CellSpan> spans;
      w.spans(i, spans);
      std::vector<int> from_spans;
      span_cells(spans, m.width, from_spans);
      ASSERT_EQ(from_spans, o) << "step " << k << " body " << i;
      if (!o.empty()) ++nonempty;
    }
  }
  EXPECT_GT(nonempty, 900);
  const Model cm = crawler_model(3, 1.0);
  PhysicsWorld cw(cm);
  for (long k = 1; k <= 50; ++k) {
    cw.step(k, park(cm));
    cells.clear();
    cw.cells(0, cells);
    std::vector<int> want;
    for (const Cell c : cw.body(0).crawler_cells) want.push_back(c.y * cm.width + c.x);
    std::sort(want.begin(), want.end());
    ASSERT_EQ(cells, want) << "step " << k;
  }
}

TEST(PhysicsWorld, CrawlerCellsAndOutline) {
  const Model m = crawler_model(1, 1.0);
  PhysicsWorld w(m);
  BodyOutline out;
  w.outline(0, out);
  ASSERT_EQ(out.polygons_m.size(), 8u);
  EXPECT_EQ(out.polygons_m[0][0], Vec2(7, 0));
  std::vector<int> cells;
  w.cells(0, cells);
  EXPECT_EQ(cells, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  // The robot on the crawler's head overlaps it.
  w.step(1, {7.5, 0.5});
  const Cell head = w.body(0).crawler_cells[0];
  w.step(2, {(head.x + 0.5), (head.y + 0.5)});
  const Cell head2 = w.body(0).crawler_cells[1];  // where the head was, now the second square
  EXPECT_EQ(head2, head);
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{0});
}

TEST(PhysicsWorld, ScheduleAppearJumpDisappear) {
  ScenarioSpec s = empty_spec(20, 20);
  ObstacleSpec o = box_at("door", MotionKind::Static, {5.5, 5.5});
  o.present = false;
  ScheduleSpec appear, jump, gone;
  appear.step = 5;
  appear.action = ScheduleAction::Appear;
  jump.step = 8;
  jump.action = ScheduleAction::Jump;
  jump.pose.position_m = {10.5, 12.5};
  jump.pose.angle_deg = 45;
  gone.step = 12;
  gone.action = ScheduleAction::Disappear;
  o.schedule = {appear, jump, gone};
  s.obstacles.push_back(o);
  // A crawler that jumps at step 0 (applies to the initial state) and at step 3.
  ObstacleSpec c;
  c.id = "worm";
  c.motion = MotionKind::Crawler;
  c.crawler.cells = {{1, 1}, {1, 2}};
  c.crawler.move_probability = 0;
  ScheduleSpec c0, c3;
  c0.step = 0;
  c0.cells = {{3, 3}, {3, 4}};
  c3.step = 3;
  c3.cells = {{9, 9}, {10, 9}, {11, 9}};
  c.schedule = {c0, c3};
  s.obstacles.push_back(c);
  const Model m = compile(s);
  EXPECT_FALSE(m.obstacles[0].fixed);
  PhysicsWorld w(m);
  EXPECT_FALSE(w.body(0).present);
  EXPECT_EQ(w.body(1).crawler_cells, (std::vector<Cell>{{3, 3}, {3, 4}}));
  BodyOutline out;
  for (long k = 1; k <= 15; ++k) {
    w.step(k, park(m));
    const bool present = k >= 5 && k < 12;
    EXPECT_EQ(w.body(0).present, present) << k;
    EXPECT_EQ(w.body(0).moved, k == 5 || k == 8 || k == 12) << k;
    EXPECT_EQ(w.body(1).moved, k == 3) << k;
    w.outline(0, out);
    EXPECT_EQ(out.polygons_m.size(), present ? 1u : 0u) << k;
    std::vector<int> cells;
    w.cells(0, cells);
    if (k == 5) {
      EXPECT_EQ(cells, std::vector<int>{5 * 20 + 5});
    }
    // Rotated 45 degrees about (10.5, 12.5): the cell and its four side neighbours.
    if (k == 9) {
      EXPECT_EQ(cells,
                (std::vector<int>{11 * 20 + 10, 12 * 20 + 9, 12 * 20 + 10, 12 * 20 + 11, 13 * 20 + 10}));
    }
    if (!present) {
      EXPECT_TRUE(cells.empty());
    }
  }
  EXPECT_EQ(w.body(0).position_m, Vec2(10.5, 12.5));
  EXPECT_EQ(w.body(1).crawler_cells, (std::vector<Cell>{{9, 9}, {10, 9}, {11, 9}}));
}

TEST(PhysicsWorld, RobotOverlapsNameTheObstacleOrTheMap) {
  ScenarioSpec s = empty_spec(0, 0);
  s.map.rows = {"..........", "..........", "......#...", "......#...", ".........."};
  s.robot.start = {0, 0};
  s.robot.goal = {9, 4};
  s.obstacles.push_back(box_at("fixed", MotionKind::Static, {1.5, 3.5}));
  ObstacleSpec mover = box_at("mover", MotionKind::Velocity, {3.0, 1.5});
  mover.velocity_mps = {1.0, 0};  // at step 10 it is centred at (4.0, 1.5)
  s.obstacles.push_back(mover);
  ObstacleSpec disc = ball_at("disc", {8.5, 0.5}, {0, 0}, 0.4);
  s.obstacles.push_back(disc);
  const Model m = compile(s);
  EXPECT_TRUE(m.obstacles[0].fixed);
  PhysicsWorld w(m);
  EXPECT_TRUE(w.robot_overlaps().empty());
  for (long k = 1; k <= 9; ++k) w.step(k, park(m));
  w.step(10, {4.5, 1.5});  // kinematic robot on a kinematic mover: found by the explicit test
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{1});
  w.step(11, {6.5, 2.5});  // the map cell (6, 2)
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{-1});
  w.step(12, {1.5, 2.9});  // 0.3 m radius reaches into the fixed box above (y > 3)
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{0});
  w.step(13, {1.5, 2.6});  // 0.1 m clear of it
  EXPECT_TRUE(w.robot_overlaps().empty());
  w.step(14, {8.5, 1.2});  // disc of 0.4 at (8.5, 0.5): 0.7 m apart, radii sum 0.7: touching only
  EXPECT_TRUE(w.robot_overlaps().empty());
  w.step(15, {8.5, 1.1});
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{2});
  w.step(16, {0.2, 0.5});  // the left border wall
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{-1});
  // At step 20 the mover spans x in (4.5, 5.5), y in (1, 2); the map cell (6, 1) is 0.5 m on.
  for (long k = 17; k <= 19; ++k) w.step(k, park(m));
  w.step(20, {5.75, 1.5});
  EXPECT_EQ(w.robot_overlaps(), (std::vector<int>{-1, 1}));
}

TEST(PhysicsWorld, JumpsReanchorKinematicLaws) {
  ScenarioSpec s = empty_spec(40, 40);
  ObstacleSpec v = box_at("v", MotionKind::Velocity, {2, 2});
  v.velocity_mps = {1, 0};
  ScheduleSpec j;
  j.step = 10;
  j.pose.position_m = {20, 20};
  v.schedule.push_back(j);
  s.obstacles.push_back(v);
  ObstacleSpec wp = box_at("wp", MotionKind::Waypoints, {0, 0}, 0.2);
  wp.waypoints.points_m = {{2, 30}, {12, 30}};
  wp.waypoints.mode = WaypointMode::Once;
  wp.waypoints.speed_mps = 1;
  j.pose.position_m = {5, 10};
  j.pose.angle_deg = 90;
  wp.schedule.push_back(j);
  s.obstacles.push_back(wp);
  const Model m = compile(s);
  PhysicsWorld w(m);
  for (long k = 1; k <= 9; ++k) w.step(k, park(m));
  expect_near(w.body(0).position_m, {2.9, 2});
  w.step(10, park(m));
  expect_near(w.body(0).position_m, {20, 20});
  expect_near(w.body(1).position_m, {5, 10});
  EXPECT_DOUBLE_EQ(w.body(1).angle_rad, M_PI / 2);
  for (long k = 11; k <= 15; ++k) w.step(k, park(m));
  expect_near(w.body(0).position_m, {20.5, 20});
  // The waypoint path moved with the body: 0.5 m further along it.
  expect_near(w.body(1).position_m, {5.5, 10});
  for (long k = 16; k <= 200; ++k) w.step(k, park(m));
  expect_near(w.body(1).position_m, {12 - 2 + 5 - 1, 10});  // the shifted last point (14, 10)
}

TEST(PhysicsWorld, AbsentBodiesAreNotOverlappedAndDoNotCollide) {
  ScenarioSpec s = empty_spec(20, 10);
  ObstacleSpec door = box_at("door", MotionKind::Static, {10, 5}, 1.0);
  door.present = false;
  ScheduleSpec appear;
  appear.step = 5;
  appear.action = ScheduleAction::Appear;
  door.schedule.push_back(appear);
  s.obstacles.push_back(door);
  // A ball that passes the door's place before it appears, then bounces off it on the way back.
  s.obstacles.push_back(ball_at("ball", {7, 5}, {20, 0}, 0.4));
  const Model m = compile(s);
  PhysicsWorld w(m);
  w.step(1, {10, 5});
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{});
  const double x1 = w.body(1).position_m.x();
  EXPECT_GT(x1, 8.9);
  w.step(2, {10, 5});
  EXPECT_GT(w.body(1).position_m.x(), 10.9);  // straight through the absent door
  for (long k = 3; k <= 5; ++k) w.step(k, {10, 5});
  EXPECT_EQ(w.robot_overlaps(), std::vector<int>{0});
  // Bounce off the right wall (x = 20), then off the door's right face (x = 11).
  double max_x = 0, min_x_after = 100;
  for (long k = 6; k <= 20; ++k) {
    w.step(k, park(m));
    max_x = std::max(max_x, w.body(1).position_m.x());
    min_x_after = std::min(min_x_after, w.body(1).position_m.x());
  }
  EXPECT_LT(max_x, 20.0 - 0.4 + 0.03);
  EXPECT_GT(min_x_after, 11.0 + 0.4 - 0.03);
}

TEST(PhysicsWorld, SameModelSameMotion) {
  ScenarioSpec s = empty_spec(30, 20);
  s.seed = 9;
  Rng rng(9, "scene");
  for (int i = 0; i < 6; ++i)
    s.obstacles.push_back(ball_at(std::string(1, 'b').append(std::to_string(i)), {3.0 + 4 * i, 10.0},
                                  {rng.uniform() * 6 - 3, rng.uniform() * 6 - 3}, 0.6));
  ObstacleSpec c;
  c.id = "worm";
  c.motion = MotionKind::Crawler;
  c.crawler.cells = {{5, 3}, {4, 3}, {3, 3}};
  s.obstacles.push_back(c);
  const Model m = compile(s);
  auto trace = [&] {
    PhysicsWorld w(m);
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the poses' bits
    for (long k = 1; k <= 500; ++k) {
      w.step(k, park(m));
      for (int i = 0; i < w.body_count(); ++i) {
        const double vals[3] = {w.body(i).position_m.x(), w.body(i).position_m.y(), w.body(i).angle_rad};
        const auto* bytes = reinterpret_cast<const unsigned char*>(vals);
        for (std::size_t b = 0; b < sizeof vals; ++b) h = (h ^ bytes[b]) * 1099511628211ull;
      }
    }
    return h;
  };
  EXPECT_EQ(trace(), trace());
}

TEST(StaticWalls, RectanglesCoverExactlyTheBlockedCells) {
  for (int trial = 0; trial < 3; ++trial) {
    const int w = 512, h = 512;
    Rng rng(static_cast<std::uint64_t>(trial), "walls");
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w) * h);
    for (auto& b : blocked) b = rng.bernoulli(0.2) ? 1 : 0;
    if (trial == 2) {
      // Rooms: long walls merge into a handful of rectangles.
      std::fill(blocked.begin(), blocked.end(), 0);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) blocked[y * w + x] = (x % 64 < 4 || y % 64 < 4) ? 1 : 0;
    }
    const auto rects = merge_blocked_cells(blocked, w, h);
    std::vector<int> cover(blocked.size(), 0);
    for (const CellRect& r : rects)
      for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) ++cover[y * w + x];
    for (std::size_t i = 0; i < blocked.size(); ++i) ASSERT_EQ(cover[i], blocked[i]) << i;
    const long n_blocked = std::count(blocked.begin(), blocked.end(), 1);
    if (trial < 2)
      EXPECT_LT(static_cast<long>(rects.size()), n_blocked * 85 / 100);
    else
      EXPECT_LE(rects.size(), 8u * 8u + 8u);
  }
}

TEST(PhysicsWorld, LargeRandomMapBuildsAndReportsMapOverlaps) {
  const int n = 512;
  ScenarioSpec s = empty_spec(n, n);
  Rng rng(5, "map");
  s.map.blocked.resize(static_cast<std::size_t>(n) * n);
  for (auto& b : s.map.blocked) b = rng.bernoulli(0.2) ? 1 : 0;
  s.map.blocked[0] = 0;
  s.map.blocked[s.map.blocked.size() - 1] = 0;
  const Model m = compile(s);
  PhysicsWorld w(m);
  int checked_blocked = 0, checked_free = 0;
  for (int i = 0; i < n * n && (checked_blocked < 50 || checked_free < 50); i += 331) {
    const Cell c{i % n, i / n};
    bool clear = true;  // the cell and its 8 neighbours are free
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell q{c.x + dx, c.y + dy};
        if (q.x < 0 || q.y < 0 || q.x >= n || q.y >= n || m.static_blocked[q.y * n + q.x]) clear = false;
      }
    const bool blocked = m.static_blocked[i] != 0;
    if (!blocked && !clear) continue;
    w.step(1 + checked_blocked + checked_free, {c.x + 0.5, c.y + 0.5});
    if (blocked) {
      EXPECT_EQ(w.robot_overlaps(), std::vector<int>{-1}) << c.x << "," << c.y;
      ++checked_blocked;
    } else {
      EXPECT_TRUE(w.robot_overlaps().empty()) << c.x << "," << c.y;
      ++checked_free;
    }
  }
  EXPECT_GE(checked_blocked, 50);
  EXPECT_GE(checked_free, 10);
}

// At run time: friction 1e20 between two colliding dynamic balls turns their
// state into NaN; the world says so, and the bodies have no outline and no cells afterwards, so
// nothing non-finite reaches the rasteriser.
TEST(PhysicsWorld, NonFiniteBodyStateIsReportedAndNeverRasterised) {
  ScenarioSpec s = empty_spec(20, 10);
  ObstacleSpec a = ball_at("a", {5.0, 5.0}, {4.0, 0.3}, 0.8);
  ObstacleSpec b = ball_at("b", {15.0, 5.0}, {-4.0, -0.3}, 0.8);
  a.dynamic.friction = 1e20;
  b.dynamic.friction = 1e20;
  s.obstacles = {a, b};
  const Model m = compile(s);
  PhysicsWorld w(m);
  long fault_step = 0;
  for (long k = 1; k <= 200 && fault_step == 0; ++k) {
    EXPECT_TRUE(w.fault().empty());
    w.step(k, park(m));
    if (!w.fault().empty()) fault_step = k;
  }
  ASSERT_GT(fault_step, 0) << "the balls never went non-finite (Box2D changed?)";
  EXPECT_NE(w.fault().find("obstacle '"), std::string::npos) << w.fault();
  EXPECT_NE(w.fault().find("non-finite in step " + std::to_string(fault_step)), std::string::npos) << w.fault();
  for (int i = 0; i < w.body_count(); ++i) {
    const BodyState& st = w.body(i);
    if (std::isfinite(st.position_m.x()) && std::isfinite(st.position_m.y()) && std::isfinite(st.angle_rad)) continue;
    std::vector<int> cells;
    w.cells(i, cells);
    EXPECT_TRUE(cells.empty());
    BodyOutline out;
    w.outline(i, out);
    EXPECT_TRUE(out.polygons_m.empty() && out.circle_centres_m.empty());
  }
}

TEST(PhysicsWorld, OverlapsAtTestsTheRobotDiscAnywhere) {
  ScenarioSpec s = empty_spec(10, 10);
  s.robot.radius_m = 0.3;
  s.obstacles.push_back(box_at("box", MotionKind::Static, {5.5, 5.5}, 0.5));
  const Model m = compile(s);
  PhysicsWorld w(m);
  EXPECT_TRUE(w.robot_overlaps().empty());
  EXPECT_EQ(w.overlaps_at({5.5, 5.5}), std::vector<int>{0});
  EXPECT_EQ(w.overlaps_at({4.75, 5.5}), std::vector<int>{0});  // 0.25 m from the box's side
  EXPECT_TRUE(w.overlaps_at({4.5, 5.5}).empty());            // 0.5 m away: no overlap
}

// Box2D's own allocator uses what malloc returns unchecked; ours (world.cc) throws bad_alloc
// instead, so a run that runs out of memory fails as a run instead of dying of SIGSEGV. Checked
// in a child under an address-space limit, through Box2D's own block allocator (a world asked for
// more bodies than the space left can hold).
// Box2D's profile timers are replaced by no-ops (world.cc): stepping a busy world reads no clock,
// and its profile says 0 for every part, where Box2D's own timers give the step a positive time.
TEST(PhysicsWorldTimers, Box2DProfileTimersAreOff) {
  b2World world(b2Vec2(0.0f, -10.0f));
  b2BodyDef ground_def;
  b2Body* ground = world.CreateBody(&ground_def);
  b2PolygonShape floor;
  floor.SetAsBox(50.0f, 0.5f);
  ground->CreateFixture(&floor, 0.0f);
  b2BodyDef def;
  def.type = b2_dynamicBody;
  b2CircleShape circle;
  circle.m_radius = 0.5f;
  for (int i = 0; i < 200; ++i) {
    def.position.Set(static_cast<float>(i % 20) - 10.0f, 1.0f + static_cast<float>(i / 20));
    world.CreateBody(&def)->CreateFixture(&circle, 1.0f);
  }
  float total_ms = 0.0f;
  for (int i = 0; i < 60; ++i) {
    world.Step(1.0f / 60.0f, 8, 3);
    const b2Profile& p = world.GetProfile();
    total_ms +=
        p.step + p.collide + p.solve + p.solveInit + p.solveVelocity + p.solvePosition + p.broadphase + p.solveTOI;
  }
  EXPECT_EQ(total_ms, 0.0f);
  b2Timer t;
  EXPECT_EQ(t.GetMilliseconds(), 0.0f);
}

TEST(PhysicsWorldMemory, Box2DAllocationFailureIsBadAllocNotACrash) {
#ifdef DMIASIM_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer's shadow memory cannot run under an address-space limit";
#endif
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    rlimit rl{};
    rl.rlim_cur = rl.rlim_max = 512u << 20;
    if (::setrlimit(RLIMIT_AS, &rl) != 0) ::_exit(10);
    int code = 11;  // no bad_alloc: the limit was never reached
    try {
      if (b2Alloc_Default(1 << 30) != nullptr) ::_exit(12);  // 1 GiB cannot fit under 512 MiB
    } catch (const std::bad_alloc&) {
      code = 0;
    }
    if (code != 0) ::_exit(code);
    code = 13;
    b2World world(b2Vec2(0.0f, 0.0f));
    try {
      b2BodyDef def;
      b2CircleShape circle;
      circle.m_radius = 0.5f;
      for (int i = 0; i < 100000000; ++i) {
        def.position.Set(static_cast<float>(i % 1000), static_cast<float>(i / 1000));
        world.CreateBody(&def)->CreateFixture(&circle, 1.0f);
      }
    } catch (const std::bad_alloc&) {
      code = 0;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace dmiasim
