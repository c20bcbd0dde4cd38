// Each step's parameter acts on the search: a planner whose crossover (planner.*.crossover_rate)
// or Step 6 selection (planner.*.selected) is silently not applied passes every quality bound, so
// these tests ask only that changing the parameter changes the run (path, the best F of every
// generation, or the evaluations spent) on the same problem and seed. Both planners, the replan
// problems of planner_problems.h, three seeds each.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"
#include "planner_problems.h"

namespace dmiasim {
namespace {

using testing_maps::Problem;

bool same_run(const PlanResult& a, const PlanResult& b) {
  return a.status == b.status && a.path == b.path && a.best_f_per_generation == b.best_f_per_generation &&
         a.evaluations == b.evaluations && a.generations == b.generations;
}

template <typename PlannerT, typename ParamsT>
PlanResult solve(const Problem& p, const ParamsT& params, std::uint64_t seed) {
  PlannerT planner(params, seed);
  return planner.solve(testing_maps::request_for(p));
}

// Some run of the problems x 3 seeds differs between `a` and `b`. The claim is only that the
// parameter acts at all (measured with the stochastic danger mutation: crossover 36 and selection
// 35 of the 36 DMIA-PP runs differ, 36 of 36 for AIS-PP; with the earlier exact repair 14 and 12
// of 36 for DMIA-PP); a step that is never applied leaves all 36 identical.
template <typename PlannerT, typename ParamsT>
void expect_parameter_matters(const ParamsT& a, const ParamsT& b, const std::string& what) {
  const std::vector<Problem> problems = testing_maps::replan_problems(4);
  ASSERT_GE(problems.size(), 10u);
  int differing = 0, total = 0;
  for (const Problem& p : problems) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const PlanResult ra = solve<PlannerT>(p, a, seed), rb = solve<PlannerT>(p, b, seed);
      // A run may end Infeasible (the stochastic danger mutation finds no way round in its
      // budget): its best antibody and the best F per generation are compared all the same.
      ASSERT_GT(ra.generations, 0) << p.name;
      differing += same_run(ra, rb) ? 0 : 1;
      ++total;
    }
  }
  std::printf("%s: %d of %d runs differ\n", what.c_str(), differing, total);
  EXPECT_GE(differing, 1) << what << " changed nothing in " << total << " runs";
}

TEST(ClonalParameters, CrossoverIsAppliedInDmia) {
  DmiaParams none, always;
  none.crossover_rate = 0.0;
  always.crossover_rate = 1.0;
  expect_parameter_matters<DmiaPlanner>(none, always, "DMIA-PP crossover_rate 0 -> 1");
}

TEST(ClonalParameters, CrossoverIsAppliedInAis) {
  AisParams none, always;
  none.crossover_rate = 0.0;
  always.crossover_rate = 1.0;
  expect_parameter_matters<AisPlanner>(none, always, "AIS-PP crossover_rate 0 -> 1");
}

TEST(ClonalParameters, Step6KeepsTheSelectedBestInDmia) {
  DmiaParams one, many;
  one.selected = 1;
  many.selected = 10;
  expect_parameter_matters<DmiaPlanner>(one, many, "DMIA-PP selected 1 -> 10");
}

TEST(ClonalParameters, Step6KeepsTheSelectedBestInAis) {
  AisParams one, many;
  one.selected = 1;
  many.selected = 10;
  expect_parameter_matters<AisPlanner>(one, many, "AIS-PP selected 1 -> 10");
}

}  // namespace
}  // namespace dmiasim
