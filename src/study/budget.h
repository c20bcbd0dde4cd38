// The budget decorators of the compare study: a planner wrapped so that each solve() gets a
// wall-time budget (BudgetedPlanner) or an affinity-evaluation cap (EvaluationBudgetedPlanner)
// taken from another planner's run on the same seed (compare --equal-time, --equal-evaluations).
#pragma once

#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

#include "planner/planner.h"

namespace dmiasim {

/// Wraps a planner and sets request.termination.budget_ms per call: budgets_ms[i] at the i-th
/// solve() since construction or reset(), fallback_ms beyond them, never below floor_ms.
class BudgetedPlanner final : public Planner {
 public:
  BudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<double> budgets_ms, double fallback_ms,
                  double floor_ms = 0.0);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The budget the next solve() will get, ms.
  double next_budget_ms() const;
  /// Per solve() since construction or reset(): whether the floor raised its budget.
  const std::vector<bool>& floored() const { return floored_; }

 private:
  std::unique_ptr<Planner> inner_;
  std::vector<double> budgets_ms_;
  double fallback_ms_;
  double floor_ms_;
  std::size_t calls_ = 0;
  std::vector<bool> floored_;
};

/// What one solve() of an EvaluationBudgetedPlanner was given and used.
struct EvaluationCall {
  long budget = 0;        ///< termination.max_evaluations it got (the floor included)
  bool floored = false;   ///< the floor raised it (the per-event budget or the pool left was lower)
  long used = 0;          ///< PlanResult::evaluations
  long pool_before = 0;   ///< per-run pool: what was left before the call (0 per event)
  long overdraft = 0;     ///< per-run pool: evaluations used beyond what was left (on floored calls)
};

/// Wraps a planner and sets request.termination.max_evaluations per call, never below `floor`:
/// - per event: budgets[i] at the i-th solve() since construction or reset(), fallback beyond;
/// - per run (with_pool): each solve() may use all that is left of `pool`; what it used is then
///   taken off (the pool never goes below 0; use beyond it, on a floored call, is an overdraft).
class EvaluationBudgetedPlanner final : public Planner {
 public:
  EvaluationBudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<long> budgets, long fallback, long floor = 0);
  static std::unique_ptr<EvaluationBudgetedPlanner> with_pool(std::unique_ptr<Planner> inner, long pool, long floor);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The evaluation cap the next solve() will get.
  long next_budget() const;
  /// Per-run pool: what is left of it (0 per event).
  long pool_left() const { return pool_left_; }
  const std::vector<EvaluationCall>& calls() const { return calls_log_; }

 private:
  /// The budget before the floor.
  long raw_budget() const;
  std::unique_ptr<Planner> inner_;
  std::vector<long> budgets_;
  long fallback_;
  long floor_;
  bool per_run_ = false;
  long pool_ = 0, pool_left_ = 0;
  std::size_t calls_ = 0;
  std::vector<EvaluationCall> calls_log_;
};

}  // namespace dmiasim
