// spec_to_json: the effective scenario in the file's own key names.
#include "scenario/load/internal.h"

#include <algorithm>
#include <variant>

#include <nlohmann/json.hpp>

namespace dmiasim {

using namespace load;  // the loader's private helpers (scenario/load/internal.h)

namespace {

nlohmann::json vec_json(const Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); }
nlohmann::json cell_json(Cell c) { return nlohmann::json::array({c.x, c.y}); }
nlohmann::json cells_json(const std::vector<Cell>& cells) {
  nlohmann::json out = nlohmann::json::array();
  for (Cell c : cells) out.push_back(cell_json(c));
  return out;
}
nlohmann::json pose_json(const PoseSpec& p) { return {{"position_m", vec_json(p.position_m)}, {"angle_deg", p.angle_deg}}; }

/// A checked planner section as the file would write it: each value in its own type.
nlohmann::json params_json(const ParamSection& p) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : p.values) std::visit([&, &k = key](const auto& v) { out[k] = v; }, value);
  return out;
}

}  // namespace

nlohmann::json spec_to_json(const ScenarioSpec& s) {
  using nlohmann::json;
  json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["seed"] = s.seed;
  j["lattice"] = {{"width", s.width}, {"height", s.height}, {"cell_m", s.cell_m}};
  j["dt_s"] = s.dt_s;
  j["max_steps"] = s.max_steps;
  j["cost"] = {{"connectivity", static_cast<int>(s.cost.connectivity)},
               {"metric", kMetricNames[static_cast<std::size_t>(s.cost.metric)]},
               {"w_distance", s.cost.weights.distance},
               {"w_turn", s.cost.weights.turn},
               {"w_clearance", s.cost.weights.clearance}};
  if (s.map.format == "ros") {
    j["map"] = {{"ros", s.map.file}};
  } else if (s.map.format == "image") {
    j["map"] = {{"image", s.map.file},
                {"occupied_thresh", s.map.occupancy.occupied_thresh},
                {"free_thresh", s.map.occupancy.free_thresh},
                {"negate", s.map.occupancy.negate},
                {"mode", kRosModeNames[static_cast<std::size_t>(s.map.occupancy.mode)]}};
  } else if (!s.map.file.empty()) {
    j["map"] = {{"file", s.map.file}};
  } else if (!s.map.rows.empty()) {
    j["map"] = {{"rows", s.map.rows}};
  } else if (std::any_of(s.map.blocked.begin(), s.map.blocked.end(), [](std::uint8_t b) { return b != 0; }) &&
             s.map.blocked.size() == static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height)) {
    // A spec built in code with only the blocked array: write it as rows, top row first.
    std::vector<std::string> rows;
    for (int y = s.height - 1; y >= 0; --y) {
      std::string row;
      for (int x = 0; x < s.width; ++x) {
        row += s.map.blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(s.width) + static_cast<std::size_t>(x)] ? '#' : '.';
      }
      rows.push_back(std::move(row));
    }
    j["map"] = {{"rows", rows}};
  }
  json obstacles = json::array();
  for (const ObstacleSpec& o : s.obstacles) {
    json jo;
    jo["id"] = o.id;
    const ObstacleKind& kind = obstacle_kind(o.motion);
    jo["type"] = kind.name;
    jo["present"] = o.present;
    const bool cell_body = kind.body == BodyModel::Cells;
    if (!cell_body) {
      json shape;
      switch (o.shape.kind) {
        case ShapeKind::Polygon: {
          json vs = json::array();
          for (const Vec2& v : o.shape.vertices_m) vs.push_back(vec_json(v));
          shape["polygon"] = vs;
          break;
        }
        case ShapeKind::Box: shape["box"] = {2.0 * o.shape.half_width_m, 2.0 * o.shape.half_height_m}; break;
        case ShapeKind::Circle: shape["circle"] = o.shape.radius_m; break;
      }
      jo["shape"] = shape;
      jo["pose"] = pose_json(o.pose);
    }
    if (kind.write) kind.write(o, jo);  // the kind's own keys
    json sched = json::array();
    for (const ScheduleSpec& e : o.schedule) {
      json je = {{"at_step", e.step}, {"action", kActionNames[static_cast<std::size_t>(e.action)]}};
      if (e.action == ScheduleAction::Jump) {
        if (cell_body) {
          je["cells"] = cells_json(e.cells);
        } else {
          je["pose"] = pose_json(e.pose);
        }
      }
      sched.push_back(je);
    }
    jo["schedule"] = sched;
    obstacles.push_back(jo);
  }
  j["obstacles"] = obstacles;
  j["robot"] = {{"start", cell_json(s.robot.start)},
                {"goal", cell_json(s.robot.goal)},
                // A spec built in code may leave these at 0 ("default"): write the default out.
                {"speed_mps", s.robot.speed_mps > 0.0 ? s.robot.speed_mps : s.cell_m / s.dt_s},
                {"radius_m", s.robot.radius_m > 0.0 ? s.robot.radius_m : 0.3 * s.cell_m},
                {"sensor_range_m", s.robot.sensor_range_m}};
  if (s.robot.inflation_radius_m > 0.0) {
    j["robot"]["inflation_radius_m"] = s.robot.inflation_radius_m;
    j["robot"]["cost_scaling_factor"] = s.robot.cost_scaling_factor;
  }
  if (s.map.unknown_free && (s.map.format == "ros" || s.map.format == "image")) j["map"]["unknown"] = "free";
  // A spec built in code may name no algorithm (the registry's default): the key is left out, so the
  // written file loads with that default.
  j["planner"] = json::object();
  if (!s.planner.algorithm.empty()) j["planner"]["algorithm"] = s.planner.algorithm;
  for (const auto& [name, section] : s.planner.params) j["planner"][name] = params_json(section);
  for (const auto& [name, section] : s.planner.sections) j["planner"][name] = json::parse(section.json);
  j["output"] = {{"frames", kFramesNames[static_cast<std::size_t>(s.output.frames)]},
                 {"frame_width_px", s.output.frame_width_px},
                 {"pixels_per_cell", s.output.pixels_per_cell},
                 {"dump_lattice", s.output.dump_lattice},
                 {"frame_wall_time", s.output.frame_wall_time}};
  json ex = json::object();
  if (s.expect.outcome) ex["outcome"] = *s.expect.outcome;
  if (s.expect.collisions_max) ex["collisions_max"] = *s.expect.collisions_max;
  if (s.expect.replans_min) ex["replans_min"] = *s.expect.replans_min;
  if (s.expect.replans_max) ex["replans_max"] = *s.expect.replans_max;
  if (s.expect.f_max) ex["f_max"] = *s.expect.f_max;
  if (s.expect.steps_max) ex["steps_max"] = *s.expect.steps_max;
  if (s.expect.fallbacks_max) ex["fallbacks_max"] = *s.expect.fallbacks_max;
  if (s.expect.infeasible_max) ex["infeasible_max"] = *s.expect.infeasible_max;
  if (s.expect.danger_replans_min) ex["danger_replans_min"] = *s.expect.danger_replans_min;
  j["expect"] = ex;
  return j;
}

}  // namespace dmiasim
