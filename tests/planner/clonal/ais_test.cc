#include "planner/clonal/ais.h"

#include <gtest/gtest.h>

#include <numeric>

#include "planner_problems.h"

namespace dmiasim {
namespace {

using testing_maps::Problem;

TEST(Ais, ReplanAroundABlockedMemoryCell) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  std::vector<double> ratios;
  int infeasible = 0, runs = 0;
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      AisPlanner planner(AisParams{}, seed);
      const PlanResult r = planner.solve(testing_maps::request_for(p));
      ++runs;
      // The defaults: the stochastic operator, no search, no fallback, R fixed.
      EXPECT_EQ(r.local_searches, 0);
      EXPECT_EQ(r.exact_searches, 0);
      EXPECT_FALSE(r.global_fallback);
      EXPECT_EQ(r.radius_used, p.danger.radius);
      ASSERT_FALSE(r.path.empty());
      EXPECT_DOUBLE_EQ(r.cost.total, evaluate(p.cost, p.lat, r.path).total);
      EXPECT_EQ(r.iterations, r.generations);
      if (r.status == PlanStatus::Infeasible) {
        ++infeasible;
        EXPECT_NE(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
        continue;
      }
      ASSERT_EQ(r.status, PlanStatus::Approximate) << p.name;
      ASSERT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
      ratios.push_back(r.cost.total / p.f_star);
    }
  }
  ASSERT_FALSE(ratios.empty());
  const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / double(ratios.size());
  std::printf("AIS replan: %d runs, %d infeasible, mean F/F* %.4f, median %.4f\n", runs, infeasible, mean,
              testing_maps::median(ratios));
  // Measured over these 240 runs: 161 infeasible (a mutation anywhere on the path lands on the
  // danger only now and then), mean F/F* 1.123 and median 1.1125 over the feasible ones.
  EXPECT_LE(infeasible, 190);
  EXPECT_LE(mean, 1.16);
}

TEST(Ais, OptimisesAFeasibleMemoryCellToo) {
  // No danger at all: AIS still improves the whole path (DMIA would return it unchanged).
  const Lattice lat(30, 12, 1.0);
  CostModel m;
  const Path memory = straight_line({0, 0}, {29, 11}, Connectivity::Eight);  // many turns
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &m;
  req.start = {0, 0};
  req.goal = {29, 11};
  req.memory = &memory;
  AisPlanner planner(AisParams{}, 3);
  const PlanResult r = planner.solve(req);
  ASSERT_TRUE(has_path(r.status));
  EXPECT_GT(r.generations, 0);
  EXPECT_LT(r.cost.total, evaluate(m, lat, memory).total);
}

TEST(Ais, SameSeedSamePath) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  AisPlanner a(AisParams{}, 9), b(AisParams{}, 9);
  const PlanResult ra = a.solve(testing_maps::request_for(problems[0]));
  const PlanResult rb = b.solve(testing_maps::request_for(problems[0]));
  EXPECT_EQ(ra.path, rb.path);
}

}  // namespace
}  // namespace dmiasim
