#include "planner/astar/astar.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include "core/interrupt.h"
#include "core/rng.h"
#include "lattice/footprint.h"
#include "lattice/lattice.h"
#include "scenario/rosmap.h"

namespace dmiasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The reference: plain Dijkstra over (cell, incoming direction) using only the cost model's
// move_allowed() and step_cost(). Returns the minimum F over the goal's states (kInf: no path).
double dijkstra_f(const Lattice& lat, const CostModel& m, Cell start, Cell goal) {
  if (start == goal) return 0.0;
  const int n = lat.size();
  std::vector<double> dist(static_cast<std::size_t>(n) * 9, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const int s0 = lat.index(start) * 9 + kNoDir;
  dist[s0] = 0.0;
  q.push({0.0, s0});
  while (!q.empty()) {
    const auto [d, s] = q.top();
    q.pop();
    if (d > dist[s]) continue;
    const Cell a = lat.cell(s / 9);
    if (a == goal) return d;
    for (int dir = 0; dir < 8; ++dir) {
      const Cell b{a.x + kDirX[dir], a.y + kDirY[dir]};
      if (!move_allowed(m, lat, a, b)) continue;
      const double nd = d + step_cost(m, lat, s % 9, dir, b);
      const int t = lat.index(b) * 9 + dir;
      if (nd < dist[t]) {
        dist[t] = nd;
        q.push({nd, t});
      }
    }
  }
  return kInf;
}

Lattice random_lattice(Rng& rng, int w, int h, double density) {
  Lattice lat(w, h, 1.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (rng.bernoulli(density)) lat.set_static({x, y}, true);
    }
  }
  return lat;
}

// The request of one query on `lat` under `m`, with no caps.
PlanRequest query(const Lattice& lat, const CostModel& m, Cell start, Cell goal) {
  return {.lattice = &lat, .cost = &m, .start = start, .goal = goal};
}

// Checks `r` against the brute force's optimum `want` (kInf: no path): then NoPath and no path;
// else an exact status, F within `tol` of it and a path the cost model accepts. Returns whether
// `r` is such an exact path, which the caller counts and may check further.
bool expect_brute_force_optimum(const PlanResult& r, double want, const CostModel& m, const Lattice& lat, double tol,
                                int trial) {
  if (want == kInf) {
    EXPECT_EQ(r.status, PlanStatus::NoPath) << "trial " << trial;
    EXPECT_TRUE(r.path.empty()) << "trial " << trial;
    return false;
  }
  if (r.status != PlanStatus::Exact) {
    ADD_FAILURE() << "trial " << trial << ": not an exact result, F* = " << want;
    return false;
  }
  EXPECT_NEAR(r.cost.total, want, tol) << "trial " << trial;
  EXPECT_EQ(check_path(m, lat, r.path), PathCheck::Ok) << "trial " << trial;
  return true;
}

double random_weight(Rng& rng) {
  // A third of the weights are zero, so that the collapsed (no-turn) search is exercised too.
  if (rng.uniform() < 0.33) return 0.0;
  return rng.uniform_int(0, 1) ? double(rng.uniform_int(1, 3)) : 0.1 + 2.0 * rng.uniform();
}

TEST(AStar, MatchesBruteForceDijkstraOnRandomLattices) {
  Rng rng(2024, "test.astar.random");
  AStarPlanner planner;  // one planner for all queries: its buffers are reused across sizes
  int with_path = 0, no_path = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int w = rng.uniform_int(2, 10), h = rng.uniform_int(2, 10);
    const Lattice lat = random_lattice(rng, w, h, 0.45 * rng.uniform());
    CostModel m;
    m.connectivity = rng.uniform_int(0, 1) ? Connectivity::Eight : Connectivity::Four;
    m.metric = rng.uniform_int(0, 1) ? Metric::Octile : Metric::Unit;
    m.weights = {0.1 + 2.0 * rng.uniform(), random_weight(rng), random_weight(rng)};
    if (trial % 7 == 0) m.weights.distance = 1.0;
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};  // may be occupied
    Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal)) continue;
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = planner.solve(req);
    const double want = dijkstra_f(lat, m, start, goal);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9, trial)) {
      if (want == kInf) ++no_path;
      continue;
    }
    ++with_path;
    ASSERT_FALSE(r.path.empty());
    EXPECT_EQ(r.path.front(), start);
    EXPECT_EQ(r.path.back(), goal);
    EXPECT_DOUBLE_EQ(evaluate(m, lat, r.path).total, r.cost.total);
    if (start != goal) {
      EXPECT_GE(r.iterations, 1);
    }
  }
  EXPECT_GT(with_path, 300);
  EXPECT_GT(no_path, 20);
}

// Larger lattices with non-integral weights and weighted turns: the two-phase search with the
// turn term in its heuristic and the level queue (many f levels, several laps of its ring).
TEST(AStar, TurnWeightedOctileMatchesBruteForceOnLargerLattices) {
  Rng rng(4048, "test.astar.turns.large");
  AStarPlanner planner;
  int with_path = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = rng.uniform_int(20, 48), h = rng.uniform_int(20, 48);
    const Lattice lat = random_lattice(rng, w, h, 0.35 * rng.uniform());
    CostModel m;
    m.connectivity = trial % 4 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = trial % 3 == 0 ? Metric::Unit : Metric::Octile;
    m.weights = {0.3 + 1.7 * rng.uniform(), 0.05 + 2.0 * rng.uniform(), trial % 5 == 0 ? 0.0 : 0.1 + 2.0 * rng.uniform()};
    if (trial % 2 == 0) m.weights = {1.0, 1.0, 1.0};
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal)) continue;
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = planner.solve(req);
    const double want = dijkstra_f(lat, m, start, goal);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9, trial)) continue;
    ++with_path;
  }
  EXPECT_GT(with_path, 25);
}

// The turn-weighted backward pass takes unsorted bands half a cheapest move wide when every move
// costs something and a move spans few bands, else the sorted bands; both must give the optimum,
// and so must the forward search's pool of records, its bound and its skipped expansions, with one
// planner reused over lattices that grow and shrink (the pool's index cleared between solves).
// Weights: moves that cost nothing (w_distance = 0), a clearance weight that dwarfs the moves (a
// move would span over 4096 unsorted bands), and ordinary fractional ones.
TEST(AStar, TurnWeightedBackwardQueuesAndPooledRecordsMatchBruteForce) {
  Rng rng(6113, "test.astar.turns.backward-queues");
  AStarPlanner planner;
  int with_path = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = rng.uniform_int(8, 40), h = rng.uniform_int(8, 40);
    const Lattice lat = random_lattice(rng, w, h, 0.3 * rng.uniform());
    CostModel m;
    m.connectivity = trial % 4 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = trial % 5 == 0 ? Metric::Unit : Metric::Octile;
    switch (trial % 3) {
      case 0: m.weights = {0.0, 0.1 + rng.uniform(), 0.1 + 2.0 * rng.uniform()}; break;
      case 1: m.weights = {1e-3 * (1.0 + rng.uniform()), 0.5 + rng.uniform(), 3.0 + rng.uniform()}; break;
      default: m.weights = {0.3 + rng.uniform(), 0.1 + 2.0 * rng.uniform(), 0.1 + 2.0 * rng.uniform()}; break;
    }
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal)) continue;
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = planner.solve(req);
    const double want = dijkstra_f(lat, m, start, goal);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9 * (1.0 + want), trial)) continue;
    ++with_path;
    // A fresh planner gives the same path and expansions as the reused one.
    const PlanResult fresh = AStarPlanner{}.solve(req);
    EXPECT_EQ(fresh.path, r.path) << "trial " << trial;
    EXPECT_EQ(fresh.iterations, r.iterations) << "trial " << trial;
  }
  EXPECT_GT(with_path, 35);
}

// nav2's inflation band on the static cells of `lat` (cells of 1 m, the robot's radius 0.4 m,
// the band 3.5 m wide), set on the lattice: the clearance term then prices every entered cell.
void add_band(Lattice& lat, double scaling) {
  lat.set_clearance_band(inflation_band(lat.static_cells(), lat.width(), lat.height(), 1.0, 0.4, 3.5, scaling));
}

// With a band the clearance charges are fractions of w_clearance: A* must still return the
// optimum of F = the brute-force Dijkstra over step_cost(), whatever the weights (integral ones
// included, which leave Dial's buckets for the exact non-integral queues), with moving bodies
// (their neighbours pay the full weight, the band stays the static map's).
TEST(AStar, InflationBandMatchesBruteForce) {
  Rng rng(7171, "test.astar.band");
  AStarPlanner planner;
  int with_path = 0, band_mattered = 0;
  for (int trial = 0; trial < 160; ++trial) {
    const int w = rng.uniform_int(6, 32), h = rng.uniform_int(6, 32);
    Lattice lat = random_lattice(rng, w, h, 0.25 * rng.uniform());
    add_band(lat, 0.5 + 2.5 * rng.uniform());
    if (trial % 3 == 0) {
      std::vector<Cell> bodies;
      for (int b = rng.uniform_int(1, 6); b > 0; --b) bodies.push_back({rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)});
      lat.set_dynamic_cells(bodies);
    }
    CostModel m;
    m.connectivity = trial % 4 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = trial % 3 == 1 ? Metric::Unit : Metric::Octile;
    m.weights = {0.2 + 1.8 * rng.uniform(), trial % 2 == 0 ? 0.0 : 0.1 + 2.0 * rng.uniform(), 0.2 + 3.0 * rng.uniform()};
    if (trial % 5 == 0) m.weights = {1.0, trial % 2 == 0 ? 0.0 : 1.0, 1.0};  // integral weights
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal) || start == goal) continue;
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = planner.solve(req);
    const double want = dijkstra_f(lat, m, start, goal);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9, trial)) continue;
    ++with_path;
    const CostBreakdown b = evaluate(m, lat, r.path);
    EXPECT_TRUE(b.banded);
    EXPECT_NEAR(b.total, r.cost.total, 1e-12) << "trial " << trial;
    // The same lattice without its band: a different optimum wherever the band was on the way.
    Lattice bare = lat;
    bare.set_clearance_band({});
    req.lattice = &bare;
    const PlanResult plain = planner.solve(req);
    ASSERT_EQ(plain.status, PlanStatus::Exact) << "trial " << trial;
    EXPECT_LE(plain.cost.total, r.cost.total + 1e-9) << "trial " << trial;
    if (b.band > 0.0) ++band_mattered;
  }
  EXPECT_GT(with_path, 90);
  EXPECT_GT(band_mattered, 60);
}

// A nav2-style occupancy image (P5 PGM, map_server's trinary rule) with free (254), occupied (0)
// and unknown (205) pixels, loaded as dmiasim loads a ROS map: unknown cells blocked.
Lattice lattice_from_pgm(Rng& rng, int w, int h, const std::filesystem::path& file) {
  {
    std::ofstream f(file, std::ios::binary);
    f << "P5\n" << w << " " << h << "\n255\n";
    for (int i = 0; i < w * h; ++i) {
      const double u = rng.uniform();
      f.put(static_cast<char>(u < 0.12 ? 0 : u < 0.24 ? 205 : 254));
    }
  }
  const GridMap g = load_occupancy_image(file.string(), file.string(), OccupancyRule{});
  Lattice lat(g.width, g.height, 1.0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (g.blocked[static_cast<std::size_t>(y) * g.width + x]) lat.set_static({x, y}, true);
    }
  }
  return lat;
}

// The turn-free search over cells keeps its records between solves (g stored so that zero bytes
// mean +inf, only the range the last solve wrote reset): a planner reused over lattices that grow
// and shrink, with and without nav2's inflation band, with unknown cells from an occupancy image,
// moving bodies, and solves stopped part-way by an iteration cap, answers every query exactly as
// a fresh planner does (the same path, the same expansions) and with the brute-force optimum.
TEST(AStar, TurnFreeCellSearchForgetsTheLastSolveAndStaysExact) {
  Rng rng(2412, "test.astar.cells");
  const std::filesystem::path pgm =
      std::filesystem::temp_directory_path() / ("dmiasim-astar-cells-" + std::to_string(::getpid()) + ".pgm");
  AStarPlanner reused;
  int with_path = 0, banded = 0, from_image = 0, capped = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const bool big = trial % 3 == 0;
    const int w = big ? rng.uniform_int(40, 90) : rng.uniform_int(5, 24);
    const int h = big ? rng.uniform_int(40, 90) : rng.uniform_int(5, 24);
    Lattice lat = trial % 4 == 1 ? lattice_from_pgm(rng, w, h, pgm) : random_lattice(rng, w, h, 0.3 * rng.uniform());
    from_image += trial % 4 == 1;
    CostModel m;
    m.connectivity = trial % 5 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = trial % 3 == 1 ? Metric::Unit : Metric::Octile;
    m.weights = {0.2 + 1.8 * rng.uniform(), 0.0, trial % 2 == 0 ? 0.0 : 0.1 + 2.0 * rng.uniform()};
    if (trial % 7 == 0) m.weights = {1.0, 0.0, trial % 2 == 0 ? 0.0 : 1.0};  // integral: Dial's buckets
    if (trial % 2 == 1 && trial % 3 != 0) {
      add_band(lat, 0.5 + 2.5 * rng.uniform());
      ++banded;
    }
    if (trial % 6 == 5) {
      std::vector<Cell> bodies;
      for (int b = rng.uniform_int(1, 6); b > 0; --b)
        bodies.push_back({rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)});
      lat.set_dynamic_cells(bodies);
    }
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal) || start == goal) continue;
    PlanRequest req = query(lat, m, start, goal);
    if (trial % 5 == 2) {  // a solve stopped part-way first: its records must not leak
      req.termination.max_iterations = rng.uniform_int(1, 40);
      const PlanResult stopped = reused.solve(req);
      if (stopped.status == PlanStatus::Timeout) ++capped;
      req.termination.max_iterations = std::numeric_limits<long>::max();
    }
    const PlanResult r = reused.solve(req);
    AStarPlanner fresh;
    const PlanResult f = fresh.solve(req);
    ASSERT_EQ(r.status, f.status) << "trial " << trial;
    EXPECT_EQ(r.path, f.path) << "trial " << trial;
    EXPECT_EQ(r.iterations, f.iterations) << "trial " << trial;
    const double want = dijkstra_f(lat, m, start, goal);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9, trial)) continue;
    ++with_path;
  }
  std::filesystem::remove(pgm);
  EXPECT_GT(with_path, 120);
  EXPECT_GT(banded, 50);
  EXPECT_GT(from_image, 50);
  EXPECT_GT(capped, 15);
}

// A band-free cell costs what it did: on a lattice whose band is all zero, A* returns the paths
// and F of the lattice without a band (the band is priced, never a cost of its own).
TEST(AStar, ZeroBandGivesTheBarePaths) {
  Rng rng(99, "test.astar.band.zero");
  AStarPlanner planner;
  for (int trial = 0; trial < 30; ++trial) {
    Lattice lat = random_lattice(rng, 24, 24, 0.2);
    Lattice banded = lat;
    banded.set_clearance_band(std::vector<std::uint8_t>(static_cast<std::size_t>(lat.size()), 0));
    CostModel m;
    m.weights = {1.0, trial % 2 == 0 ? 0.0 : 0.7, 1.3};
    const Cell goal{23, 23};
    if (lat.occupied(goal)) continue;
    const PlanResult a = plan_exact(lat, m, Cell{0, 0}, goal);
    const PlanResult b = plan_exact(banded, m, Cell{0, 0}, goal);
    ASSERT_EQ(a.status, b.status);
    EXPECT_NEAR(a.cost.total, b.cost.total, 1e-9) << "trial " << trial;
  }
}

// The turn-free queue's order pinned: the paths and expansion counts of 2526 random turn-free
// queries (integral and non-integral weights, 4- and 8-connected, unit and octile), hashed. The
// value is the one the binary-heap-per-band queue gave before the bands were sorted instead, so a
// change of tie order (a different path of the same F, other expansions) shows here. It moved
// once, when the octile distance-only search began to measure lengths by their move counts
// (a + b * sqrt 2, so that two paths of the same counts tie exactly instead of by the rounding of
// their sums): the 1844 other queries hash as before; of the 682 octile distance-only ones, 336
// return another path of the same F and 429 other expansion counts (55,490 -> 47,375 in all).
// The octile distance-only queries then began to expand jump points only: with those off
// (set_jump_points(false)) the hash is the one above, so the search over every cell is unchanged;
// with them on (the default) it is the second value (those 682 queries give the same lengths,
// as OctileJumpPointsMatchTheSearchOverEveryCell checks, by paths that may be other ones among
// the equal-length optima, and other expansion counts; the 1844 others run the same searches).
std::uint64_t turn_free_tie_hash(bool jump_points);
TEST(AStar, TurnFreeTieOrderPinned) {
  EXPECT_EQ(turn_free_tie_hash(false), 0x8b1f360c66cc44caull);
  EXPECT_EQ(turn_free_tie_hash(true), 0x7d5405fd95ba00ceull);
}
std::uint64_t turn_free_tie_hash(bool jump_points) {
  Rng rng(77, "eq");
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  AStarPlanner planner;
  planner.set_jump_points(jump_points);
  long n = 0;
  for (int t = 0; t < 3000; ++t) {
    const int w = rng.uniform_int(5, 70), h = rng.uniform_int(5, 70);
    Lattice lat(w, h, 1.0);
    const double density = 0.3 * rng.uniform();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (rng.bernoulli(density)) lat.set_static({x, y}, true);
      }
    }
    CostModel m;
    m.connectivity = t % 5 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = t % 3 == 0 ? Metric::Unit : Metric::Octile;
    m.weights = {0.3 + rng.uniform(), 0.0, t % 2 ? 0.0 : 0.1 + 2 * rng.uniform()};
    if (t % 7 == 0) m.weights.distance = 1.0;
    const Cell s{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell g{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(g)) continue;
    PlanRequest r;
    r.lattice = &lat;
    r.cost = &m;
    r.start = s;
    r.goal = g;
    const PlanResult res = planner.solve(r);
    for (const Cell c : res.path) hash = (hash ^ static_cast<std::uint64_t>(c.x * 131 + c.y)) * 1099511628211ull;
    hash = (hash ^ static_cast<std::uint64_t>(res.iterations)) * 1099511628211ull;
    ++n;
  }
  EXPECT_EQ(n, 2526);
  return hash;
}

// The turn-weighted queues' order pinned the same way: turn weight on, integral weights (Dial's
// buckets) and not (the level queue, both phases), with and without the clearance term. The value
// is the one the level queue gave before its pops and pushes were cached, so a change of which
// level an entry joins or of the order within a level (another path of the same F, other
// expansion counts) shows here.
TEST(AStar, TurnWeightedTieOrderPinned) {
  Rng rng(91, "eq");
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  AStarPlanner planner;
  long n = 0;
  for (int t = 0; t < 1500; ++t) {
    const int w = rng.uniform_int(5, 60), h = rng.uniform_int(5, 60);
    Lattice lat(w, h, 1.0);
    const double density = 0.3 * rng.uniform();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (rng.bernoulli(density)) lat.set_static({x, y}, true);
      }
    }
    CostModel m;
    m.connectivity = t % 5 == 0 ? Connectivity::Four : Connectivity::Eight;
    m.metric = t % 3 == 0 ? Metric::Unit : Metric::Octile;
    m.weights = {1.0, 1.0, t % 2 ? 0.0 : 1.0};
    if (t % 4 == 1) m.weights = {0.3 + rng.uniform(), 0.1 + 2 * rng.uniform(), t % 2 ? 0.0 : 0.1 + 2 * rng.uniform()};
    const Cell s{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell g{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(g)) continue;
    PlanRequest r;
    r.lattice = &lat;
    r.cost = &m;
    r.start = s;
    r.goal = g;
    const PlanResult res = planner.solve(r);
    for (const Cell c : res.path) hash = (hash ^ static_cast<std::uint64_t>(c.x * 131 + c.y)) * 1099511628211ull;
    hash = (hash ^ static_cast<std::uint64_t>(res.iterations)) * 1099511628211ull;
    ++n;
  }
  EXPECT_EQ(n, 1284);
  // Re-pinned when min_turns() learnt that nothing is left to turn at the goal (it answered 1
  // there): over these queries the summed F is unchanged (34899.843842759), the expansions fell
  // from 1,489,342 to 1,418,530, and some equal-cost paths are now others.
  EXPECT_EQ(hash, 0x9196e4b22917a525ull);
}

TEST(AStar, IntegralWeightsMatchBruteForce) {
  // Weights that are whole multiples of a quantum (1, 1/2, 1/4) on moves of length 1 take the
  // bucket-queue path; it must give the same optimum as the heap.
  Rng rng(77, "test.astar.integral");
  AStarPlanner planner;
  const double choices[] = {0.0, 0.25, 0.5, 1.0, 2.0, 3.0};
  int with_path = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int w = rng.uniform_int(2, 11), h = rng.uniform_int(2, 11);
    const Lattice lat = random_lattice(rng, w, h, 0.4 * rng.uniform());
    CostModel m;
    m.connectivity = rng.uniform_int(0, 1) ? Connectivity::Eight : Connectivity::Four;
    m.metric = m.connectivity == Connectivity::Four && rng.uniform_int(0, 1) ? Metric::Octile : Metric::Unit;
    m.weights = {choices[rng.uniform_int(2, 5)], choices[rng.uniform_int(0, 5)], choices[rng.uniform_int(0, 5)]};
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal)) continue;
    const double want = dijkstra_f(lat, m, start, goal);
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = planner.solve(req);
    if (!expect_brute_force_optimum(r, want, m, lat, 1e-9, trial)) continue;
    ++with_path;
  }
  EXPECT_GT(with_path, 200);
}

Lattice from_rows(const std::vector<std::string>& rows_top_first) {
  const int h = static_cast<int>(rows_top_first.size());
  const int w = static_cast<int>(rows_top_first[0].size());
  Lattice lat(w, h, 1.0);
  for (int r = 0; r < h; ++r) {
    for (int x = 0; x < w; ++x) {
      if (rows_top_first[r][x] == '#') lat.set_static({x, h - 1 - r}, true);
    }
  }
  return lat;
}

TEST(AStar, StraightCorridorPinnedNumbers) {
  const Lattice lat = from_rows({
      "#######",
      ".......",
      "#######",
  });
  CostModel m;  // unit metric, 8-connected, all weights 1
  const PlanResult r = plan_exact(lat, m, {0, 1}, {6, 1});
  ASSERT_EQ(r.status, PlanStatus::Exact);
  EXPECT_EQ(r.path.size(), 7u);
  EXPECT_DOUBLE_EQ(r.cost.distance, 6.0);
  EXPECT_EQ(r.cost.turns, 0);
  EXPECT_EQ(r.cost.clearance, 6);  // every entered cell lies next to a wall
  EXPECT_DOUBLE_EQ(r.cost.total, 12.0);
}

TEST(AStar, PrefersFewerTurnsWhenTurnsCost) {
  // From the bottom-left to the top-right of an empty 5x5: with turns weighted, the path with
  // one turn (an L) beats every staircase; unit metric makes the diagonal as long as two sides.
  const Lattice lat(5, 5, 1.0);
  CostModel m;
  m.connectivity = Connectivity::Four;
  m.weights = {1.0, 1.0, 0.0};
  const PlanResult r = plan_exact(lat, m, {0, 0}, {4, 4});
  ASSERT_EQ(r.status, PlanStatus::Exact);
  EXPECT_DOUBLE_EQ(r.cost.distance, 8.0);
  EXPECT_EQ(r.cost.turns, 1);
  EXPECT_DOUBLE_EQ(r.cost.total, 9.0);
  // 8-connected with the octile metric: the straight diagonal, no turns.
  m.connectivity = Connectivity::Eight;
  m.metric = Metric::Octile;
  const PlanResult d = plan_exact(lat, m, {0, 0}, {4, 4});
  EXPECT_NEAR(d.cost.total, 4 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(d.path.size(), 5u);
}

TEST(AStar, NoCornerCutting) {
  const Lattice lat = from_rows({
      ".#",
      "..",
  });
  CostModel m;
  m.weights = {1.0, 0.0, 0.0};
  // (0,1) -> (1,0) diagonally would cut the corner of the blocked (1,1).
  const PlanResult r = plan_exact(lat, m, {0, 1}, {1, 0});
  ASSERT_EQ(r.status, PlanStatus::Exact);
  EXPECT_EQ(r.path.size(), 3u);  // around through (0,0), not the diagonal past (1,1)
  EXPECT_EQ(r.path[1], (Cell{0, 0}));
}

TEST(AStar, EnclosedGoalIsNoPath) {
  const Lattice lat = from_rows({
      ".....",
      "..#..",
      ".#.#.",
      "..#..",
      ".....",
  });
  CostModel m;
  const PlanResult r = plan_exact(lat, m, {0, 0}, {2, 2});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.iterations, 0);
  // 4-connected too, and from a walled-in start.
  m.connectivity = Connectivity::Four;
  EXPECT_EQ(plan_exact(lat, m, {2, 2}, {0, 0}).status, PlanStatus::NoPath);
}

TEST(AStar, StartEqualsGoalIsOneCellAtZeroCost) {
  const Lattice lat(4, 4, 1.0);
  CostModel m;
  const PlanResult r = plan_exact(lat, m, {2, 1}, {2, 1});
  EXPECT_EQ(r.status, PlanStatus::Exact);
  EXPECT_EQ(r.path, (Path{{2, 1}}));
  EXPECT_EQ(r.cost.total, 0.0);
}

TEST(AStar, OccupiedStartIsTheRobotsAndAllowed) {
  Lattice lat(4, 1, 1.0);
  lat.add_dynamic(lat.index({0, 0}));  // the robot's own footprint
  CostModel m;
  m.weights = {1.0, 1.0, 0.0};
  const PlanResult r = plan_exact(lat, m, {0, 0}, {3, 0});
  ASSERT_EQ(r.status, PlanStatus::Exact);
  EXPECT_EQ(r.path.size(), 4u);
  EXPECT_DOUBLE_EQ(r.cost.total, 3.0);
}

TEST(AStar, InvalidStartAndGoal) {
  Lattice lat(4, 4, 1.0);
  lat.set_static({3, 3}, true);
  CostModel m;
  EXPECT_EQ(plan_exact(lat, m, {-1, 0}, {1, 1}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(plan_exact(lat, m, {0, 4}, {1, 1}).status, PlanStatus::InvalidStart);
  EXPECT_EQ(plan_exact(lat, m, {0, 0}, {3, 3}).status, PlanStatus::InvalidGoal);
  EXPECT_EQ(plan_exact(lat, m, {0, 0}, {4, 0}).status, PlanStatus::InvalidGoal);
  EXPECT_EQ(plan_exact(lat, m, {9, 9}, {3, 3}).status, PlanStatus::InvalidStart);  // start first
}

TEST(AStar, IterationCapGivesTimeout) {
  const Lattice lat(50, 50, 1.0);
  CostModel m;
  AStarPlanner planner;
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = {49, 49};
  req.termination.max_iterations = 5;
  const PlanResult r = planner.solve(req);
  EXPECT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_EQ(r.iterations, 5);
  // A spent budget is noticed at the first check, after 1024 expansions: a 50x50 search (with
  // turns weighted, a backward pass over all 2500 cells first) times out, a 20x20 one does not.
  req.termination.budget_ms = 0.0;
  req.termination.max_iterations = std::numeric_limits<long>::max();
  req.goal = {49, 0};
  EXPECT_EQ(planner.solve(req).status, PlanStatus::Timeout);
  const Lattice small(20, 20, 1.0);
  req.lattice = &small;
  req.goal = {19, 0};
  const PlanResult quick = planner.solve(req);
  EXPECT_EQ(quick.status, PlanStatus::Exact);
  EXPECT_LT(quick.iterations, 1024);
}

// SIGINT/SIGTERM (here request_interrupt()) stops both passes at their first poll, before any
// expansion, with Timeout, whatever the weights; once cleared, the same planner finds the optimum.
TEST(AStar, InterruptGivesTimeoutAtOnce) {
  struct Clear {
    ~Clear() { clear_interrupt(); }
  } clear;
  const Lattice lat(64, 64, 1.0);
  for (const CostWeights w : {CostWeights{1, 1, 1}, CostWeights{1, 0, 0}, CostWeights{1, 0, 1}}) {
    CostModel m;
    m.metric = Metric::Octile;
    m.weights = w;
    AStarPlanner planner;
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &m;
    req.start = {0, 0};
    req.goal = {63, 40};
    request_interrupt(SIGTERM);
    const PlanResult cut = planner.solve(req);
    EXPECT_EQ(cut.status, PlanStatus::Timeout);
    EXPECT_EQ(cut.iterations, 0);
    EXPECT_TRUE(cut.path.empty());
    clear_interrupt();
    const PlanResult r = planner.solve(req);
    EXPECT_EQ(r.status, PlanStatus::Exact);
    // Near, not to the last bits: with distance only the path is one of several of 23 straight
    // and 40 diagonal moves, whose sums round differently (exactness in counts is tested below).
    EXPECT_NEAR(r.cost.total, dijkstra_f(lat, m, req.start, req.goal), 1e-9);
  }
}

// Octile distance only: the search measures a path by its numbers of straight and diagonal moves.
// Checked against a brute force in exact arithmetic (no floating point): Dijkstra over cells whose
// lengths a + b * sqrt 2 are compared by integers alone, on random lattices and weights. The path
// A* returns has the least length, and so exactly the optimum's counts.
TEST(AStar, OctileDistanceOnlyIsExactInMoveCounts) {
  struct Len {
    long a, b;  // a straight moves, b diagonal ones
  };
  // a1 + b1 sqrt2 < a2 + b2 sqrt2 exactly: da < db sqrt2 with da = a1 - a2, db = b2 - b1.
  auto less = [](Len x, Len y) {
    const long da = x.a - y.a, db = y.b - x.b;
    if (da == 0 || db == 0) return da < 0 || (da == 0 && db > 0);
    if (da < 0 && db > 0) return true;
    if (da > 0 && db < 0) return false;
    if (da > 0) return da * da < 2 * db * db;  // both positive
    return da * da > 2 * db * db;              // both negative
  };
  Rng rng(4242, "test.astar.counts");
  AStarPlanner reused;
  int with_path = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int w = rng.uniform_int(5, 60), h = rng.uniform_int(5, 60);
    Lattice lat = random_lattice(rng, w, h, 0.35 * rng.uniform());
    CostModel m;
    m.metric = Metric::Octile;
    m.weights = {0.1 + 3.0 * rng.uniform(), 0.0, 0.0};
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal) || start == goal) continue;
    // The exact brute force: a plain O(n^2) Dijkstra (no heap, no rounding).
    const int n = lat.size();
    std::vector<Len> dist(static_cast<std::size_t>(n), Len{-1, -1});
    std::vector<char> done(static_cast<std::size_t>(n), 0);
    dist[static_cast<std::size_t>(lat.index(start))] = {0, 0};
    for (;;) {
      int best = -1;
      for (int i = 0; i < n; ++i) {
        if (done[static_cast<std::size_t>(i)] || dist[static_cast<std::size_t>(i)].a < 0) continue;
        if (best < 0 || less(dist[static_cast<std::size_t>(i)], dist[static_cast<std::size_t>(best)])) best = i;
      }
      if (best < 0) break;
      done[static_cast<std::size_t>(best)] = 1;
      const Cell c = lat.cell(best);
      for (int d = 0; d < 8; ++d) {
        const Cell nb{c.x + kDirX[d], c.y + kDirY[d]};
        if (!move_allowed(m, lat, c, nb)) continue;
        Len l = dist[static_cast<std::size_t>(best)];
        ((d & 1) ? l.b : l.a) += 1;
        Len& t = dist[static_cast<std::size_t>(lat.index(nb))];
        if (t.a < 0 || less(l, t)) t = l;
      }
    }
    PlanRequest req = query(lat, m, start, goal);
    const PlanResult r = reused.solve(req);
    const Len want = dist[static_cast<std::size_t>(lat.index(goal))];
    if (want.a < 0) {
      EXPECT_EQ(r.status, PlanStatus::NoPath) << "trial " << trial;
      continue;
    }
    ++with_path;
    ASSERT_EQ(r.status, PlanStatus::Exact) << "trial " << trial;
    ASSERT_EQ(check_path(m, lat, r.path), PathCheck::Ok) << "trial " << trial;
    Len got{0, 0};
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      const bool diagonal = r.path[i].x != r.path[i - 1].x && r.path[i].y != r.path[i - 1].y;
      (diagonal ? got.b : got.a) += 1;
    }
    EXPECT_EQ(got.a, want.a) << "trial " << trial;
    EXPECT_EQ(got.b, want.b) << "trial " << trial;
    EXPECT_NEAR(r.cost.total, dijkstra_f(lat, m, start, goal), 1e-9) << "trial " << trial;
  }
  EXPECT_GT(with_path, 120);
}

// Jump points against the search over every cell, both exact in move counts (the latter checked
// against an integer brute force above): on random lattices (scattered cells, rectangles, mazes of
// walls with gaps, up to 300 cells a side, so that scans pass the 64-cell cap), random ends (the
// start occupied at times), the same counts, a path the cost model accepts, and NoPath alike.
// One planner per mode is reused throughout (records and written ranges carried over).
TEST(AStar, OctileJumpPointsMatchTheSearchOverEveryCell) {
  Rng rng(9090, "test.astar.jumps");
  AStarPlanner jumps, every;
  every.set_jump_points(false);
  int with_path = 0, fewer = 0;
  auto counts = [](const Path& p) {
    std::pair<long, long> c{0, 0};
    for (std::size_t i = 1; i < p.size(); ++i) {
      const bool diagonal = p[i].x != p[i - 1].x && p[i].y != p[i - 1].y;
      (diagonal ? c.second : c.first) += 1;
    }
    return c;
  };
  for (int trial = 0; trial < 1500; ++trial) {
    const int kind = trial % 3;
    const int w = rng.uniform_int(2, trial % 10 == 0 ? 300 : 80), h = rng.uniform_int(2, trial % 10 == 0 ? 300 : 80);
    Lattice lat(w, h, 1.0);
    if (kind == 0) {
      lat = random_lattice(rng, w, h, 0.45 * rng.uniform());
    } else if (kind == 1) {
      const int n = rng.uniform_int(0, 30);
      for (int i = 0; i < n; ++i) {
        const int x0 = rng.uniform_int(0, w - 1), y0 = rng.uniform_int(0, h - 1);
        const int x1 = std::min(w - 1, x0 + rng.uniform_int(0, 12)), y1 = std::min(h - 1, y0 + rng.uniform_int(0, 12));
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) lat.set_static({x, y}, true);
        }
      }
    } else {
      // Walls every few rows or columns, each with a few gaps.
      const bool rows = rng.uniform_int(0, 1) == 1;
      const int step = rng.uniform_int(2, 6), len = rows ? w : h, count = rows ? h : w;
      for (int k = 1; k < count; k += step) {
        for (int i = 0; i < len; ++i) {
          if (rng.uniform() < 0.9) lat.set_static(rows ? Cell{i, k} : Cell{k, i}, true);
        }
      }
    }
    CostModel m;
    m.metric = Metric::Octile;
    m.weights = {0.1 + 3.0 * rng.uniform(), 0.0, 0.0};
    const Cell start{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    const Cell goal{rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1)};
    if (lat.occupied(goal)) continue;
    const PlanRequest req = query(lat, m, start, goal);
    const PlanResult a = jumps.solve(req), b = every.solve(req);
    ASSERT_EQ(a.status, b.status) << "trial " << trial;
    if (b.status != PlanStatus::Exact) {
      EXPECT_TRUE(a.path.empty()) << "trial " << trial;
      continue;
    }
    ++with_path;
    ASSERT_EQ(check_path(m, lat, a.path), PathCheck::Ok) << "trial " << trial;
    ASSERT_EQ(a.path.front(), start) << "trial " << trial;
    ASSERT_EQ(a.path.back(), goal) << "trial " << trial;
    EXPECT_EQ(counts(a.path), counts(b.path)) << "trial " << trial;
    EXPECT_NEAR(a.cost.total, b.cost.total, 1e-9 * (1.0 + b.cost.total)) << "trial " << trial;
    fewer += a.iterations < b.iterations;
  }
  EXPECT_GT(with_path, 800);
  EXPECT_GT(fewer, with_path / 2);
}

// The move counts are 16 bits each: a path of more than 65,534 straight moves (a serpentine
// corridor of 256 rows of 260 cells) makes the search start again on doubles. The answer is
// still the optimum, its expansions count both searches, and the planner stays reusable.
TEST(AStar, OctileDistanceOnlyPastTheCountsFallsBackExactly) {
  const int w = 260, rows = 256, h = 2 * rows - 1;
  Lattice lat(w, h, 1.0);
  for (int y = 1; y < h; y += 2) {
    for (int x = 0; x < w; ++x) {
      const bool gap = (y / 2) % 2 == 0 ? x == w - 1 : x == 0;  // the way on, at alternate ends
      if (!gap) lat.set_static({x, y}, true);
    }
  }
  CostModel m;
  m.metric = Metric::Octile;
  m.weights = {1.0, 0.0, 0.0};
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = {rows % 2 == 0 ? 0 : w - 1, h - 1};  // the far end of the last corridor
  // Every corridor end to end, and one step through each gap: all straight (a diagonal through a
  // gap would cut a corner).
  const double moves = static_cast<double>(rows) * (w - 1) + (rows - 1) * 2;
  EXPECT_GT(moves, 65534.0);
  AStarPlanner planner;
  for (const bool jump_points : {false, true}) {
    planner.set_jump_points(jump_points);
    const PlanResult r = planner.solve(req);
    ASSERT_EQ(r.status, PlanStatus::Exact);
    EXPECT_EQ(check_path(m, lat, r.path), PathCheck::Ok);
    EXPECT_DOUBLE_EQ(r.cost.total, moves);
    EXPECT_EQ(r.path.size(), static_cast<std::size_t>(moves) + 1);
    // Over every cell both searches expand nearly the whole corridor (more than 2 x 65,534 cells
    // in all); by jump points the first stops at a few jump points per corridor, and the search
    // on doubles (over every cell) expands the corridor once. A budget one short of the sum stops
    // the second.
    EXPECT_GT(r.iterations, jump_points ? 65534 : 2 * 65534);
    if (jump_points) {
      EXPECT_LT(r.iterations, 2 * 65534);
    }
    req.termination.max_iterations = r.iterations - 1;
    AStarPlanner capped;
    capped.set_jump_points(jump_points);
    EXPECT_EQ(capped.solve(req).status, PlanStatus::Timeout);
    req.termination.max_iterations = std::numeric_limits<long>::max();
  }
  // A reused planner answers a small query afterwards as a fresh one does.
  Lattice small(20, 20, 1.0);
  req.lattice = &small;
  req.goal = {19, 13};
  req.termination.max_iterations = std::numeric_limits<long>::max();
  const PlanResult again = planner.solve(req);
  AStarPlanner fresh;
  const PlanResult f = fresh.solve(req);
  EXPECT_EQ(again.path, f.path);
  EXPECT_EQ(again.iterations, f.iterations);
}

// The planner keeps its padded copy of the lattice between solves and patches it from the
// lattice's change history: after every change (a few cells, static or dynamic, or more than the
// history keeps) it must answer exactly as a fresh planner does, clearance bits included.
TEST(AStar, ReusedPlannerFollowsLatticeChanges) {
  Rng rng(12, "test.astar.grid_cache");
  Lattice lat = random_lattice(rng, 40, 40, 0.15);
  const Cell start{0, 0}, goal{39, 39};
  lat.set_static(goal, false);
  for (const CostWeights w : {CostWeights{1, 1, 1}, CostWeights{1, 0, 1}, CostWeights{1, 0, 0}}) {
    CostModel m;
    m.metric = Metric::Octile;
    m.weights = w;
    AStarPlanner reused;
    PlanRequest req;
    req.cost = &m;
    req.start = start;
    req.goal = goal;
    for (int round = 0; round < 40; ++round) {
      const int flips = round % 10 == 9 ? 400 : rng.uniform_int(1, 4);  // 400: past the kept history
      for (int i = 0; i < flips; ++i) {
        const Cell c{rng.uniform_int(0, 39), rng.uniform_int(0, 39)};
        if (c == goal) continue;
        if (rng.uniform() < 0.5) {
          lat.set_static(c, !lat.is_static(c));
        } else if (lat.occupied(c)) {
          lat.clear_dynamic();
        } else {
          lat.add_dynamic(lat.index(c));
        }
      }
      // Every few rounds a copy (a new lineage) is planned on instead of the lattice itself.
      const Lattice copy = lat;
      req.lattice = round % 7 == 3 ? &copy : &lat;
      const PlanResult a = reused.solve(req);
      AStarPlanner fresh;
      const PlanResult b = fresh.solve(req);
      ASSERT_EQ(a.status, b.status) << "round " << round;
      EXPECT_EQ(a.path, b.path) << "round " << round;
      EXPECT_EQ(a.iterations, b.iterations) << "round " << round;
      if (b.status == PlanStatus::Exact) {
        EXPECT_NEAR(a.cost.total, dijkstra_f(*req.lattice, m, start, goal), 1e-9) << "round " << round;
      }
    }
  }
}

TEST(AStar, DeterministicAcrossRunsAndReuse) {
  Rng rng(5, "test.astar.determinism");
  const Lattice lat = random_lattice(rng, 40, 40, 0.2);
  CostModel m;
  Cell goal{39, 39};
  for (int i = 0; lat.occupied(goal); ++i) goal = {39 - i, 39};
  AStarPlanner a;
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = goal;
  const PlanResult first = a.solve(req);
  const PlanResult again = a.solve(req);
  const PlanResult fresh = plan_exact(lat, m, {0, 0}, goal);
  EXPECT_EQ(first.path, again.path);
  EXPECT_EQ(first.path, fresh.path);
  EXPECT_EQ(first.iterations, fresh.iterations);
}

}  // namespace
}  // namespace dmiasim
