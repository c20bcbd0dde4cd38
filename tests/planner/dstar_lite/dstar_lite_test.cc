#include "planner/dstar_lite/dstar_lite.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "core/interrupt.h"
#include "core/rng.h"
#include "lattice/footprint.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"

namespace dmiasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;  // F agreement with the exact planner

Lattice random_lattice(Rng& rng, int w, int h, double density) {
  Lattice lat(w, h, 1.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (rng.bernoulli(density)) lat.set_static({x, y}, true);
    }
  }
  return lat;
}

// A serpentine: horizontal walls every 4 rows, each with a 2-cell gap at alternating ends.
Lattice corridor_lattice(int w, int h) {
  Lattice lat(w, h, 1.0);
  int wall = 0;
  for (int y = 3; y < h - 1; y += 4, ++wall) {
    for (int x = 0; x < w; ++x) {
      const bool gap = (wall % 2 == 0) ? x >= w - 2 : x < 2;
      if (!gap) lat.set_static({x, y}, true);
    }
  }
  return lat;
}

Cell random_free_cell(Rng& rng, const Lattice& lat) {
  for (;;) {
    const Cell c{rng.uniform_int(0, lat.width() - 1), rng.uniform_int(0, lat.height() - 1)};
    if (lat.free(c)) return c;
  }
}

CostModel random_model(Rng& rng, Connectivity conn, Metric metric) {
  CostModel m;
  m.connectivity = conn;
  m.metric = metric;
  m.weights.distance = 0.5 + 1.5 * rng.uniform();
  m.weights.turn = rng.bernoulli(0.2) ? 0.0 : 2.0 * rng.uniform();
  m.weights.clearance = rng.bernoulli(0.15) ? 0.0 : 0.1 + 1.9 * rng.uniform();
  return m;
}

PlanRequest request(const Lattice& lat, const CostModel& m, Cell start, Cell goal) {
  return {.lattice = &lat, .cost = &m, .start = start, .goal = goal};
}

void toggle(Lattice& lat, Cell c) {
  if (lat.inside(c)) lat.set_static(c, !lat.is_static(c));
}

void toggle_block(Lattice& lat, Cell centre, int half) {
  for (int dy = -half; dy <= half; ++dy) {
    for (int dx = -half; dx <= half; ++dx) toggle(lat, Cell{centre.x + dx, centre.y + dy});
  }
}

// D* Lite's answer must be the exact optimum, a valid path from start to goal, scored by evaluate().
void expect_matches_exact(const PlanResult& d, const Lattice& lat, const CostModel& m, Cell start, Cell goal,
                          const std::string& where) {
  const PlanResult a = plan_exact(lat, m, start, goal);
  ASSERT_EQ(to_string(d.status), to_string(a.status)) << where;
  if (!has_path(a.status)) {
    EXPECT_TRUE(d.path.empty()) << where;
    return;
  }
  ASSERT_FALSE(d.path.empty()) << where;
  EXPECT_EQ(d.path.front(), start) << where;
  EXPECT_EQ(d.path.back(), goal) << where;
  EXPECT_EQ(to_string(check_path(m, lat, d.path)), to_string(PathCheck::Ok)) << where;
  EXPECT_NEAR(d.cost.total, a.cost.total, kTol) << where;
  EXPECT_EQ(d.cost.total, evaluate(m, lat, d.path).total) << where;
}

// The reference: plain Dijkstra over (cell, incoming direction) using only the cost model's
// move_allowed() and step_cost(). The minimum F over the goal's states (kInf: no path).
double dijkstra_f(const Lattice& lat, const CostModel& m, Cell start, Cell goal) {
  if (start == goal) return 0.0;
  std::vector<double> dist(static_cast<std::size_t>(lat.size()) * 9, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const int s0 = lat.index(start) * 9 + kNoDir;
  dist[static_cast<std::size_t>(s0)] = 0.0;
  q.push({0.0, s0});
  while (!q.empty()) {
    const auto [d, s] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(s)]) continue;
    const Cell a = lat.cell(s / 9);
    if (a == goal) return d;
    for (int dir = 0; dir < 8; ++dir) {
      const Cell b{a.x + kDirX[dir], a.y + kDirY[dir]};
      if (!move_allowed(m, lat, a, b)) continue;
      const double nd = d + step_cost(m, lat, s % 9, dir, b);
      const int t = lat.index(b) * 9 + dir;
      if (nd < dist[static_cast<std::size_t>(t)]) {
        dist[static_cast<std::size_t>(t)] = nd;
        q.push({nd, t});
      }
    }
  }
  return kInf;
}

TEST(DStarLite, Name) { EXPECT_EQ(DStarLitePlanner().name(), "dstar-lite"); }

// D* Lite and A* against the brute-force Dijkstra on the full cost, as the simulation drives
// D* Lite: a static map, moving bodies (dynamic cells) appearing, moving and vanishing, the robot
// stepping along its path. The static map's potential stays valid all along (uses_potential()).
TEST(DStarLite, MatchesBruteForceAndAStarUnderMovingBodies) {
  Rng rng(31, "test.dstar.bodies");
  int checks = 0, with_path = 0;
  for (int map = 0; map < 12; ++map) {
    const int w = rng.uniform_int(12, 40), h = rng.uniform_int(12, 40);
    Lattice lat = random_lattice(rng, w, h, 0.3 * rng.uniform());
    CostModel m = random_model(rng, map % 3 == 0 ? Connectivity::Four : Connectivity::Eight,
                               map % 2 == 0 ? Metric::Octile : Metric::Unit);
    if (map % 4 == 1) m.weights = {1.0, 1.0, 1.0};
    Cell start = random_free_cell(rng, lat);
    const Cell goal = random_free_cell(rng, lat);
    DStarLitePlanner planner;
    planner.set_check_extraction(true);
    PlanResult r = planner.solve(request(lat, m, start, goal));
    for (int step = 0; step < 25; ++step) {
      const std::string where = "map " + std::to_string(map) + " step " + std::to_string(step);
      const double want = dijkstra_f(lat, m, start, goal);
      if (want == kInf) {
        EXPECT_EQ(r.status, PlanStatus::NoPath) << where;
      } else {
        ASSERT_EQ(r.status, PlanStatus::Exact) << where;
        EXPECT_NEAR(r.cost.total, want, kTol) << where;
        ++with_path;
      }
      expect_matches_exact(r, lat, m, start, goal, where);
      if (::testing::Test::HasFatalFailure()) return;
      EXPECT_TRUE(planner.uses_potential()) << where;
      ++checks;
      // Bodies: a few 2x2 blocks, some on the path ahead; the goal cell kept clear.
      std::vector<Cell> bodies;
      const int n = rng.uniform_int(0, 4);
      for (int b = 0; b < n; ++b) {
        Cell c{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
        if (r.path.size() > 3 && rng.bernoulli(0.5)) {
          c = r.path[static_cast<std::size_t>(rng.uniform_int(2, static_cast<int>(r.path.size()) - 1))];
        }
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            const Cell d{c.x + dx, c.y + dy};
            if (lat.inside(d) && d != goal) bodies.push_back(d);
          }
        }
      }
      lat.set_dynamic_cells(bodies);
      if (r.path.size() > 1 && rng.bernoulli(0.5)) start = r.path[1];
      r = planner.solve(request(lat, m, start, goal));
    }
  }
  EXPECT_EQ(checks, 12 * 25);
  EXPECT_GT(with_path, 150);
}

// nav2's inflation band on the static cells (cells of 1 m, robot radius 0.4 m, 3.5 m band).
void add_band(Lattice& lat, double scaling) {
  lat.set_clearance_band(inflation_band(lat.static_cells(), lat.width(), lat.height(), 1.0, 0.4, 3.5, scaling));
}

// With nav2's inflation band every entered cell pays its share of w_clearance. D* Lite's first
// plan and every repair (moving bodies, the robot stepping on) must equal the brute-force
// Dijkstra over step_cost(), and evaluate() of its path its F; the band is static, so the
// repairs keep it and the potential stays in use.
TEST(DStarLite, InflationBandMatchesBruteForceAlongARun) {
  Rng rng(517, "test.dstar.band");
  int checks = 0, with_path = 0, band_on_path = 0;
  for (int map = 0; map < 10; ++map) {
    const int w = rng.uniform_int(12, 36), h = rng.uniform_int(12, 36);
    Lattice lat = random_lattice(rng, w, h, 0.25 * rng.uniform());
    add_band(lat, 0.5 + 2.5 * rng.uniform());
    CostModel m = random_model(rng, map % 3 == 0 ? Connectivity::Four : Connectivity::Eight,
                               map % 2 == 0 ? Metric::Octile : Metric::Unit);
    m.weights.clearance = 0.3 + 2.0 * rng.uniform();
    if (map % 4 == 1) m.weights = {1.0, 1.0, 1.0};
    if (map % 4 == 2) m.weights.turn = 0.0;  // one state per cell
    Cell start = random_free_cell(rng, lat);
    const Cell goal = random_free_cell(rng, lat);
    DStarLitePlanner planner;
    planner.set_check_extraction(true);
    PlanResult r = planner.solve(request(lat, m, start, goal));
    for (int step = 0; step < 15; ++step) {
      const std::string where = "map " + std::to_string(map) + " step " + std::to_string(step);
      const double want = dijkstra_f(lat, m, start, goal);
      if (want == kInf) {
        EXPECT_EQ(r.status, PlanStatus::NoPath) << where;
      } else {
        ASSERT_EQ(r.status, PlanStatus::Exact) << where;
        EXPECT_NEAR(r.cost.total, want, kTol) << where;
        const CostBreakdown b = evaluate(m, lat, r.path);
        EXPECT_EQ(b.total, r.cost.total) << where;
        if (b.band > 0.0) ++band_on_path;
        ++with_path;
      }
      expect_matches_exact(r, lat, m, start, goal, where);
      if (::testing::Test::HasFatalFailure()) return;
      EXPECT_TRUE(planner.uses_potential()) << where;
      ++checks;
      std::vector<Cell> bodies;
      for (int b = rng.uniform_int(0, 4); b > 0; --b) {
        Cell c{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
        if (r.path.size() > 3 && rng.bernoulli(0.5)) {
          c = r.path[static_cast<std::size_t>(rng.uniform_int(2, static_cast<int>(r.path.size()) - 1))];
        }
        if (c != goal) bodies.push_back(c);
      }
      lat.set_dynamic_cells(bodies);
      if (r.path.size() > 1 && rng.bernoulli(0.5)) start = r.path[1];
      r = planner.solve(request(lat, m, start, goal));
    }
  }
  EXPECT_EQ(checks, 10 * 15);
  EXPECT_GT(with_path, 100);
  EXPECT_GT(band_on_path, 60);
}

// The edge costs it keeps price the band exactly as step_cost() does, and a lattice given another
// band (or none) is searched afresh, not repaired with the old band's costs.
TEST(DStarLite, BandEdgeCostsAndANewBandStartsAfresh) {
  Rng rng(518, "test.dstar.band.edges");
  Lattice lat = random_lattice(rng, 20, 20, 0.2);
  add_band(lat, 1.0);
  CostModel m;
  m.weights = {1.0, 0.5, 2.0};
  const Cell start = random_free_cell(rng, lat), goal = random_free_cell(rng, lat);
  DStarLitePlanner planner;
  planner.solve(request(lat, m, start, goal));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      for (int in = 0; in <= kNoDir; ++in) {
        for (int d = 0; d < 8; ++d) {
          const Cell a{x, y}, b{x + kDirX[d], y + kDirY[d]};
          const double want = move_allowed(m, lat, a, b) ? step_cost(m, lat, in, d, b) : kInf;
          ASSERT_EQ(planner.edge_cost(a, in, d), want) << x << "," << y << " in " << in << " d " << d;
        }
      }
    }
  }
  for (const double scaling : {3.0, 0.3}) {
    add_band(lat, scaling);
    const PlanResult r = planner.solve(request(lat, m, start, goal));
    const double want = dijkstra_f(lat, m, start, goal);
    ASSERT_NE(want, kInf) << scaling;
    ASSERT_EQ(r.status, PlanStatus::Exact) << scaling;
    EXPECT_NEAR(r.cost.total, want, kTol) << scaling;
    // Afresh: the expansions of a new planner's first plan (kept, the search would expand nothing).
    DStarLitePlanner fresh;
    const PlanResult f = fresh.solve(request(lat, m, start, goal));
    EXPECT_EQ(r.iterations, f.iterations) << scaling;
    EXPECT_EQ(r.path, f.path) << scaling;
  }
  Lattice bare = lat;
  bare.set_clearance_band({});
  const PlanResult r = planner.solve(request(bare, m, start, goal));
  const double want = dijkstra_f(bare, m, start, goal);
  ASSERT_NE(want, kInf);
  ASSERT_EQ(r.status, PlanStatus::Exact);
  EXPECT_NEAR(r.cost.total, want, kTol);
  DStarLitePlanner fresh;
  EXPECT_EQ(r.iterations, fresh.solve(request(bare, m, start, goal)).iterations);
}

// A cell of the static map that becomes free invalidates the potential: the keys fall back to the
// octile h, and the answers stay exact.
TEST(DStarLite, FreedStaticCellDropsThePotential) {
  Lattice lat(30, 20, 1.0);
  for (int y = 0; y < 17; ++y) lat.set_static({15, y}, true);  // a wall with a gap at the top
  CostModel m;
  m.metric = Metric::Octile;
  const Cell start{2, 2}, goal{27, 2};
  DStarLitePlanner planner;
  PlanResult r = planner.solve(request(lat, m, start, goal));
  expect_matches_exact(r, lat, m, start, goal, "wall");
  EXPECT_TRUE(planner.uses_potential());
  lat.add_dynamic(lat.index({15, 18}));  // a body in the gap: only costs rise
  r = planner.solve(request(lat, m, start, goal));
  expect_matches_exact(r, lat, m, start, goal, "body in the gap");
  EXPECT_TRUE(planner.uses_potential());
  lat.set_static({15, 2}, false);  // a hole in the wall: a cheaper path than the potential knew
  r = planner.solve(request(lat, m, start, goal));
  expect_matches_exact(r, lat, m, start, goal, "hole");
  EXPECT_FALSE(planner.uses_potential());
  EXPECT_LT(r.cost.total, 40.0);
  DStarLitePlanner fresh;
  expect_matches_exact(fresh.solve(request(lat, m, start, goal)), lat, m, start, goal, "fresh");
  EXPECT_TRUE(fresh.uses_potential());
}

TEST(DStarLite, EdgeCostsAgreeWithCostModel) {
  Rng rng(7, "test.dstar.edges");
  for (int round = 0; round < 8; ++round) {
    const Connectivity conn = round % 2 ? Connectivity::Four : Connectivity::Eight;
    const Metric metric = (round / 2) % 2 ? Metric::Octile : Metric::Unit;
    const CostModel m = random_model(rng, conn, metric);
    Lattice lat = random_lattice(rng, 12, 9, 0.3);
    const Cell start = random_free_cell(rng, lat), goal = random_free_cell(rng, lat);
    DStarLitePlanner planner;
    for (int change = 0; change < 3; ++change) {
      planner.solve(request(lat, m, start, goal));
      if (start == goal) break;
      for (int y = 0; y < lat.height(); ++y) {
        for (int x = 0; x < lat.width(); ++x) {
          const Cell a{x, y};
          for (int in = 0; in <= kNoDir; ++in) {
            for (int d = 0; d < 8; ++d) {
              const Cell b{x + kDirX[d], y + kDirY[d]};
              const double want = move_allowed(m, lat, a, b) ? step_cost(m, lat, in, d, b) : kInf;
              ASSERT_EQ(planner.edge_cost(a, in, d), want) << x << "," << y << " in " << in << " dir " << d;
            }
          }
        }
      }
      for (int k = 0; k < 6; ++k) toggle(lat, random_free_cell(rng, lat));
      if (lat.occupied(goal)) toggle(lat, goal);
    }
  }
}

TEST(DStarLite, MatchesAStarFromScratch) {
  Rng rng(11, "test.dstar.scratch");
  for (int round = 0; round < 24; ++round) {
    const CostModel m = random_model(rng, round % 2 ? Connectivity::Four : Connectivity::Eight,
                                     (round / 2) % 2 ? Metric::Octile : Metric::Unit);
    const Lattice lat = random_lattice(rng, rng.uniform_int(8, 40), rng.uniform_int(8, 40), 0.25);
    const Cell start = random_free_cell(rng, lat), goal = random_free_cell(rng, lat);
    DStarLitePlanner planner;
    expect_matches_exact(planner.solve(request(lat, m, start, goal)), lat, m, start, goal,
                         "round " + std::to_string(round));
  }
}

// With w_distance = 0 a move away from obstacles costs nothing: the potential's Dijkstra cannot
// use bands a cheapest move wide and takes its binary heap instead. Its keys must still give the
// brute force's optimum, with the potential in use.
TEST(DStarLite, MovesThatCostNothingMatchBruteForce) {
  Rng rng(23, "test.dstar.zero-distance");
  for (int round = 0; round < 16; ++round) {
    CostModel m;
    m.connectivity = round % 2 ? Connectivity::Four : Connectivity::Eight;
    m.metric = Metric::Octile;
    m.weights.distance = 0.0;
    m.weights.turn = round % 4 < 2 ? 0.0 : 0.5 + rng.uniform();
    m.weights.clearance = 0.5 + rng.uniform();
    const Lattice lat = random_lattice(rng, rng.uniform_int(8, 30), rng.uniform_int(8, 30), 0.2);
    const Cell start = random_free_cell(rng, lat), goal = random_free_cell(rng, lat);
    const std::string where = "round " + std::to_string(round);
    DStarLitePlanner planner;
    const PlanResult d = planner.solve(request(lat, m, start, goal));
    EXPECT_TRUE(planner.uses_potential()) << where;
    const double f = dijkstra_f(lat, m, start, goal);
    if (f == kInf) {
      EXPECT_TRUE(d.path.empty()) << where;
      continue;
    }
    ASSERT_FALSE(d.path.empty()) << where << " " << to_string(d.status) << " f " << f;
    EXPECT_EQ(to_string(check_path(m, lat, d.path)), to_string(PathCheck::Ok)) << where;
    EXPECT_EQ(d.path.front(), start) << where;
    EXPECT_EQ(d.path.back(), goal) << where;
    EXPECT_NEAR(d.cost.total, f, kTol) << where;
  }
}

TEST(DStarLite, InvalidRequestsAsAStar) {
  Lattice lat(10, 10, 1.0);
  lat.set_static({5, 5}, true);
  const CostModel m;
  DStarLitePlanner planner;
  EXPECT_EQ(planner.solve(request(lat, m, {-1, 0}, {3, 3})).status, PlanStatus::InvalidStart);
  EXPECT_EQ(planner.solve(request(lat, m, {0, 0}, {10, 3})).status, PlanStatus::InvalidGoal);
  EXPECT_EQ(planner.solve(request(lat, m, {0, 0}, {5, 5})).status, PlanStatus::InvalidGoal);
  const PlanResult same = planner.solve(request(lat, m, {2, 2}, {2, 2}));
  EXPECT_EQ(same.status, PlanStatus::Exact);
  const Path only_start = {Cell{2, 2}};
  EXPECT_EQ(same.path, only_start);
  // The robot's own cell may be occupied.
  const PlanResult from_occupied = planner.solve(request(lat, m, {5, 5}, {8, 8}));
  expect_matches_exact(from_occupied, lat, m, {5, 5}, {8, 8}, "occupied start");
}

TEST(DStarLite, NoChangeGivesSamePathWithoutExpansions) {
  Rng rng(3, "test.dstar.nochange");
  const Lattice lat = random_lattice(rng, 48, 48, 0.2);
  const CostModel m;
  const Cell start{0, 0}, goal{47, 47};
  Lattice clear = lat;
  clear.set_static(start, false);
  clear.set_static(goal, false);
  DStarLitePlanner planner;
  const PlanResult first = planner.solve(request(clear, m, start, goal));
  ASSERT_EQ(first.status, PlanStatus::Exact);
  EXPECT_GT(first.iterations, 100);
  const PlanResult again = planner.solve(request(clear, m, start, goal));
  EXPECT_EQ(again.status, PlanStatus::Exact);
  EXPECT_EQ(again.path, first.path);
  EXPECT_EQ(again.iterations, 0);
}

TEST(DStarLite, ChangeOnPathTriggersDetour) {
  Lattice lat(20, 20, 1.0);
  CostModel m;
  m.weights = {1.0, 0.5, 0.25};
  const Cell start{2, 10}, goal{17, 10};
  DStarLitePlanner planner;
  const PlanResult before = planner.solve(request(lat, m, start, goal));
  ASSERT_EQ(before.status, PlanStatus::Exact);
  ASSERT_EQ(before.path.size(), 16u);  // straight along y = 10
  const Cell blocked{10, 10};
  ASSERT_NE(std::find(before.path.begin(), before.path.end(), blocked), before.path.end());
  lat.set_static(blocked, true);
  const PlanResult after = planner.solve(request(lat, m, start, goal));
  ASSERT_EQ(after.status, PlanStatus::Exact);
  EXPECT_EQ(std::find(after.path.begin(), after.path.end(), blocked), after.path.end());
  EXPECT_GT(after.cost.total, before.cost.total);
  EXPECT_GT(after.iterations, 0);
  // Against a fresh search on the octile h (the repair's keys come from the potential of the map
  // before the change, which does not know the new cell): a fresh search with its own, up to
  // date, potential is about as cheap as this repair here (910 expansions against 928).
  DStarLitePlanner fresh;
  fresh.set_potential(false);
  const long scratch = fresh.solve(request(lat, m, start, goal)).iterations;
  EXPECT_LE(after.iterations, scratch);
  expect_matches_exact(after, lat, m, start, goal, "detour");
  // Removing the obstacle gives the straight path back.
  lat.set_static(blocked, false);
  const PlanResult restored = planner.solve(request(lat, m, start, goal));
  EXPECT_EQ(restored.path, before.path);
  // An obstacle right in front of the robot (D* Lite's home ground): a small local repair.
  const Cell ahead{4, 10};
  lat.set_static(ahead, true);
  const PlanResult near = planner.solve(request(lat, m, start, goal));
  expect_matches_exact(near, lat, m, start, goal, "near detour");
  EXPECT_EQ(std::find(near.path.begin(), near.path.end(), ahead), near.path.end());
  DStarLitePlanner fresh_near;
  const long scratch_near = fresh_near.solve(request(lat, m, start, goal)).iterations;
  EXPECT_LT(near.iterations * 4, scratch_near);
}

TEST(DStarLite, MovingStartAlongPathIsCheap) {
  Rng rng(5, "test.dstar.move");
  Lattice lat = random_lattice(rng, 64, 64, 0.2);
  const CostModel m;
  const Cell goal{60, 60};
  lat.set_static(goal, false);
  lat.set_static({2, 2}, false);
  DStarLitePlanner planner;
  PlanResult r = planner.solve(request(lat, m, {2, 2}, goal));
  ASSERT_EQ(r.status, PlanStatus::Exact);
  const long first = r.iterations;
  long moves = 0, replan_expansions = 0;
  while (r.path.size() > 2 && moves < 40) {
    const Cell next = r.path[1];
    r = planner.solve(request(lat, m, next, goal));
    expect_matches_exact(r, lat, m, next, goal, "move " + std::to_string(moves));
    ++moves;
    replan_expansions += r.iterations;
  }
  ASSERT_GT(moves, 20);
  EXPECT_LT(replan_expansions / moves, first / 20);  // on average well under 5% of a fresh search
}

TEST(DStarLite, NoPathThenOpened) {
  Lattice lat(16, 12, 1.0);
  for (int y = 0; y < 12; ++y) lat.set_static({8, y}, true);
  const CostModel m;
  DStarLitePlanner planner;
  const Cell start{2, 6}, goal{13, 6};
  EXPECT_EQ(planner.solve(request(lat, m, start, goal)).status, PlanStatus::NoPath);
  EXPECT_EQ(planner.solve(request(lat, m, start, goal)).status, PlanStatus::NoPath);
  lat.set_static({8, 3}, false);
  expect_matches_exact(planner.solve(request(lat, m, start, goal)), lat, m, start, goal, "opened");
  lat.set_static({8, 3}, true);
  EXPECT_EQ(planner.solve(request(lat, m, start, goal)).status, PlanStatus::NoPath);
}

TEST(DStarLite, TimeoutResumesOnNextCall) {
  Rng rng(9, "test.dstar.timeout");
  Lattice lat = random_lattice(rng, 40, 40, 0.2);
  const CostModel m;
  const Cell start{1, 1}, goal{38, 38};
  lat.set_static(start, false);
  lat.set_static(goal, false);
  DStarLitePlanner planner;
  PlanRequest req = request(lat, m, start, goal);
  req.termination.max_iterations = 50;
  const PlanResult cut = planner.solve(req);
  EXPECT_EQ(cut.status, PlanStatus::Timeout);
  EXPECT_EQ(cut.iterations, 50);
  long total = cut.iterations;
  PlanResult r;
  for (int i = 0; i < 1000; ++i) {
    r = planner.solve(req);
    total += r.iterations;
    if (r.status != PlanStatus::Timeout) break;
  }
  expect_matches_exact(r, lat, m, start, goal, "resumed");
  DStarLitePlanner fresh;
  EXPECT_EQ(fresh.solve(request(lat, m, start, goal)).iterations, total);
}

// SIGINT/SIGTERM (here request_interrupt()) stops the search at its first poll, before any
// expansion, with Timeout; once cleared, the next call finishes the search with the optimum.
TEST(DStarLite, InterruptGivesTimeoutAtOnceAndResumes) {
  struct Clear {
    ~Clear() { clear_interrupt(); }
  } clear;
  Rng rng(9, "test.dstar.interrupt");
  Lattice lat = random_lattice(rng, 64, 64, 0.2);
  const CostModel m;
  const Cell start{1, 1}, goal{62, 62};
  lat.set_static(start, false);
  lat.set_static(goal, false);
  DStarLitePlanner planner;
  const PlanRequest req = request(lat, m, start, goal);
  request_interrupt(SIGINT);
  const PlanResult cut = planner.solve(req);
  EXPECT_EQ(cut.status, PlanStatus::Timeout);
  EXPECT_EQ(cut.iterations, 0);
  clear_interrupt();
  const PlanResult r = planner.solve(req);
  expect_matches_exact(r, lat, m, start, goal, "after the interrupt");
  EXPECT_GT(r.iterations, 1024);  // the search was far from done when it was stopped
}

TEST(DStarLite, NewGoalOrSizeOrModelResets) {
  Rng rng(13, "test.dstar.reset");
  Lattice lat = random_lattice(rng, 30, 30, 0.2);
  CostModel m;
  const Cell start{0, 0}, g1{29, 29}, g2{29, 0};
  for (Cell c : {start, g1, g2}) lat.set_static(c, false);
  DStarLitePlanner planner;
  expect_matches_exact(planner.solve(request(lat, m, start, g1)), lat, m, start, g1, "g1");
  expect_matches_exact(planner.solve(request(lat, m, start, g2)), lat, m, start, g2, "g2");
  m.weights.turn = 3.0;
  expect_matches_exact(planner.solve(request(lat, m, start, g2)), lat, m, start, g2, "model");
  m.connectivity = Connectivity::Four;
  expect_matches_exact(planner.solve(request(lat, m, start, g2)), lat, m, start, g2, "four");
  Lattice small(20, 20, 1.0);
  const Cell g3{19, 19};
  expect_matches_exact(planner.solve(request(small, m, start, g3)), small, m, start, g3, "size");
  // Searches from scratch: the first plan, the new goal, the new model twice, the new size (the
  // planner never searched afresh otherwise: the repairs are counted apart).
  EXPECT_EQ(planner.fresh_searches(), 5);
  planner.reset();
  EXPECT_EQ(planner.total_expansions(), 0);
  const long again = planner.solve(request(small, m, start, g3)).iterations;
  EXPECT_EQ(planner.fresh_searches(), 6);  // reset() forgot the search: the next one is fresh
  DStarLitePlanner fresh;
  EXPECT_EQ(fresh.solve(request(small, m, start, g3)).iterations, again);
  EXPECT_EQ(fresh.fresh_searches(), 1);
  // A repair (a changed cell, a moved start) is not a fresh search.
  small.set_static(Cell{10, 10}, true);
  const Cell moved{1, 1};
  expect_matches_exact(fresh.solve(request(small, m, moved, g3)), small, m, moved, g3, "repair");
  EXPECT_EQ(fresh.fresh_searches(), 1);
}

// The planner reads changes from the lattice's history when it reaches back to the last call,
// else it diffs the whole occupancy. Both must see every change: a copy with the same revision
// but other cells (a new lineage), and more flips than the history keeps.
TEST(DStarLite, SeesChangesThroughCopiesAndLongHistories) {
  CostModel m;
  m.connectivity = Connectivity::Eight;
  m.weights = {1.0, 1.0, 1.0};
  const Cell start{1, 1}, goal{30, 30};
  Lattice lat(32, 32, 1.0);
  DStarLitePlanner planner;
  planner.set_check_extraction(true);
  expect_matches_exact(planner.solve(request(lat, m, start, goal)), lat, m, start, goal, "initial");
  // Same revision, different cells: only the lineage tells them apart.
  Lattice other(32, 32, 1.0);
  for (int k = 0; k < 10; ++k) other.set_static({5 + k, 5 + k}, true);
  Lattice same_rev(32, 32, 1.0);
  for (int k = 0; k < 10; ++k) same_rev.set_static({20, 10 + k}, true);
  ASSERT_EQ(other.revision(), same_rev.revision());
  expect_matches_exact(planner.solve(request(other, m, start, goal)), other, m, start, goal, "other");
  expect_matches_exact(planner.solve(request(same_rev, m, start, goal)), same_rev, m, start, goal, "same revision");
  // Thousands of flips between two calls (past the history's cap), ending in a new wall.
  for (int round = 0; round < 40; ++round) {
    for (int x = 0; x < 28; ++x) same_rev.set_static({x, 16}, round % 2 == 0);
  }
  for (int x = 0; x < 28; ++x) same_rev.set_static({x, 16}, true);
  expect_matches_exact(planner.solve(request(same_rev, m, start, goal)), same_rev, m, start, goal, "long history");
  // And a few flips, read from the history.
  same_rev.set_static({28, 16}, true);
  same_rev.set_static({10, 16}, false);
  expect_matches_exact(planner.solve(request(same_rev, m, start, goal)), same_rev, m, start, goal, "short history");
}

// A run like the benchmark's: the robot walks its path, blocks land on the path ahead and are
// lifted again, and every replan must cost what A* from scratch costs. The repairs queue keys
// below the queue's last minimum, so both parts of the queue (key_queue.h) are used.
TEST(DStarLite, BothQueuePartsAgreeWithAStarAlongARun) {
  for (const double density : {0.0, 0.1}) {
    Rng rng(77, "test.dstar.split");
    Lattice lat = density > 0 ? random_lattice(rng, 160, 160, density) : Lattice(160, 160, 1.0);
    const Cell goal{150, 150};
    Cell start{4, 4};
    lat.set_static(start, false);
    lat.set_static(goal, false);
    CostModel m;
    m.connectivity = Connectivity::Eight;
    m.weights = {1.0, 1.0, 1.0};
    DStarLitePlanner planner;
    planner.set_check_extraction(true);
    PlanResult r = planner.solve(request(lat, m, start, goal));
    std::size_t most_low = 0;
    std::vector<std::vector<Cell>> live;
    for (int step = 0; step < 60 && has_path(r.status) && r.path.size() > 16; ++step) {
      start = r.path[2];
      if (live.size() >= 2) {
        for (Cell c : live.front()) lat.set_static(c, false);
        live.erase(live.begin());
      }
      const Cell centre = r.path[10];
      std::vector<Cell> placed;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell c{centre.x + dx, centre.y + dy};
          if (!lat.inside(c) || lat.occupied(c) || c == start || c == goal) continue;
          lat.set_static(c, true);
          placed.push_back(c);
        }
      }
      live.push_back(placed);
      r = planner.solve(request(lat, m, start, goal));
      expect_matches_exact(r, lat, m, start, goal, "density " + std::to_string(density) + " step " + std::to_string(step));
      if (::testing::Test::HasFatalFailure()) return;
      most_low = std::max(most_low, planner.low_queue_size());
    }
    EXPECT_GT(most_low, 0u) << "the low part of the queue was never used (density " << density << ")";
  }
}

// The differential test: many random changes, each followed by an incremental replan that must
// agree with a from-scratch A* on the same lattice.
struct MapCase {
  std::string kind;  // "random", "corridor", "open"
  Connectivity conn;
  Metric metric;
};

class DStarLiteDifferential : public ::testing::TestWithParam<MapCase> {};

TEST_P(DStarLiteDifferential, AgreesWithAStarAfterEveryChange) {
  const MapCase mc = GetParam();
  long checks = 0, incremental_expansions = 0, scratch_expansions = 0;
  for (int map = 0; map < 3; ++map) {
    Rng rng(1000 + static_cast<std::uint64_t>(map),
            "test.dstar.diff." + mc.kind + std::to_string(int(mc.conn)) + std::string(to_string(mc.metric)));
    Lattice lat;
    if (mc.kind == "random") {
      const int size = rng.uniform_int(24, 64);
      lat = random_lattice(rng, size, rng.uniform_int(24, 64), 0.2 + 0.1 * rng.uniform());
    } else if (mc.kind == "corridor") {
      lat = corridor_lattice(rng.uniform_int(24, 48), rng.uniform_int(24, 40));
    } else {
      lat = Lattice(rng.uniform_int(24, 48), rng.uniform_int(24, 48), 1.0);
    }
    const CostModel m = random_model(rng, mc.conn, mc.metric);
    Cell start = random_free_cell(rng, lat);
    const Cell goal = random_free_cell(rng, lat);
    DStarLitePlanner planner;
    planner.set_check_extraction(true);  // the kept best moves must give the full search's path
    PlanResult r = planner.solve(request(lat, m, start, goal));
    expect_matches_exact(r, lat, m, start, goal, mc.kind + " initial");
    for (int change = 0; change < 60; ++change) {
      const std::string where = mc.kind + " map " + std::to_string(map) + " change " + std::to_string(change);
      if (rng.bernoulli(0.3) && r.path.size() > 1) {
        start = r.path[1];  // the robot steps along its path
      }
      const int blocks = rng.bernoulli(0.2) ? rng.uniform_int(2, 4) : 1;
      for (int b = 0; b < blocks; ++b) {
        Cell centre;
        if (r.path.size() > 2 && rng.bernoulli(0.4)) {
          centre = r.path[static_cast<std::size_t>(rng.uniform_int(1, static_cast<int>(r.path.size()) - 1))];
        } else {
          centre = {rng.uniform_int(0, lat.width() - 1), rng.uniform_int(0, lat.height() - 1)};
        }
        toggle_block(lat, centre, rng.uniform_int(0, 1));
      }
      // Mostly keep the goal free; now and then leave it covered (both planners say InvalidGoal).
      if (lat.occupied(goal) && rng.bernoulli(0.8)) lat.set_static(goal, false);
      r = planner.solve(request(lat, m, start, goal));
      expect_matches_exact(r, lat, m, start, goal, where + " start " + std::to_string(start.x) + "," +
                           std::to_string(start.y) + (lat.occupied(start) ? " occupied" : " free") + " goal " +
                           std::to_string(goal.x) + "," + std::to_string(goal.y));
      if (::testing::Test::HasFatalFailure()) return;
      ++checks;
      if (has_path(r.status)) {
        incremental_expansions += r.iterations;
        // Against a fresh search on the octile h. A fresh search on its own potential (from this
        // start, knowing the cells made static since) is not always dearer than the repair: on
        // 2 of these 8 map sets as clang draws them, the repairs cost more in total.
        DStarLitePlanner fresh;
        fresh.set_potential(false);
        scratch_expansions += fresh.solve(request(lat, m, start, goal)).iterations;
      }
    }
  }
  EXPECT_EQ(checks, 180);
  // Incremental repairs must cost less than searching again (statistically, over all changes).
  EXPECT_LT(incremental_expansions, scratch_expansions);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, DStarLiteDifferential,
    ::testing::Values(MapCase{"random", Connectivity::Eight, Metric::Unit},
                      MapCase{"random", Connectivity::Eight, Metric::Octile},
                      MapCase{"random", Connectivity::Four, Metric::Unit},
                      MapCase{"random", Connectivity::Four, Metric::Octile},
                      MapCase{"corridor", Connectivity::Eight, Metric::Octile},
                      MapCase{"corridor", Connectivity::Four, Metric::Unit},
                      MapCase{"open", Connectivity::Eight, Metric::Unit},
                      MapCase{"open", Connectivity::Four, Metric::Octile}),
    [](const ::testing::TestParamInfo<MapCase>& param_info) {
      const MapCase& p = param_info.param;
      return p.kind + "_" + (p.conn == Connectivity::Eight ? "8" : "4") + "_" + std::string(to_string(p.metric));
    });

}  // namespace
}  // namespace dmiasim
