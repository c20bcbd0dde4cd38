// The clearance term B with nav2's inflation band on the lattice: a cell next to an occupied cell
// weighs 1, every other entered cell its band cost / 252 (cost/cost.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "cost/cost.h"
#include "lattice/footprint.h"
#include "lattice/lattice.h"

namespace dmiasim {
namespace {

// 14 x 9 cells of 0.1 m, a wall along the bottom row; a robot of 0.12 m with a band to 0.45 m.
// With the footprint the bottom two rows are occupied for the robot's centre (row 1's centre is
// 0.05 m from row 0), and so are the cells along the lattice's edge (a wall for the footprint),
// so row 2 is next to an occupied cell and rows 3-5 lie in the band (row 6 is beyond it).
Lattice banded(double cost_scaling_factor = 5.0) {
  const int w = 14, h = 9;
  const double cell_m = 0.1, radius_m = 0.12, inflation_m = 0.45;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w * h), 0);
  for (int x = 0; x < w; ++x) blocked[static_cast<std::size_t>(x)] = 1;
  Lattice lat(w, h, cell_m);
  for (int x = 0; x < w; ++x) lat.set_static({x, 0}, true);
  lat.set_footprint(radius_m);
  lat.set_clearance_band(inflation_band(blocked, w, h, cell_m, radius_m, inflation_m, cost_scaling_factor));
  return lat;
}

TEST(ClearanceBand, EachCellWeighsOneNextToAnObstacleElseItsBandShare) {
  const Lattice lat = banded();
  ASSERT_TRUE(lat.has_clearance_band());
  ASSERT_TRUE(lat.occupied(Cell{4, 1}));  // the footprint's band is occupied, not priced
  EXPECT_EQ(near_obstacle(lat, {4, 2}), 1);
  EXPECT_DOUBLE_EQ(clearance_of(lat, {4, 2}), 1.0);  // adjacency wins over the band
  for (int y = 3; y < 5; ++y) {
    const int i = lat.index({4, y});
    const std::uint8_t c = lat.band_cost(i);
    // Rows 3 and 4 are 0.25 m and 0.35 m from the wall (footprint.h measures from the cell's
    // centre to the nearest point of the obstacle cell): nav2's cost there, rounded down.
    EXPECT_EQ(c, inflation_cost(centre_to_cell_m(0, y, 0.1), 0.12, 0.45, 5.0)) << "row " << y;
    EXPECT_EQ(c, y == 3 ? 131 : 79) << "row " << y;  // 252 exp(-5 (0.25 - 0.12)), 252 exp(-5 (0.35 - 0.12))
    EXPECT_GT(c, 0) << "row " << y;
    EXPECT_LT(c, 252) << "row " << y;
    EXPECT_DOUBLE_EQ(clearance_of(lat, {4, y}), c / 252.0) << "row " << y;
  }
  EXPECT_GT(clearance_of(lat, {4, 3}), clearance_of(lat, {4, 4}));  // it falls off with distance
  EXPECT_EQ(lat.band_cost(lat.index({4, 6})), 0);                    // 0.55 m: beyond the band
  EXPECT_DOUBLE_EQ(clearance_of(lat, {4, 6}), 0.0);
  EXPECT_DOUBLE_EQ(clearance_of(lat, {-5, 4}), 0.0);                 // outside: nothing
}

TEST(ClearanceBand, EvaluateReportsTheCountAndTheBandShareAndFAddsBoth) {
  const Lattice lat = banded();
  CostModel m;
  m.weights = {1.0, 2.0, 3.0};
  // Along row 2 (next to the occupied rows), up to row 4, along row 4.
  const std::vector<Cell> path = {{1, 2}, {2, 2}, {3, 3}, {4, 4}, {5, 4}, {6, 4}};
  const CostBreakdown b = evaluate(m, lat, path);
  EXPECT_TRUE(b.banded);
  EXPECT_EQ(b.clearance, 1);  // (2,2); the first cell is never entered
  const double share = (lat.band_cost(lat.index({3, 3})) + 3.0 * lat.band_cost(lat.index({4, 4}))) / 252.0;
  EXPECT_DOUBLE_EQ(b.band, share);
  EXPECT_EQ(b.turns, 2);
  EXPECT_DOUBLE_EQ(b.total, 1.0 * 5 + 2.0 * 2 + 3.0 * (1 + share));
  // step_cost() over the moves sums to the same F: the edge cost the searches use.
  double sum = 0.0;
  int prev = kNoDir;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int d = direction_of(path[k - 1], path[k]);
    sum += step_cost(m, lat, prev, d, path[k]);
    prev = d;
  }
  EXPECT_NEAR(sum, b.total, 1e-12);
}

TEST(ClearanceBand, NoBandLeavesBAsThePapersCount) {
  Lattice lat = banded();
  lat.set_clearance_band({});
  EXPECT_FALSE(lat.has_clearance_band());
  const std::vector<Cell> path = {{1, 2}, {2, 2}, {3, 3}, {4, 4}};
  const CostBreakdown b = evaluate(CostModel{}, lat, path);
  EXPECT_FALSE(b.banded);
  EXPECT_EQ(b.band, 0.0);
  EXPECT_EQ(b.clearance, 1);
  EXPECT_DOUBLE_EQ(clearance_of(lat, {4, 4}), 0.0);
}

TEST(ClearanceBand, SettingABandGivesANewLineageAndCopiesKeepIt) {
  Lattice lat = banded();
  const std::uint64_t before = lat.lineage();
  lat.set_clearance_band(std::vector<std::uint8_t>(static_cast<std::size_t>(lat.size()), 7));
  EXPECT_NE(lat.lineage(), before);  // an incremental planner that saw the old costs starts afresh
  const Lattice copy = lat;
  EXPECT_EQ(copy.band_cost(copy.index({5, 4})), 7);
  Lattice moved = std::move(lat);
  EXPECT_EQ(moved.band_cost(moved.index({5, 4})), 7);
}

}  // namespace
}  // namespace dmiasim
