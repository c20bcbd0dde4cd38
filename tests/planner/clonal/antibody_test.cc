#include "planner/clonal/antibody.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "cost/cost.h"
#include "lattice/lattice.h"
#include "test_maps.h"

namespace dmiasim {
namespace {

bool contiguous(const Path& p, Connectivity conn) {
  for (std::size_t i = 1; i < p.size(); ++i) {
    const int d = direction_of(p[i - 1], p[i]);
    if (d < 0 || (conn == Connectivity::Four && (d & 1))) return false;
  }
  return true;
}

TEST(StraightLine, EightConnectedBresenham) {
  const Path line = straight_line({0, 0}, {10, 3}, Connectivity::Eight);
  ASSERT_EQ(line.size(), 11u);  // max(dx, dy) + 1 cells
  EXPECT_EQ(line.front(), (Cell{0, 0}));
  EXPECT_EQ(line.back(), (Cell{10, 3}));
  EXPECT_TRUE(contiguous(line, Connectivity::Eight));
  EXPECT_EQ(std::set<Cell>(line.begin(), line.end()).size(), line.size());
}

TEST(StraightLine, FourConnectedHasNoDiagonals) {
  for (const Cell goal : {Cell{7, 5}, Cell{-4, 9}, Cell{3, -8}, Cell{-6, -6}, Cell{0, 5}}) {
    const Path line = straight_line({1, 1}, {1 + goal.x, 1 + goal.y}, Connectivity::Four);
    EXPECT_EQ(line.size(), static_cast<std::size_t>(std::abs(goal.x) + std::abs(goal.y) + 1));
    EXPECT_TRUE(contiguous(line, Connectivity::Four));
    EXPECT_EQ(line.back(), (Cell{1 + goal.x, 1 + goal.y}));
  }
}

TEST(StraightLine, SameCell) {
  EXPECT_EQ(straight_line({2, 2}, {2, 2}, Connectivity::Eight), (Path{{2, 2}}));
}

TEST(RemoveLoops, CutsBetweenVisits) {
  std::vector<int> seen;
  Path p = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 0}, {1, -1}};
  for (Cell& c : p) c.y += 1;
  remove_loops(p, 5, 5, seen);
  EXPECT_EQ(p, (Path{{0, 1}, {1, 1}, {1, 0}}));
  for (const int s : seen) EXPECT_EQ(s, 0);  // scratch left clean
  Path q = {{0, 0}, {1, 1}, {0, 0}, {1, 0}};
  remove_loops(q, 5, 5, seen);
  EXPECT_EQ(q, (Path{{0, 0}, {1, 0}}));
}

TEST(ScoreContext, MatchesEvaluateAndCheckPath) {
  const Lattice lat = testing_maps::from_rows({
      "..........",
      "...###....",
      "...###....",
      "..........",
      "..........",
  });
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody ab;
  ab.path = straight_line({0, 2}, {9, 3}, Connectivity::Eight);
  sc.score(ab);
  const CostBreakdown b = evaluate(m, lat, ab.path);
  EXPECT_NEAR(ab.f, b.total, 1e-9);
  EXPECT_GT(ab.violations, 0);
  EXPECT_NE(check_path(m, lat, ab.path), PathCheck::Ok);
  EXPECT_NEAR(ab.affinity, ab.f + 1000.0 * ab.violations, 1e-9);

  Antibody free_path;
  free_path.path = straight_line({0, 0}, {9, 0}, Connectivity::Eight);
  sc.score(free_path);
  EXPECT_EQ(free_path.violations, 0);
  EXPECT_EQ(check_path(m, lat, free_path.path), PathCheck::Ok);
  EXPECT_NEAR(free_path.affinity, evaluate(m, lat, free_path.path).total, 1e-9);
}

TEST(ScoreContext, CornerCutIsAViolation) {
  const Lattice lat = testing_maps::from_rows({
      "...",
      ".#.",
      "...",
  });
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody ab;
  ab.path = {{0, 0}, {1, 0}, {2, 1}};  // (1,0)->(2,1) cuts the corner of (1,1)
  sc.score(ab);
  EXPECT_EQ(ab.violations, 1);
  EXPECT_EQ(check_path(m, lat, ab.path), PathCheck::CornerCut);
}

// With nav2's inflation band on the lattice the cached clearance term is the band's share, so
// the incremental score still equals evaluate() cell for cell (cost/cost.h's clearance_of()).
TEST(ScoreContext, MatchesEvaluateOnALatticeWithAnInflationBand) {
  Lattice lat = testing_maps::from_rows({
      "............",
      "............",
      "............",
      "....####....",
      "............",
      "............",
      "............",
  });
  std::vector<std::uint8_t> band(static_cast<std::size_t>(lat.size()), 0);
  for (int i = 0; i < lat.size(); ++i) {
    const Cell c = lat.cell(i);
    if (!lat.occupied(c)) band[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(17 * (c.x % 5) + 3 * c.y);
  }
  lat.set_clearance_band(band);
  CostModel m;
  m.weights = {1.0, 0.5, 4.0};
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  for (const Path& p : {straight_line({0, 0}, {11, 6}, Connectivity::Eight),
                        straight_line({0, 5}, {11, 5}, Connectivity::Eight),
                        straight_line({2, 1}, {9, 6}, Connectivity::Eight)}) {
    Antibody ab;
    ab.path = p;
    sc.score(ab);
    const CostBreakdown b = evaluate(m, lat, p);
    EXPECT_TRUE(b.banded);
    EXPECT_GT(b.band, 0.0);
    EXPECT_NEAR(ab.f, b.total, 1e-9);
    for (const Cell c : p) EXPECT_DOUBLE_EQ(sc.clearance(c), clearance_of(lat, c));
  }
}

}  // namespace
}  // namespace dmiasim
