// DMIA-PP as the paper specifies it (`dmia`, defaults: the stochastic danger mutation, R fixed,
// no exact fallback). Its quality bounds are pinned from measured margins over seeds; the
// quality of the hybrid lives in dmia_repair_test.cc.
#include "planner/clonal/dmia.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/interrupt.h"
#include "planner/clonal/ais.h"
#include "planner/clonal/dmia_repair.h"
#include "planner_problems.h"

namespace dmiasim {
namespace {

using testing_maps::Problem;

constexpr int kSeeds = 25;

// The faithful operator never searches and nothing falls back without being asked.
void expect_no_search(const PlanResult& r, const std::string& what) {
  EXPECT_EQ(r.local_searches, 0) << what;
  EXPECT_EQ(r.exact_searches, 0) << what;
  EXPECT_FALSE(r.global_fallback) << what;
}

// A result is either a valid feasible path or the best (penalised) antibody marked Infeasible.
void expect_sound(const PlanResult& r, const Problem& p) {
  ASSERT_TRUE(r.status == PlanStatus::Approximate || r.status == PlanStatus::Infeasible)
      << p.name << ": " << to_string(r.status);
  ASSERT_FALSE(r.path.empty()) << p.name;
  EXPECT_EQ(r.path.front(), p.start);
  EXPECT_EQ(r.path.back(), p.goal);
  const bool feasible = check_path(p.cost, p.lat, r.path) == PathCheck::Ok;
  EXPECT_EQ(feasible, r.status == PlanStatus::Approximate) << p.name;
  EXPECT_DOUBLE_EQ(r.cost.total, evaluate(p.cost, p.lat, r.path).total);
  EXPECT_EQ(r.iterations, r.generations);
  EXPECT_EQ(static_cast<int>(r.best_f_per_generation.size()), r.generations);
  for (std::size_t g = 1; g < r.best_f_per_generation.size(); ++g) {
    EXPECT_LE(r.best_f_per_generation[g], r.best_f_per_generation[g - 1]);  // elitist
  }
  EXPECT_EQ(r.radius_used, p.danger.radius);  // R fixed: the paper's rule, the default
  // P^M, then at least one clone in every generation that lowered the best (a generation in which
  // no clone could change scores nothing; kIdleGenerations of them in a row end the run).
  long improved = 0;
  for (std::size_t g = 1; g < r.best_f_per_generation.size(); ++g) {
    improved += r.best_f_per_generation[g] < r.best_f_per_generation[g - 1] ? 1 : 0;
  }
  EXPECT_GE(r.evaluations, 1 + improved);
  EXPECT_NE(r.stop, "none");
  expect_no_search(r, p.name);
}

struct Tally {
  std::vector<double> ratios;  // F/F* of the feasible answers
  int infeasible = 0, runs = 0;
  long evaluations = 0;
};

template <class PlannerT, class Params>
Tally replan_tally(const std::vector<Problem>& problems, const Params& params, int seeds) {
  Tally t;
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
      PlannerT planner(params, seed);
      const PlanResult r = planner.solve(testing_maps::request_for(p));
      expect_sound(r, p);
      ++t.runs;
      t.evaluations += r.evaluations;
      if (r.status == PlanStatus::Infeasible) {
        ++t.infeasible;
        continue;
      }
      EXPECT_GE(r.cost.total, p.f_star - 1e-9);
      t.ratios.push_back(r.cost.total / p.f_star);
    }
  }
  return t;
}

double mean_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

TEST(Dmia, ReplanAroundABlockedMemoryCell) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  ASSERT_GE(problems.size(), 10u);
  const Tally t = replan_tally<DmiaPlanner>(problems, DmiaParams{}, kSeeds);
  std::printf("dmia replan: %d runs, %d infeasible, mean F/F* %.4f, median %.4f, max %.4f, mean evaluations %.0f\n",
              t.runs, t.infeasible, mean_of(t.ratios), testing_maps::median(t.ratios),
              *std::max_element(t.ratios.begin(), t.ratios.end()), double(t.evaluations) / t.runs);
  // Measured over these 300 runs (the cut confined to the area, the stretch a walk that may leave
  // it, one danger mutation per danger point): 0 infeasible (110 under the old `confine: area,
  // stretch: line` rule, all 50 runs of rooms4/rooms8 (0,0) among them), mean F/F* 1.0831 and
  // median 1.0548. The bounds leave about 20% of that margin above 1.
  EXPECT_LE(t.infeasible, 6);
  EXPECT_LE(mean_of(t.ratios), 1.10);
  EXPECT_LE(testing_maps::median(t.ratios), 1.07);
}

TEST(Dmia, FirstPlanFromTheStraightLine) {
  constexpr std::uint64_t kFirstPlanSeeds = 10;
  std::vector<double> ratios;
  int infeasible = 0, runs = 0;
  for (std::uint64_t map_seed = 1; map_seed <= 6; ++map_seed) {
    Problem p;
    p.name = "first plan, random15 seed " + std::to_string(map_seed);
    p.start = {1, 1};
    p.goal = {38, 37};
    p.lat = testing_maps::random_map(40, 40, 0.15, map_seed, p.start, p.goal);
    p.danger.radius = DmiaParams{}.danger_radius;
    const PlanResult exact = plan_exact(p.lat, p.cost, p.start, p.goal);
    if (!has_path(exact.status)) continue;
    for (std::uint64_t seed = 1; seed <= kFirstPlanSeeds; ++seed) {
      DmiaPlanner planner(DmiaParams{}, seed);
      PlanRequest req = testing_maps::request_for(p);
      req.memory = nullptr;  // first plan: the straight line of Fig. 2
      const PlanResult r = planner.solve(req);
      expect_sound(r, p);
      ++runs;
      if (r.status == PlanStatus::Infeasible) {
        ++infeasible;
        continue;
      }
      ratios.push_back(r.cost.total / exact.cost.total);
    }
  }
  ASSERT_GE(runs, 40);
  std::printf("dmia first plan: %d runs, %d infeasible, mean F/F* %.4f, median %.4f\n", runs, infeasible,
              ratios.empty() ? 0.0 : mean_of(ratios), ratios.empty() ? 0.0 : testing_maps::median(ratios));
  ASSERT_FALSE(ratios.empty());
  // Measured: 0 of 60 infeasible, mean F/F* 1.358, median 1.314 (under the old area rule 20 of 60
  // infeasible, mean 1.341 over the 40 feasible ones; the hybrid: 0 infeasible, mean 1.016).
  // Bounds with a margin of about a quarter of that.
  EXPECT_LE(infeasible, 3);
  EXPECT_LE(mean_of(ratios), 1.45);
}

TEST(Dmia, TheFaithfulOperatorNeverRunsASearch) {
  // dmia and ais with their defaults, over replans and first plans; the hybrid's counter moves,
  // so the counter itself can fail.
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  long hybrid_searches = 0;
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      for (const bool first : {false, true}) {
        PlanRequest req = testing_maps::request_for(p);
        if (first) req.memory = nullptr;
        DmiaPlanner dmia(DmiaParams{}, seed);
        AisPlanner ais(AisParams{}, seed);
        expect_no_search(dmia.solve(req), "dmia " + p.name);
        expect_no_search(ais.solve(req), "ais " + p.name);
        if (seed == 1 && !first) {
          DmiaRepairPlanner hybrid(DmiaParams{}, seed);
          hybrid_searches += hybrid.solve(req).local_searches;
        }
      }
    }
  }
  EXPECT_GT(hybrid_searches, 0);
}

// Two walls across a 60 x 60 map, their gaps at opposite ends (x = 20 open at the top, x = 40 at
// the bottom): every path from (5, 30) to (55, 30) leaves the danger band of R = 4 around the
// straight line by more than 20 cells.
Problem two_walls() {
  Problem p;
  p.name = "two walls 60 x 60";
  p.lat = Lattice(60, 60, 1.0);
  for (int y = 0; y <= 51; ++y) p.lat.set_static({20, y}, true);
  for (int y = 8; y < 60; ++y) p.lat.set_static({40, y}, true);
  p.start = {5, 30};
  p.goal = {55, 30};
  p.danger.radius = DmiaParams{}.danger_radius;
  return p;
}

TEST(Dmia, FirstPlansAroundWallsFarWiderThanTheDangerBandAreFeasible) {
  // With the defaults (the cut confined to the danger area, the stretch an obstacle-avoiding
  // walk that may leave it), from either initial path; no search, no fallback.
  const Problem p = two_walls();
  const PlanResult exact = plan_exact(p.lat, p.cost, p.start, p.goal);
  ASSERT_TRUE(has_path(exact.status));
  for (const InitialPath initial : {InitialPath::Line, InitialPath::Random}) {
    int feasible = 0;
    std::vector<double> ratios;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      DmiaParams params;
      params.initial = initial;
      DmiaPlanner planner(params, seed);
      PlanRequest req = testing_maps::request_for(p);
      req.memory = nullptr;
      const PlanResult r = planner.solve(req);
      expect_sound(r, p);
      if (r.status != PlanStatus::Approximate) continue;
      ++feasible;
      EXPECT_EQ(r.reachability_checks, 0);
      EXPECT_GE(r.first_feasible_generation, 0);
      EXPECT_GT(r.walk_steps, 0);
      ratios.push_back(r.cost.total / exact.cost.total);
    }
    std::printf("dmia first plan, two walls, initial %s: %d of 20 feasible, F/F* median %.4f\n", to_name(initial),
                feasible, ratios.empty() ? 0.0 : testing_maps::median(ratios));
    EXPECT_GE(feasible, 19) << to_name(initial);
  }
}

TEST(Dmia, ConfinedToTheAreaTheTwoWallsAreNeverPassed) {
  // The ablation (`confine: area`, `stretch: line`, the rule before): cells outside the danger
  // area never change, and no path around the walls lies inside the band.
  const Problem p = two_walls();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    DmiaParams params;
    params.confine = DangerConfinement::Area;
    params.stretch = StretchRule::Line;
    DmiaPlanner planner(params, seed);
    PlanRequest req = testing_maps::request_for(p);
    req.memory = nullptr;
    const PlanResult r = planner.solve(req);
    EXPECT_EQ(r.status, PlanStatus::Infeasible);
    EXPECT_EQ(r.reachability_checks, 1);  // the flood fill that told infeasible from no_path, counted
    EXPECT_EQ(r.walk_steps, 0);
    EXPECT_GT(r.violations, 0);
    expect_no_search(r, "confined");
  }
}

// A wall across the straight line y = 16, open only at y < 10. Under the ablation (`confine: area`,
// `stretch: line`: every new cell inside the area) no detour fits in R = 4 (the via cell stays
// within 3 cells of the wall's danger point), one fits in R = 8; with the defaults the walk gets
// round it at R = 4.
struct WallProblem {
  Lattice lat{40, 30, 1.0};
  CostModel m;
  WallProblem() {
    for (int y = 10; y < 30; ++y) lat.set_static({20, y}, true);
  }
  PlanRequest request() const {
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &m;
    req.start = {2, 16};
    req.goal = {37, 16};
    req.danger.radius = 4;
    return req;
  }
};

// The ablation's parameters: the danger mutation confined to the area, joined by lattice lines.
DmiaParams area_lines_dmia() {
  DmiaParams p;
  p.confine = DangerConfinement::Area;
  p.stretch = StretchRule::Line;
  return p;
}
AisParams lines_ais() {
  AisParams p;
  p.stretch = StretchRule::Line;
  return p;
}

TEST(Dmia, WithTheDefaultsTheWallIsPassedAtR4) {
  const WallProblem w;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DmiaPlanner dmia(DmiaParams{}, seed);
    AisPlanner ais(AisParams{}, seed);
    for (const PlanResult& r : {dmia.solve(w.request()), ais.solve(w.request())}) {
      ASSERT_EQ(r.status, PlanStatus::Approximate) << "seed " << seed;
      EXPECT_EQ(check_path(w.m, w.lat, r.path), PathCheck::Ok);
      EXPECT_EQ(r.radius_used, 4);
      expect_no_search(r, "wall, defaults");
    }
  }
}

TEST(Dmia, NothingFeasibleIsInfeasibleNotAnExactPath) {
  const WallProblem w;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DmiaPlanner dmia(area_lines_dmia(), seed);
    AisPlanner ais(lines_ais(), seed);
    for (const PlanResult& r : {dmia.solve(w.request()), ais.solve(w.request())}) {
      ASSERT_EQ(r.status, PlanStatus::Infeasible) << "seed " << seed;
      EXPECT_FALSE(has_path(r.status));
      expect_no_search(r, "wall");
      // The best antibody: start to goal, through the wall (never driven).
      ASSERT_FALSE(r.path.empty());
      EXPECT_EQ(r.path.front(), (Cell{2, 16}));
      EXPECT_EQ(r.path.back(), (Cell{37, 16}));
      EXPECT_NE(check_path(w.m, w.lat, r.path), PathCheck::Ok);
      EXPECT_EQ(r.radius_used, 4);
      EXPECT_GT(r.generations, 0);
    }
  }
}

TEST(Dmia, TheExactFallbackOnlyWhenAskedAndCounted) {
  const WallProblem w;
  const PlanResult exact = plan_exact(w.lat, w.m, {2, 16}, {37, 16});
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    DmiaParams dp = area_lines_dmia();
    dp.fallback = ClonalFallback::Exact;
    AisParams ap = lines_ais();
    ap.fallback = ClonalFallback::Exact;
    DmiaPlanner dmia(dp, seed);
    AisPlanner ais(ap, seed);
    for (const PlanResult& r : {dmia.solve(w.request()), ais.solve(w.request())}) {
      ASSERT_EQ(r.status, PlanStatus::Approximate);
      EXPECT_TRUE(r.global_fallback);
      EXPECT_EQ(r.exact_searches, 1);
      EXPECT_EQ(r.local_searches, 0);  // the operator itself is still the stochastic one
      EXPECT_EQ(r.path, exact.path);
      EXPECT_EQ(check_path(w.m, w.lat, r.path), PathCheck::Ok);
    }
  }
}

TEST(Dmia, FeasibilityWideningIsAnOptionThatWidens) {
  const WallProblem w;
  int feasible = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    DmiaParams dp = area_lines_dmia();
    dp.widen = RadiusWidening::Feasibility;
    DmiaPlanner dmia(dp, seed);
    const PlanResult r = dmia.solve(w.request());
    expect_no_search(r, "wall, widen feasibility");
    EXPECT_GT(r.radius_used, 4);
    if (r.status == PlanStatus::Approximate) {
      ++feasible;
      EXPECT_EQ(check_path(w.m, w.lat, r.path), PathCheck::Ok);
    } else {
      EXPECT_EQ(r.status, PlanStatus::Infeasible);
      EXPECT_EQ(r.radius_used, dp.max_radius);  // widened all the way before giving up
    }
  }
  std::printf("dmia widen feasibility on the wall: %d of 10 seeds feasible\n", feasible);
  EXPECT_GT(feasible, 0);
}

TEST(Dmia, NoPathExactlyWhenTheExactPlannerSaysSo) {
  // The goal (12, 5) is walled in; the straight line runs into the wall. (18, 5) is reachable.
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
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    DmiaPlanner planner(DmiaParams{}, seed);
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &m;
    req.start = {1, 5};
    req.goal = {12, 5};
    const PlanResult r = planner.solve(req);
    EXPECT_EQ(r.status, PlanStatus::NoPath);  // the BFS reachability check, not a fallback
    expect_no_search(r, "walled-in goal");
    req.goal = {18, 5};
    const PlanResult r2 = planner.solve(req);
    EXPECT_TRUE(r2.status == PlanStatus::Approximate || r2.status == PlanStatus::Infeasible);
    expect_no_search(r2, "reachable goal");
  }
  DmiaPlanner planner(DmiaParams{}, 1);
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {1, 5};
  req.goal = {10, 5};  // occupied: the exact planner's InvalidGoal too
  EXPECT_EQ(planner.solve(req).status, plan_exact(lat, m, req.start, req.goal).status);
}

TEST(Dmia, NoDangerMeansNothingToDo) {
  const Lattice lat(10, 10, 1.0);
  CostModel m;
  const Path memory = straight_line({0, 0}, {9, 9}, Connectivity::Eight);
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = {9, 9};
  req.memory = &memory;
  DmiaPlanner planner(DmiaParams{}, 1);
  const PlanResult r = planner.solve(req);
  EXPECT_EQ(r.status, PlanStatus::Approximate);
  EXPECT_EQ(r.path, memory);  // Step 2: s = 0
  EXPECT_EQ(r.generations, 0);
  EXPECT_EQ(r.evaluations, 1);  // P^M scored once
}

TEST(Dmia, HonoursTheEvaluationCap) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    for (const long cap : {1L, 2L, 7L, 60L, 500L}) {
      PlanRequest req = testing_maps::request_for(p);
      req.termination.max_evaluations = cap;
      DmiaParams dp;
      dp.stall_generations = 1 << 20;  // only the cap stops it
      DmiaPlanner dmia(dp, 3);
      AisParams ap;
      ap.stall_generations = 1 << 20;
      AisPlanner ais(ap, 3);
      for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
        EXPECT_LE(r.evaluations, cap) << p.name;
        // Checked before every antibody: the cap is used up to the last one or two (a crossover
        // scores two children, so it is skipped when only one evaluation is left), unless the
        // run ended first on the generation cap or on kIdleGenerations generations in a row in
        // which no clone changed.
        if (cap >= 60 && r.stop == "evaluation_cap") {
          EXPECT_GE(r.evaluations, cap - 1) << p.name;
        }
        if (cap >= 60 && r.stop != "evaluation_cap") {
          EXPECT_TRUE(r.stop == "generation_cap" || r.stop == "idle") << p.name << ": " << r.stop;
        }
        if (cap <= 7) {
          EXPECT_TRUE(r.stop == "evaluation_cap" || r.stop == "none") << p.name << ": " << r.stop;
        }
        if (cap == 1) {
          EXPECT_EQ(r.generations, 0);  // only P^M was scored
        }
      }
    }
  }
}

TEST(Dmia, CountsEveryAntibodyScored) {
  // Population 1, always mutate, no crossover: one clone per generation, so the count is P^M plus
  // the clones that changed (a clone whose three draws all failed is not scored).
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    DmiaParams dp;
    dp.population = dp.clones = dp.selected = 1;
    dp.mutation_rate = 1.0;
    dp.crossover_rate = 0.0;
    DmiaPlanner dmia(dp, 4);
    const PlanResult r = dmia.solve(testing_maps::request_for(p));
    EXPECT_LE(r.evaluations, 1 + r.generations) << p.name;
    // Every generation that lowered the best scored at least its one clone.
    long improved = 0;
    for (std::size_t g = 1; g < r.best_f_per_generation.size(); ++g) {
      improved += r.best_f_per_generation[g] < r.best_f_per_generation[g - 1] ? 1 : 0;
    }
    EXPECT_GE(r.evaluations, 1 + improved) << p.name;
  }
}

TEST(Dmia, StopsAtOnceOnASignal) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  request_interrupt(2);
  for (const Problem& p : problems) {
    DmiaParams dp;
    dp.fallback = ClonalFallback::Exact;  // not even the fallback runs
    DmiaPlanner dmia(dp, 1);
    const PlanResult r = dmia.solve(testing_maps::request_for(p));
    EXPECT_EQ(r.status, PlanStatus::Timeout) << p.name;
    EXPECT_LE(r.generations, 1) << p.name;  // polled once per generation
    EXPECT_EQ(r.exact_searches, 0);
    AisPlanner ais(AisParams{}, 1);
    EXPECT_EQ(ais.solve(testing_maps::request_for(p)).status, PlanStatus::Timeout);
    DmiaRepairPlanner hybrid(DmiaParams{}, 1);
    const PlanResult h = hybrid.solve(testing_maps::request_for(p));
    EXPECT_EQ(h.status, PlanStatus::Timeout);
    EXPECT_EQ(h.exact_searches, 0);
  }
  clear_interrupt();
}

TEST(Dmia, SplicesAMemoryCellThatMissesTheStart) {
  std::vector<Problem> problems = testing_maps::replan_problems(4);
  Problem& p = problems.front();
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
    DmiaPlanner planner(DmiaParams{}, seed);
    const PlanResult r = planner.solve(testing_maps::request_for(p));
    expect_sound(r, p);
  }
}

TEST(Dmia, SameSeedSamePath) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    DmiaPlanner a(DmiaParams{}, 42), b(DmiaParams{}, 42);
    const PlanResult ra = a.solve(testing_maps::request_for(p));
    const PlanResult rb = b.solve(testing_maps::request_for(p));
    EXPECT_EQ(ra.path, rb.path) << p.name;
    EXPECT_EQ(ra.best_f_per_generation, rb.best_f_per_generation) << p.name;
    EXPECT_EQ(ra.evaluations, rb.evaluations) << p.name;
    a.reset();
    EXPECT_EQ(a.solve(testing_maps::request_for(p)).path, ra.path) << p.name;
  }
}

// Step 5: "the optimal antibody in P_g^M2 keeps unchanged for continuous g* generation". A run
// that ends on the stall rule ends exactly g* generations after its last improvement (or after g*
// generations when none improved), for DMIA-PP and AIS-PP, at two values of g*.
TEST(Dmia, TheStallRuleStopsExactlyGStarGenerationsAfterTheLastImprovement) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  int stalls = 0;
  for (const int g_star : {4, 10}) {
    for (const Problem& p : problems) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        DmiaParams dp;
        dp.stall_generations = g_star;
        AisParams ap;
        ap.stall_generations = g_star;
        DmiaPlanner dmia(dp, seed);
        AisPlanner ais(ap, seed);
        for (const PlanResult& r : {dmia.solve(testing_maps::request_for(p)), ais.solve(testing_maps::request_for(p))}) {
          if (r.stop != "stall") continue;
          ++stalls;
          const std::vector<double>& g = r.best_f_per_generation;
          const int n = static_cast<int>(g.size());
          ASSERT_EQ(n, r.generations);
          int last_improvement = -1;  // the generation (0-based) whose best was last lower than before
          for (int k = 1; k < n; ++k) {
            if (g[static_cast<std::size_t>(k)] < g[static_cast<std::size_t>(k - 1)] - 1e-9) last_improvement = k;
          }
          if (last_improvement < 0) {
            // No improvement after the first generation: the first one either improved on P^M
            // (then g* more followed) or did not (then the run is g* long).
            EXPECT_TRUE(n == g_star || n == g_star + 1) << p.name << " seed " << seed << ": " << n;
          } else {
            EXPECT_EQ(n - 1 - last_improvement, g_star) << p.name << " seed " << seed;
          }
        }
      }
    }
  }
  EXPECT_GT(stalls, 50);  // the rule is exercised, not skipped
}

TEST(Dmia, HonoursTheGenerationCap) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    DmiaPlanner planner(DmiaParams{}, 5);
    PlanRequest req = testing_maps::request_for(p);
    req.termination.max_iterations = 3;
    const PlanResult r = planner.solve(req);
    expect_sound(r, p);
    EXPECT_LE(r.generations, 3);
  }
}

}  // namespace
}  // namespace dmiasim
