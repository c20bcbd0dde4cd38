// compile(spec): defaults, convex pieces, the static map with fixed obstacles burnt in, and the
// checks only the compiled lattice can make.
#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "core/polygon.h"
#include "lattice/footprint.h"
#include "lattice/rasterise.h"

namespace dmiasim {
namespace {

constexpr int kFree = -2;
constexpr int kMapOwner = -1;

std::string cell_str(Cell c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

SourceLoc file_loc(const ScenarioSpec& spec) { return SourceLoc{spec.source_file, 0, 0}; }

bool is_blocked_char(char ch) { return ch == '#' || ch == '@' || ch == 'O' || ch == 'T' || ch == 'W'; }

// The body-frame pieces of one obstacle (none for circles and cell bodies).
std::vector<std::vector<Vec2>> body_pieces(const ObstacleSpec& o, const ObstacleKind& kind, const std::string& key) {
  std::vector<std::vector<Vec2>> pieces;
  if (kind.body == BodyModel::Cells) return pieces;
  switch (o.shape.kind) {
    case ShapeKind::Polygon: {
      if (auto problem = polygon_problem(o.shape.vertices_m))
        throw InputError(o.loc, key + ".shape.polygon", "the polygon " + *problem,
                         "list the outline's corners in order, without crossings");
      pieces = convex_decompose(o.shape.vertices_m);
      break;
    }
    case ShapeKind::Box: {
      const double hw = o.shape.half_width_m, hh = o.shape.half_height_m;
      // Box2D needs an edge of at least b2_linearSlop (0.005 m); 0.005 m half sides keep clear of it.
      if (!(hw >= 0.005) || !(hh >= 0.005) || !std::isfinite(hw) || !std::isfinite(hh))
        throw InputError(o.loc, key + ".shape.box", "the box must be at least 0.01 m on each side",
                         "give box: [width, height] of at least 0.01 m");
      pieces.push_back({{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}});
      break;
    }
    case ShapeKind::Circle:
      if (!(o.shape.radius_m >= 0.005) || !std::isfinite(o.shape.radius_m))
        throw InputError(o.loc, key + ".shape.circle", "the circle's radius must be at least 0.005 m",
                         "give circle: a radius of at least 0.005 m");
      break;
  }
  return pieces;
}

Vec2 to_world(const PoseSpec& pose, const Vec2& body_m) {
  const double a = pose.angle_deg * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  return pose.position_m + Vec2(c * body_m.x() - s * body_m.y(), s * body_m.x() + c * body_m.y());
}

}  // namespace

Model compile(ScenarioSpec spec) {
  Model m;
  // Lattice size: explicit, else the inline map's rows (the loader fills width and height for
  // map files).
  const int map_h = static_cast<int>(spec.map.rows.size());
  const int map_w = map_h > 0 ? static_cast<int>(spec.map.rows.front().size()) : 0;
  if (spec.width <= 0) spec.width = map_w;
  if (spec.height <= 0) spec.height = map_h;
  if (spec.width <= 0 || spec.height <= 0)
    throw InputError(spec.map.loc.file.empty() ? file_loc(spec) : spec.map.loc, "width",
                     "the lattice size is unknown", "give width and height, or a map");
  if (!(spec.cell_m > 0) || !std::isfinite(spec.cell_m))
    throw InputError(file_loc(spec), "cell_m", "must be a positive number of metres", "e.g. cell_m: 1.0");
  if (!(spec.dt_s > 0) || !std::isfinite(spec.dt_s))
    throw InputError(file_loc(spec), "dt_s", "must be a positive number of seconds", "e.g. dt_s: 0.1");
  const int w = spec.width, h = spec.height;
  const std::size_t n_cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);

  std::vector<std::uint8_t> blocked = spec.map.blocked;
  if (blocked.empty() && map_h > 0) {
    blocked.assign(static_cast<std::size_t>(map_w) * map_h, 0);
    for (int r = 0; r < map_h; ++r) {
      const std::string& row = spec.map.rows[r];
      for (int x = 0; x < map_w && x < static_cast<int>(row.size()); ++x)
        blocked[static_cast<std::size_t>(map_h - 1 - r) * map_w + x] = is_blocked_char(row[x]) ? 1 : 0;
    }
  }
  if (blocked.empty()) blocked.assign(n_cells, 0);
  if (blocked.size() != n_cells)
    throw InputError(spec.map.loc, "map",
                     "the map has " + std::to_string(blocked.size()) + " cells but the lattice is " +
                         std::to_string(w) + " x " + std::to_string(h),
                     "make width and height match the map, or leave them out");
  spec.map.blocked = blocked;

  // Robot defaults: one cell per step, a disc of 0.3 cells.
  if (spec.robot.speed_mps <= 0) spec.robot.speed_mps = spec.cell_m / spec.dt_s;
  if (spec.robot.radius_m <= 0) spec.robot.radius_m = 0.3 * spec.cell_m;

  // Who blocks each cell: kFree, kMapOwner, or the index of a fixed obstacle.
  std::vector<int> owner(n_cells, kFree);
  for (std::size_t i = 0; i < n_cells; ++i)
    if (blocked[i]) owner[i] = kMapOwner;

  std::vector<int> covered;
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    ObstacleSpec& o = spec.obstacles[i];
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    const ObstacleKind& kind = obstacle_kind(o.motion);
    ObstacleModel om;
    om.spec_index = static_cast<int>(i);
    om.pieces_m = body_pieces(o, kind, key);
    if (kind.compile) kind.compile(o, key);
    om.fixed = kind.body == BodyModel::Static && o.present && o.schedule.empty();
    if (om.fixed) {
      covered.clear();
      if (o.shape.kind == ShapeKind::Circle) {
        rasterise_circle(o.pose.position_m, o.shape.radius_m, w, h, spec.cell_m, covered);
      } else {
        for (const auto& piece : om.pieces_m) {
          std::vector<Vec2> world;
          for (const Vec2& p : piece) world.push_back(to_world(o.pose, p));
          rasterise_convex(world, w, h, spec.cell_m, covered);
        }
      }
      for (int c : covered) {
        blocked[c] = 1;
        if (owner[c] == kFree) owner[c] = static_cast<int>(i);
      }
    }
    m.obstacles.push_back(std::move(om));
  }

  auto inside = [&](Cell c) { return c.x >= 0 && c.y >= 0 && c.x < w && c.y < h; };
  auto blocker = [&](Cell c) -> std::string {
    const int who = owner[static_cast<std::size_t>(c.y) * w + c.x];
    if (who == kFree) return {};
    if (who == kMapOwner) return "the map";
    return "obstacle \"" + spec.obstacles[who].id + "\"";
  };
  const std::string size = std::to_string(w) + " x " + std::to_string(h);
  auto check_robot_cell = [&](Cell c, const std::string& key) {
    if (!inside(c))
      throw InputError(spec.robot.loc, key, "cell " + cell_str(c) + " is outside the " + size + " lattice",
                       "use 0 <= x < " + std::to_string(w) + " and 0 <= y < " + std::to_string(h));
    if (const std::string b = blocker(c); !b.empty())
      throw InputError(spec.robot.loc, key, "cell " + cell_str(c) + " is blocked by " + b,
                       "move it to a free cell");
  };
  check_robot_cell(spec.robot.start, "robot.start");
  check_robot_cell(spec.robot.goal, "robot.goal");
  // The robot's centre must keep its radius from every static cell (its configuration space).
  if (!(spec.robot.radius_m / spec.cell_m <= kMaxFootprintRadiusCells)) {
    char cells[32];
    std::snprintf(cells, sizeof cells, "%.4g", spec.robot.radius_m / spec.cell_m);
    throw InputError(spec.robot.loc, "robot.radius_m",
                     std::string("the robot's radius is ") + cells + " cells",
                     "allowed: at most " + std::to_string(static_cast<int>(kMaxFootprintRadiusCells)) +
                         " cells; give a smaller robot.radius_m or a larger cell_m");
  }
  const std::vector<CellOffset> disc = footprint_offsets(spec.robot.radius_m, spec.cell_m);
  auto check_clearance = [&](Cell c, const std::string& key) {
    const bool metres = key == "robot.start" ? spec.robot.start_m.has_value() : spec.robot.goal_m.has_value();
    char radius[32];
    std::snprintf(radius, sizeof radius, "%.4g", spec.robot.radius_m);
    // The lattice's edge is a wall too (the physics puts one there).
    const double edge_m = std::min({(c.x + 0.5) * spec.cell_m, (w - c.x - 0.5) * spec.cell_m, (c.y + 0.5) * spec.cell_m,
                                    (h - c.y - 0.5) * spec.cell_m});
    if (edge_m < spec.robot.radius_m) {
      char gap[32];
      std::snprintf(gap, sizeof gap, "%.4g", edge_m);
      throw InputError(spec.robot.loc, metres ? key + "_m" : key,
                       "cell " + cell_str(c) + " is " + gap + " m from the lattice's edge, closer than the robot's radius " +
                           radius + " m",
                       "move it into open space, or give a smaller robot.radius_m");
    }
    for (const CellOffset& o : disc) {
      const Cell q{c.x + o.dx, c.y + o.dy};
      if (!inside(q)) continue;
      if (const std::string b = blocker(q); !b.empty()) {
        char gap[32];
        std::snprintf(gap, sizeof gap, "%.4g", centre_to_cell_m(o.dx, o.dy, spec.cell_m));
        throw InputError(spec.robot.loc, metres ? key + "_m" : key,
                         "cell " + cell_str(c) + " is " + gap + " m from cell " + cell_str(q) + " of " + b +
                             ", closer than the robot's radius " + radius + " m",
                         "move it into open space, or give a smaller robot.radius_m");
      }
    }
  };
  check_clearance(spec.robot.start, "robot.start");
  check_clearance(spec.robot.goal, "robot.goal");

  // A cell body (a crawler) is a chain of free cells inside the lattice, at the start and after
  // every jump.
  auto check_body_cells = [&](const std::string& kind, const std::vector<Cell>& cells, const SourceLoc& loc,
                              const std::string& key) {
    if (cells.empty())
      throw InputError(loc, key, "a " + kind + " needs at least one cell", "list its cells, head first");
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const std::string k = key + "[" + std::to_string(j) + "]";
      if (j > 0 && std::abs(cells[j].x - cells[j - 1].x) + std::abs(cells[j].y - cells[j - 1].y) != 1)
        throw InputError(loc, k, "cell " + cell_str(cells[j]) + " is not a 4-neighbour of the cell before it",
                         "list the " + kind + "'s cells as a chain, head first");
      for (std::size_t q = 0; q < j; ++q)
        if (cells[q] == cells[j])
          throw InputError(loc, k, "cell " + cell_str(cells[j]) + " is listed twice", "list each cell once");
      if (!inside(cells[j]))
        throw InputError(loc, k, "cell " + cell_str(cells[j]) + " is outside the " + size + " lattice",
                         "keep " + kind + " cells inside the lattice");
      if (const std::string b = blocker(cells[j]); !b.empty())
        throw InputError(loc, k, "cell " + cell_str(cells[j]) + " is blocked by " + b,
                         "start the " + kind + " on free cells");
    }
  };
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    const ObstacleSpec& o = spec.obstacles[i];
    const ObstacleKind& kind = obstacle_kind(o.motion);
    if (kind.body != BodyModel::Cells) continue;
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    check_body_cells(kind.name, kind.cells(o), o.loc, key + "." + kind.cells_key);
    for (std::size_t j = 0; j < o.schedule.size(); ++j)
      if (o.schedule[j].action == ScheduleAction::Jump)
        check_body_cells(kind.name, o.schedule[j].cells, o.schedule[j].loc,
                         key + ".schedule[" + std::to_string(j) + "].cells");
  }

  m.width = w;
  m.height = h;
  m.cell_m = spec.cell_m;
  if (spec.map.unknown.size() == n_cells) m.unknown = std::move(spec.map.unknown);
  if (spec.robot.inflation_radius_m > spec.robot.radius_m)
    m.inflation = inflation_band(blocked, w, h, spec.cell_m, spec.robot.radius_m, spec.robot.inflation_radius_m,
                                 spec.robot.cost_scaling_factor);
  m.static_blocked = std::move(blocked);
  m.spec = std::move(spec);
  return m;
}

}  // namespace dmiasim
