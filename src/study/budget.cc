#include "study/budget.h"

#include <algorithm>

namespace dmiasim {

BudgetedPlanner::BudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<double> budgets_ms, double fallback_ms,
                                 double floor_ms)
    : inner_(std::move(inner)), budgets_ms_(std::move(budgets_ms)), fallback_ms_(fallback_ms), floor_ms_(floor_ms) {}

double BudgetedPlanner::next_budget_ms() const {
  return std::max(calls_ < budgets_ms_.size() ? budgets_ms_[calls_] : fallback_ms_, floor_ms_);
}

PlanResult BudgetedPlanner::solve(const PlanRequest& request) {
  PlanRequest r = request;  // the simulation's request stays as it was
  const double raw = calls_ < budgets_ms_.size() ? budgets_ms_[calls_] : fallback_ms_;
  r.termination.budget_ms = next_budget_ms();
  floored_.push_back(raw < floor_ms_);
  ++calls_;
  return inner_->solve(r);
}

void BudgetedPlanner::reset() {
  inner_->reset();
  calls_ = 0;
  floored_.clear();
}

EvaluationBudgetedPlanner::EvaluationBudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<long> budgets,
                                                     long fallback, long floor)
    : inner_(std::move(inner)), budgets_(std::move(budgets)), fallback_(fallback), floor_(floor) {}

std::unique_ptr<EvaluationBudgetedPlanner> EvaluationBudgetedPlanner::with_pool(std::unique_ptr<Planner> inner,
                                                                                long pool, long floor) {
  auto p = std::make_unique<EvaluationBudgetedPlanner>(std::move(inner), std::vector<long>{}, 0, floor);
  p->per_run_ = true;
  p->pool_ = p->pool_left_ = std::max(0L, pool);
  return p;
}

long EvaluationBudgetedPlanner::raw_budget() const {
  if (per_run_) return pool_left_;
  return calls_ < budgets_.size() ? budgets_[calls_] : fallback_;
}

long EvaluationBudgetedPlanner::next_budget() const { return std::max(raw_budget(), floor_); }

PlanResult EvaluationBudgetedPlanner::solve(const PlanRequest& request) {
  PlanRequest r = request;  // the simulation's request stays as it was
  EvaluationCall call;
  call.budget = next_budget();
  call.floored = raw_budget() < floor_;
  call.pool_before = per_run_ ? pool_left_ : 0;
  r.termination.max_evaluations = call.budget;
  ++calls_;
  PlanResult result = inner_->solve(r);
  call.used = result.evaluations;
  if (per_run_) {
    call.overdraft = std::max(0L, call.used - pool_left_);
    pool_left_ = std::max(0L, pool_left_ - call.used);
  }
  calls_log_.push_back(call);
  return result;
}

void EvaluationBudgetedPlanner::reset() {
  inner_->reset();
  calls_ = 0;
  pool_left_ = pool_;
  calls_log_.clear();
}

}  // namespace dmiasim
