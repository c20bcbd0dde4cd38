// compile(spec) -> Model: what was loaded, made ready to simulate, and never changed after.
#pragma once

#include <cstdint>
#include <vector>

#include "scenario/spec.h"

namespace dmiasim {

struct ObstacleModel {
  int spec_index = 0;  ///< into Model::spec.obstacles
  /// The shape as convex counter-clockwise pieces (<= 8 vertices each) in the body frame, metres.
  /// Boxes are one piece; circles have none (see ShapeSpec::radius_m); crawlers have none.
  std::vector<std::vector<Vec2>> pieces_m;
  /// Static, present from the start and never scheduled: burnt into Model::static_blocked.
  bool fixed = false;
};

struct Model {
  ScenarioSpec spec;  ///< with every default resolved (robot speed and radius filled in)
  int width = 0;
  int height = 0;
  double cell_m = 1.0;
  /// Map cells plus the cells of fixed obstacles, row-major from the bottom row.
  std::vector<std::uint8_t> static_blocked;
  std::vector<ObstacleModel> obstacles;  ///< same order as spec.obstacles
  /// The map's unknown cells (ROS maps and images; blocked unless map.unknown is free), same
  /// layout; empty for other maps. Frames draw them apart.
  std::vector<std::uint8_t> unknown;
  /// nav2's inflation cost (0..252, lattice/footprint.h) of each cell from the static cells, for a
  /// band between robot.radius_m and robot.inflation_radius_m; empty without a band.
  std::vector<std::uint8_t> inflation;
};

/// Resolves defaults, decomposes polygons, burns fixed obstacles into the static map and checks
/// what only the compiled model can tell (start or goal blocked, or closer to a static cell than
/// the robot's radius). Throws InputError.
Model compile(ScenarioSpec spec);

}  // namespace dmiasim
