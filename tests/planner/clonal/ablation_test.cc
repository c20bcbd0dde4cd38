// Tests that fail when the immune part is removed: at equal affinity
// evaluations, DMIA-PP with its population (Q = N = 50, 10 selected, crossover 0.2) against the
// population-1 ablation (Q = N = 1, 1 selected, no crossover: a (1+1) hill climber with the same
// stochastic danger mutation), over 20 seeds, by a one-sided exact Wilcoxon signed-rank test at
// alpha = 0.05. Also the statistic itself against known values.
#include <gtest/gtest.h>

#include <cstdio>

#include "planner/clonal/dmia.h"
#include "planner_problems.h"
#include "signed_rank.h"

namespace dmiasim {
namespace {

using testing_stats::signed_rank_greater;

TEST(SignedRank, KnownValues) {
  // All n = 5 differences positive: W+ = 15, p = 1/32.
  const auto all = signed_rank_greater({1, 2, 3, 4, 5});
  EXPECT_EQ(all.n, 5);
  EXPECT_DOUBLE_EQ(all.w_plus, 15.0);
  EXPECT_DOUBLE_EQ(all.p_value, 1.0 / 32.0);
  // Ranks 1..4 with the smallest negative: W+ = 9; P(W+ >= 9) = 2/16 for n = 4.
  const auto one_neg = signed_rank_greater({-0.5, 2, 3, 4});
  EXPECT_DOUBLE_EQ(one_neg.w_plus, 9.0);
  EXPECT_DOUBLE_EQ(one_neg.p_value, 2.0 / 16.0);
  // Zeros are dropped, ties share their rank: |d| = 1, 1, 2 -> ranks 1.5, 1.5, 3.
  const auto ties = signed_rank_greater({0.0, 1, -1, 2});
  EXPECT_EQ(ties.n, 3);
  EXPECT_DOUBLE_EQ(ties.w_plus, 4.5);
  EXPECT_DOUBLE_EQ(ties.p_value, 3.0 / 8.0);  // sums >= 9 (doubled) of {3, 3, 6}: {3,6},{3,6},{3,3,6}
  // Symmetric: no evidence.
  EXPECT_GT(signed_rank_greater({1, -1, 2, -2}).p_value, 0.5);
}

TEST(Ablation, PopulationBeatsPopulationOneAtEqualEvaluations) {
  constexpr int kSeeds = 20;
  constexpr long kEvaluations = 2000;
  constexpr double kAlpha = 0.05;
  const std::vector<testing_maps::Problem> problems = testing_maps::replan_problems(4);
  ASSERT_GE(problems.size(), 10u);
  auto run = [&](const DmiaParams& params, std::uint64_t seed) {
    // The per-seed score: mean over the problems of the best antibody's affinity / F* (an
    // infeasible best keeps its eq. 3 penalty, so it counts against the planner).
    double sum = 0.0;
    for (const testing_maps::Problem& p : problems) {
      PlanRequest req = testing_maps::request_for(p);
      req.termination.max_evaluations = kEvaluations;
      DmiaPlanner planner(params, seed);
      const PlanResult r = planner.solve(req);
      EXPECT_LE(r.evaluations, kEvaluations);
      // The evaluations, not g*, end both; or nothing could change any more (the detour left the
      // danger area, where the danger mutation acts).
      if (r.stop == "evaluation_cap") {
        EXPECT_GE(r.evaluations, kEvaluations - 1) << p.name;
      } else {
        EXPECT_EQ(r.stop, "idle") << p.name;
      }
      sum += r.best_f_per_generation.back() / p.f_star;
    }
    return sum / double(problems.size());
  };
  DmiaParams full;
  full.stall_generations = 1 << 20;
  full.max_generations = 1 << 20;
  DmiaParams one = full;
  one.population = one.clones = one.selected = 1;
  one.crossover_rate = 0.0;
  std::vector<double> diff;
  double mean_full = 0.0, mean_one = 0.0;
  int full_better = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const double f = run(full, seed), o = run(one, seed);
    diff.push_back(o - f);  // > 0: the population is better (lower affinity)
    mean_full += f / kSeeds;
    mean_one += o / kSeeds;
    full_better += o > f ? 1 : 0;
  }
  const auto t = signed_rank_greater(diff);
  std::printf("ablation, %ld evaluations, %d seeds: mean affinity/F* population 50 %.4f, population 1 %.4f; "
              "population better on %d seeds; Wilcoxon W+ = %.1f (n = %d), one-sided p = %.3g (alpha %.2f)\n",
              kEvaluations, kSeeds, mean_full, mean_one, full_better, t.w_plus, t.n, t.p_value, kAlpha);
  EXPECT_LT(t.p_value, kAlpha);
}

}  // namespace
}  // namespace dmiasim
