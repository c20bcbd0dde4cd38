#include "planner/clonal/dmia_repair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "planner/clonal/ais.h"
#include "planner_problems.h"

namespace dmiasim {
namespace {

using testing_maps::Problem;

constexpr int kSeeds = 25;

// Every returned path is valid and scored by evaluate(); the clonal bookkeeping is consistent.
void expect_sound(const PlanResult& r, const Problem& p) {
  ASSERT_TRUE(has_path(r.status)) << p.name << ": " << to_string(r.status);
  EXPECT_EQ(r.status, PlanStatus::Approximate);
  ASSERT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
  EXPECT_EQ(r.path.front(), p.start);
  EXPECT_EQ(r.path.back(), p.goal);
  EXPECT_DOUBLE_EQ(r.cost.total, evaluate(p.cost, p.lat, r.path).total);
  EXPECT_EQ(r.iterations, r.generations);
  EXPECT_EQ(static_cast<int>(r.best_f_per_generation.size()), r.generations);
  // Elitist, and every widening round (feasibility or quality) starts from the best so far.
  for (std::size_t g = 1; g < r.best_f_per_generation.size(); ++g) {
    EXPECT_LE(r.best_f_per_generation[g], r.best_f_per_generation[g - 1]);
  }
  EXPECT_GE(r.radius_used, p.danger.radius);
  EXPECT_LE(r.radius_used, DmiaParams{}.max_radius);
  if (!r.best_f_per_generation.empty() && !r.global_fallback) {
    // The last generation's best, or lower: a widening splice after it may have improved it.
    EXPECT_LE(r.cost.total, r.best_f_per_generation.back() + 1e-9);
  }
  // The hybrid searches: its repair operator runs local A*s; the exact one only as a fallback.
  EXPECT_GT(r.local_searches, 0) << p.name;
  EXPECT_EQ(r.exact_searches, r.global_fallback ? 1 : 0) << p.name;
  EXPECT_GT(r.evaluations, r.generations) << p.name;
}

TEST(DmiaRepair, ReplanAroundABlockedMemoryCell) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  ASSERT_GE(problems.size(), 10u);
  std::vector<double> ratios;
  int fallbacks = 0;
  for (const Problem& p : problems) {
    double problem_sum = 0.0;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      DmiaParams params;
      DmiaRepairPlanner planner(params, seed);
      const PlanResult r = planner.solve(testing_maps::request_for(p));
      expect_sound(r, p);
      if (!has_path(r.status)) continue;
      EXPECT_GE(r.generations, params.stall_generations);
      fallbacks += r.global_fallback ? 1 : 0;
      ratios.push_back(r.cost.total / p.f_star);
      problem_sum += r.cost.total / p.f_star;
      EXPECT_GE(r.cost.total, p.f_star - 1e-9);
    }
    std::printf("  %-24s F* %6.1f  memory F %6.1f  mean F/F* %.4f\n", p.name.c_str(), p.f_star,
                evaluate(p.cost, p.lat, p.memory).total, problem_sum / kSeeds);
  }
  ASSERT_EQ(ratios.size(), problems.size() * kSeeds);  // success rate 100%
  EXPECT_EQ(fallbacks, 0);
  const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / double(ratios.size());
  const double med = testing_maps::median(ratios);
  std::printf("dmia-repair replan: %zu runs, mean F/F* %.4f, median %.4f, max %.4f, global fallbacks %d\n",
              ratios.size(), mean, med, *std::max_element(ratios.begin(), ratios.end()), fallbacks);
  // Measured over these 300 runs: mean, median and max 1.0000. On these 40 x 40 maps the widening
  // splices reach R = 64, an area that holds the whole map, so the last one is a global optimum
  // (before the splices, with clonal widening rounds alone: mean 1.024, median 1.0105). The bound
  // leaves room for ties in F broken differently, not for a lost splice.
  EXPECT_LE(mean, 1.001);
  EXPECT_LE(med, 1.0 + 1e-9);
}

TEST(DmiaRepair, WideningCeilingIsAQuarterOfTheLatticeUnlessSet) {
  DmiaParams p;  // danger_radius 4, max_radius 64, splice_radius auto (0)
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(40, 40, 1.0)), 64);     // max_radius
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(256, 256, 1.0)), 64);   // 256 / 4
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(512, 512, 1.0)), 128);  // 512 / 4
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(1006, 1674, 1.0)), 419);  // longer side, rounded up
  p.max_radius = 200;
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(512, 512, 1.0)), 200);
  p.splice_radius = 32;  // set: it alone decides (never below R)
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(512, 512, 1.0)), 32);
  p.danger_radius = 40;
  EXPECT_EQ(DmiaRepairPlanner::widening_ceiling(p, Lattice(512, 512, 1.0)), 40);
}

TEST(DmiaRepair, OnALargeLatticeTheWideningReachesBeyondMaxRadius) {
  // A 300 x 160 lattice (auto ceiling 75): the memory cell runs along row 80; a wall at x = 150
  // from row 10 to row 150 cuts it. The nearest gap is 71 rows off the path, out of reach of every
  // area up to max_radius = 64 (R = 64 covers rows 17..143), so with splice_radius 64 the hybrid
  // finds nothing feasible and falls back to the global search; with auto it finds the detour
  // itself at R = 75.
  Problem p;
  p.name = "wall across a long corridor";
  p.lat = Lattice(300, 160, 1.0);
  p.start = {5, 80};
  p.goal = {294, 80};
  for (int y = 10; y <= 150; ++y) p.lat.set_static({150, y}, true);
  for (int x = p.start.x; x <= p.goal.x; ++x) p.memory.push_back({x, 80});
  p.danger.radius = 4;
  p.danger.points = {{150, 80}};
  p.danger.path_indices = {150 - p.start.x};
  p.f_star = plan_exact(p.lat, p.cost, p.start, p.goal).cost.total;
  DmiaParams params;
  params.stall_generations = 3;
  {
    DmiaRepairPlanner planner(params, 1);
    const PlanResult r = planner.solve(testing_maps::request_for(p));
    ASSERT_TRUE(has_path(r.status)) << to_string(r.status);
    EXPECT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok);
    EXPECT_FALSE(r.global_fallback);
    EXPECT_EQ(r.exact_searches, 0);
    EXPECT_EQ(r.radius_used, 75);
    EXPECT_GE(r.cost.total, p.f_star - 1e-9);
    std::printf("auto ceiling: R used %d, F %.2f, F* %.2f\n", r.radius_used, r.cost.total, p.f_star);
  }
  params.splice_radius = 64;
  DmiaRepairPlanner planner(params, 1);
  const PlanResult r = planner.solve(testing_maps::request_for(p));
  ASSERT_TRUE(has_path(r.status)) << to_string(r.status);
  EXPECT_TRUE(r.global_fallback);
  EXPECT_EQ(r.exact_searches, 1);
  EXPECT_EQ(r.radius_used, 64);
}

TEST(DmiaRepair, TheFirstPlanIsOneCountedExactSearch) {
  // The hybrid does not start from the straight line: its memory cell is the exact optimum,
  // found by one global search that is counted (exact_searches) but is not a fallback.
  int problems = 0;
  for (std::uint64_t map_seed = 1; map_seed <= 6; ++map_seed) {
    Problem p;
    p.start = {1, 1};
    p.goal = {38, 37};
    p.lat = testing_maps::random_map(40, 40, 0.15, map_seed, p.start, p.goal);
    const PlanResult exact = plan_exact(p.lat, p.cost, p.start, p.goal);
    DmiaRepairPlanner planner(DmiaParams{}, map_seed);
    PlanRequest req = testing_maps::request_for(p);
    req.memory = nullptr;  // a first plan
    const PlanResult r = planner.solve(req);
    EXPECT_EQ(r.status, exact.status);
    EXPECT_EQ(r.exact_searches, 1);
    EXPECT_EQ(r.local_searches, 0);
    EXPECT_EQ(r.evaluations, 0);
    EXPECT_EQ(r.generations, 0);
    EXPECT_FALSE(r.global_fallback);
    if (!has_path(exact.status)) continue;
    ++problems;
    EXPECT_EQ(r.path, exact.path);
    EXPECT_DOUBLE_EQ(r.cost.total, exact.cost.total);
  }
  EXPECT_GE(problems, 4);
}

TEST(DmiaRepair, BeatsAisOnTheSameGenerationBudget) {
  // The paper's comparison with effort held equal: AIS-PP gets exactly as many generations as
  // DMIA-PP used on the same replan (a count, so the test does not depend on the clock).
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  double dmia_sum = 0.0, ais_sum = 0.0;
  int runs = 0;
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      DmiaRepairPlanner dmia(DmiaParams{}, seed);
      const PlanResult d = dmia.solve(testing_maps::request_for(p));
      ASSERT_TRUE(has_path(d.status));
      PlanRequest req = testing_maps::request_for(p);
      req.termination.max_iterations = std::max(1, d.generations);
      // The earlier AIS-PP configuration (repair operator, feasibility widening, exact
      // fallback): the hybrid against the same hybrid operator anchored anywhere.
      AisParams ap;
      ap.mutation = MutationOperator::Repair;
      ap.widen = RadiusWidening::Feasibility;
      ap.fallback = ClonalFallback::Exact;
      ap.stall_generations = 1 << 20;  // the generation count decides, as with --equal-time
      AisPlanner ais(ap, seed);
      const PlanResult a = ais.solve(req);
      ASSERT_TRUE(has_path(a.status));
      ASSERT_EQ(check_path(p.cost, p.lat, a.path), PathCheck::Ok);
      dmia_sum += d.cost.total / p.f_star;
      ais_sum += a.cost.total / p.f_star;
      ++runs;
    }
  }
  std::printf("same generations: %d runs, mean F/F* dmia-repair %.4f, AIS-PP (repair operator) %.4f\n", runs, dmia_sum / runs, ais_sum / runs);
  EXPECT_LT(dmia_sum / runs, ais_sum / runs);
}

TEST(DmiaRepair, NoPathExactlyWhenTheExactPlannerSaysSo) {
  // The goal (12, 5) is walled in; the straight line runs into the wall.
  Lattice lat(20, 11, 1.0);
  for (int x = 10; x <= 14; ++x) {
    lat.set_static({x, 3}, true);
    lat.set_static({x, 7}, true);
  }
  for (int y = 3; y <= 7; ++y) {
    lat.set_static({10, y}, true);
    lat.set_static({14, y}, true);
  }
  CostModel m;
  for (const Cell goal : {Cell{12, 5}, Cell{18, 5}}) {
    const PlanResult exact = plan_exact(lat, m, {1, 5}, goal);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      DmiaRepairPlanner planner(DmiaParams{}, seed);
      PlanRequest req;
      req.lattice = &lat;
      req.cost = &m;
      req.start = {1, 5};
      req.goal = goal;
      const PlanResult r = planner.solve(req);
      EXPECT_EQ(has_path(r.status), has_path(exact.status));
      if (!has_path(exact.status)) {
        EXPECT_EQ(r.status, PlanStatus::NoPath);
      } else {
        EXPECT_EQ(check_path(m, lat, r.path), PathCheck::Ok);
      }
    }
  }
  // An occupied goal is the exact planner's InvalidGoal too.
  DmiaRepairPlanner planner(DmiaParams{}, 1);
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {1, 5};
  req.goal = {10, 5};
  EXPECT_EQ(planner.solve(req).status, plan_exact(lat, m, req.start, req.goal).status);
}

TEST(DmiaRepair, WidensTheDangerAreaWhenItMustGoFar) {
  // A long wall across the straight line: no detour fits in R = 4, so R doubles.
  Lattice lat(40, 30, 1.0);
  for (int y = 3; y < 30; ++y) lat.set_static({20, y}, true);
  CostModel m;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DmiaRepairPlanner planner(DmiaParams{}, seed);
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &m;
    req.start = {2, 25};
    req.goal = {37, 25};
    // A replan: the memory cell is the straight line through the wall (the first plan would be
    // the hybrid's exact search).
    const Path memory = straight_line(req.start, req.goal, m.connectivity);
    req.memory = &memory;
    const PlanResult r = planner.solve(req);
    ASSERT_TRUE(has_path(r.status));
    EXPECT_EQ(check_path(m, lat, r.path), PathCheck::Ok);
    EXPECT_TRUE(r.radius_used > 4 || r.global_fallback);
  }
}

TEST(DmiaRepair, NoDangerMeansNothingToDo) {
  const Lattice lat(10, 10, 1.0);
  CostModel m;
  const Path memory = straight_line({0, 0}, {9, 9}, Connectivity::Eight);
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = {9, 9};
  req.memory = &memory;
  DmiaRepairPlanner planner(DmiaParams{}, 1);
  const PlanResult r = planner.solve(req);
  EXPECT_EQ(r.status, PlanStatus::Approximate);
  EXPECT_EQ(r.path, memory);  // Step 2: s = 0
  EXPECT_EQ(r.generations, 0);
}

TEST(DmiaRepair, SplicesAMemoryCellThatMissesTheStart) {
  std::vector<Problem> problems = testing_maps::replan_problems(4);
  Problem& p = problems.front();
  // The robot stands one cell off its memory cell, three cells along it.
  Cell start = p.memory[3];
  for (int d = 0; d < 8; ++d) {
    const Cell c{start.x + kDirX[d], start.y + kDirY[d]};
    if (p.lat.free(c) && std::find(p.memory.begin(), p.memory.end(), c) == p.memory.end()) {
      start = c;
      break;
    }
  }
  ASSERT_NE(start, p.memory[3]);
  p.start = start;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DmiaRepairPlanner planner(DmiaParams{}, seed);
    const PlanResult r = planner.solve(testing_maps::request_for(p));
    ASSERT_TRUE(has_path(r.status));
    EXPECT_EQ(r.path.front(), start);
    EXPECT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok);
  }
}

TEST(DmiaRepair, SameSeedSamePath) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    DmiaRepairPlanner a(DmiaParams{}, 42), b(DmiaParams{}, 42);
    const PlanResult ra = a.solve(testing_maps::request_for(p));
    const PlanResult rb = b.solve(testing_maps::request_for(p));
    EXPECT_EQ(ra.path, rb.path) << p.name;
    EXPECT_EQ(ra.best_f_per_generation, rb.best_f_per_generation) << p.name;
    a.reset();
    EXPECT_EQ(a.solve(testing_maps::request_for(p)).path, ra.path) << p.name;
  }
}

TEST(DmiaRepair, HonoursTheGenerationCap) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    DmiaRepairPlanner planner(DmiaParams{}, 5);
    PlanRequest req = testing_maps::request_for(p);
    req.termination.max_iterations = 3;
    const PlanResult r = planner.solve(req);
    ASSERT_TRUE(has_path(r.status));
    EXPECT_LE(r.generations, 3);
    EXPECT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok);
  }
}

}  // namespace
}  // namespace dmiasim

namespace dmiasim {
namespace {

TEST(DmiaRepair, ATinyBudgetStillGivesAFeasiblePath) {
  const std::vector<testing_maps::Problem> problems = testing_maps::replan_problems(4);
  for (const testing_maps::Problem& p : problems) {
    DmiaRepairPlanner planner(DmiaParams{}, 11);
    PlanRequest req = testing_maps::request_for(p);
    req.termination.budget_ms = 1e-6;  // over before the first generation ends
    const PlanResult r = planner.solve(req);
    ASSERT_TRUE(has_path(r.status)) << p.name;
    EXPECT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
    EXPECT_EQ(r.generations, 1);  // Step 5 checks the budget after each generation
  }
}

TEST(DmiaRepair, OctileMetric) {
  std::vector<testing_maps::Problem> problems = testing_maps::replan_problems(4);
  for (testing_maps::Problem& p : problems) {
    p.cost.metric = Metric::Octile;
    const PlanResult exact = plan_exact(p.lat, p.cost, p.start, p.goal);
    ASSERT_TRUE(has_path(exact.status));
    DmiaRepairPlanner planner(DmiaParams{}, 2);
    const PlanResult r = planner.solve(testing_maps::request_for(p));
    ASSERT_TRUE(has_path(r.status)) << p.name;
    EXPECT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
    EXPECT_GE(r.cost.total, exact.cost.total - 1e-9);
    EXPECT_LE(r.cost.total, 1.25 * exact.cost.total) << p.name;
  }
}

TEST(DmiaRepair, FreeTurnsSearchCellsOnly) {
  // w_turn = 0 (Fig. 3a/3b criteria): the local search drops its turn states; F must still be
  // the cost model's and close to the optimum over seeds.
  std::vector<testing_maps::Problem> problems = testing_maps::replan_problems(4);
  std::vector<double> ratios;
  for (testing_maps::Problem& p : problems) {
    p.cost.weights.turn = 0.0;
    const PlanResult exact = plan_exact(p.lat, p.cost, p.start, p.goal);
    ASSERT_TRUE(has_path(exact.status));
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      DmiaRepairPlanner planner(DmiaParams{}, seed);
      const PlanResult r = planner.solve(testing_maps::request_for(p));
      ASSERT_TRUE(has_path(r.status)) << p.name;
      ASSERT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
      EXPECT_DOUBLE_EQ(r.cost.total, evaluate(p.cost, p.lat, r.path).total);
      EXPECT_GE(r.cost.total, exact.cost.total - 1e-9);
      ratios.push_back(r.cost.total / exact.cost.total);
    }
  }
  const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / double(ratios.size());
  std::printf("dmia-repair w_turn = 0: %zu runs, mean F/F* %.4f, median %.4f\n", ratios.size(), mean,
              testing_maps::median(ratios));
  EXPECT_LE(mean, 1.05);
}

}  // namespace
}  // namespace dmiasim
