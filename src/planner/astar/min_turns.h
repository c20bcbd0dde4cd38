// The turn term of A*'s heuristic when turns are weighted (astar.cc): a lower bound on the
// direction changes left, exact on the empty unbounded lattice.
#pragma once

namespace dmiasim::astar_detail {

/// The fewest direction changes of any path from a state at offset (dx, dy) from the goal cell
/// (goal minus cell) whose incoming direction is d (kDirX/kDirY order), on an empty unbounded
/// lattice with or without diagonal moves: 0 at the goal or with the goal on the ray ahead, 1 if
/// some point of that ray (the cell itself included) sees the goal along one move direction,
/// else 2 (two straight runs reach any offset, the first of them a turn unless it is the ray).
/// Exact there, so it satisfies T(s) <= turns(s -> s') + T(s') on every edge of every real
/// lattice (a subgraph): the Bellman inequality that makes the turn term of the heuristic
/// consistent. tests/planner/astar/min_turns_test.cc checks it against a 0-1 BFS.
inline int min_turns(int dx, int dy, int d, bool diagonals) {
  if (dx == 0 && dy == 0) return 0;  // at the goal: no move is left to turn
  // Rotate by -90 degrees d / 2 times: d becomes 0 (+x) or 1 (+x+y).
  for (int r = d >> 1; r > 0; --r) {
    const int t = dx;
    dx = dy;
    dy = -t;
  }
  if ((d & 1) == 0) {
    if (dy == 0) return dx > 0 ? 0 : 1;  // ahead, or behind (one reversal)
    // From (k, 0), k >= 0: straight up/down needs dx >= 0; diagonally needs dx + |dy| >= 0.
    return (diagonals ? dx + (dy > 0 ? dy : -dy) : dx) >= 0 ? 1 : 2;
  }
  if (dx == dy) return dx > 0 ? 0 : 1;  // ahead, or behind
  // From (k, k), k >= 0: along x needs dy >= 0, along y dx >= 0, the other diagonal
  // dx + dy >= 0 and even (implied by one of the first two when it is >= 0).
  return (dx >= 0 || dy >= 0) ? 1 : 2;
}

}  // namespace dmiasim::astar_detail
