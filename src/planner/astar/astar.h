// The exact planner: A* over states (cell, incoming direction) with an admissible heuristic,
// giving the path of minimum F (cost/cost.h) or NoPath. The reference for every other planner.
#pragma once

#include "planner/planner.h"

namespace dmiasim {

class AStarPlanner final : public Planner {
 public:
  std::string_view name() const override { return "astar"; }
  /// Ignores request.memory and request.danger. Honours request.termination (iterations =
  /// node expansions; a budget hit before the goal gives Timeout).
  PlanResult solve(const PlanRequest& request) override;

 private:
  // Scratch buffers reused across calls (sized to the lattice on demand).
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

/// Convenience: the optimum of F from start to goal on `lat` (status Exact or NoPath).
PlanResult plan_exact(const Lattice& lat, const CostModel& cost, Cell start, Cell goal);

}  // namespace dmiasim
