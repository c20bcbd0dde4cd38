#include "planner/clonal/walk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "lattice/lattice.h"
#include "planner/clonal/antibody.h"
#include "test_maps.h"

namespace dmiasim {
namespace {

// Every move of `from` + `walked` is one move_allowed() move.
bool all_moves_allowed(const CostModel& m, const Lattice& lat, Cell from, const Path& walked) {
  Cell c = from;
  for (const Cell q : walked) {
    if (!move_allowed(m, lat, c, q)) return false;
    c = q;
  }
  return true;
}

TEST(ObstacleWalk, WithNothingInTheWayItIsALatticePathOfOneTurn) {
  // The fewest turns a lattice path can have: 8-connected, one run of diagonal moves and one of
  // straight moves; 4-connected, one run along x and one along y; either first, at random.
  const Lattice lat(40, 30, 1.0);
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    CostModel m;
    m.connectivity = conn;
    ObstacleWalk walker;
    Rng rng(5, "test.walk");
    int straight_first = 0, trials = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Cell a{rng.uniform_int(0, 39), rng.uniform_int(0, 29)}, b{rng.uniform_int(0, 39), rng.uniform_int(0, 29)};
      Path walked;
      ASSERT_TRUE(walker.walk(lat, m, a, b, rng, ObstacleWalk::default_cap(lat), walked));
      const int ax = std::abs(b.x - a.x), ay = std::abs(b.y - a.y);
      const std::size_t shortest = static_cast<std::size_t>(conn == Connectivity::Eight ? std::max(ax, ay) : ax + ay);
      ASSERT_EQ(walked.size(), shortest);
      if (shortest == 0) continue;
      ASSERT_EQ(walked.back(), b);
      ASSERT_TRUE(all_moves_allowed(m, lat, a, walked));
      int turns = 0;
      Cell prev = a;
      int last_dir = -1;
      for (const Cell c : walked) {
        const int d = direction_of(prev, c);
        if (last_dir >= 0 && d != last_dir) ++turns;
        last_dir = d;
        prev = c;
      }
      EXPECT_LE(turns, 1);
      if (ax != ay && ax != 0 && ay != 0) {
        ++trials;
        const int d0 = direction_of(a, walked.front());
        straight_first += (d0 % 2 == 0) ? 1 : 0;
      }
    }
    if (conn == Connectivity::Eight) {
      EXPECT_GT(straight_first, trials / 4);  // both orders are drawn
      EXPECT_LT(straight_first, trials * 3 / 4);
    }
  }
}

TEST(ObstacleWalk, GoesAroundAWallWiderThanAnyBandOnEitherHand) {
  // A wall across x = 20 with its only gap at the top: the line from (2, 5) to (37, 5) meets it,
  // and the walk follows it on the hand drawn, around the end of the wall.
  Lattice lat(40, 30, 1.0);
  for (int y = 0; y <= 26; ++y) lat.set_static({20, y}, true);
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    CostModel m;
    m.connectivity = conn;
    ObstacleWalk walker;
    std::set<std::size_t> lengths;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      Rng rng(seed, "test.walk");
      Path walked;
      ASSERT_TRUE(walker.walk(lat, m, {2, 5}, {37, 5}, rng, ObstacleWalk::default_cap(lat), walked)) << seed;
      EXPECT_EQ(walked.back(), (Cell{37, 5}));
      EXPECT_TRUE(all_moves_allowed(m, lat, {2, 5}, walked));
      lengths.insert(walked.size());
    }
    // The hand drawn at the wall decides the way round: down first (a dead end at the border) or up.
    EXPECT_GE(lengths.size(), 2u);
  }
}

TEST(ObstacleWalk, AWalledInTargetEndsTheWalkWhenTheBoundaryComesRound) {
  // The target sits inside a closed ring: the walk follows the ring once and gives up, long
  // before its cap.
  const Lattice lat = testing_maps::from_rows({
      "..............",
      "..#######.....",
      "..#.....#.....",
      "..#.....#.....",
      "..#######.....",
      "..............",
  });
  CostModel m;
  ObstacleWalk walker;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed, "test.walk");
    Path walked;
    const long before = walker.steps_taken();
    EXPECT_FALSE(walker.walk(lat, m, {0, 2}, {5, 2}, rng, ObstacleWalk::default_cap(lat), walked));
    EXPECT_TRUE(all_moves_allowed(m, lat, {0, 2}, walked));
    EXPECT_LT(walker.steps_taken() - before, 60);  // once round the ring (about 26 cells) and back
    EXPECT_EQ(walker.steps_taken() - before, static_cast<long>(walked.size()));
  }
  // A target no move reaches within the cap: false after exactly the cap's moves.
  Rng rng(1, "test.walk");
  Path walked;
  EXPECT_FALSE(walker.walk(Lattice(50, 5, 1.0), m, {0, 2}, {49, 2}, rng, 10, walked));
  EXPECT_EQ(walked.size(), 10u);
}

TEST(ObstacleWalk, StopsOnTheFirstMarkedCellItEnters) {
  const Lattice lat(30, 10, 1.0);
  CostModel m;
  ObstacleWalk walker;
  walker.clear_joins(lat);
  for (int y = 0; y < 10; ++y) walker.mark_join(lat, {15, y}, 100 + y);
  Rng rng(2, "test.walk");
  Path walked;
  int joined = -1;
  ASSERT_TRUE(walker.walk(lat, m, {0, 4}, {29, 4}, rng, 1000, walked, &joined));
  EXPECT_EQ(walked.back(), (Cell{15, 4}));
  EXPECT_EQ(joined, 104);
  // Forgotten marks stop nothing.
  walker.clear_joins(lat);
  walked.clear();
  ASSERT_TRUE(walker.walk(lat, m, {0, 4}, {29, 4}, rng, 1000, walked, &joined));
  EXPECT_EQ(joined, -1);
  EXPECT_EQ(walked.back(), (Cell{29, 4}));
}

}  // namespace
}  // namespace dmiasim
