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
  /// node expansions, counting the backward pass over cells that runs first when turns are
  /// weighted; a budget hit before the goal gives Timeout, checked every 1024 expansions).
  PlanResult solve(const PlanRequest& request) override;

  /// A queue entry and a search record (public only so that astar.cc's helpers can name them).
  struct Entry {
    double f, g;
    std::uint32_t state;
  };
  struct Node {
    double g;             ///< cost so far (in quanta when the bucket queue runs)
    std::uint32_t stamp;  ///< g and parent are valid for this solve when == epoch_
    std::uint8_t parent;  ///< bits 0-3 the move's direction, bits 4-7 the parent's slot
  };

 private:
  // Scratch buffers reused across calls (sized to the lattice on demand). States are
  // padded cell * slots + slot, slot = incoming direction (slots = 9), or 0 when turns are free.
  std::vector<Node> nodes_;  ///< one record per state: one cache line per lookup
  std::uint32_t epoch_ = 0;
  std::vector<std::uint8_t> grid_;           ///< padded lattice: blocked / near-obstacle bits
  std::vector<std::uint8_t> row_near_;       ///< scratch for the near-obstacle dilation
  std::vector<double> hcell_;                ///< per padded cell: turn-free cost to the goal
  /// The queue's ring: Dial's buckets on integral f (integral weights), else bands of f.
  std::vector<std::vector<Entry>> buckets_;
};

/// Convenience: the optimum of F from start to goal on `lat` (status Exact or NoPath).
PlanResult plan_exact(const Lattice& lat, const CostModel& cost, Cell start, Cell goal);

}  // namespace dmiasim
