// A*'s turn heuristic min_turns() (planner/astar/min_turns.h) is what its comment claims: the
// exact fewest direction changes to the goal on the empty unbounded lattice, for every offset
// and incoming direction, with and without diagonal moves; checked against a 0-1 BFS over
// (cell, incoming direction) on a lattice wide enough to stand for the unbounded one.
#include "planner/astar/min_turns.h"

#include <gtest/gtest.h>

#include <deque>
#include <limits>
#include <vector>

#include "core/cell.h"

namespace dmiasim {
namespace {

constexpr int kReach = 9;          // offsets -kReach..kReach on each axis
constexpr int kHalf = 3 * kReach;  // the BFS lattice: -kHalf..kHalf (room for any detour)
constexpr int kSide = 2 * kHalf + 1;
constexpr int kUnreached = std::numeric_limits<int>::max();

// Fewest turns from every (cell, incoming direction) to the goal at the origin: a backward 0-1
// BFS would need the reverse graph, so this runs one forward 0-1 BFS per start state instead and
// keeps the table small.
int bfs_turns(int x0, int y0, int d0, bool diagonals) {
  if (x0 == 0 && y0 == 0) return 0;
  const int step = diagonals ? 1 : 2;
  std::vector<int> best(static_cast<std::size_t>(kSide * kSide * 8), kUnreached);
  auto at = [](int x, int y, int d) { return static_cast<std::size_t>(((y + kHalf) * kSide + (x + kHalf)) * 8 + d); };
  struct State {
    int x, y, d, t;
  };
  std::deque<State> q;
  best[at(x0, y0, d0)] = 0;
  q.push_back({x0, y0, d0, 0});
  while (!q.empty()) {
    const State s = q.front();
    q.pop_front();
    if (s.t > best[at(s.x, s.y, s.d)]) continue;
    if (s.x == 0 && s.y == 0) return s.t;  // 0-1 BFS pops in order of t
    for (int d = 0; d < 8; d += step) {
      const int nx = s.x + kDirX[d], ny = s.y + kDirY[d];
      if (nx < -kHalf || ny < -kHalf || nx > kHalf || ny > kHalf) continue;
      const int nt = s.t + (d == s.d ? 0 : 1);
      if (nt >= best[at(nx, ny, d)]) continue;
      best[at(nx, ny, d)] = nt;
      if (d == s.d)
        q.push_front({nx, ny, d, nt});
      else
        q.push_back({nx, ny, d, nt});
    }
  }
  return kUnreached;
}

void check_every_offset(bool diagonals) {
  const int step = diagonals ? 1 : 2;
  int checked = 0, ones = 0, twos = 0;
  for (int d = 0; d < 8; d += step) {
    for (int y = -kReach; y <= kReach; ++y) {
      for (int x = -kReach; x <= kReach; ++x) {
        // The state sits at (x, y); the goal is at the origin, so the offset is (-x, -y).
        const int want = bfs_turns(x, y, d, diagonals);
        const int got = astar_detail::min_turns(-x, -y, d, diagonals);
        ASSERT_EQ(got, want) << "cell (" << x << "," << y << ") entered by direction " << d
                             << (diagonals ? " (8-connected)" : " (4-connected)");
        ++checked;
        ones += want == 1;
        twos += want == 2;
      }
    }
  }
  // Every answer of the rule occurs, so no branch goes untested.
  EXPECT_GT(ones, 0);
  EXPECT_GT(twos, 0);
  EXPECT_EQ(checked, (8 / step) * (2 * kReach + 1) * (2 * kReach + 1));
}

TEST(MinTurns, ExactOnTheEmptyEightConnectedLattice) { check_every_offset(true); }

TEST(MinTurns, ExactOnTheEmptyFourConnectedLattice) { check_every_offset(false); }

TEST(MinTurns, NothingLeftToTurnAtTheGoal) {
  for (int d = 0; d < 8; ++d) {
    EXPECT_EQ(astar_detail::min_turns(0, 0, d, true), 0) << d;
    EXPECT_EQ(astar_detail::min_turns(0, 0, d, false), 0) << d;
  }
}

}  // namespace
}  // namespace dmiasim
