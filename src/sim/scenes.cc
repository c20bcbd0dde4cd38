#include "sim/scenes.h"

#include <string>

#include "planner/factory.h"

namespace dmiasim {

ScenarioSpec movers_scene(const MoversSceneDef& def) {
  ScenarioSpec s;
  s.name = "movers-scene";
  s.description = "built in code: vertical movers clear of the robot's row";
  s.seed = def.seed;
  s.width = def.width;
  s.height = def.height;
  s.cell_m = 1.0;
  s.dt_s = 0.1;
  s.max_steps = def.max_steps;
  s.map.rows.assign(static_cast<std::size_t>(def.height), std::string(static_cast<std::size_t>(def.width), '.'));
  s.map.format = "ascii";
  s.map.blocked.assign(static_cast<std::size_t>(def.width) * static_cast<std::size_t>(def.height), 0);
  const double spacing_m = static_cast<double>(def.width) / (def.movers + 1);
  for (int i = 0; i < def.movers; ++i) {
    ObstacleSpec o;
    o.id = "mover" + std::to_string(i);
    o.motion = MotionKind::Waypoints;
    o.shape.kind = ShapeKind::Box;
    o.shape.half_width_m = 0.4;
    o.shape.half_height_m = 0.4;
    const double x_m = spacing_m * (i + 1);
    // Staggered starts so the movers are not in lock step.
    const double y0_m = 8.5 + (i % 5) * 7.0;
    o.waypoints.points_m = {Vec2(x_m, y0_m), Vec2(x_m, def.height - 4.5), Vec2(x_m, 8.5)};
    o.waypoints.speed_mps = 2.0 + 0.5 * (i % 3);
    o.waypoints.mode = WaypointMode::Loop;
    o.pose.position_m = o.waypoints.points_m.front();
    s.obstacles.push_back(o);
  }
  s.robot.start = Cell{1, 1};
  s.robot.goal = Cell{def.width - 2, 1};
  s.robot.speed_mps = def.robot_speed_mps;
  s.robot.radius_m = 0.3;
  s.planner.algorithm = exact_planner_names().front();  // the registry's first exact planner (A*): no draws
  s.output.frames = FramesMode::None;
  s.source_file = "<movers_scene>";
  return s;
}

}  // namespace dmiasim
