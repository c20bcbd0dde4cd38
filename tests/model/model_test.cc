#include "model/model.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace dmiasim {
namespace {

ScenarioSpec base_spec() {
  ScenarioSpec s;
  s.source_file = "test.yaml";
  s.map.rows = {"..........", "..##......", "..........", "..........", "..........",
                "..........", "..........", "..........", "..........", ".........."};
  s.robot.start = {0, 0};
  s.robot.goal = {9, 9};
  s.robot.loc = {"test.yaml", 20, 3};
  return s;
}

std::string error_of(const ScenarioSpec& s) {
  try {
    compile(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Compile, ResolvesDefaultsFromTheMap) {
  ScenarioSpec s = base_spec();
  s.cell_m = 0.5;
  s.dt_s = 0.25;
  const Model m = compile(s);
  EXPECT_EQ(m.width, 10);
  EXPECT_EQ(m.height, 10);
  EXPECT_DOUBLE_EQ(m.cell_m, 0.5);
  EXPECT_DOUBLE_EQ(m.spec.robot.speed_mps, 2.0);  // one cell per step
  EXPECT_DOUBLE_EQ(m.spec.robot.radius_m, 0.15);
  ASSERT_EQ(m.static_blocked.size(), 100u);
  // Row "..##......" is the second from the top: y = 8.
  EXPECT_EQ(m.static_blocked[8 * 10 + 2], 1);
  EXPECT_EQ(m.static_blocked[8 * 10 + 3], 1);
  EXPECT_EQ(std::count(m.static_blocked.begin(), m.static_blocked.end(), 1), 2);
}

TEST(Compile, KeepsGivenRobotSpeedAndRadius) {
  ScenarioSpec s = base_spec();
  s.robot.speed_mps = 3;
  s.robot.radius_m = 0.4;
  const Model m = compile(s);
  EXPECT_DOUBLE_EQ(m.spec.robot.speed_mps, 3);
  EXPECT_DOUBLE_EQ(m.spec.robot.radius_m, 0.4);
}

TEST(Compile, FixedObstaclesAreBurntIntoTheStaticMap) {
  ScenarioSpec s = base_spec();
  ObstacleSpec box;
  box.id = "wall";
  box.shape.kind = ShapeKind::Box;
  box.shape.half_width_m = 1.0;
  box.shape.half_height_m = 0.5;
  box.pose.position_m = {5.0, 5.0};  // covers x in (4, 6), y in (4.5, 5.5): cells x 4..5, y 4..5
  s.obstacles.push_back(box);
  ObstacleSpec scheduled = box;
  scheduled.id = "later";
  scheduled.pose.position_m = {5.0, 2.0};
  scheduled.present = false;
  s.obstacles.push_back(scheduled);
  const Model m = compile(s);
  ASSERT_EQ(m.obstacles.size(), 2u);
  EXPECT_TRUE(m.obstacles[0].fixed);
  EXPECT_FALSE(m.obstacles[1].fixed);
  ASSERT_EQ(m.obstacles[0].pieces_m.size(), 1u);
  EXPECT_EQ(m.obstacles[0].pieces_m[0].size(), 4u);
  for (int y : {4, 5})
    for (int x : {4, 5}) EXPECT_EQ(m.static_blocked[y * 10 + x], 1) << x << "," << y;
  EXPECT_EQ(std::count(m.static_blocked.begin(), m.static_blocked.end(), 1), 6);
}

TEST(Compile, RotatedFixedPolygonIsRasterisedAtItsPose) {
  ScenarioSpec s = base_spec();
  ObstacleSpec l;
  l.id = "ell";
  l.shape.kind = ShapeKind::Polygon;
  l.shape.vertices_m = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  l.pose.position_m = {6.0, 3.0};
  l.pose.angle_deg = 90;  // (x, y) -> (6 - y, 3 + x): cells (5, 3), (5, 4) and (4, 3)
  s.obstacles.push_back(l);
  const Model m = compile(s);
  EXPECT_EQ(m.obstacles[0].pieces_m.size(), 2u);
  EXPECT_EQ(m.static_blocked[3 * 10 + 5], 1);
  EXPECT_EQ(m.static_blocked[4 * 10 + 5], 1);
  EXPECT_EQ(m.static_blocked[3 * 10 + 4], 1);
  EXPECT_EQ(m.static_blocked[4 * 10 + 4], 0);
  EXPECT_EQ(std::count(m.static_blocked.begin(), m.static_blocked.end(), 1), 2 + 3);
}

TEST(Compile, StartOrGoalBlocked) {
  ScenarioSpec s = base_spec();
  s.robot.goal = {2, 8};
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.goal: cell (2, 8) is blocked by the map; move it to a free cell");
  s = base_spec();
  ObstacleSpec box;
  box.id = "crate";
  box.pose.position_m = {0.5, 0.5};
  s.obstacles.push_back(box);
  EXPECT_EQ(
      error_of(s),
      "test.yaml:20:3: robot.start: cell (0, 0) is blocked by obstacle \"crate\"; move it to a free cell");
  s = base_spec();
  s.robot.start = {10, 0};
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.start: cell (10, 0) is outside the 10 x 10 lattice; use 0 <= x < 10 and 0 "
            "<= y < 10");
}

TEST(Compile, StartAndGoalKeepTheRobotsRadiusFromStaticCellsAndTheEdge) {
  ScenarioSpec s = base_spec();  // blocked cells (2, 8) and (3, 8), 1 m cells
  s.robot.start = {4, 4};
  s.robot.goal = {4, 7};
  s.robot.radius_m = 0.6;  // the 4-neighbours' squares are 0.5 m away: (3, 8) is not, (4, 8) is free
  EXPECT_EQ(error_of(s), "");
  s.robot.goal = {3, 7};  // right below (3, 8)
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.goal: cell (3, 7) is 0.5 m from cell (3, 8) of the map, closer than the robot's "
            "radius 0.6 m; move it into open space, or give a smaller robot.radius_m");
  s.robot.goal = {4, 7};
  s.robot.radius_m = 0.75;  // now the diagonal (3, 8), 0.707 m away, is too close as well
  s.robot.goal_m = Vec2(4.5, 7.5);
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.goal_m: cell (4, 7) is 0.7071 m from cell (3, 8) of the map, closer than the "
            "robot's radius 0.75 m; move it into open space, or give a smaller robot.radius_m");
  s = base_spec();
  s.robot.radius_m = 0.6;  // (0, 0)'s centre is 0.5 m from the lattice's edge
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.start: cell (0, 0) is 0.5 m from the lattice's edge, closer than the robot's "
            "radius 0.6 m; move it into open space, or give a smaller robot.radius_m");
  s.robot.radius_m = 200.0;
  EXPECT_EQ(error_of(s),
            "test.yaml:20:3: robot.radius_m: the robot's radius is 200 cells; allowed: at most 128 cells; give "
            "a smaller robot.radius_m or a larger cell_m");
}

TEST(Compile, CrawlerCells) {
  ScenarioSpec s = base_spec();
  ObstacleSpec c;
  c.id = "worm";
  c.motion = MotionKind::Crawler;
  c.loc = {"test.yaml", 30, 5};
  c.crawler.cells = {{1, 8}, {1, 7}};
  s.obstacles.push_back(c);
  EXPECT_NO_THROW(compile(s));
  s.obstacles[0].crawler.cells = {{1, 8}, {2, 8}};
  EXPECT_EQ(error_of(s),
            "test.yaml:30:5: obstacles[0].crawler.cells[1]: cell (2, 8) is blocked by the map; start the "
            "crawler on "
            "free cells");
  s.obstacles[0].crawler.cells = {{1, 8}, {1, 6}};
  EXPECT_NE(error_of(s).find("obstacles[0].crawler.cells[1]: cell (1, 6) is not a 4-neighbour"),
            std::string::npos);
}

TEST(Compile, BadPolygonIsAnInputError) {
  ScenarioSpec s = base_spec();
  ObstacleSpec p;
  p.id = "bow";
  p.motion = MotionKind::Velocity;
  p.shape.kind = ShapeKind::Polygon;
  p.shape.vertices_m = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  s.obstacles.push_back(p);
  EXPECT_NE(error_of(s).find("obstacles[0].shape.polygon: the polygon edges 1 and 3 cross"),
            std::string::npos);
}

TEST(Compile, UnknownSizeAndMismatchedMap) {
  ScenarioSpec s = base_spec();
  s.map.rows.clear();
  EXPECT_NE(error_of(s).find("the lattice size is unknown"), std::string::npos);
  s.width = 4;
  s.height = 4;
  s.robot.goal = {3, 3};
  EXPECT_NO_THROW(compile(s));
  s = base_spec();
  s.width = 12;
  EXPECT_NE(error_of(s).find("the map has 100 cells but the lattice is 12 x 10"), std::string::npos);
}

}  // namespace
}  // namespace dmiasim
