// F(P), the path cost of paper eq. 2-3, and the rules every path must obey. The single place where
// cost is computed: every planner and every report calls these functions.
//
// F = w_distance * distance + w_turn * turns + w_clearance * clearance, where
//   distance  (A): the sum of move lengths (metric `unit`: every move 1, as in the paper;
//                  `octile`: diagonal moves sqrt 2);
//   turns     (C, smoothness): direction changes between consecutive moves;
//   clearance (B): entered cells (every cell but the first) 8-adjacent to an occupied cell.
//                  Outside the lattice is not an obstacle. With nav2's inflation band on the
//                  lattice (robot.inflation_radius_m), every other entered cell adds its band
//                  cost / 252 (nav2's 0..252 scale, so a fraction below 1): B is then the count
//                  of cells next to an obstacle plus the band's share, clearance_of() per cell.
#pragma once

#include <span>
#include <string_view>

#include "core/cell.h"

namespace dmiasim {

class Lattice;

enum class Metric { Unit, Octile };

struct CostWeights {
  double distance = 1.0;   ///< per unit of move length
  double turn = 1.0;       ///< per direction change
  double clearance = 1.0;  ///< per entered cell next to an obstacle
};

struct CostModel {
  Connectivity connectivity = Connectivity::Eight;
  Metric metric = Metric::Unit;
  CostWeights weights;
};

struct CostBreakdown {
  double distance = 0.0;
  int turns = 0;
  int clearance = 0;   ///< entered cells next to an occupied cell
  double total = 0.0;  ///< F
  // After total, so that {distance, turns, clearance, total} still fills the first four.
  double band = 0.0;   ///< the inflation band's share of B (the other cells' cost / 252)
  bool banded = false; ///< the lattice has a band (so `band` is reported)
};

/// The top of nav2's inflation scale: a band cost of kBandCostFull would weigh one clearance unit.
inline constexpr double kBandCostFull = 252.0;

/// Length of the move in direction index d (see kDirX/kDirY).
double move_length(const CostModel& m, int dir);

/// The cost of stepping into cell `to` by direction `dir`, coming in with direction `prev_dir`
/// (kNoDir for the first move): the edge cost A* and friends search over.
double step_cost(const CostModel& m, const Lattice& lat, int prev_dir, int dir, Cell to);

/// 1 if `c` is 8-adjacent to an occupied cell (the clearance term B), else 0.
int near_obstacle(const Lattice& lat, Cell c);

/// The clearance term B of entering `c`: 1 next to an occupied cell, else the lattice's
/// inflation band cost / kBandCostFull (0 without a band or outside the lattice).
double clearance_of(const Lattice& lat, Cell c);

/// F(P) and its breakdown on `lat`. The path need not be valid (planners score infeasible
/// antibodies too); non-adjacent steps are charged their Euclidean length and count as turns.
CostBreakdown evaluate(const CostModel& m, const Lattice& lat, std::span<const Cell> path);

enum class PathCheck {
  Ok,
  Empty,
  OutOfBounds,
  NotContiguous,  ///< a step that is not a move allowed by the connectivity
  Repeat,         ///< a cell visited twice
  Occupied,       ///< an occupied cell other than the first
  CornerCut,      ///< a diagonal move with an orthogonal neighbour occupied
};
std::string_view to_string(PathCheck c);

/// Whether `path` is a valid path on `lat` (the first cell may be occupied: it is the robot's).
PathCheck check_path(const CostModel& m, const Lattice& lat, std::span<const Cell> path);

/// Whether the single move a->b is allowed (adjacency per connectivity, b free, no corner cut).
bool move_allowed(const CostModel& m, const Lattice& lat, Cell a, Cell b);

/// The same rule over any grid: `is_free(c)` says whether cell c is inside and free (the
/// simulation's reachability test runs it over its own byte grid, without a Lattice).
template <class IsFree>
bool move_allowed_on(const CostModel& m, const IsFree& is_free, Cell a, Cell b) {
  const int d = direction_of(a, b);
  if (d < 0) return false;
  if ((d & 1) && m.connectivity == Connectivity::Four) return false;
  if (!is_free(b)) return false;
  if (d & 1) {  // no corner cutting: both orthogonal neighbours free
    if (!is_free(Cell{b.x, a.y}) || !is_free(Cell{a.x, b.y})) return false;
  }
  return true;
}

/// Admissible lower bound of F from a to b on an empty lattice (distance part only). Inline:
/// the incremental planners call it for every key they compute.
inline double heuristic(const CostModel& m, Cell a, Cell b) {
  const int dx = a.x > b.x ? a.x - b.x : b.x - a.x;
  const int dy = a.y > b.y ? a.y - b.y : b.y - a.y;
  double h;
  if (m.connectivity == Connectivity::Four) {
    h = dx + dy;
  } else if (m.metric == Metric::Unit) {
    h = dx > dy ? dx : dy;
  } else {
    h = (dx > dy ? dx : dy) + (1.4142135623730951 - 1.0) * (dx < dy ? dx : dy);  // sqrt 2 - 1
  }
  return m.weights.distance * h;
}

std::string_view to_string(Metric m);

}  // namespace dmiasim
