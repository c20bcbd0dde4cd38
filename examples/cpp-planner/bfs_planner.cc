#include "bfs_planner.h"

#include <algorithm>
#include <deque>
#include <vector>

#include "cost/cost.h"
#include "lattice/lattice.h"

using dmiasim::Cell;
using dmiasim::PlanResult;
using dmiasim::PlanStatus;

PlanResult BfsPlanner::solve(const dmiasim::PlanRequest& request) {
  const dmiasim::Lattice& lat = *request.lattice;
  const dmiasim::CostModel& cost = *request.cost;
  PlanResult result;
  if (!lat.inside(request.start)) return result.status = PlanStatus::InvalidStart, result;
  if (!lat.free(request.goal)) return result.status = PlanStatus::InvalidGoal, result;

  const int moves = cost.connectivity == dmiasim::Connectivity::Eight ? 8 : 4;
  const int step = moves == 8 ? 1 : 2;  // orthogonal directions are the even indices
  std::vector<int> parent(static_cast<std::size_t>(lat.size()), -1);
  std::deque<Cell> open{request.start};
  parent[static_cast<std::size_t>(lat.index(request.start))] = lat.index(request.start);
  bool found = request.start == request.goal;
  const dmiasim::Stopwatch clock;
  while (!open.empty() && !found) {
    // The same termination every planner honours: iterations, wall time, SIGINT/SIGTERM.
    if (result.iterations >= request.termination.max_iterations ||
        (result.iterations % 1024 == 0 &&
         (clock.elapsed_ms() > request.termination.budget_ms || request.termination.interrupted()))) {
      result.status = PlanStatus::Timeout;
      return result;
    }
    const Cell c = open.front();
    open.pop_front();
    ++result.iterations;
    for (int d = 0; d < 8; d += step) {
      const Cell n{c.x + dmiasim::kDirX[d], c.y + dmiasim::kDirY[d]};
      if (!dmiasim::move_allowed(cost, lat, c, n)) continue;  // adjacency, free, no corner cut
      int& p = parent[static_cast<std::size_t>(lat.index(n))];
      if (p >= 0) continue;
      p = lat.index(c);
      if (n == request.goal) found = true;
      open.push_back(n);
    }
  }
  if (!found) return result;  // NoPath
  for (int i = lat.index(request.goal);; i = parent[static_cast<std::size_t>(i)]) {
    result.path.push_back(lat.cell(i));
    if (i == lat.index(request.start)) break;
  }
  std::reverse(result.path.begin(), result.path.end());
  result.status = PlanStatus::Approximate;
  result.cost = dmiasim::evaluate(cost, lat, result.path);  // F, from the shared cost model
  return result;
}
