// ScenarioSpec: the plain structs a scenario file becomes. Only the loader (scenario/load/) includes
// yaml-cpp; everything downstream reads these. Units are in the field names; every default here
// is the documented default (scenarios/README.md). Keys in the YAML file mirror the field names.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/cell.h"
#include "core/error.h"
#include "core/params.h"
#include "cost/cost.h"
#include "scenario/obstacle_kind.h"

namespace dmiasim {

enum class RosMapMode { Trinary, Scale, Raw };

/// How an occupancy image's pixels become cells (ROS map_server's rules; scenario/rosmap.h).
struct OccupancyRule {
  double occupied_thresh = 0.65;  ///< p above this: occupied
  double free_thresh = 0.196;     ///< p below this: free; in between: unknown, blocked here
  bool negate = false;            ///< white is occupied instead of black
  RosMapMode mode = RosMapMode::Trinary;
};

/// `map:` the static map. Exactly one of rows / file / ros / image, or none (an empty map).
struct MapSpec {
  /// Inline ASCII rows, top row (y = height-1) first. '.' free, '#' or '@' blocked (others in doc).
  std::vector<std::string> rows;
  /// The map file as written in the scenario (relative to the scenario's folder): the MovingAI
  /// .map (`file:`), the ROS YAML (`ros:`) or the PGM/PNG image (`image:`).
  std::string file;
  std::string file_resolved;///< absolute path after resolution
  /// "ascii" (inline), "movingai" (.map), "ros" (map_server YAML), "image"; loader fills it in
  std::string format;
  OccupancyRule occupancy;  ///< image: from the scenario's keys; ros: from the YAML
  std::string image_resolved;  ///< ros: the image the YAML names (absolute)
  double resolution_m = 0.0;   ///< ros: metres per pixel (the cell size unless lattice.cell_m is given)
  /// ros: [x_m, y_m, yaw_rad] of the lower-left pixel's corner; robot.start_m and goal_m are
  /// taken through it (the yaw is ignored, as nav2 ignores it)
  std::array<double, 3> origin = {0.0, 0.0, 0.0};
  /// ros and image: unknown cells (map_server's -1) are free (nav2's allow_unknown), not blocked
  bool unknown_free = false;
  /// Blocked cells after loading, row-major from the bottom row (y up), width*height entries.
  std::vector<std::uint8_t> blocked;
  /// ros and image: the unknown cells (blocked or not, per unknown_free), same layout; else empty
  std::vector<std::uint8_t> unknown;
  SourceLoc loc;
};

enum class ShapeKind { Polygon, Box, Circle };

/// A body's shape in its own frame (metres, origin at the body's position).
struct ShapeSpec {
  ShapeKind kind = ShapeKind::Box;
  std::vector<Vec2> vertices_m;  ///< Polygon: a simple polygon, any orientation, >= 3 vertices
  double half_width_m = 0.5;     ///< Box
  double half_height_m = 0.5;    ///< Box
  double radius_m = 0.5;         ///< Circle
};

struct PoseSpec {
  Vec2 position_m = Vec2::Zero();
  double angle_deg = 0.0;
};

enum class WaypointMode { Loop, PingPong, Once };

struct WaypointsSpec {
  std::vector<Vec2> points_m;  ///< positions of the body's origin; the first is the start
  double speed_mps = 1.0;
  WaypointMode mode = WaypointMode::Loop;
};

struct DynamicSpec {
  Vec2 velocity_mps = Vec2::Zero();
  double angular_velocity_dps = 0.0;
  double restitution = 1.0;  ///< 1 = perfectly elastic bounce
  double friction = 0.0;
  double density_kgpm2 = 1.0;
};

struct CrawlerSpec {
  std::vector<Cell> cells;        ///< head first; 4-connected chain, no repeats, all free
  double move_probability = 0.5;  ///< chance per step to crawl one square (else stay)
  /// The pace per second when the scenario gives `moves_per_s` (squares per second, on average);
  /// move_probability is then moves_per_s * dt_s, so a change of dt_s keeps the speed. 0: not given.
  double moves_per_s = 0.0;
};

enum class ScheduleAction { Appear, Disappear, Jump };

/// A scheduled change: at `step` the obstacle appears, disappears or jumps to a pose (or, for a
/// crawler, to new cells). Written as `at_step` or `at_s` (converted to the first step >= at_s).
struct ScheduleSpec {
  long step = 0;
  ScheduleAction action = ScheduleAction::Jump;
  PoseSpec pose;            ///< Jump of a non-crawler
  std::vector<Cell> cells;  ///< Jump of a crawler
  SourceLoc loc;
};

/// One obstacle. Its kind (`type:`) is an entry of the kind registry (scenario/obstacle_kind.h);
/// the built-in kinds keep their parameters in the named fields below, a registered kind in
/// `params`.
struct ObstacleSpec {
  std::string id;
  MotionKind motion = MotionKind::Static;
  ShapeSpec shape;  ///< unused by crawlers (their shape is their cells)
  PoseSpec pose;    ///< initial pose (Waypoints: defaults to the first waypoint)
  Vec2 velocity_mps = Vec2::Zero();  ///< Velocity
  double angular_velocity_dps = 0.0; ///< Velocity
  WaypointsSpec waypoints;
  DynamicSpec dynamic;
  CrawlerSpec crawler;
  std::shared_ptr<const KindParams> params;  ///< a registered kind's own parameters
  bool present = true;  ///< present at step 0 (false: appears later by schedule)
  std::vector<ScheduleSpec> schedule;
  SourceLoc loc;
};

/// The default robot.radius_m on a ROS map_server map: nav2's turtlebot robot_radius.
inline constexpr double kRosMapRobotRadiusM = 0.22;

struct RobotSpec {
  Cell start;
  Cell goal;
  /// Speed along the path. <= 0 in the file is an error; default: one cell per step (cell_m/dt_s).
  double speed_mps = 0.0;
  /// The robot's disc (its configuration space on the lattice, lattice/footprint.h); default
  /// kRosMapRobotRadiusM on a ROS map, else 0.3 * cell_m.
  double radius_m = 0.0;
  /// The start and goal as given in map-frame metres (robot.start_m, goal_m); start and goal
  /// hold the cells they fall in.
  std::optional<Vec2> start_m, goal_m;
  /// nav2's inflation_radius: cells whose centre is closer than this to an obstacle cell (and not
  /// closer than radius_m) get nav2's inflation cost, drawn in frames; 0 = no band.
  double inflation_radius_m = 0.0;
  double cost_scaling_factor = 10.0;  ///< nav2's cost_scaling_factor, per metre
  /// Only moving obstacles within this range are perceived; 0 = the whole map is known (paper).
  double sensor_range_m = 0.0;
  SourceLoc loc;
};

/// A registered planner's own section `planner.<name>`, kept as the file wrote it: its JSON text
/// (scalars typed as YAML reads them: quoted ones stay strings) and where it starts, so the
/// planner can report a bad key at file:line:col.
struct PlannerSection {
  std::string json;
  SourceLoc loc;
};

struct PlannerSpec {
  /// A built-in planner's name or a registered one's (planner/factory.h, planner_names()); empty:
  /// the registry's default planner (the loader writes that name in).
  std::string algorithm;
  /// The built-in planners' own sections by section name (`planner.<name>` under `<name>`), read
  /// and checked by the schema each states in its registry entry. The loader fills in every one,
  /// at its defaults where the scenario leaves it out; a spec built in code may lack some (their
  /// planners take the defaults; planner/factory.h's complete_planner_spec() fills them in).
  std::map<std::string, ParamSection> params;
  /// The sections of registered planners, by planner name, kept raw.
  std::map<std::string, PlannerSection> sections;
  SourceLoc loc;
};

enum class FramesMode { None, Events, Every };

struct OutputSpec {
  FramesMode frames = FramesMode::Events;
  int frame_width_px = 800;  ///< frame width; height follows the lattice's aspect ratio
  int pixels_per_cell = 0;   ///< if > 0, overrides frame_width_px
  bool dump_lattice = false;
  bool frame_wall_time = false;  ///< print the planner's wall time in frames (then runs differ)
};

struct ExpectSpec {
  std::optional<std::string> outcome;  ///< reached | timeout | no_path
  std::optional<long> collisions_max;
  std::optional<long> replans_min;
  std::optional<long> replans_max;
  std::optional<double> f_max;
  std::optional<long> steps_max;
  std::optional<long> fallbacks_max;       ///< events whose path came from an exact fallback
  std::optional<long> infeasible_max;      ///< events answered with status infeasible
  std::optional<long> danger_replans_min;  ///< danger-triggered replans (summary danger_signals)
  SourceLoc loc;
  bool any() const {
    return outcome || collisions_max || replans_min || replans_max || f_max || steps_max || fallbacks_max ||
           infeasible_max || danger_replans_min;
  }
};

struct ScenarioSpec {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  int width = 0;          ///< cells; default: the map's width
  int height = 0;         ///< cells; default: the map's height
  double cell_m = 1.0;
  double dt_s = 0.1;
  long max_steps = 1000;
  CostModel cost;
  MapSpec map;
  std::vector<ObstacleSpec> obstacles;
  RobotSpec robot;
  PlannerSpec planner;
  OutputSpec output;
  ExpectSpec expect;

  /// What the loader accepted but a user may want to know (e.g. a ROS YAML key nav2 ignores), one
  /// line each, "file:line:col: ..."; `dmiasim run` prints them.
  std::vector<std::string> warnings;

  std::string source_file;  ///< the scenario file as given
  std::string source_text;  ///< its bytes (for the sha256 in summary.json)
};

}  // namespace dmiasim
