// EvaluationBudgetedPlanner and the work counts of aggregate() (study/compare.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "study/compare_report.h"
#include "study/stats.h"

namespace dmiasim {
namespace {

/// Records the evaluation cap of every request and reports it as used.
class CapRecorder final : public Planner {
 public:
  explicit CapRecorder(std::vector<long>& caps) : caps_(caps) {}
  std::string_view name() const override { return "ais"; }
  PlanResult solve(const PlanRequest& r) override {
    caps_.push_back(r.termination.max_evaluations);
    PlanResult res;
    res.evaluations = r.termination.max_evaluations;
    return res;
  }
  void reset() override { ++resets; }
  int resets = 0;

 private:
  std::vector<long>& caps_;
};

TEST(EvaluationBudget, GivesTheIthBudgetToTheIthCallThenTheFallback) {
  std::vector<long> caps;
  auto inner = std::make_unique<CapRecorder>(caps);
  EvaluationBudgetedPlanner p(std::move(inner), {500, 0, 1250}, 777);
  EXPECT_EQ(p.name(), "ais");
  PlanRequest req;
  req.termination.max_evaluations = 42;
  const std::vector<long> want = {500, 0, 1250, 777, 777};
  for (long w : want) {
    EXPECT_EQ(p.next_budget(), w);
    p.solve(req);
  }
  EXPECT_EQ(caps, (std::vector<long>{500, 0, 1250, 777, 777}));
  EXPECT_EQ(req.termination.max_evaluations, 42);  // the caller's request is left alone
  p.reset();
  p.solve(req);
  EXPECT_EQ(caps.back(), 500);  // reset starts the list again
}

/// Uses `use[i]` evaluations at its i-th call (never more than the cap it is given).
class Spender final : public Planner {
 public:
  explicit Spender(std::vector<long> use) : use_(std::move(use)) {}
  std::string_view name() const override { return "ais"; }
  PlanResult solve(const PlanRequest& r) override {
    PlanResult res;
    res.evaluations = std::min(use_.at(calls_++), r.termination.max_evaluations);
    return res;
  }
  void reset() override { calls_ = 0; }

 private:
  std::vector<long> use_;
  std::size_t calls_ = 0;
};

TEST(EvaluationBudget, TheFloorRaisesZeroAndSmallBudgetsAndIsCounted) {
  std::vector<long> caps;
  EvaluationBudgetedPlanner p(std::make_unique<CapRecorder>(caps), {500, 0, 30, 51}, 0, 51);
  PlanRequest req;
  for (int i = 0; i < 6; ++i) p.solve(req);
  // dmia scored nothing at event 1 and its median is 0 here: both get the floor of 51.
  EXPECT_EQ(caps, (std::vector<long>{500, 51, 51, 51, 51, 51}));
  std::vector<bool> floored;
  for (const EvaluationCall& c : p.calls()) floored.push_back(c.floored);
  EXPECT_EQ(floored, (std::vector<bool>{false, true, true, false, true, true}));
}

TEST(EvaluationBudget, FloorIsOneGenerationOfTheAisParameters) {
  ClonalParams ais;
  EXPECT_EQ(evaluation_floor(ais), 51);  // N = 50 clones + P^M
  ais.clones = 20;
  EXPECT_EQ(evaluation_floor(ais), 21);
}

// A pool of 1000: the first call may use it all (uses 600), the second what is left (400, uses
// 350), the third 50 < floor 60 so it gets 60 (uses 60: 10 beyond the pool), then the floor.
TEST(EvaluationBudget, APoolIsSpentInOrderAndTheFloorOverdraftIsCounted) {
  auto p = EvaluationBudgetedPlanner::with_pool(std::make_unique<Spender>(std::vector<long>{600, 350, 9999, 9999}),
                                                1000, 60);
  PlanRequest req;
  EXPECT_EQ(p->next_budget(), 1000);
  for (int i = 0; i < 4; ++i) p->solve(req);
  const std::vector<EvaluationCall>& c = p->calls();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].budget, 1000);
  EXPECT_EQ(c[0].pool_before, 1000);
  EXPECT_EQ(c[0].used, 600);
  EXPECT_EQ(c[1].budget, 400);
  EXPECT_EQ(c[1].used, 350);
  EXPECT_FALSE(c[1].floored);
  EXPECT_EQ(c[2].pool_before, 50);
  EXPECT_EQ(c[2].budget, 60);
  EXPECT_TRUE(c[2].floored);
  EXPECT_EQ(c[2].overdraft, 10);
  EXPECT_EQ(c[3].pool_before, 0);
  EXPECT_EQ(c[3].budget, 60);
  EXPECT_EQ(c[3].overdraft, 60);
  EXPECT_EQ(p->pool_left(), 0);
  p->reset();
  EXPECT_EQ(p->pool_left(), 1000);
  EXPECT_TRUE(p->calls().empty());
}

TEST(TimeBudget, TheFloorRaisesSmallBudgets) {
  std::vector<long> caps;
  BudgetedPlanner p(std::make_unique<CapRecorder>(caps), {0.01, 5.0}, 0.0, kTimeFloorMs);
  EXPECT_DOUBLE_EQ(p.next_budget(), kTimeFloorMs);
  PlanRequest req;
  p.solve(req);
  EXPECT_DOUBLE_EQ(p.next_budget(), 5.0);
  p.solve(req);
  p.solve(req);  // beyond: the fallback 0, floored
  EXPECT_EQ(p.floored(), (std::vector<bool>{true, false, true}));
}

CompareEvent event(long evaluations, bool fallback, bool infeasible, double f, std::optional<double> f_star) {
  CompareEvent e;
  e.evaluations = evaluations;
  e.global_fallback = fallback;
  e.infeasible = infeasible;
  e.status = infeasible ? "infeasible" : "approximate";
  e.has_path = !infeasible;
  e.cost = {f - 2.0, 1, 1, f};
  e.f = f;
  e.f_star = f_star;
  return e;
}

CompareRun run(std::uint64_t seed, double executed_f, std::vector<CompareEvent> events, long danger) {
  CompareRun r;
  r.planner = "dmia";
  r.seed = seed;
  r.outcome = "reached";
  r.executed = {executed_f - 2.0, 1, 1, executed_f};
  r.danger_signals = danger;
  r.replans = static_cast<long>(events.size()) - 1;
  r.events = std::move(events);
  return r;
}

TEST(CompareCounts, AggregateCountsFallbacksInfeasibleEventsAndEvaluations) {
  const std::vector<CompareRun> runs = {
      run(1, 50.0, {event(100, false, false, 40, 40), event(30, true, false, 22, 20), event(10, false, true, 0, 18)}, 2),
      run(2, 54.0, {event(200, false, false, 44, 40), event(50, false, false, 30, 30)}, 1),
  };
  const CompareRow row = aggregate("dmia", runs);
  EXPECT_EQ(row.runs, 2);
  EXPECT_EQ(row.events, 5);
  EXPECT_EQ(row.global_fallbacks, 1);
  EXPECT_EQ(row.infeasible_events, 1);
  EXPECT_EQ(row.evaluations, 390);
  EXPECT_DOUBLE_EQ(row.evaluations_median, 50.0);  // 10 30 50 100 200
  EXPECT_DOUBLE_EQ(row.danger_replans, 1.5);
  // The executed F's interval is the report's own (Student t, n - 1 dof).
  const MeanCi ci = mean_ci95({50.0, 54.0});
  EXPECT_DOUBLE_EQ(row.f_ci.mean, 52.0);
  EXPECT_DOUBLE_EQ(row.f_ci.half_width, ci.half_width);
  // Table 1 by phase: first plans 40, 44; replans 22, 30 (the infeasible event has no path).
  EXPECT_EQ(row.first.n, 2);
  EXPECT_DOUBLE_EQ(*row.first.f, 42.0);
  EXPECT_DOUBLE_EQ(*row.first.ratio_median, 1.05);
  EXPECT_EQ(row.replan.n, 2);
  EXPECT_DOUBLE_EQ(*row.replan.f, 26.0);
  EXPECT_EQ(row.replan.ratio_events, 2);
  EXPECT_DOUBLE_EQ(*row.replan.ratio_median, 1.05);
  EXPECT_EQ(row.executed.n, 2);
  EXPECT_DOUBLE_EQ(*row.executed.f, 52.0);
  EXPECT_EQ(row.events_without_path, 1);
}

TEST(CompareCounts, OutcomesAreCountedByNameAndSuccessHasAWilsonInterval) {
  std::vector<CompareRun> runs;
  const char* outcomes[] = {"reached", "reached", "reached", "infeasible", "timeout", "no_path", "planner_error"};
  std::uint64_t seed = 1;
  for (const char* o : outcomes) {
    CompareRun r = run(seed++, 60.0, {event(10, false, false, 40, 40)}, 0);
    r.outcome = o;
    r.wait_steps = 10;
    r.held_steps = 4;
    runs.push_back(r);
  }
  const CompareRow row = aggregate("dmia", runs);
  EXPECT_EQ(row.runs, 7);
  EXPECT_EQ(row.reached, 3);
  EXPECT_EQ(row.outcomes.at("reached"), 3);
  EXPECT_EQ(row.outcomes.at("infeasible"), 1);  // its own outcome, apart from timeout and no_path
  EXPECT_EQ(row.outcomes.at("timeout"), 1);
  EXPECT_EQ(row.outcomes.at("no_path"), 1);
  EXPECT_EQ(row.outcomes.at("planner_error"), 1);
  const BinomialCi w = wilson_interval(3, 7);
  EXPECT_DOUBLE_EQ(row.success_ci.lower, w.lower);
  EXPECT_DOUBLE_EQ(row.success_ci.upper, w.upper);
  EXPECT_NEAR(row.success_ci.lower, 0.15821985525146975, 1e-12);
  EXPECT_DOUBLE_EQ(row.held_steps, 4.0);
  EXPECT_DOUBLE_EQ(row.wait_steps, 10.0);
  // What each phase's n is out of.
  EXPECT_EQ(row.first.of, 7);
  EXPECT_EQ(row.replan.of, 0);
  EXPECT_EQ(row.executed.n, 3);
  EXPECT_EQ(row.executed.of, 7);
}

TEST(ComparePairs, PairsTheSeedsBothPlannersFinishedAndRanksUnreachedWorst) {
  auto r = [](const char* planner, std::uint64_t seed, double f, const char* outcome) {
    CompareRun x;
    x.planner = planner;
    x.seed = seed;
    x.executed.total = f;
    x.outcome = outcome;
    return x;
  };
  // Seed 4 has no ais run (an interrupted comparison): it is not paired.
  const std::vector<CompareRun> runs = {r("dmia", 1, 50, "reached"), r("ais", 1, 55, "reached"),
                                        r("dmia", 2, 60, "reached"), r("ais", 2, 61, "reached"),
                                        r("dmia", 3, 70, "reached"), r("ais", 3, 0, "timeout"),
                                        r("dmia", 4, 80, "reached")};
  const std::vector<ComparePair> pairs = pair_runs({"dmia", "ais"}, runs);
  ASSERT_EQ(pairs.size(), 1u);
  const ComparePair& p = pairs[0];
  EXPECT_EQ(p.a, "dmia");
  EXPECT_EQ(p.b, "ais");
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(p.stats.both_reached, 2u);
  EXPECT_EQ(p.stats.only_a_reached, 1u);
  EXPECT_DOUBLE_EQ(p.stats.t.mean_diff, -3.0);  // (-5 + -1) / 2
  // d = -5, -1, -inf: all negative, ranks 2, 1, 3: W+ = 0, exact p = 2 / 2^3.
  EXPECT_DOUBLE_EQ(p.stats.wilcoxon.w_plus, 0.0);
  EXPECT_DOUBLE_EQ(p.stats.wilcoxon.w_minus, 6.0);
  EXPECT_DOUBLE_EQ(p.stats.wilcoxon.p_two_sided, 0.25);
}

TEST(CompareCounts, PlannerNoteLabelsTheHybridOnly) {
  EXPECT_NE(planner_note("dmia-repair").find("hybrid"), std::string::npos);
  for (const char* p : {"dmia", "ais", "astar", "dstar-lite"}) EXPECT_EQ(planner_note(p), "") << p;
}

}  // namespace
}  // namespace dmiasim
