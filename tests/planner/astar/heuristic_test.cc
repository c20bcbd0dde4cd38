// The claims astar.cc makes about its heuristic, checked through the planner's answers: the turn
// term (the fewest direction changes to the goal on an empty unbounded lattice) is exact there and
// never above the true number of turns on a real lattice, so with the turn weight dominating F the
// planner's F is the fewest turns a breadth-first search over (cell, incoming direction) finds;
// and an admissible, consistent heuristic gives the optimum on every lattice (the reference is an
// independent Dijkstra). The turn term runs only when the weights are not integral (octile
// diagonals, or fractional weights): all of these use such weights.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "../../compare/reference_optimum.h"
#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"

namespace dmiasim {
namespace {

// The fewest turns of any path start -> goal (no corner cutting), by a 0-1 breadth-first search
// over (cell, incoming direction): a move in the same direction costs 0, any other move 1, the
// first move 0. -1 when the goal cannot be reached.
int fewest_turns(const Lattice& lat, Cell start, Cell goal, bool eight) {
  static constexpr int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static constexpr int dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  if (start == goal) return 0;
  const int w = lat.width(), h = lat.height();
  auto free = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && !lat.occupied(Cell{x, y}); };
  const auto id = [&](int x, int y, int d) { return (static_cast<std::size_t>(y) * w + x) * 9 + d; };
  std::vector<int> dist(static_cast<std::size_t>(w) * h * 9, std::numeric_limits<int>::max());
  std::deque<std::array<int, 3>> open;
  dist[id(start.x, start.y, 8)] = 0;
  open.push_back({start.x, start.y, 8});
  while (!open.empty()) {
    const auto [x, y, in] = open.front();
    open.pop_front();
    const int d0 = dist[id(x, y, in)];
    if (x == goal.x && y == goal.y) return d0;
    for (int d = 0; d < 8; ++d) {
      if (d % 2 == 1 && !eight) continue;
      const int nx = x + dx[d], ny = y + dy[d];
      if (!free(nx, ny) || (d % 2 == 1 && (!free(nx, y) || !free(x, ny)))) continue;
      const int turn = (in != 8 && in != d) ? 1 : 0;
      if (d0 + turn < dist[id(nx, ny, d)]) {
        dist[id(nx, ny, d)] = d0 + turn;
        if (turn == 0) {
          open.push_front({nx, ny, d});
        } else {
          open.push_back({nx, ny, d});
        }
      }
    }
  }
  return -1;
}

PlanResult solve(const Lattice& lat, const CostModel& m, Cell s, Cell g) {
  AStarPlanner planner;
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = s;
  req.goal = g;
  return planner.solve(req);
}

// F = 1000 x turns + 0.001 x length: the fewest turns decide, the length only breaks ties.
CostModel turn_dominated(Connectivity conn) {
  CostModel m;
  m.connectivity = conn;
  m.metric = Metric::Octile;
  m.weights.distance = 0.001;
  m.weights.turn = 1000.0;
  m.weights.clearance = 0.0;
  return m;
}

TEST(AStarHeuristic, TurnDominatedFIsTheFewestTurnsOfABreadthFirstSearch) {
  // Walls with gaps make paths wind: many states head away from the goal on the way.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Lattice lat(14, 14, 1.0);
    Rng rng(seed, "test.turns");
    for (int y = 0; y < 14; ++y) {
      for (int x = 0; x < 14; ++x) {
        if (rng.bernoulli(0.22)) lat.set_static({x, y}, true);
      }
    }
    const Cell s{0, 0}, g{13, 13};
    lat.set_static(s, false);
    lat.set_static(g, false);
    for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
      const CostModel m = turn_dominated(conn);
      const int want = fewest_turns(lat, s, g, conn == Connectivity::Eight);
      const PlanResult r = solve(lat, m, s, g);
      if (want < 0) {
        EXPECT_EQ(r.status, PlanStatus::NoPath) << "seed " << seed;
        continue;
      }
      ASSERT_TRUE(has_path(r.status)) << "seed " << seed;
      EXPECT_EQ(r.cost.turns, want) << "seed " << seed << (conn == Connectivity::Four ? " 4" : " 8");
      const auto ref = testing_reference::optimum(lat, m, s, g);
      ASSERT_TRUE(ref.has_value());
      EXPECT_NEAR(r.cost.total, *ref, 1e-9 * *ref) << "seed " << seed;
    }
  }
}

// On the empty lattice every goal from the centre: the fewest turns are 0 on the eight rays and
// 1 everywhere else (two straight runs), and the planner finds exactly that.
TEST(AStarHeuristic, OnAnEmptyLatticeTheFewestTurnsAreZeroOnARayAndOneElsewhere) {
  const Lattice lat(15, 15, 1.0);
  const Cell s{7, 7};
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    const bool eight = conn == Connectivity::Eight;
    const CostModel m = turn_dominated(conn);
    for (int y = 0; y < 15; ++y) {
      for (int x = 0; x < 15; ++x) {
        const Cell g{x, y};
        if (g == s) continue;
        const int ox = x - s.x, oy = y - s.y;
        const bool on_ray = ox == 0 || oy == 0 || (eight && std::abs(ox) == std::abs(oy));
        const int want = on_ray ? 0 : 1;
        ASSERT_EQ(fewest_turns(lat, s, g, eight), want);
        const PlanResult r = solve(lat, m, s, g);
        ASSERT_TRUE(has_path(r.status));
        EXPECT_EQ(r.cost.turns, want) << "goal (" << x << ", " << y << ")" << (eight ? " 8" : " 4");
      }
    }
  }
}

// Admissible and consistent: the optimum under fractional weights on cluttered lattices, from
// several starts, with the start's first move free and turns charged at every change.
TEST(AStarHeuristic, FractionalWeightsGiveTheOptimumFromEveryStart) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Lattice lat(12, 10, 1.0);
    Rng rng(seed, "test.admissible");
    for (int y = 0; y < 10; ++y) {
      for (int x = 0; x < 12; ++x) {
        if (rng.bernoulli(0.25)) lat.set_static({x, y}, true);
      }
    }
    const Cell g{11, 9};
    lat.set_static(g, false);
    CostModel m;
    m.metric = Metric::Octile;
    m.weights.distance = 1.0;
    m.weights.turn = 2.7;
    m.weights.clearance = 0.35;
    for (int sx = 0; sx < 12; sx += 3) {
      for (int sy = 0; sy < 10; sy += 3) {
        const Cell s{sx, sy};
        const auto ref = testing_reference::optimum(lat, m, s, g);
        const PlanResult r = solve(lat, m, s, g);
        if (!ref) {
          EXPECT_FALSE(has_path(r.status));
          continue;
        }
        ASSERT_TRUE(has_path(r.status)) << "seed " << seed;
        EXPECT_NEAR(r.cost.total, *ref, 1e-9 * std::max(1.0, *ref)) << "seed " << seed << " start " << sx << "," << sy;
      }
    }
  }
}

}  // namespace
}  // namespace dmiasim
