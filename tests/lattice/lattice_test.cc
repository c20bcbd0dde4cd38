#include "lattice/lattice.h"

#include <gtest/gtest.h>

#include <vector>

namespace dmiasim {
namespace {

TEST(Lattice, StaticAndDynamicOccupancyCombine) {
  Lattice lat(4, 3, 0.5);
  EXPECT_EQ(lat.size(), 12);
  EXPECT_EQ(lat.index({1, 2}), 9);
  EXPECT_EQ(lat.cell(9), (Cell{1, 2}));
  EXPECT_TRUE(lat.free({0, 0}));
  EXPECT_FALSE(lat.free({-1, 0}));
  EXPECT_FALSE(lat.occupied({4, 0}));  // outside is not occupied
  const auto r0 = lat.revision();
  lat.set_static({1, 1}, true);
  EXPECT_TRUE(lat.occupied({1, 1}));
  EXPECT_TRUE(lat.is_static({1, 1}));
  EXPECT_GT(lat.revision(), r0);
  // Two bodies on one cell: it stays occupied until both leave.
  const int i = lat.index({2, 0});
  lat.add_dynamic(i);
  lat.add_dynamic(i);
  lat.remove_dynamic(i);
  EXPECT_TRUE(lat.occupied(i));
  const auto r1 = lat.revision();
  lat.remove_dynamic(i);
  EXPECT_FALSE(lat.occupied(i));
  EXPECT_GT(lat.revision(), r1);
  // A dynamic body on a static cell; clearing keeps the static cell.
  lat.add_dynamic(lat.index({1, 1}));
  lat.clear_dynamic();
  EXPECT_TRUE(lat.occupied({1, 1}));
  const std::vector<Cell> cells = {{0, 2}, {0, 2}, {9, 9}, {3, 0}};
  lat.set_dynamic_cells(cells);
  EXPECT_TRUE(lat.occupied({0, 2}));
  EXPECT_TRUE(lat.occupied({3, 0}));
  EXPECT_FALSE(lat.is_static({3, 0}));
  int n = 0;
  for (auto v : lat.occupancy()) n += v;
  EXPECT_EQ(n, 3);
}

TEST(Lattice, CentreAndCellAt) {
  Lattice lat(4, 3, 0.5);
  EXPECT_DOUBLE_EQ(lat.centre({1, 2}).x(), 0.75);
  EXPECT_DOUBLE_EQ(lat.centre({1, 2}).y(), 1.25);
  EXPECT_EQ(lat.cell_at({0.75, 1.25}), (Cell{1, 2}));
  EXPECT_EQ(lat.cell_at({0.5, 0.0}), (Cell{1, 0}));  // a cell's low edges belong to it
  EXPECT_EQ(lat.cell_at({-0.1, 0.2}), (Cell{-1, 0}));
}

}  // namespace
}  // namespace dmiasim
