// PhysicsWorld step cost. One iteration = one step(k) of the world (plus, where named, the
// rasterisation of every moved body). Scenes are built by the helpers below, seeded.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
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

// A scene like physics60 (bench/peers.py's loop): 40 discs and 20 boxes bouncing elastically in a
// 48 x 32 lattice of 1 m cells at dt_s = 0.05, speeds up to 3.8 m/s, boxes spinning up to 90 deg/s.
Model bouncing_scene(std::uint64_t seed) {
  ScenarioSpec s;
  s.seed = seed;
  s.width = 48;
  s.height = 32;
  s.dt_s = 0.05;
  s.robot.start = {0, 0};
  s.robot.goal = {47, 0};
  Rng rng(seed, "bench.bouncing");
  for (int i = 0; i < 60; ++i) {
    ObstacleSpec o;
    o.id = std::to_string(i);
    o.id.insert(0, 1, 'b');
    o.motion = MotionKind::Dynamic;
    o.pose.position_m = {2.5 + 4.5 * (i % 10), 6.0 + 4.3 * (i / 10)};
    if (i % 3 == 2) {
      o.shape.kind = ShapeKind::Box;
      o.shape.half_width_m = 0.43 + 0.27 * rng.uniform();
      o.shape.half_height_m = 0.43 + 0.27 * rng.uniform();
      o.pose.angle_deg = 90 * rng.uniform();
      o.dynamic.angular_velocity_dps = 180 * rng.uniform() - 90;
    } else {
      o.shape.kind = ShapeKind::Circle;
      o.shape.radius_m = 0.4 + 0.4 * rng.uniform();
    }
    o.dynamic.velocity_mps = {7.6 * rng.uniform() - 3.8, 7.6 * rng.uniform() - 3.8};
    s.obstacles.push_back(o);
  }
  return compile(s);
}

// Signed separation, in cells, of the unit cell (x, y) from a convex polygon in cell units by the
// separating axes (x, y and the edge normals) in the max norm: positive when apart, negative when
// they overlap. Its magnitude is how far (in the max norm, so also in metres / cell_m) the polygon
// can move before that cell can enter or leave its cells.
double cell_separation(const std::vector<Vec2>& poly, int x, int y) {
  const Vec2 centre(x + 0.5, y + 0.5);
  double best = -std::numeric_limits<double>::infinity();
  auto axis = [&](const Vec2& u) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec2& v : poly) {
      lo = std::min(lo, u.dot(v));
      hi = std::max(hi, u.dot(v));
    }
    best = std::max(best, std::max(u.dot(centre) - hi, lo - u.dot(centre)) / (std::abs(u.x()) + std::abs(u.y())) - 0.5);
  };
  axis({1, 0});
  axis({0, 1});
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e = poly[(i + 1) % poly.size()] - poly[i];
    axis({-e.y(), e.x()});
  }
  return best;
}

// What a per-body motion margin could save in that scene: after each scan, the least distance any
// nearby lattice cell is from entering or leaving the body's cells (exact for a disc, the
// separating-axis bound for a box); a later step may skip the scan while the body has moved less
// than that (translation plus rotation times its reach). Counters, per moved body: `changed` = the
// scan found new spans; `skippable` = the margin allowed no scan. Also the cost of such a step.
void BM_BouncingMarginCeiling(benchmark::State& state) {
  const Model m = bouncing_scene(5);
  struct Last {
    Vec2 p = Vec2::Zero();
    double a = 0;
    double margin_m = 0;
    double reach_m = 0;
    std::vector<CellSpan> spans;
  };
  double moved[2] = {0, 0}, changed[2] = {0, 0}, skippable[2] = {0, 0}, wrong = 0;
  for (auto _ : state) {
    PhysicsWorld w(m);
    std::vector<Last> last(static_cast<std::size_t>(w.body_count()));
    BodyOutline outline;
    auto rescan = [&](int i, Last& l) {
      const ObstacleModel& om = m.obstacles[static_cast<std::size_t>(i)];
      const ObstacleSpec& spec = m.spec.obstacles[om.spec_index];
      const BodyState& b = w.body(i);
      l.spans.clear();
      w.spans(i, l.spans);
      double margin = std::numeric_limits<double>::infinity();
      auto near = [&](double x0, double y0, double x1, double y1, auto&& sep) {
        for (int y = static_cast<int>(std::floor(y0)) - 2; y <= static_cast<int>(std::floor(y1)) + 2; ++y)
          for (int x = static_cast<int>(std::floor(x0)) - 2; x <= static_cast<int>(std::floor(x1)) + 2; ++x)
            if (x >= 0 && y >= 0 && x < m.width && y < m.height) margin = std::min(margin, std::abs(sep(x, y)));
      };
      if (spec.shape.kind == ShapeKind::Circle) {
        const Vec2 c = b.position_m / m.cell_m;
        const double r = spec.shape.radius_m / m.cell_m;
        near(c.x() - r, c.y() - r, c.x() + r, c.y() + r, [&](int x, int y) {
          const double dx = std::max({0.0, x - c.x(), c.x() - x - 1}), dy = std::max({0.0, y - c.y(), c.y() - y - 1});
          return std::hypot(dx, dy) - r;
        });
        l.reach_m = 0;
      } else {
        w.outline(i, outline);
        l.reach_m = 0;
        for (const auto& piece : om.pieces_m)
          for (const Vec2& v : piece) l.reach_m = std::max(l.reach_m, v.norm());
        for (const auto& piece : outline.polygons_m) {
          std::vector<Vec2> p;
          for (const Vec2& v : piece) p.push_back(v / m.cell_m);
          double x0 = p[0].x(), x1 = x0, y0 = p[0].y(), y1 = y0;
          for (const Vec2& v : p) {
            x0 = std::min(x0, v.x());
            x1 = std::max(x1, v.x());
            y0 = std::min(y0, v.y());
            y1 = std::max(y1, v.y());
          }
          near(x0, y0, x1, y1, [&](int x, int y) { return cell_separation(p, x, y); });
        }
      }
      l.margin_m = margin * m.cell_m - 1e-9;  // a tolerance far above the rounding
      l.p = b.position_m;
      l.a = b.angle_rad;
    };
    for (int i = 0; i < w.body_count(); ++i) rescan(i, last[static_cast<std::size_t>(i)]);
    std::vector<CellSpan> now;
    for (long k = 1; k <= 2000; ++k) {
      w.step(k, w.robot_position());
      for (int i = 0; i < w.body_count(); ++i) {
        const BodyState& b = w.body(i);
        if (!b.moved) continue;
        Last& l = last[static_cast<std::size_t>(i)];
        const int kind = l.reach_m > 0 ? 1 : 0;
        ++moved[kind];
        now.clear();
        w.spans(i, now);
        const double travel_m = (b.position_m - l.p).norm() + std::abs(b.angle_rad - l.a) * l.reach_m;
        if (travel_m < l.margin_m) {
          ++skippable[kind];
          wrong += now != l.spans ? 1 : 0;
          continue;
        }
        changed[kind] += now != l.spans ? 1 : 0;
        rescan(i, l);
      }
    }
  }
  state.counters["disc_changed_%"] = 100 * changed[0] / moved[0];
  state.counters["disc_skippable_%"] = 100 * skippable[0] / moved[0];
  state.counters["box_changed_%"] = 100 * changed[1] / moved[1];
  state.counters["box_skippable_%"] = 100 * skippable[1] / moved[1];
  state.counters["wrong_skips"] = wrong;
}
BENCHMARK(BM_BouncingMarginCeiling)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
