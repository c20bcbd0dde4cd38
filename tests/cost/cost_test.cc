#include "cost/cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lattice/lattice.h"

namespace dmiasim {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// 5 x 4 cells, one obstacle at (2,2):
//   y=3  . . . . .
//   y=2  . . # . .
//   y=1  . . . . .
//   y=0  . . . . .
Lattice small() {
  Lattice lat(5, 4, 1.0);
  lat.set_static({2, 2}, true);
  return lat;
}

CostModel model(Metric metric, Connectivity conn, CostWeights w = {}) {
  CostModel m;
  m.metric = metric;
  m.connectivity = conn;
  m.weights = w;
  return m;
}

// (0,0) -> (1,1) diagonal, then right twice, then down: 4 moves, 2 turns; (1,1), (2,1), (3,1)
// touch the obstacle, (3,0) does not.
const Path kPath = {{0, 0}, {1, 1}, {2, 1}, {3, 1}, {3, 0}};

TEST(Cost, EvaluateUnitMetric) {
  const Lattice lat = small();
  const CostBreakdown b = evaluate(model(Metric::Unit, Connectivity::Eight), lat, kPath);
  EXPECT_DOUBLE_EQ(b.distance, 4.0);
  EXPECT_EQ(b.turns, 2);
  EXPECT_EQ(b.clearance, 3);
  EXPECT_DOUBLE_EQ(b.total, 9.0);
  const CostBreakdown w = evaluate(model(Metric::Unit, Connectivity::Eight, {2.0, 0.5, 3.0}), lat, kPath);
  EXPECT_DOUBLE_EQ(w.total, 2.0 * 4 + 0.5 * 2 + 3.0 * 3);
}

TEST(Cost, EvaluateOctileMetric) {
  const Lattice lat = small();
  const CostBreakdown b = evaluate(model(Metric::Octile, Connectivity::Eight), lat, kPath);
  EXPECT_DOUBLE_EQ(b.distance, 3.0 + kSqrt2);
  EXPECT_EQ(b.turns, 2);
  EXPECT_EQ(b.clearance, 3);
  EXPECT_DOUBLE_EQ(b.total, 8.0 + kSqrt2);
}

TEST(Cost, EvaluateEdgeCases) {
  const Lattice lat = small();
  const CostModel m = model(Metric::Unit, Connectivity::Eight);
  EXPECT_EQ(evaluate(m, lat, Path{}).total, 0.0);
  // One cell next to the obstacle: the first cell is never charged clearance.
  const CostBreakdown one = evaluate(m, lat, Path{{1, 2}});
  EXPECT_EQ(one.clearance, 0);
  EXPECT_EQ(one.total, 0.0);
  // A U-turn is one turn; the corner (0,0) of the lattice is not next to an obstacle.
  const CostBreakdown u = evaluate(m, lat, Path{{1, 0}, {0, 0}, {1, 0}});
  EXPECT_EQ(u.turns, 1);
  EXPECT_EQ(u.clearance, 0);
  EXPECT_DOUBLE_EQ(u.total, 3.0);
  // A jump (not a move) is charged its Euclidean length and counts as a turn, and so does the
  // move after it.
  const CostBreakdown j = evaluate(m, lat, Path{{0, 0}, {1, 0}, {4, 0}, {4, 1}});
  EXPECT_DOUBLE_EQ(j.distance, 1.0 + 3.0 + 1.0);
  EXPECT_EQ(j.turns, 2);
  const CostBreakdown j0 = evaluate(m, lat, Path{{0, 0}, {3, 4}, {4, 4}});
  EXPECT_DOUBLE_EQ(j0.distance, 5.0 + 1.0);
  EXPECT_EQ(j0.turns, 1);  // the first step has nothing to turn from; the move after the jump does
}

TEST(Cost, ClearanceCountsEnteredCellsOnly) {
  Lattice lat(3, 3, 1.0);
  lat.set_static({0, 0}, true);
  const CostModel m = model(Metric::Unit, Connectivity::Eight);
  // (1,0), (0,1) and (1,1) touch (0,0); (1,2), (2,1) and (2,2) do not.
  EXPECT_EQ(near_obstacle(lat, {1, 1}), 1);
  EXPECT_EQ(near_obstacle(lat, {2, 2}), 0);
  EXPECT_EQ(near_obstacle(lat, {0, 0}), 0);  // itself, with no occupied neighbour
  EXPECT_EQ(near_obstacle(Lattice(2, 2, 1.0), {0, 0}), 0);  // outside is not an obstacle
  EXPECT_EQ(evaluate(m, lat, Path{{1, 1}, {2, 2}}).clearance, 0);
  EXPECT_EQ(evaluate(m, lat, Path{{2, 2}, {1, 1}}).clearance, 1);
  EXPECT_EQ(evaluate(m, lat, Path{{1, 0}, {1, 1}, {1, 2}, {2, 2}}).clearance, 1);
  EXPECT_EQ(evaluate(m, lat, Path{{2, 2}, {1, 1}, {0, 1}, {1, 0}}).clearance, 3);
  // A moving body counts the same as a static cell.
  Lattice dyn(3, 3, 1.0);
  dyn.add_dynamic(dyn.index({2, 2}));
  EXPECT_EQ(near_obstacle(dyn, {1, 1}), 1);
}

// Each of the 8 neighbours alone makes a cell "near an obstacle" (eq. 3), written out here rather
// than looped over kDirX/kDirY so that a direction the code skips cannot be skipped here too.
TEST(Cost, NearObstacleSeesEachOfTheEightNeighboursAlone) {
  const Cell centre{2, 2};
  const Cell neighbours[8] = {{3, 2}, {3, 3}, {2, 3}, {1, 3}, {1, 2}, {1, 1}, {2, 1}, {3, 1}};
  const CostModel m = model(Metric::Unit, Connectivity::Eight, {1.0, 1.0, 5.0});
  for (const Cell n : neighbours) {
    Lattice lat(5, 5, 1.0);
    lat.set_static(n, true);
    EXPECT_EQ(near_obstacle(lat, centre), 1) << "obstacle at (" << n.x << "," << n.y << ")";
    // The same through evaluate() and step_cost(): entering the centre from (0,2)'s side costs
    // the clearance weight.
    const Cell from = n.x == 1 && n.y == 2 ? Cell{3, 2} : Cell{1, 2};
    if (lat.free(from)) {
      EXPECT_EQ(evaluate(m, lat, Path{from, centre}).clearance, 1) << "obstacle at (" << n.x << "," << n.y << ")";
      EXPECT_DOUBLE_EQ(step_cost(m, lat, kNoDir, direction_of(from, centre), centre), 1.0 + 5.0);
    }
    // A cell two away from the obstacle in that direction is not near it.
    const Cell far{centre.x - 2 * (n.x - centre.x), centre.y - 2 * (n.y - centre.y)};
    EXPECT_EQ(near_obstacle(lat, far), 0) << "(" << far.x << "," << far.y << ")";
  }
}

TEST(Cost, StepCostMatchesEvaluate) {
  const Lattice lat = small();
  for (Metric metric : {Metric::Unit, Metric::Octile}) {
    const CostModel m = model(metric, Connectivity::Eight, {1.5, 0.7, 2.0});
    double sum = 0.0;
    int prev = kNoDir;
    for (std::size_t i = 1; i < kPath.size(); ++i) {
      const int d = direction_of(kPath[i - 1], kPath[i]);
      sum += step_cost(m, lat, prev, d, kPath[i]);
      prev = d;
    }
    EXPECT_NEAR(sum, evaluate(m, lat, kPath).total, 1e-12);
  }
  const CostModel m = model(Metric::Octile, Connectivity::Eight, {2.0, 0.5, 3.0});
  EXPECT_DOUBLE_EQ(step_cost(m, lat, kNoDir, 1, {1, 1}), 2.0 * kSqrt2 + 3.0);
  EXPECT_DOUBLE_EQ(step_cost(m, lat, 1, 1, {4, 3}), 2.0 * kSqrt2);
  EXPECT_DOUBLE_EQ(step_cost(m, lat, 0, 2, {4, 1}), 2.0 + 0.5);
  EXPECT_DOUBLE_EQ(step_cost(m, lat, 4, 4, {3, 2}), 2.0 + 3.0);
  EXPECT_DOUBLE_EQ(move_length(m, 3), kSqrt2);
  EXPECT_DOUBLE_EQ(move_length(model(Metric::Unit, Connectivity::Eight), 3), 1.0);
}

TEST(Cost, MoveAllowed) {
  const Lattice lat = small();
  const CostModel m8 = model(Metric::Unit, Connectivity::Eight);
  const CostModel m4 = model(Metric::Unit, Connectivity::Four);
  EXPECT_TRUE(move_allowed(m8, lat, {0, 0}, {1, 1}));
  EXPECT_FALSE(move_allowed(m4, lat, {0, 0}, {1, 1}));  // diagonal on a 4-lattice
  EXPECT_TRUE(move_allowed(m4, lat, {0, 0}, {1, 0}));
  EXPECT_FALSE(move_allowed(m8, lat, {1, 1}, {2, 2}));  // into the obstacle
  EXPECT_FALSE(move_allowed(m8, lat, {1, 2}, {2, 3}));  // cuts the corner of (2,2)
  EXPECT_TRUE(move_allowed(m8, lat, {3, 1}, {2, 0}));   // (2,1) and (3,0) are free
  EXPECT_FALSE(move_allowed(m8, lat, {2, 1}, {3, 2}));  // cuts (2,2)
  EXPECT_FALSE(move_allowed(m8, lat, {0, 0}, {2, 0}));  // not adjacent
  EXPECT_FALSE(move_allowed(m8, lat, {0, 0}, {0, 0}));
  EXPECT_FALSE(move_allowed(m8, lat, {0, 0}, {-1, 0}));  // off the lattice
  EXPECT_TRUE(move_allowed(m8, lat, {2, 2}, {2, 3}));    // leaving an occupied cell (the robot's)
}

TEST(Cost, CheckPathEveryVerdict) {
  const Lattice lat = small();
  const CostModel m8 = model(Metric::Unit, Connectivity::Eight);
  const CostModel m4 = model(Metric::Unit, Connectivity::Four);
  EXPECT_EQ(check_path(m8, lat, kPath), PathCheck::Ok);
  EXPECT_EQ(check_path(m4, lat, kPath), PathCheck::NotContiguous);
  EXPECT_EQ(check_path(m8, lat, Path{}), PathCheck::Empty);
  EXPECT_EQ(check_path(m8, lat, Path{{0, 0}, {-1, 0}}), PathCheck::OutOfBounds);
  EXPECT_EQ(check_path(m8, lat, Path{{5, 0}}), PathCheck::OutOfBounds);
  EXPECT_EQ(check_path(m8, lat, Path{{0, 0}, {2, 0}}), PathCheck::NotContiguous);
  EXPECT_EQ(check_path(m8, lat, Path{{0, 0}, {1, 0}, {0, 0}}), PathCheck::Repeat);
  EXPECT_EQ(check_path(m8, lat, Path{{2, 1}, {2, 2}}), PathCheck::Occupied);
  EXPECT_EQ(check_path(m8, lat, Path{{1, 2}, {2, 3}}), PathCheck::CornerCut);
  EXPECT_EQ(check_path(m8, lat, Path{{2, 2}, {2, 3}, {3, 3}}), PathCheck::Ok);  // occupied start
  EXPECT_EQ(check_path(m8, lat, Path{{3, 3}}), PathCheck::Ok);
  EXPECT_EQ(to_string(PathCheck::CornerCut), "corner cut");
  EXPECT_EQ(to_string(Metric::Octile), "octile");
}

TEST(Cost, HeuristicPerMetricAndConnectivity) {
  const Cell a{0, 0}, b{3, 5};
  EXPECT_DOUBLE_EQ(heuristic(model(Metric::Unit, Connectivity::Four), a, b), 8.0);
  EXPECT_DOUBLE_EQ(heuristic(model(Metric::Octile, Connectivity::Four), a, b), 8.0);
  EXPECT_DOUBLE_EQ(heuristic(model(Metric::Unit, Connectivity::Eight), a, b), 5.0);
  EXPECT_DOUBLE_EQ(heuristic(model(Metric::Octile, Connectivity::Eight), a, b), 5.0 + 3.0 * (kSqrt2 - 1.0));
  EXPECT_DOUBLE_EQ(heuristic(model(Metric::Octile, Connectivity::Eight, {2.0, 1.0, 1.0}), b, a),
                   2.0 * (5.0 + 3.0 * (kSqrt2 - 1.0)));
  EXPECT_EQ(heuristic(model(Metric::Unit, Connectivity::Eight), b, b), 0.0);
}

}  // namespace
}  // namespace dmiasim
