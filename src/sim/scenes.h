// Scenarios built in code, shared by the tests and the benchmarks (Box2D's habit): a benchmark
// scene can also be run, written out and looked at.
#pragma once

#include "scenario/spec.h"

namespace dmiasim {

struct MoversSceneDef {
  int width = 64;   ///< cells
  int height = 64;  ///< cells
  int movers = 10;  ///< boxes going up and down above the robot's row, never touching it
  double robot_speed_mps = 10.0;  ///< one cell per step at dt_s = 0.1
  long max_steps = 1000;
  std::uint64_t seed = 1;
};

/// An empty map; the robot drives along row 1 from x = 1 to x = width - 2; the movers ping-pong
/// vertically between rows 8 and height - 4, so the planner is only called for the initial plan.
ScenarioSpec movers_scene(const MoversSceneDef& def = {});

}  // namespace dmiasim
