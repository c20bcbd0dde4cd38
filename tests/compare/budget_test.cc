// EvaluationBudgetedPlanner and the issue-10 counts of aggregate() (sim/compare.h).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/compare.h"
#include "sweep/stats.h"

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

TEST(CompareCounts, PlannerNoteLabelsTheHybridOnly) {
  EXPECT_NE(planner_note("dmia-repair").find("hybrid"), std::string::npos);
  for (const char* p : {"dmia", "ais", "astar", "dstar-lite"}) EXPECT_EQ(planner_note(p), "") << p;
}

}  // namespace
}  // namespace dmiasim
