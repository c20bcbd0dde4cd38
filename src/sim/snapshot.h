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
  BodyOutline outline;
};

struct Snapshot {
  const Lattice* lattice = nullptr;  ///< occupancy now (static + moving)
  long step = 0;
  double time_s = 0.0;
  bool is_event = false;  ///< a planning event happened at this step
  int event_index = -1;   ///< its index in events.jsonl
  int change_counter = 0; ///< paper's c: danger signals so far (+1 for the initial plan)
  std::vector<BodySnapshot> bodies;
  Vec2 robot_m = Vec2::Zero();
  double robot_radius_m = 0.3;
  std::vector<Vec2> trail_m;  ///< robot positions so far
  Cell start, goal;
  Path old_path;  ///< the memory cell before this event (empty if none)
  Path path;      ///< the current memory cell
  DangerInfo danger;
  CostBreakdown cost;   ///< of `path`
  std::string planner;
  int generations = 0;
  double replan_ms = 0.0;
};

}  // namespace dmiasim
