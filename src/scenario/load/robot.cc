// The `robot` section: start and goal cells, speed, radius and sensor range.
#include "scenario/load/internal.h"

namespace dmiasim::load {

void Loader::read_robot(const YAML::Node& n, ScenarioSpec& s) {
  Fields f(r_, n, "robot", {"start", "goal", "speed_mps", "radius_m", "sensor_range_m"});
  RobotSpec& rb = s.robot;
  rb.loc = r_.loc(n);
  rb.start = read_free_cell(f.need("start", "[x, y]"), "robot.start", s);
  rb.goal = read_free_cell(f.need("goal", "[x, y]"), "robot.goal", s);
  rb.speed_mps = s.cell_m / s.dt_s;  // one cell per step
  rb.radius_m = 0.3 * s.cell_m;
  if (auto v = f.get("speed_mps")) rb.speed_mps = read_number(r_, *v, "robot.speed_mps", kPositive);
  if (auto v = f.get("radius_m")) rb.radius_m = read_number(r_, *v, "robot.radius_m", kPositive);
  if (auto v = f.get("sensor_range_m")) rb.sensor_range_m = read_number(r_, *v, "robot.sensor_range_m", kNonNegative);
}

}  // namespace dmiasim::load
