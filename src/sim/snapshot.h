// A plain-data picture of the simulation at one moment: what the renderer and the event log
// read. It holds no Box2D and no planner internals.
#pragma once

#include <string>
#include <vector>

#include "core/cell.h"
#include "cost/cost.h"
#include "physics/world.h"
#include "planner/planner.h"
#include "scenario/spec.h"

namespace dmiasim {

class Lattice;

struct BodySnapshot {
  std::string id;
  MotionKind motion = MotionKind::Static;
  bool fixed = false;  ///< burnt into the static map
  bool present = true;
  bool seen = true;    ///< some cell of it is within robot.sensor_range_m (always, without a range)
  BodyOutline outline;
};

struct Snapshot {
  const Lattice* lattice = nullptr;  ///< occupancy now (static + moving)
  /// What the robot knows (robot.sensor_range_m > 0), else null: occupied cells of `lattice`
  /// missing here are obstacles the robot cannot see.
  const Lattice* perceived = nullptr;
  double sensor_range_m = 0.0;  ///< 0: the robot sees everything
  long step = 0;
  double time_s = 0.0;
  bool is_event = false;  ///< a planning event happened at this step
  int event_index = -1;   ///< its index in events.jsonl
  int change_counter = 0; ///< paper's c: danger signals so far (+1 for the initial plan)
  long danger_signals = 0;
  std::vector<BodySnapshot> bodies;
  Vec2 robot_m = Vec2::Zero();
  double robot_radius_m = 0.3;
  std::vector<Vec2> trail_m;  ///< robot positions so far
  Cell start, goal;
  /// The latest planning event's picture, kept on step frames until the next event so that a
  /// video shows every danger signal: the memory cell before it, its danger points and radius.
  Path old_path;  ///< the memory cell before the latest event (empty if none)
  Path path;      ///< the current memory cell
  /// The last event's infeasible best antibody, kept as the next event's memory cell and never
  /// driven (empty unless the robot holds on an infeasible answer): drawn apart from `path`.
  Path held;
  DangerInfo danger;
  long event_step = -1;     ///< step of the latest event (-1: none yet)
  long event_age_steps = 0; ///< steps since it (0 on its own frame): step frames fade it out
  bool has_path = false;    ///< the latest plan found a path; false draws "no path", not F = 0
  std::string plan_status;  ///< the latest plan's status ("exact", "infeasible", "no_path", ...)
  CostBreakdown cost;   ///< of the latest plan (the memory cell it returned), not of what was driven
  CostBreakdown executed;  ///< of the cells the robot has entered so far (summary.json's executed at the end)
  CostWeights weights;  ///< F = w_d*distance + w_t*turns + w_c*clearance
  std::string planner;
  int generations = 0;
  int radius_used = 0;  ///< clonal planners: the danger radius (dmia) or mutation reach (ais) used
  /// The robot holds still: it did not move during the last step (next cell occupied, or no path).
  bool waiting = false;
  long wait_steps = 0;  ///< consecutive steps it has held still
  double replan_ms = 0.0;
  bool show_wall_time = false;  ///< output.frame_wall_time: print replan_ms (differs between runs)
};

}  // namespace dmiasim
