// The robot's configuration space on the lattice: the footprint disc, the dilated occupancy kept
// in step with static and moving obstacle cells, its change history, and nav2's inflation band.
#include "lattice/footprint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "lattice/lattice.h"

namespace dmiasim {
namespace {

// Metres from a point to the square of cell (x, y) of side cell_m: what "an obstacle cell within
// the radius" means, computed from the geometry rather than from half-cell offsets.
double point_to_cell_m(double px, double py, int x, int y, double cell_m) {
  const double x0 = x * cell_m, x1 = (x + 1) * cell_m, y0 = y * cell_m, y1 = (y + 1) * cell_m;
  const double dx = std::max({x0 - px, 0.0, px - x1}), dy = std::max({y0 - py, 0.0, py - y1});
  return std::hypot(dx, dy);
}

// The configuration space by its definition: every cell against every obstacle cell.
std::vector<std::uint8_t> brute_force(const Lattice& lat, double radius_m) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(lat.size()), 0);
  for (int i = 0; i < lat.size(); ++i) {
    const Cell c = lat.cell(i);
    const Vec2 p = lat.centre(c);
    const double w_m = lat.width() * lat.cell_m(), h_m = lat.height() * lat.cell_m();
    if (std::min({p.x(), p.y(), w_m - p.x(), h_m - p.y()}) < radius_m) out[static_cast<std::size_t>(i)] = 1;  // the edge
    for (int j = 0; j < lat.size() && out[static_cast<std::size_t>(i)] == 0; ++j) {
      if (!lat.obstacle(j)) continue;
      const Cell o = lat.cell(j);
      if (o == c || point_to_cell_m(p.x(), p.y(), o.x, o.y, lat.cell_m()) < radius_m) out[static_cast<std::size_t>(i)] = 1;
    }
  }
  return out;
}

TEST(Footprint, DiscOfAtMostHalfACellIsTheCellAlone) {
  EXPECT_EQ(footprint_offsets(0.0, 1.0).size(), 1u);
  EXPECT_EQ(footprint_offsets(0.3, 1.0).size(), 1u);  // the paper scenarios' default robot
  EXPECT_EQ(footprint_offsets(0.5, 1.0).size(), 1u);  // a neighbour's square is 0.5 away: not closer
  // Just over half a cell: the 4 neighbours (0.5 away), not the diagonals (0.707 away).
  EXPECT_EQ(footprint_offsets(0.51, 1.0).size(), 5u);
  EXPECT_EQ(footprint_offsets(0.71, 1.0).size(), 9u);
  const std::vector<CellOffset> d = footprint_offsets(0.25, 0.05);  // nav2-sized robot, depot cells
  EXPECT_EQ(d.front().dx, 0);
  EXPECT_EQ(d.front().dy, 0);
  for (const CellOffset& o : d) {
    EXPECT_LT(centre_to_cell_m(o.dx, o.dy, 0.05), 0.25);
    EXPECT_NE(std::find_if(d.begin(), d.end(), [&](const CellOffset& q) { return q.dx == -o.dx && q.dy == -o.dy; }),
              d.end());
  }
  // Exactly the cells closer than the radius, nothing left out in the square around.
  int closer = 0;
  for (int dy = -8; dy <= 8; ++dy)
    for (int dx = -8; dx <= 8; ++dx) closer += centre_to_cell_m(dx, dy, 0.05) < 0.25 ? 1 : 0;
  EXPECT_EQ(static_cast<int>(d.size()), closer);
  EXPECT_DOUBLE_EQ(centre_to_cell_m(3, 0, 0.05), 0.125);
  EXPECT_DOUBLE_EQ(centre_to_cell_m(2, 2, 1.0), std::hypot(1.5, 1.5));
}

TEST(Footprint, StaticCellsBlockTheirDiscAndObstacleKeepsTheRasterisedCells) {
  Lattice lat(9, 9, 1.0);
  lat.set_static({4, 4}, true);
  // (The edge is 0.5 cells from the outer cells' centres: a radius of 0.75 bans them too.)
  lat.set_footprint(0.75);  // 4-neighbours and diagonals
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 9; ++x) {
      const bool edge = x == 0 || y == 0 || x == 8 || y == 8;
      const bool near = (std::abs(x - 4) <= 1 && std::abs(y - 4) <= 1) || edge;
      EXPECT_EQ(lat.occupied({x, y}), near) << x << "," << y;
      EXPECT_EQ(lat.obstacle({x, y}), x == 4 && y == 4);
      EXPECT_EQ(lat.inflated(lat.index({x, y})), near && !(x == 4 && y == 4));
    }
  }
  // A static cell set after the footprint updates its neighbourhood; clearing it frees it again.
  lat.set_static({1, 1}, true);
  EXPECT_TRUE(lat.occupied({2, 2}));
  lat.set_static({1, 1}, false);
  EXPECT_FALSE(lat.occupied({2, 2}));
  EXPECT_TRUE(lat.occupied({3, 3}));
  EXPECT_TRUE(lat.occupied({0, 5}));  // the edge stays
}

TEST(Footprint, RandomStaticAndMovingCellsMatchTheDefinitionAndTheHistory) {
  std::mt19937 rng(7);
  for (double radius_m : {0.3, 0.6, 1.1, 1.9}) {
    Lattice lat(17, 13, 0.5);
    std::bernoulli_distribution wall(0.08);
    for (int i = 0; i < lat.size(); ++i)
      if (wall(rng)) lat.set_static(lat.cell(i), true);
    lat.set_footprint(radius_m);
    EXPECT_EQ(lat.occupancy(), brute_force(lat, radius_m)) << radius_m;
    std::vector<std::uint8_t> seen = lat.occupancy();
    std::uint64_t rev = lat.revision();
    std::vector<int> added;
    std::uniform_int_distribution<int> cell(0, lat.size() - 1);
    for (int step = 0; step < 60; ++step) {
      // Bodies arrive and leave (a cell may hold two), a wall appears or goes now and then.
      const int op = step % 5;
      if (op <= 1 || added.empty()) {
        const int c = cell(rng);
        lat.add_dynamic(c);
        added.push_back(c);
      } else if (op <= 3) {
        const std::size_t k = static_cast<std::size_t>(cell(rng)) % added.size();
        lat.remove_dynamic(added[k]);
        added.erase(added.begin() + static_cast<std::ptrdiff_t>(k));
      } else {
        const Cell c = lat.cell(cell(rng));
        lat.set_static(c, !lat.is_static(c));
      }
      ASSERT_EQ(lat.occupancy(), brute_force(lat, radius_m)) << radius_m << " step " << step;
      // The change history replays to the same occupancy.
      std::span<const int> flips;
      ASSERT_TRUE(lat.changes_since(rev, flips));
      for (int f : flips) seen[static_cast<std::size_t>(f)] ^= 1;
      ASSERT_EQ(seen, lat.occupancy());
      rev = lat.revision();
    }
    lat.clear_dynamic();
    EXPECT_EQ(lat.occupancy(), brute_force(lat, radius_m));
    // A copy carries the footprint.
    const Lattice copy = lat;
    EXPECT_EQ(copy.occupancy(), lat.occupancy());
    EXPECT_EQ(copy.footprint().size(), lat.footprint().size());
  }
}

TEST(Footprint, MarkedOccupancyIsTheLatticesWithNoMovingBody) {
  // mark_footprint_occupancy() over one byte a cell gives what a whole Lattice with the same static
  // cells and footprint has, leaves the obstacle bit and every other bit as they were.
  std::mt19937 rng(11);
  for (double radius_m : {0.0, 0.25, 0.3, 0.6, 1.1, 1.9, 3.2}) {
    for (double density : {0.02, 0.1, 0.4}) {
      Lattice lat(23, 17, 0.5);
      std::bernoulli_distribution wall(density), stray(0.3);
      std::vector<std::uint8_t> cells(static_cast<std::size_t>(lat.size()), 0);
      for (int i = 0; i < lat.size(); ++i) {
        if (wall(rng)) {
          lat.set_static(lat.cell(i), true);
          cells[static_cast<std::size_t>(i)] = 4;
        }
        if (stray(rng)) cells[static_cast<std::size_t>(i)] |= 1;  // a bit the marking must not touch
      }
      lat.set_footprint(radius_m);
      const std::vector<std::uint8_t> before = cells;
      mark_footprint_occupancy(cells, lat.width(), lat.height(), lat.cell_m(), radius_m, 4, 16);
      for (int i = 0; i < lat.size(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        ASSERT_EQ((cells[k] & 16) != 0, lat.occupied(i)) << radius_m << " " << density << " cell " << i;
        ASSERT_EQ(cells[k] & ~16, before[k]) << radius_m << " " << density << " cell " << i;
      }
    }
  }
}

TEST(Footprint, MovingCellsAddedBeforeTheFootprintAreDilatedByIt) {
  // The per-cell counters are made on the first moving body; a footprint set afterwards counts
  // the bodies already there.
  std::mt19937 rng(5);
  Lattice lat(15, 11, 0.5);
  EXPECT_EQ(lat.occupancy(), std::vector<std::uint8_t>(static_cast<std::size_t>(lat.size()), 0));
  lat.clear_dynamic();  // nothing to clear yet
  lat.set_static({7, 5}, true);
  std::uniform_int_distribution<int> cell(0, lat.size() - 1);
  std::vector<int> added;
  for (int k = 0; k < 6; ++k) {
    added.push_back(cell(rng));
    lat.add_dynamic(added.back());
  }
  lat.set_footprint(1.1);
  EXPECT_EQ(lat.occupancy(), brute_force(lat, 1.1));
  for (int c : added) lat.remove_dynamic(c);
  EXPECT_EQ(lat.occupancy(), brute_force(lat, 1.1));
  // A whole disc of moving cells: the centre's counter reaches the disc's size and back to zero.
  const Cell centre{7, 2};
  std::vector<Cell> disc;
  for (const CellOffset& o : lat.footprint()) {
    const Cell c{centre.x + o.dx, centre.y + o.dy};
    if (lat.inside(c)) disc.push_back(c);
  }
  lat.set_dynamic_cells(disc);
  EXPECT_EQ(lat.occupancy(), brute_force(lat, 1.1));
  lat.clear_dynamic();
  EXPECT_EQ(lat.occupancy(), brute_force(lat, 1.1));
}

TEST(Footprint, TheLargestDiscFitsTheSixteenBitCounters) {
  // A cell's counter of moving cells within the footprint is at most the disc's size.
  EXPECT_LT(footprint_offsets(kMaxFootprintRadiusCells, 1.0).size(), 0xFFFFu);
  EXPECT_LT(footprint_offsets(kMaxFootprintRadiusCells * 0.05, 0.05).size(), 0xFFFFu);
}

TEST(Footprint, WithoutAFootprintOccupancyIsTheObstacleCells) {
  Lattice lat(5, 5, 1.0);
  lat.set_static({2, 2}, true);
  lat.add_dynamic(lat.index({0, 0}));
  lat.set_footprint(0.3);
  EXPECT_EQ(lat.footprint().size(), 1u);
  for (int i = 0; i < lat.size(); ++i) EXPECT_EQ(lat.occupied(i), lat.obstacle(i));
}

TEST(Footprint, InflationCostIsNav2sExponential) {
  // nav2 InflationLayer::computeCost: (INSCRIBED_INFLATED_OBSTACLE - 1) * exp(-factor * (d - r)).
  EXPECT_EQ(inflation_cost(0.25, 0.25, 0.55, 10.0), 252);
  EXPECT_EQ(inflation_cost(0.35, 0.25, 0.55, 10.0), static_cast<int>(std::floor(252.0 * std::exp(-1.0))));
  EXPECT_EQ(inflation_cost(0.56, 0.25, 0.55, 10.0), 0);  // beyond the inflation radius
  EXPECT_EQ(inflation_cost(0.2, 0.25, 0.55, 10.0), 0);   // inside the footprint: blocked, not priced
}

TEST(Footprint, InflationBandMeasuresToTheNearestObstacleCell) {
  const int w = 15, h = 11;
  const double cell_m = 0.1;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w * h), 0);
  for (int y = 3; y < 6; ++y) blocked[static_cast<std::size_t>(y * w + 6)] = 1;  // a short wall
  blocked[static_cast<std::size_t>(10 * w + 14)] = 1;                         // a corner post
  const std::vector<std::uint8_t> band = inflation_band(blocked, w, h, cell_m, 0.12, 0.47, 5.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * w + x);
      double d = 1e9;
      for (int oy = 0; oy < h; ++oy)
        for (int ox = 0; ox < w; ++ox)
          if (blocked[static_cast<std::size_t>(oy * w + ox)] != 0)
            d = std::min(d, point_to_cell_m((x + 0.5) * cell_m, (y + 0.5) * cell_m, ox, oy, cell_m));
      const int want = blocked[i] != 0 ? 0 : inflation_cost(d, 0.12, 0.47, 5.0);
      EXPECT_EQ(band[i], want) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace dmiasim
