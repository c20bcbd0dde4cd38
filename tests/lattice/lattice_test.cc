#include "lattice/lattice.h"

#include <gtest/gtest.h>

#include <span>
#include <utility>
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

TEST(Lattice, ChangesSinceListsEveryFlipInOrder) {
  Lattice lat(8, 8, 1.0);
  const auto r0 = lat.revision();
  lat.set_static({1, 1}, true);
  lat.set_static({1, 1}, true);  // no flip: not listed
  lat.add_dynamic(lat.index({2, 3}));
  lat.add_dynamic(lat.index({2, 3}));  // still occupied: no flip
  lat.remove_dynamic(lat.index({2, 3}));
  lat.remove_dynamic(lat.index({2, 3}));
  std::span<const int> flips;
  ASSERT_TRUE(lat.changes_since(r0, flips));
  EXPECT_EQ(std::vector<int>(flips.begin(), flips.end()),
            (std::vector<int>{lat.index({1, 1}), lat.index({2, 3}), lat.index({2, 3})}));
  EXPECT_EQ(lat.revision() - r0, flips.size());
  ASSERT_TRUE(lat.changes_since(lat.revision(), flips));
  EXPECT_TRUE(flips.empty());
  EXPECT_FALSE(lat.changes_since(lat.revision() + 1, flips));  // from the future
}

TEST(Lattice, ChangeHistoryIsBoundedAndKeepsTheNewest) {
  Lattice lat(32, 32, 1.0);  // kept: the last max(256, 1024 / 8) = 256 flips at least
  const auto r0 = lat.revision();
  for (int k = 0; k < 1000; ++k) lat.set_static({k % 32, k / 32}, true);  // 1000 flips
  ASSERT_EQ(lat.revision() - r0, 1000u);
  std::span<const int> flips;
  EXPECT_FALSE(lat.changes_since(r0, flips));  // too old
  const auto recent = lat.revision() - 100;
  ASSERT_TRUE(lat.changes_since(recent, flips));
  ASSERT_EQ(flips.size(), 100u);
  EXPECT_EQ(flips.front(), 900);
  EXPECT_EQ(flips.back(), 999);
}

TEST(Lattice, CopiesGetANewLineageAndNoHistory) {
  Lattice a(6, 6, 1.0);
  a.set_static({2, 2}, true);
  const auto id = a.lineage();
  Lattice b = a;
  EXPECT_NE(b.lineage(), id);
  EXPECT_EQ(b.revision(), a.revision());
  EXPECT_EQ(b.occupancy(), a.occupancy());
  std::span<const int> flips;
  EXPECT_FALSE(b.changes_since(0, flips));
  ASSERT_TRUE(b.changes_since(b.revision(), flips));
  EXPECT_TRUE(flips.empty());
  Lattice c(3, 3, 1.0);
  c = a;
  EXPECT_NE(c.lineage(), id);
  EXPECT_NE(c.lineage(), b.lineage());
  // A move keeps the lineage and the history.
  const auto r = a.revision();
  a.set_static({3, 3}, true);
  Lattice d = std::move(a);
  EXPECT_EQ(d.lineage(), id);
  ASSERT_TRUE(d.changes_since(r, flips));
  ASSERT_EQ(flips.size(), 1u);
  EXPECT_EQ(flips[0], d.index({3, 3}));
}

}  // namespace
}  // namespace dmiasim
