// The exact planner: A* over states (cell, incoming direction) with an admissible heuristic,
// giving the path of minimum F (cost/cost.h) or NoPath. The reference for every other planner.
#pragma once

#include <cstdint>
#include <vector>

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
  // States are padded cell * slots + incoming direction (slots = 9, or 1 when turns are free).
  std::vector<double> g_;
  std::vector<std::int64_t> parent_;  ///< previous state, -1 at the start
  std::vector<std::uint32_t> stamp_;  ///< g_/parent_ are valid for this solve when == epoch_
  std::uint32_t epoch_ = 0;
  std::vector<std::uint8_t> grid_;      ///< padded lattice: blocked / near-obstacle bits
  std::vector<std::uint8_t> row_near_;  ///< scratch for the near-obstacle dilation
  struct Entry {
    double f, g;
    std::uint32_t state;
  };
  std::vector<Entry> heap_;
};

/// Convenience: the optimum of F from start to goal on `lat` (status Exact or NoPath).
PlanResult plan_exact(const Lattice& lat, const CostModel& cost, Cell start, Cell goal);

}  // namespace dmiasim
