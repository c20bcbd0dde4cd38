// The counting rules of the clonal planners pinned to exact numbers, not bounds
// (src/planner/clonal/README.md, "Step 5", "Affinity evaluations", "No feasible antibody"):
// a cap of N evaluations that stops a solve has scored exactly N antibodies; a generation cap of
// G that stops it ran exactly G generations; the exact fallback runs one exact search; a solve
// that found nothing feasible runs one reachability check.
#include <gtest/gtest.h>

#include <vector>

#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"
#include "planner_problems.h"

namespace dmiasim {
namespace {

using testing_maps::Problem;

DmiaParams dmia_lifted() {
  DmiaParams p;
  p.stall_generations = 1 << 20;  // only the cap under test stops a solve
  p.max_generations = 1 << 20;
  return p;
}

AisParams ais_lifted() {
  AisParams p;
  p.stall_generations = 1 << 20;
  p.max_generations = 1 << 20;
  return p;
}

// "The cap is checked before each antibody is scored (a crossover is skipped when fewer than 2
// are left), so a solve never exceeds it": the one evaluation a skipped crossover leaves is the
// next generation's first clone, so a solve stopped by the cap has used all of it.
TEST(ClonalCounting, AnEvaluationCapThatStopsASolveIsSpentExactly) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  int capped = 0;
  for (const Problem& p : problems) {
    for (const long cap : {2L, 3L, 52L, 101L, 333L}) {
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        PlanRequest req = testing_maps::request_for(p);
        req.termination.max_evaluations = cap;
        DmiaPlanner dmia(dmia_lifted(), seed);
        AisPlanner ais(ais_lifted(), seed);
        for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
          EXPECT_LE(r.evaluations, cap) << p.name;
          if (r.stop != "evaluation_cap") continue;
          ++capped;
          EXPECT_EQ(r.evaluations, cap) << p.name << " seed " << seed;
        }
      }
    }
  }
  EXPECT_GT(capped, 150);  // most solves end on the cap: the rule is exercised
}

// A cap of 1 scores P^M and nothing else: no generation runs.
TEST(ClonalCounting, AnEvaluationCapOfOneScoresOnlyTheMemoryCell) {
  for (const Problem& p : testing_maps::replan_problems(4)) {
    PlanRequest req = testing_maps::request_for(p);
    req.termination.max_evaluations = 1;
    DmiaPlanner dmia(dmia_lifted(), 1);
    AisPlanner ais(ais_lifted(), 1);
    for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
      EXPECT_EQ(r.evaluations, 1) << p.name;
      EXPECT_EQ(r.generations, 0) << p.name;
      EXPECT_EQ(r.stop, "evaluation_cap") << p.name;
    }
  }
}

// Step 5's cap `max_generations` per run, and the request's max_iterations over the solve: a run
// they stop has exactly that many generations, one best affinity recorded per generation.
TEST(ClonalCounting, GenerationCapsStopAfterExactlyThatManyGenerations) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  for (const Problem& p : problems) {
    for (const int cap : {1, 3, 17}) {
      DmiaParams dp = dmia_lifted();
      dp.max_generations = cap;
      AisParams ap = ais_lifted();
      ap.max_generations = cap;
      DmiaPlanner dmia(dp, 2);
      AisPlanner ais(ap, 2);
      const PlanRequest req = testing_maps::request_for(p);
      for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
        if (r.stop == "idle") continue;  // no clone could change: not a cap
        EXPECT_EQ(r.stop, "generation_cap") << p.name;
        EXPECT_EQ(r.generations, cap) << p.name;
        EXPECT_EQ(r.best_f_per_generation.size(), static_cast<std::size_t>(cap)) << p.name;
      }
      PlanRequest capped = testing_maps::request_for(p);
      capped.termination.max_iterations = cap;
      DmiaPlanner dmia2(dmia_lifted(), 2);
      AisPlanner ais2(ais_lifted(), 2);
      for (const PlanResult& r : {dmia2.solve(capped), ais2.solve(capped)}) {
        if (r.stop == "idle") continue;
        EXPECT_EQ(r.stop, "iteration_cap") << p.name;
        EXPECT_EQ(r.generations, cap) << p.name;
        EXPECT_EQ(r.iterations, cap) << p.name;
      }
    }
  }
}

// "No feasible antibody at the end of the runs: a BFS checks whether start and goal are connected
// at all ... counted (reachability_checks)", then "fallback: exact: plan_exact() ...,
// global_fallback = true, exact_searches = 1; fallback: none (default): the best antibody, status
// infeasible". A cap of one evaluation leaves the blocked memory cell as the best.
TEST(ClonalCounting, NothingFeasibleRunsOneReachabilityCheckAndAtMostOneExactFallback) {
  for (const Problem& p : testing_maps::replan_problems(4)) {
    PlanRequest req = testing_maps::request_for(p);
    req.termination.max_evaluations = 1;
    for (const ClonalFallback fb : {ClonalFallback::None, ClonalFallback::Exact}) {
      DmiaParams dp = dmia_lifted();
      dp.fallback = fb;
      AisParams ap = ais_lifted();
      ap.fallback = fb;
      DmiaPlanner dmia(dp, 1);
      AisPlanner ais(ap, 1);
      for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
        EXPECT_EQ(r.reachability_checks, 1) << p.name;
        if (fb == ClonalFallback::Exact) {
          EXPECT_TRUE(r.global_fallback) << p.name;
          EXPECT_EQ(r.exact_searches, 1) << p.name;
          EXPECT_TRUE(has_path(r.status)) << p.name;
          EXPECT_NEAR(r.cost.total, p.f_star, 1e-9) << p.name;  // the exact optimum itself
        } else {
          EXPECT_FALSE(r.global_fallback) << p.name;
          EXPECT_EQ(r.exact_searches, 0) << p.name;
          EXPECT_EQ(r.status, PlanStatus::Infeasible) << p.name;
        }
      }
    }
  }
}

// Result (README): "best_f_per_generation = best affinity after each generation (never rises
// within a solve)", one entry per generation, and `generations` = `iterations` over all runs.
TEST(ClonalCounting, TheBestAffinityNeverRisesAndHasOneEntryPerGeneration) {
  int solves = 0;
  for (const Problem& p : testing_maps::replan_problems(4)) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      DmiaPlanner dmia(DmiaParams{}, seed);
      AisPlanner ais(AisParams{}, seed);
      const PlanRequest req = testing_maps::request_for(p);
      for (const PlanResult& r : {dmia.solve(req), ais.solve(req)}) {
        ++solves;
        EXPECT_EQ(r.best_f_per_generation.size(), static_cast<std::size_t>(r.generations)) << p.name;
        EXPECT_EQ(r.iterations, r.generations) << p.name;
        for (std::size_t k = 1; k < r.best_f_per_generation.size(); ++k) {
          EXPECT_LE(r.best_f_per_generation[k], r.best_f_per_generation[k - 1]) << p.name << " generation " << k;
        }
      }
    }
  }
  EXPECT_GT(solves, 50);
}

}  // namespace
}  // namespace dmiasim
