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
  static AStarPlanner planner;  // reused, as the simulation reuses its planner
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

// Admissible and consistent: the optimum under fractional weights on many small cluttered
// lattices, between random cells, where paths wind and states often head away from the goal (the
// states whose turn term is easiest to get wrong).
TEST(AStarHeuristic, FractionalWeightsGiveTheOptimumBetweenRandomCells) {
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed, "test.admissible");
    const int w = 6 + static_cast<int>(rng.uniform_int(0, 6)), h = 6 + static_cast<int>(rng.uniform_int(0, 6));
    Lattice lat(w, h, 1.0);
    const double fraction = 0.15 + 0.2 * rng.uniform();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (rng.bernoulli(fraction)) lat.set_static({x, y}, true);
      }
    }
    const Cell s{static_cast<int>(rng.uniform_int(0, w - 1)), static_cast<int>(rng.uniform_int(0, h - 1))};
    const Cell g{static_cast<int>(rng.uniform_int(0, w - 1)), static_cast<int>(rng.uniform_int(0, h - 1))};
    lat.set_static(g, false);
    CostModel m;
    m.connectivity = seed % 3 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = seed % 5 < 2 ? Metric::Unit : Metric::Octile;  // fractional weights keep the turn term on
    m.weights.distance = seed % 2 == 0 ? 0.001 : 1.0;
    m.weights.turn = seed % 2 == 0 ? 1000.0 : 1.0 + 4.0 * rng.uniform();
    m.weights.clearance = seed % 4 == 1 ? 0.35 : 0.0;
    const auto ref = testing_reference::optimum(lat, m, s, g);
    const PlanResult r = solve(lat, m, s, g);
    if (!ref) {
      EXPECT_FALSE(has_path(r.status)) << "seed " << seed;
      continue;
    }
    ASSERT_TRUE(has_path(r.status)) << "seed " << seed;
    ++solved;
    EXPECT_NEAR(r.cost.total, *ref, 1e-9 * std::max(1.0, *ref)) << "seed " << seed;
  }
  EXPECT_GT(solved, 250);
}

}  // namespace
}  // namespace dmiasim
