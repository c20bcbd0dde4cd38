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
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      AisPlanner planner(AisParams{}, seed);
      const PlanResult r = planner.solve(testing_maps::request_for(p));
      ASSERT_TRUE(has_path(r.status)) << p.name;
      ASSERT_EQ(check_path(p.cost, p.lat, r.path), PathCheck::Ok) << p.name;
      EXPECT_DOUBLE_EQ(r.cost.total, evaluate(p.cost, p.lat, r.path).total);
      EXPECT_EQ(r.iterations, r.generations);
      ratios.push_back(r.cost.total / p.f_star);
    }
  }
  const double mean = std::accumulate(ratios.begin(), ratios.end(), 0.0) / double(ratios.size());
  std::printf("AIS replan: %zu runs, mean F/F* %.4f, median %.4f\n", ratios.size(), mean,
              testing_maps::median(ratios));
  EXPECT_LE(mean, 1.15);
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
