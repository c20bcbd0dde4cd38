// The `obstacles` section: shapes, poses, the five motion types and schedules.
#include "core/number_text.h"
#include "scenario/load/internal.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "core/polygon.h"

namespace dmiasim::load {

void Loader::read_obstacles(const YAML::Node& n, ScenarioSpec& s) {
  if (n.IsNull()) return;  // `obstacles:` with nothing after it
  need_list(r_, n, "obstacles", "obstacles", 0, kMaxObstacles);
  std::map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = index_path("obstacles", i);
    ObstacleSpec o = read_obstacle(n[i], p, s);
    const auto [it, fresh] = ids.emplace(o.id, i);
    if (!fresh) {
      r_.fail(n[i]["id"], p + ".id", "duplicate id '" + printable(o.id) + "' (also obstacles[" + std::to_string(it->second) + "])",
              "give every obstacle its own id");
    }
    s.obstacles.push_back(std::move(o));
  }
}

ObstacleSpec Loader::read_obstacle(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
  static const std::vector<std::string> all = {"id",       "type",    "shape",    "pose",    "velocity_mps",
                                               "angular_velocity_dps", "waypoints", "dynamic", "crawler",
                                               "present",  "schedule"};
  Fields f(r_, n, p, all);
  ObstacleSpec o;
  o.loc = r_.loc(n);
  const YAML::Node idn = f.need("id", "<a name>");
  o.id = read_string(r_, idn, p + ".id");
  if (o.id.empty()) r_.fail(idn, p + ".id", "empty id", "give the obstacle a name");
  if (auto v = f.get("type")) o.motion = static_cast<MotionKind>(read_enum(r_, *v, p + ".type", kMotionNames, "type"));
  const std::string type_name = kMotionNames[static_cast<std::size_t>(o.motion)];

  // Keys that belong to another motion type are mistakes, not silently ignored.
  std::vector<std::string> allowed = {"id", "type", "present", "schedule"};
  switch (o.motion) {
    case MotionKind::Static: allowed.insert(allowed.end(), {"shape", "pose"}); break;
    case MotionKind::Velocity: allowed.insert(allowed.end(), {"shape", "pose", "velocity_mps", "angular_velocity_dps"}); break;
    case MotionKind::Waypoints: allowed.insert(allowed.end(), {"shape", "pose", "waypoints"}); break;
    case MotionKind::Dynamic: allowed.insert(allowed.end(), {"shape", "pose", "dynamic"}); break;
    case MotionKind::Crawler: allowed.insert(allowed.end(), {"crawler"}); break;
  }
  for (const std::string& key : f.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      r_.fail(f.key_node(key), f.path(key), "not used by an obstacle of type " + type_name,
              "allowed for " + type_name + ": " + join_list(allowed));
    }
  }

  if (o.motion == MotionKind::Crawler) {
    read_crawler(f.need("crawler", "{cells: [[x, y], ...]}"), p + ".crawler", s, o.crawler);
  } else {
    read_shape(f.need("shape", "{box: [width_m, height_m]}, {circle: radius_m} or {polygon: [[x, y], ...]}"),
               p + ".shape", o.shape);
    if (auto v = f.get("pose")) {
      o.pose = read_pose(*v, p + ".pose", false);
    }
  }
  if (o.motion == MotionKind::Velocity) {
    if (auto v = f.get("velocity_mps")) o.velocity_mps = read_vec2(r_, *v, p + ".velocity_mps", kVelocityRange);
    if (auto v = f.get("angular_velocity_dps")) o.angular_velocity_dps = read_number(r_, *v, p + ".angular_velocity_dps", kAngleRange);
  }
  if (o.motion == MotionKind::Waypoints) {
    read_waypoints(f.need("waypoints", "{points_m: [[x, y], ...], speed_mps: 1}"), p + ".waypoints", o.waypoints);
    if (!f.has("pose")) o.pose.position_m = o.waypoints.points_m.front();
  }
  if (o.motion == MotionKind::Dynamic) {
    if (auto v = f.get("dynamic")) read_dynamic(*v, p + ".dynamic", o.dynamic);
  }
  if (auto v = f.get("present")) o.present = read_bool(r_, *v, p + ".present");
  if (auto v = f.get("schedule")) read_schedule(*v, p + ".schedule", s, o);
  return o;
}

void Loader::read_shape(const YAML::Node& n, const std::string& p, ShapeSpec& sh) {
  Fields f(r_, n, p, {"polygon", "box", "circle"});
  const std::vector<std::string> keys = f.keys();
  if (keys.size() != 1) {
    r_.fail(n, p, keys.empty() ? "no shape given" : "more than one shape given (" + join_list(keys) + ")",
            "give exactly one of polygon, box, circle");
  }
  if (auto v = f.get("polygon")) {
    const std::string pp = p + ".polygon";
    sh.kind = ShapeKind::Polygon;
    need_list(r_, *v, pp, "vertices", 3, kMaxPolygonVertices);
    for (std::size_t i = 0; i < v->size(); ++i) sh.vertices_m.push_back(read_vec2(r_, (*v)[i], index_path(pp, i), kPositionRange));
    if (auto why = polygon_problem(sh.vertices_m, 0.01, static_cast<int>(kMaxPolygonVertices))) {
      r_.fail(*v, pp, *why, "allowed: a simple polygon (edges meet only at shared corners, no zero area) of 3 to 1024 vertices");
    }
  } else if (auto b = f.get("box")) {
    sh.kind = ShapeKind::Box;
    const Vec2 size = read_vec2(r_, *b, p + ".box", kSizeRange);
    sh.half_width_m = size.x() / 2.0;
    sh.half_height_m = size.y() / 2.0;
  } else if (auto c = f.get("circle")) {
    sh.kind = ShapeKind::Circle;
    sh.radius_m = read_number(r_, *c, p + ".circle", kSizeRange);
  }
}

PoseSpec Loader::read_pose(const YAML::Node& n, const std::string& p, bool need_position) {
  Fields f(r_, n, p, {"position_m", "angle_deg"});
  PoseSpec pose;
  if (need_position) {
    pose.position_m = read_vec2(r_, f.need("position_m", "[x, y]"), p + ".position_m", kPositionRange);
  } else if (auto v = f.get("position_m")) {
    pose.position_m = read_vec2(r_, *v, p + ".position_m", kPositionRange);
  }
  if (auto v = f.get("angle_deg")) pose.angle_deg = read_number(r_, *v, p + ".angle_deg", kAngleRange);
  return pose;
}

void Loader::read_waypoints(const YAML::Node& n, const std::string& p, WaypointsSpec& w) {
  Fields f(r_, n, p, {"points_m", "speed_mps", "mode"});
  const YAML::Node pts = f.need("points_m", "[[x, y], ...]");
  need_list(r_, pts, p + ".points_m", "points", 1, kMaxListEntries);
  for (std::size_t i = 0; i < pts.size(); ++i) w.points_m.push_back(read_vec2(r_, pts[i], index_path(p + ".points_m", i), kPositionRange));
  if (auto v = f.get("speed_mps")) w.speed_mps = read_number(r_, *v, p + ".speed_mps", kSpeedRange);
  if (auto v = f.get("mode")) w.mode = static_cast<WaypointMode>(read_enum(r_, *v, p + ".mode", kModeNames, "mode"));
}

void Loader::read_dynamic(const YAML::Node& n, const std::string& p, DynamicSpec& d) {
  Fields f(r_, n, p, {"velocity_mps", "angular_velocity_dps", "restitution", "friction", "density_kgpm2"});
  if (auto v = f.get("velocity_mps")) d.velocity_mps = read_vec2(r_, *v, p + ".velocity_mps", kVelocityRange);
  if (auto v = f.get("angular_velocity_dps")) d.angular_velocity_dps = read_number(r_, *v, p + ".angular_velocity_dps", kAngleRange);
  if (auto v = f.get("restitution")) d.restitution = read_number(r_, *v, p + ".restitution", kProbability);
  if (auto v = f.get("friction")) d.friction = read_number(r_, *v, p + ".friction", kFrictionRange);
  if (auto v = f.get("density_kgpm2")) d.density_kgpm2 = read_number(r_, *v, p + ".density_kgpm2", kDensityRange);
}

/// A crawler body: head first, each cell sharing a side with the previous, no repeats, all free.
std::vector<Cell> Loader::read_chain(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
  need_list(r_, n, p, "cells", 1, kMaxListEntries);
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ip = index_path(p, i);
    const Cell c = read_free_cell(n[i], ip, s);
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (cells[j] == c) r_.fail(n[i], ip, "cell " + cell_text(c) + " repeats " + index_path(p, j), "a crawler visits each cell once");
    }
    if (i > 0) {
      const Cell b = cells.back();
      if (std::abs(c.x - b.x) + std::abs(c.y - b.y) != 1) {
        r_.fail(n[i], ip, "cell " + cell_text(c) + " does not share a side with " + cell_text(b),
                "a crawler is a 4-connected chain, head first");
      }
    }
    cells.push_back(c);
  }
  return cells;
}

void Loader::read_crawler(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, CrawlerSpec& c) {
  Fields f(r_, n, p, {"cells", "move_probability", "moves_per_s"});
  c.cells = read_chain(f.need("cells", "[[x, y], ...] (head first)"), p + ".cells", s);
  if (f.has("move_probability") && f.has("moves_per_s")) {
    r_.fail(f.key_node("moves_per_s"), f.path("moves_per_s"), "is given next to move_probability",
            "give one pace: move_probability (per step) or moves_per_s (per second)");
  }
  if (auto v = f.get("move_probability")) c.move_probability = read_number(r_, *v, p + ".move_probability", kProbability);
  if (auto v = f.get("moves_per_s")) {
    // The pace per second: the chance per step follows dt_s, so the speed does not.
    const double max_per_s = 1.0 / s.dt_s;
    c.moves_per_s = read_number(r_, *v, p + ".moves_per_s", kNonNegative);
    if (c.moves_per_s * s.dt_s > 1.0 + 1e-9) {  // a rounding hair over one square per step is one
      r_.fail(*v, p + ".moves_per_s",
              fmt_double(c.moves_per_s) + " squares per second is more than one square per step of dt_s " +
                  fmt_double(s.dt_s) + " s",
              "a crawler moves at most one square per step: at most " + shortest_number(max_per_s) +
                  " per second here (or a smaller dt_s)");
    }
    c.move_probability = std::min(1.0, c.moves_per_s * s.dt_s);
  }
}

/// Step k has time k * dt_s; `at_s` is the first step whose time is >= at_s.
long Loader::step_at(double at_s, double dt_s) const {
  double k = std::ceil(at_s / dt_s);
  while (k > 0 && (k - 1) * dt_s >= at_s) k -= 1;
  while (k * dt_s < at_s) k += 1;
  return static_cast<long>(k);
}

void Loader::read_schedule(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, ObstacleSpec& o) {
  if (n.IsNull()) return;
  need_list(r_, n, p, "schedule entries", 0, kMaxListEntries);
  const bool crawler = o.motion == MotionKind::Crawler;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string ip = index_path(p, i);
    Fields f(r_, n[i], ip, {"at_step", "at_s", "action", "pose", "cells"});
    ScheduleSpec e;
    e.loc = r_.loc(n[i]);
    if (f.has("at_step") == f.has("at_s")) {
      r_.fail(n[i], ip, f.has("at_s") ? "has both at_step and at_s" : "has neither at_step nor at_s",
              "give exactly one: at_step: <step> or at_s: <seconds>");
    }
    if (auto v = f.get("at_step")) e.step = static_cast<long>(read_int(r_, *v, ip + ".at_step", 0, kMaxSteps));
    if (auto v = f.get("at_s")) {
      const double t = read_number(r_, *v, ip + ".at_s", NumRange{0.0, static_cast<double>(kMaxSteps) * s.dt_s, false, false});
      e.step = step_at(t, s.dt_s);
    }
    e.action = static_cast<ScheduleAction>(read_enum(r_, f.need("action", "appear, disappear or jump"), ip + ".action",
                                                     kActionNames, "action"));
    const std::string used = crawler ? "cells" : "pose";
    const std::string unused = crawler ? "pose" : "cells";
    if (f.has(unused)) {
      r_.fail(f.key_node(unused), f.path(unused), std::string("not used by ") + (crawler ? "a crawler" : "a non-crawler"),
              crawler ? "a crawler jumps to new cells: write cells: [[x, y], ...]" : "write pose: {position_m: [x, y]}");
    }
    if (e.action != ScheduleAction::Jump) {
      if (f.has(used)) {
        r_.fail(f.key_node(used), f.path(used), "only a jump takes a " + used, "remove it or write action: jump");
      }
    } else if (crawler) {
      e.cells = read_chain(f.need("cells", "[[x, y], ...]"), ip + ".cells", s);
      if (e.cells.size() != o.crawler.cells.size()) {
        r_.fail(*f.get("cells"), ip + ".cells", "has " + std::to_string(e.cells.size()) + " cells, the crawler has " +
                                                   std::to_string(o.crawler.cells.size()),
                "a crawler keeps its length");
      }
    } else {
      e.pose = read_pose(f.need("pose", "{position_m: [x, y]}"), ip + ".pose", true);
    }
    o.schedule.push_back(std::move(e));
  }
  std::stable_sort(o.schedule.begin(), o.schedule.end(),
                   [](const ScheduleSpec& a, const ScheduleSpec& b) { return a.step < b.step; });
}

}  // namespace dmiasim::load
