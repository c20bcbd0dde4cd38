// The `robot` section: start and goal (cells, or map-frame metres), speed, footprint and sensor range.
#include "scenario/load/internal.h"

#include "scenario/rosmap.h"

namespace dmiasim::load {

namespace {

const std::vector<std::string> kRobotKeys = {"start",  "goal",     "start_m",            "goal_m",
                                             "speed_mps", "radius_m", "inflation_radius_m", "cost_scaling_factor",
                                             "sensor_range_m"};
const NumRange kScalingRange{0.0, 1e6, false, false};

/// A length in cells for a message: to one decimal, without a trailing ".0".
std::string cells_text(double cells) {
  const double tenths = std::round(cells * 10.0);
  const long long whole = static_cast<long long>(tenths / 10.0);
  const long long frac = static_cast<long long>(tenths) % 10;
  return std::to_string(whole) + (frac != 0 ? "." + std::to_string(frac) : "");
}

}  // namespace

Cell Loader::read_free_point(const YAML::Node& n, const std::string& path, const ScenarioSpec& s, Vec2& point_m) {
  point_m = read_vec2(r_, n, path, kPositionRange);
  // A ROS map's frame is its origin and pixels (nav2's worldToMap); other maps start at (0, 0).
  const bool ros = s.map.format == "ros";
  const std::array<double, 3> origin = ros ? s.map.origin : std::array<double, 3>{0.0, 0.0, 0.0};
  const double res_m = ros ? s.map.resolution_m : s.cell_m;
  const Cell c = map_frame_cell(point_m, origin, res_m);
  const std::string at = "(" + fmt_double(point_m.x()) + ", " + fmt_double(point_m.y()) + ") m";
  if (!inside(s, c)) {
    r_.fail(n, path, "point " + at + " is outside the map",
            "allowed: x in [" + fmt_double(origin[0]) + ", " + fmt_double(origin[0] + s.width * res_m) + "), y in [" +
                fmt_double(origin[1]) + ", " + fmt_double(origin[1] + s.height * res_m) + ") m" +
                (ros ? " (the map's origin and size)" : ""));
  }
  if (map_blocked(s, c)) {
    r_.fail(n, path, "point " + at + " falls in cell " + cell_text(c) + ", which is blocked in the map",
            "choose a point in free space");
  }
  return c;
}

void Loader::read_robot(const YAML::Node& n, ScenarioSpec& s) {
  Fields f(r_, n, "robot", kRobotKeys);
  RobotSpec& rb = s.robot;
  rb.loc = r_.loc(n);
  for (const char* which : {"start", "goal"}) {
    const std::string cell_key = which, metre_key = cell_key + "_m";
    const std::string cell_path = "robot." + cell_key, metre_path = "robot." + metre_key;
    Cell& c = cell_key == "start" ? rb.start : rb.goal;
    std::optional<Vec2>& m = cell_key == "start" ? rb.start_m : rb.goal_m;
    if (f.has(cell_key) && f.has(metre_key)) {
      r_.fail(f.key_node(metre_key), metre_path, "both " + cell_key + " and " + metre_key + " are given",
              "give one: " + cell_key + ": [x, y] (a cell) or " + metre_key + ": [x_m, y_m] (map-frame metres)");
    }
    if (auto v = f.get(metre_key)) {
      Vec2 p = Vec2::Zero();
      c = read_free_point(*v, metre_path, s, p);
      m = p;
    } else {
      c = read_free_cell(f.need(cell_key, "[x, y]"), cell_path, s);
    }
  }
  rb.speed_mps = s.cell_m / s.dt_s;  // one cell per step
  // A robot of a real size on a real map; elsewhere a disc well inside its cell (the paper's point robot).
  rb.radius_m = s.map.format == "ros" ? kRosMapRobotRadiusM : 0.3 * s.cell_m;
  if (auto v = f.get("speed_mps")) rb.speed_mps = read_number(r_, *v, "robot.speed_mps", kSpeedRange);
  if (!f.has("speed_mps") && !kSpeedRange.contains(rb.speed_mps)) {
    r_.fail(n, "robot.speed_mps",
            "the default speed (one cell per step, cell_m / dt_s) is " + fmt_double(rb.speed_mps) + " m/s",
            "allowed: " + kSpeedRange.text() + " m/s; give robot.speed_mps, or change dt_s or lattice.cell_m");
  }
  if (auto v = f.get("radius_m")) rb.radius_m = read_number(r_, *v, "robot.radius_m", kRadiusRange);
  const double max_radius_m = kMaxFootprintRadiusCells * s.cell_m;
  if (rb.radius_m > max_radius_m) {
    r_.fail(f.has("radius_m") ? *f.get("radius_m") : n, "robot.radius_m",
            "the robot's radius " + fmt_double(rb.radius_m) + " m is " + cells_text(rb.radius_m / s.cell_m) +
                " cells of " + fmt_double(s.cell_m) + " m",
            "allowed: at most " + fmt_double(kMaxFootprintRadiusCells) + " cells (" + fmt_double(max_radius_m) +
                " m); give a smaller robot.radius_m or a larger lattice.cell_m");
  }
  if (auto v = f.get("inflation_radius_m")) {
    rb.inflation_radius_m = read_number(r_, *v, "robot.inflation_radius_m", kRangeM);
    if (rb.inflation_radius_m > 0.0 && rb.inflation_radius_m < rb.radius_m) {
      r_.fail(*v, "robot.inflation_radius_m",
              "the band ends at " + fmt_double(rb.inflation_radius_m) + " m, inside the robot's radius " +
                  fmt_double(rb.radius_m) + " m",
              "give at least robot.radius_m (nav2's inflation_radius is measured from the obstacle), or 0 for none");
    }
    if (rb.inflation_radius_m > max_radius_m) {
      r_.fail(*v, "robot.inflation_radius_m", "the band reaches " + cells_text(rb.inflation_radius_m / s.cell_m) + " cells",
              "allowed: at most " + fmt_double(kMaxFootprintRadiusCells) + " cells (" + fmt_double(max_radius_m) + " m)");
    }
  }
  if (auto v = f.get("cost_scaling_factor")) {
    rb.cost_scaling_factor = read_number(r_, *v, "robot.cost_scaling_factor", kScalingRange);
  }
  if (auto v = f.get("sensor_range_m")) rb.sensor_range_m = read_number(r_, *v, "robot.sensor_range_m", kRangeM);
}

}  // namespace dmiasim::load
