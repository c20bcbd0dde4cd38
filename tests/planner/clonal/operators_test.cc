#include "planner/clonal/operators.h"
#include "planner/clonal/clonal_search.h"
#include "planner/clonal/params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <set>
#include <string>

#include "lattice/lattice.h"
#include "scenario/spec.h"
#include "test_maps.h"

namespace dmiasim {
namespace {

// A 24 x 11 room with a 3 x 3 block on the straight line y = 5 from (0,5) to (23,5).
Lattice blocked_room() {
  Lattice lat(24, 11, 1.0);
  testing_maps::block_square(lat, {11, 5}, 3, {0, 5}, {23, 5});
  return lat;
}

bool valid_shape(const Path& p, Connectivity conn) {
  std::set<Cell> seen;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!seen.insert(p[i]).second) return false;
    if (i == 0) continue;
    const int d = direction_of(p[i - 1], p[i]);
    if (d < 0 || (conn == Connectivity::Four && (d & 1))) return false;
  }
  return true;
}

std::vector<Cell> outside(const Path& p, const DangerArea& area) {
  std::vector<Cell> out;
  for (const Cell c : p) {
    if (!area.contains(c)) out.push_back(c);
  }
  return out;
}

TEST(DangerArea, StrictSquareOfDefinition3) {
  const Lattice lat(20, 20, 1.0);
  DangerArea area;
  const std::vector<Cell> pts = {{10, 10}};
  area.build(lat, pts, 3);
  int count = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) count += area.contains({x, y}) ? 1 : 0;
  }
  EXPECT_EQ(count, 25);  // x0-3 < x < x0+3: 5 x 5
  EXPECT_TRUE(area.contains({8, 12}));
  EXPECT_FALSE(area.contains({7, 10}));
  EXPECT_FALSE(area.contains({10, 13}));
}

// The ablation's rule: every replaced and every new cell inside the area, joined by lines.
constexpr StochasticRule kAreaLines{true, false};
// The default: only the cut confined, the stretch an obstacle-avoiding walk.
constexpr StochasticRule kCutWalk{false, true};

bool mutate(Operators& ops, MutationOperator op, Antibody& ab, MutationScope scope, int radius,
            const DangerArea& area, ScoreContext& sc, Rng& rng, const StochasticRule& rule = kAreaLines) {
  return op == MutationOperator::Stochastic ? ops.mutate_stochastic(ab, scope, radius, area, sc, rng, rule)
                                            : ops.mutate_repair(ab, scope, radius, area, sc, rng);
}

class Mutation : public ::testing::TestWithParam<MutationOperator> {};
INSTANTIATE_TEST_SUITE_P(BothOperators, Mutation,
                         ::testing::Values(MutationOperator::Stochastic, MutationOperator::Repair),
                         [](const auto& test_param) { return std::string(to_name(test_param.param)); });

TEST_P(Mutation, ConfinedToTheAreaNeverChangesCellsOutsideItNorDoesCrossover) {
  const MutationOperator op = GetParam();
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    const Lattice lat = blocked_room();
    CostModel m;
    m.connectivity = conn;
    ScoreContext sc;
    sc.reset(lat, m, 1000.0);
    Antibody memory;
    memory.path = straight_line({0, 5}, {23, 5}, conn);
    sc.score(memory);
    std::vector<Cell> points;
    for (std::size_t k = 1; k < memory.path.size(); ++k) {
      if (lat.occupied(memory.path[k])) points.push_back(memory.path[k]);
    }
    ASSERT_EQ(points.size(), 3u);
    DangerArea area;
    area.build(lat, points, 4);
    const std::vector<Cell> kept = outside(memory.path, area);
    Operators ops;
    int changed = 0, feasible = 0;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
      Rng rng(seed, "test.mutation");
      Antibody ab = memory;
      // Stochastic: more draws, since one rarely clears the whole block.
      const int reps = op == MutationOperator::Stochastic ? 12 : 4;
      for (int rep = 0; rep < reps; ++rep) {
        Antibody before = ab;
        const long evals = sc.evaluations();
        if (!mutate(ops, op, ab, MutationScope::DangerArea, 4, area, sc, rng)) {
          EXPECT_EQ(ab.path, before.path);  // a failed draw leaves the antibody alone, unscored
          EXPECT_EQ(sc.evaluations(), evals);
          continue;
        }
        EXPECT_EQ(sc.evaluations(), evals + 1);  // one antibody scored
        ++changed;
        ASSERT_TRUE(valid_shape(ab.path, conn));
        EXPECT_EQ(ab.path.front(), memory.path.front());
        EXPECT_EQ(ab.path.back(), memory.path.back());
        // Outside the area the path is the memory cell's, cell for cell and in order.
        ASSERT_EQ(outside(ab.path, area), kept) << "seed " << seed;
        // The incremental affinity is the full one.
        Antibody full = ab;
        sc.score(full);
        ASSERT_NEAR(ab.f, full.f, 1e-6);
        ASSERT_EQ(ab.violations, full.violations);
        // Keep the better one, as selection would (so the walk makes progress).
        if (before.affinity < ab.affinity) ab = before;
      }
      if (ab.feasible()) ++feasible;
      // Crossover with another mutant keeps the outside cells too.
      Antibody other = memory;
      for (int rep = 0; rep < 3; ++rep) mutate(ops, op, other, MutationScope::DangerArea, 4, area, sc, rng);
      Antibody x = ab;
      if (ops.crossover(x, other, MutationScope::DangerArea, area, sc, rng, true)) {
        ASSERT_TRUE(valid_shape(x.path, conn));
        ASSERT_TRUE(valid_shape(other.path, conn));
        ASSERT_EQ(outside(x.path, area), kept) << "seed " << seed;
        ASSERT_EQ(outside(other.path, area), kept) << "seed " << seed;
      }
    }
    std::printf("%s, %s: %d mutations changed the antibody, %d of 200 walks feasible\n", to_name(op),
                conn == Connectivity::Eight ? "8-connected" : "4-connected", changed, feasible);
    EXPECT_GT(changed, 400);
    EXPECT_GT(feasible, 50);  // a 3 x 3 block is passable inside R = 4
  }
}

TEST_P(Mutation, WholePathCutPointsRangeOverTheWholePath) {
  // AIS-PP: "the area of the mutation operator was the whole path". On an open corridor every
  // third of the path is where some mutation starts.
  const MutationOperator op = GetParam();
  const Lattice lat(64, 9, 1.0);
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody memory;
  memory.path = straight_line({0, 4}, {63, 4}, Connectivity::Eight);
  sc.score(memory);
  DangerArea none;
  none.build(lat, {}, 4);
  Operators ops;
  int thirds[3] = {0, 0, 0};
  std::size_t first_min = memory.path.size(), last_max = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng rng(seed, "test.ais");
    Antibody ab = memory;
    if (!mutate(ops, op, ab, MutationScope::WholePath, 4, none, sc, rng)) continue;
    ASSERT_TRUE(valid_shape(ab.path, Connectivity::Eight));
    std::size_t i = 0;
    while (i < ab.path.size() && ab.path[i] == memory.path[i]) ++i;
    ++thirds[std::min<std::size_t>(2, i * 3 / memory.path.size())];
    first_min = std::min(first_min, i);
    // The last changed cell, from the end.
    std::size_t k = 0;
    while (k < ab.path.size() && ab.path[ab.path.size() - 1 - k] == memory.path[memory.path.size() - 1 - k]) ++k;
    last_max = std::max(last_max, memory.path.size() - 1 - k);
  }
  for (const int t : thirds) EXPECT_GT(t, 10);
  EXPECT_LE(first_min, 4u);                          // near the start
  EXPECT_GE(last_max, memory.path.size() - 5);       // and near the goal

  // The same antibody under DMIA with no danger point has nothing to mutate.
  Rng rng(1, "test.ais");
  Antibody ab = memory;
  EXPECT_FALSE(mutate(ops, op, ab, MutationScope::DangerArea, 4, none, sc, rng));
}

TEST(StochasticMutation, ViaCellAndLinesOnly) {
  // With R = 2 the via cell is within one cell of p_j and the cut points within two indices, so
  // a mutation replaces at most 3 cells by at most a few: the operator is local and searches nothing.
  const Lattice lat(30, 9, 1.0);
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody memory;
  memory.path = straight_line({0, 4}, {29, 4}, Connectivity::Eight);
  sc.score(memory);
  DangerArea none;
  none.build(lat, {}, 2);
  Operators ops;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Rng rng(seed, "test.local");
    Antibody ab = memory;
    if (!ops.mutate_stochastic(ab, MutationScope::WholePath, 2, none, sc, rng, kAreaLines)) continue;
    for (const Cell c : ab.path) EXPECT_LE(std::abs(c.y - 4), 1) << "seed " << seed;
    EXPECT_LE(ab.path.size(), memory.path.size() + 2);
  }
  EXPECT_EQ(ops.searches_run(), 0);
}

// A 40 x 30 room with a wall across x = 20 from y = 0 to y = 26 (a gap at y = 27..29): far wider
// than the danger band of R = 4 around the straight line y = 5.
Lattice wide_wall_room() {
  Lattice lat(40, 30, 1.0);
  for (int y = 0; y <= 26; ++y) lat.set_static({20, y}, true);
  return lat;
}

TEST(StochasticMutation, TheCutIsTheDangerAreasTheStretchWalksAroundWhatIsWiderThanTheArea) {
  // Definition 4 confines where the mutation appears: j is an occupied cell in the area and the
  // cut points lie in [j - R, j + R]; the new stretch (walks through a via cell in the square
  // around p_j) may leave the area. One mutation of the straight line clears the wall.
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    const Lattice lat = wide_wall_room();
    CostModel m;
    m.connectivity = conn;
    ScoreContext sc;
    sc.reset(lat, m, 1000.0);
    Antibody memory;
    memory.path = straight_line({2, 5}, {37, 5}, conn);
    sc.score(memory);
    ASSERT_EQ(memory.violations, 1);
    const std::vector<Cell> points = {{20, 5}};
    DangerArea area;
    area.build(lat, points, 4);
    Operators ops;
    int feasible = 0, left_area = 0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      Rng rng(seed, "test.cut");
      Antibody ab = memory;
      const long evals = sc.evaluations();
      if (!ops.mutate_stochastic(ab, MutationScope::DangerArea, 4, area, sc, rng, kCutWalk)) continue;
      EXPECT_EQ(sc.evaluations(), evals + 1);
      ASSERT_TRUE(valid_shape(ab.path, conn));
      ASSERT_EQ(ab.path.front(), memory.path.front());
      ASSERT_EQ(ab.path.back(), memory.path.back());
      Antibody full = ab;
      sc.score(full);
      ASSERT_NEAR(ab.f, full.f, 1e-6);
      ASSERT_EQ(ab.violations, full.violations);
      // The change starts inside [j - R, j + R] of the only danger index j = 18 (cell (20, 5)).
      std::size_t first = 0;
      while (first < ab.path.size() && ab.path[first] == memory.path[first]) ++first;
      EXPECT_GE(first, 18u - 4u);
      EXPECT_LE(first, 18u);
      if (ab.feasible()) ++feasible;
      if (std::any_of(ab.path.begin(), ab.path.end(), [&](Cell c) { return !area.contains(c) && c.y > 9; })) {
        ++left_area;
      }
    }
    EXPECT_GE(feasible, 90) << (conn == Connectivity::Eight ? "8" : "4");  // the walk finds the gap
    EXPECT_GE(left_area, 90);  // through the gap at y >= 27, far outside the area
    EXPECT_EQ(ops.searches_run(), 0);
    EXPECT_GT(ops.walk_steps(), 0);
  }
}

TEST(StochasticMutation, ConfinedToTheAreaTheWideWallCannotBePassed) {
  // The ablation: with every new cell inside the area no antibody of the wide-wall room is feasible.
  const Lattice lat = wide_wall_room();
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody memory;
  memory.path = straight_line({2, 5}, {37, 5}, Connectivity::Eight);
  sc.score(memory);
  const std::vector<Cell> points = {{20, 5}};
  DangerArea area;
  area.build(lat, points, 4);
  Operators ops;
  for (const StochasticRule rule : {kAreaLines, StochasticRule{true, true}}) {
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
      Rng rng(seed, "test.area");
      Antibody ab = memory;
      for (int rep = 0; rep < 10; ++rep) ops.mutate_stochastic(ab, MutationScope::DangerArea, 4, area, sc, rng, rule);
      EXPECT_FALSE(ab.feasible());
      EXPECT_EQ(outside(ab.path, area), outside(memory.path, area));
    }
  }
}

TEST(SpliceArea, TheHybridsSeedIsTheBestDetourInsideTheArea) {
  // The 3 x 3 block on the straight line, R = 4: splice_area() reroutes the line through the area
  // once, by one search, no draw; the cells outside the area stay; no repair mutation does better.
  const Lattice lat = blocked_room();
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody memory;
  memory.path = straight_line({0, 5}, {23, 5}, Connectivity::Eight);
  sc.score(memory);
  std::vector<Cell> points;
  for (const Cell c : memory.path) {
    if (lat.occupied(c)) points.push_back(c);
  }
  DangerArea area;
  area.build(lat, points, 4);
  Operators ops;
  Rng rng(1, "test.splice");
  Antibody spliced = memory;
  const long evals = sc.evaluations();
  ASSERT_TRUE(ops.splice_area(spliced, 4, area, sc, rng));
  EXPECT_EQ(sc.evaluations(), evals + 1);
  EXPECT_EQ(ops.searches_run(), 1);
  EXPECT_TRUE(spliced.feasible());
  EXPECT_TRUE(valid_shape(spliced.path, Connectivity::Eight));
  EXPECT_EQ(outside(spliced.path, area), outside(memory.path, area));
  EXPECT_EQ(spliced.hash, path_hash(spliced.path));
  Antibody rescored = spliced;
  sc.score(rescored);
  EXPECT_DOUBLE_EQ(rescored.affinity, spliced.affinity);  // the incremental score is the full one
  double best_repair = 1e300;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    Rng r(seed, "test.repair");
    Antibody ab = memory;
    for (int rep = 0; rep < 6; ++rep) ops.mutate_repair(ab, MutationScope::DangerArea, 4, area, sc, r);
    if (ab.feasible()) best_repair = std::min(best_repair, ab.affinity);
  }
  EXPECT_LE(spliced.affinity, best_repair + 1e-9);
  // Nothing of the antibody in the area: nothing to do, nothing counted.
  DangerArea far;
  const std::vector<Cell> corner = {{23, 0}};
  far.build(lat, corner, 1);
  Antibody same = memory;
  EXPECT_FALSE(ops.splice_area(same, 1, far, sc, rng));
  EXPECT_EQ(same.path, memory.path);
}

TEST(SpliceArea, AnAreaOverTheWholeMapGivesTheGlobalOptimum) {
  // With the danger area and the box over the whole lattice, the splice of the straight line is
  // one local search from the start to the goal: its F must be the exact planner's, for every
  // weighting (turn states or cells only, octile or unit moves, 8- or 4-connected) and map.
  struct Weights {
    Connectivity conn;
    Metric metric;
    double distance, turn, clearance;
  };
  const Weights cases[] = {{Connectivity::Eight, Metric::Octile, 1.0, 1.0, 1.0},
                           {Connectivity::Eight, Metric::Unit, 1.0, 2.5, 0.5},
                           {Connectivity::Eight, Metric::Octile, 1.0, 0.0, 3.0},
                           {Connectivity::Four, Metric::Unit, 1.0, 1.0, 1.0},
                           {Connectivity::Eight, Metric::Octile, 0.5, 4.0, 0.0}};
  int spliced_count = 0;
  for (const Weights& w : cases) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const Cell start{0, 0}, goal{23, 17};
      const Lattice lat = testing_maps::random_map(24, 18, 0.25, seed, start, goal);
      CostModel m;
      m.connectivity = w.conn;
      m.metric = w.metric;
      m.weights = {w.distance, w.turn, w.clearance};
      const PlanResult exact = plan_exact(lat, m, start, goal);
      if (!has_path(exact.status)) continue;
      ScoreContext sc;
      sc.reset(lat, m, 1000.0);
      Antibody memory;
      memory.path = straight_line(start, goal, w.conn);
      sc.score(memory);
      const std::vector<Cell> points = {memory.path[memory.path.size() / 2]};
      DangerArea area;
      area.build(lat, points, 64);
      Operators ops;
      Rng rng(seed, "test.splice");
      Antibody spliced = memory;
      if (ops.splice_area(spliced, 64, area, sc, rng)) ++spliced_count;
      SCOPED_TRACE(testing::Message() << "seed " << seed << " turn " << w.turn << " clearance " << w.clearance);
      EXPECT_TRUE(spliced.feasible());
      EXPECT_TRUE(valid_shape(spliced.path, w.conn));
      EXPECT_NEAR(spliced.f, exact.cost.total, 1e-9);
      Antibody rescored = spliced;
      sc.score(rescored);
      EXPECT_NEAR(rescored.affinity, spliced.affinity, 1e-9);
    }
  }
  EXPECT_GT(spliced_count, 40);  // the maps block the line: the search did the work
}

TEST(SpliceArea, NoFreeRouteGivesTheFewestViolations) {
  // A wall across the whole room: every route enters one wall cell (the eq. 3 penalty), and the
  // splice still finds one that enters exactly one, through the wall's cheapest gap.
  Lattice lat(16, 9, 1.0);
  for (int y = 0; y < 9; ++y) lat.set_static({8, y}, true);
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody memory;
  memory.path = straight_line({0, 0}, {15, 8}, Connectivity::Eight);
  sc.score(memory);
  DangerArea area;
  const std::vector<Cell> points = {{8, 4}};
  area.build(lat, points, 64);
  Operators ops;
  Rng rng(1, "test.splice");
  Antibody spliced = memory;
  ops.splice_area(spliced, 64, area, sc, rng);
  EXPECT_EQ(spliced.violations, 1);
  EXPECT_TRUE(valid_shape(spliced.path, Connectivity::Eight));
  EXPECT_LE(spliced.affinity, memory.affinity);
}

TEST(Crossover, SwapsTailsAndStaysAPath) {
  const Lattice lat(12, 12, 1.0);
  CostModel m;
  ScoreContext sc;
  sc.reset(lat, m, 1000.0);
  Antibody x, y;
  x.path = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 3}, {5, 3}, {6, 4}, {7, 5}};
  y.path = {{0, 0}, {1, 0}, {2, 1}, {3, 2}, {3, 3}, {3, 4}, {4, 5}, {5, 5}, {6, 5}, {7, 5}};
  sc.score(x);
  sc.score(y);
  DangerArea none;
  none.build(lat, {}, 1);
  Operators ops;
  Rng rng(3, "test.crossover");
  ASSERT_TRUE(ops.crossover(x, y, MutationScope::WholePath, none, sc, rng, false));
  // The only shared interior cell with different successors is (3,3).
  EXPECT_EQ(x.path, (Path{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {3, 4}, {4, 5}, {5, 5}, {6, 5}, {7, 5}}));
  EXPECT_EQ(y.path, (Path{{0, 0}, {1, 0}, {2, 1}, {3, 2}, {3, 3}, {4, 3}, {5, 3}, {6, 4}, {7, 5}}));
  EXPECT_NEAR(x.affinity, evaluate(m, lat, x.path).total, 1e-9);
  // Under DMIA the crossing cell must lie in the danger area.
  DangerArea far;
  const std::vector<Cell> pts = {{10, 10}};
  far.build(lat, pts, 2);
  EXPECT_FALSE(ops.crossover(x, y, MutationScope::DangerArea, far, sc, rng, false));
  EXPECT_FALSE(ops.crossover(x, y, MutationScope::DangerArea, far, sc, rng, true));
}

TEST(Reachability, AgreesWithTheExactPlannerOnConnectedAndCutMaps) {
  // reachable() (the BFS behind status no_path) against the exact planner: dense random maps cut
  // the goal off about half the time; 8-connected moves may not cut a corner, 4-connected have none.
  int connected = 0, cut = 0;
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const Cell start{0, 0}, goal{19, 13};
      const Lattice lat = testing_maps::random_map(20, 14, 0.34, seed, start, goal);
      CostModel m;
      m.connectivity = conn;
      const bool exact = has_path(plan_exact(lat, m, start, goal).status);
      ClonalWorkspace ws;
      SCOPED_TRACE(testing::Message() << "seed " << seed << " eight " << (conn == Connectivity::Eight));
      EXPECT_EQ(reachable(lat, m, start, goal, ws), exact);
      EXPECT_EQ(reachable(lat, m, goal, start, ws), exact);  // the same workspace again: stamps reset
      ++(exact ? connected : cut);
    }
  }
  EXPECT_GT(connected, 10);
  EXPECT_GT(cut, 10);
}

TEST(CloneCounts, Eq4SumsToQ) {
  Rng rng(7, "test.counts");
  std::vector<int> counts;
  for (int trial = 0; trial < 500; ++trial) {
    const int n = rng.uniform_int(1, 12), q = rng.uniform_int(1, 80);
    std::vector<double> fit(static_cast<std::size_t>(n));
    for (double& f : fit) f = rng.bernoulli(0.2) ? 0.0 : rng.uniform();
    clone_counts(fit, q, counts);
    ASSERT_EQ(std::accumulate(counts.begin(), counts.end(), 0), q);
    const double sum = std::accumulate(fit.begin(), fit.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double share = sum > 0 ? q * fit[static_cast<std::size_t>(i)] / sum : double(q) / n;
      EXPECT_LE(std::abs(counts[static_cast<std::size_t>(i)] - share), 1.0);  // rounding only
    }
  }
  clone_counts(std::vector<double>{3.0, 1.0}, 50, counts);
  EXPECT_EQ(counts, (std::vector<int>{38, 12}));  // 37.5 -> 38 (earlier on the tie), 12.5 -> 12
}

}  // namespace
}  // namespace dmiasim
