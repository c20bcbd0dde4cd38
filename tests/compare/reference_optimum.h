// An independent F* for the compare tests: plain Dijkstra over (cell, incoming direction) states,
// written from the cost definition (paper eq. 2-3, the README's cost model) and sharing no code
// with src/planner/astar or src/cost beyond reading the lattice's occupancy and the weights. Slow
// (a binary heap over 9 states per cell) and simple on purpose.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <tuple>
#include <vector>

#include "cost/cost.h"
#include "lattice/lattice.h"

namespace dmiasim::testing_reference {

/// The least F(P) over the paths from `start` to `goal` on `lat` under `m`, or none when the goal
/// cannot be reached. A path enters only free cells inside the lattice (the start cell may be
/// occupied: it is the robot's), moves to one of the 8 (or 4) neighbours, never cuts a corner (a
/// diagonal needs both cells beside it free), and pays per move: distance weight x length (1, or
/// sqrt 2 for a diagonal under the octile metric), the turn weight when the direction differs from
/// the previous move's, the clearance weight when the entered cell has an occupied neighbour.
inline std::optional<double> optimum(const Lattice& lat, const CostModel& m, Cell start, Cell goal) {
  // Directions written out here, counter-clockwise from +x (diagonals at odd positions).
  static constexpr int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static constexpr int dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const int w = lat.width(), h = lat.height();
  auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  auto blocked = [&](int x, int y) { return inside(x, y) && lat.occupied(Cell{x, y}); };
  auto free = [&](int x, int y) { return inside(x, y) && !lat.occupied(Cell{x, y}); };
  if (!inside(start.x, start.y) || !free(goal.x, goal.y)) return std::nullopt;
  if (start == goal) return 0.0;
  auto near = [&](int x, int y) {
    for (int ox = -1; ox <= 1; ++ox) {
      for (int oy = -1; oy <= 1; ++oy) {
        if ((ox != 0 || oy != 0) && blocked(x + ox, y + oy)) return true;
      }
    }
    return false;
  };
  const bool eight = m.connectivity == Connectivity::Eight;
  constexpr int kNone = 8;  // the start state: no incoming direction
  const auto state = [&](int x, int y, int dir) { return (static_cast<std::size_t>(y) * w + x) * 9 + dir; };
  std::vector<double> dist(static_cast<std::size_t>(w) * h * 9, std::numeric_limits<double>::infinity());
  using Item = std::tuple<double, int, int, int>;  // (cost so far, x, y, incoming direction)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[state(start.x, start.y, kNone)] = 0.0;
  open.emplace(0.0, start.x, start.y, kNone);
  while (!open.empty()) {
    const auto [d, x, y, in] = open.top();
    open.pop();
    if (d > dist[state(x, y, in)]) continue;
    if (x == goal.x && y == goal.y) return d;  // the first goal state popped is the cheapest
    for (int dir = 0; dir < 8; ++dir) {
      const bool diagonal = dir % 2 == 1;
      if (diagonal && !eight) continue;
      const int nx = x + dx[dir], ny = y + dy[dir];
      if (!free(nx, ny)) continue;
      if (diagonal && (!free(nx, y) || !free(x, ny))) continue;
      double step = m.weights.distance * (diagonal && m.metric == Metric::Octile ? std::sqrt(2.0) : 1.0);
      if (in != kNone && in != dir) step += m.weights.turn;
      if (near(nx, ny)) step += m.weights.clearance;
      const double nd = d + step;
      if (nd < dist[state(nx, ny, dir)]) {
        dist[state(nx, ny, dir)] = nd;
        open.emplace(nd, nx, ny, dir);
      }
    }
  }
  return std::nullopt;
}

}  // namespace dmiasim::testing_reference
