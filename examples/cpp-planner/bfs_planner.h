// An example planner: breadth-first search over the lattice's allowed moves (the fewest moves,
// ignoring turns and clearance). Not F-optimal, so it reports its paths as approximate; compare
// shows how far from F* that leaves it.
#pragma once

#include "planner/planner.h"

class BfsPlanner final : public dmiasim::Planner {
 public:
  std::string_view name() const override { return "bfs"; }
  dmiasim::PlanResult solve(const dmiasim::PlanRequest& request) override;
};
