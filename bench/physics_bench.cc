// PhysicsWorld step cost. One iteration = one step(k) of the world (plus, where named, the
// rasterisation of every moved body). Scenes are built by the helpers below, seeded.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "model/model.h"
#include "physics/world.h"

namespace dmiasim {
namespace {

std::vector<Vec2> hexagon(double r_m) {
  std::vector<Vec2> v;
  for (int i = 0; i < 6; ++i)
    v.push_back({r_m * std::cos(i * std::numbers::pi / 3), r_m * std::sin(i * std::numbers::pi / 3)});
  return v;
}

// `movers` kinematic hexagons looping round random triangles on a side x side lattice, one
// static box that a schedule moves once (so it is a body, not burnt into the map).
Model movers_scene(int side, int movers, std::uint64_t seed) {
  ScenarioSpec s;
  s.seed = seed;
  s.width = side;
  s.height = side;
  s.dt_s = 0.1;
  s.robot.start = {0, 0};
  s.robot.goal = {side - 1, side - 1};
  Rng rng(seed, "bench");
  auto random_point = [&] { return Vec2(2 + (side - 4) * rng.uniform(), 2 + (side - 4) * rng.uniform()); };
  for (int i = 0; i < movers; ++i) {
    ObstacleSpec o;
    o.id = std::to_string(i);
    o.id.insert(0, 1, 'm');
    o.motion = MotionKind::Waypoints;
    o.shape.kind = ShapeKind::Polygon;
    o.shape.vertices_m = hexagon(0.6 + rng.uniform());
    o.waypoints.points_m = {random_point(), random_point(), random_point()};
    o.waypoints.speed_mps = 0.5 + 2 * rng.uniform();
    o.waypoints.mode = WaypointMode::Loop;
    s.obstacles.push_back(o);
  }
  ObstacleSpec wall;
  wall.id = "wall";
  wall.motion = MotionKind::Static;
  wall.shape.half_width_m = 3;
  wall.shape.half_height_m = 0.5;
  wall.pose.position_m = {side / 2.0, side / 2.0};
  ScheduleSpec jump;
  jump.step = 1000000000;
  jump.pose.position_m = {side / 3.0, side / 3.0};
  wall.schedule.push_back(jump);
  s.obstacles.push_back(wall);
  return compile(s);
}

void BM_Step20KinematicPolygons(benchmark::State& state) {
  const Model m = movers_scene(64, 20, 1);
  PhysicsWorld w(m);
  long k = 0;
  for (auto _ : state) {
    w.step(++k, {0.5, 0.5});
    benchmark::DoNotOptimize(w.body(0).position_m);
  }
}
BENCHMARK(BM_Step20KinematicPolygons);

void BM_Step10MoversWithCells64(benchmark::State& state) {
  const Model m = movers_scene(64, 10, 2);
  PhysicsWorld w(m);
  std::vector<int> cells;
  long k = 0;
  for (auto _ : state) {
    w.step(++k, {0.5, 0.5});
    cells.clear();
    for (int i = 0; i < w.body_count(); ++i)
      if (w.body(i).moved) w.cells(i, cells);
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells"] = static_cast<double>(cells.size());
}
BENCHMARK(BM_Step10MoversWithCells64);

void BM_StepCrawler8(benchmark::State& state) {
  ScenarioSpec s;
  s.width = 64;
  s.height = 64;
  s.robot.start = {63, 63};
  s.robot.goal = {62, 63};
  ObstacleSpec c;
  c.id = "worm";
  c.motion = MotionKind::Crawler;
  for (int x = 7; x >= 0; --x) c.crawler.cells.push_back({x + 20, 20});
  s.obstacles.push_back(c);
  const Model m = compile(s);
  PhysicsWorld w(m);
  long k = 0;
  for (auto _ : state) {
    w.step(++k, {63.5, 63.5});
    benchmark::DoNotOptimize(w.body(0).crawler_cells.data());
  }
}
BENCHMARK(BM_StepCrawler8);

void BM_Build512RandomMap(benchmark::State& state) {
  ScenarioSpec s;
  s.width = 512;
  s.height = 512;
  Rng rng(3, "map");
  s.map.blocked.resize(512 * 512);
  for (auto& b : s.map.blocked) b = rng.bernoulli(0.2) ? 1 : 0;
  s.map.blocked.front() = 0;
  s.map.blocked.back() = 0;
  s.robot.start = {0, 0};
  s.robot.goal = {511, 511};
  const Model m = compile(s);
  for (auto _ : state) {
    PhysicsWorld w(m);
    w.step(1, {0.5, 0.5});
    benchmark::DoNotOptimize(w.robot_position());
  }
}
BENCHMARK(BM_Build512RandomMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
