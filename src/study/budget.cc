#include "study/budget.h"

namespace dmiasim {

template <BudgetAxis Axis>
typename Budgeted<Axis>::Value Budgeted<Axis>::raw_budget() const {
  if (per_run_) return pool_left_;
  return calls_ < budgets_.size() ? budgets_[calls_] : fallback_;
}

template <BudgetAxis Axis>
typename Budgeted<Axis>::Value Budgeted<Axis>::next_budget() const { return std::max(raw_budget(), floor_); }

template <BudgetAxis Axis>
std::vector<bool> Budgeted<Axis>::floored() const {
  std::vector<bool> f;
  f.reserve(calls_log_.size());
  for (const BudgetCall<Value>& c : calls_log_) f.push_back(c.floored);
  return f;
}

template <BudgetAxis Axis>
PlanResult Budgeted<Axis>::solve(const PlanRequest& request) {
  PlanRequest r = request;  // the simulation's request stays as it was
  BudgetCall<Value> call;
  call.budget = next_budget();
  call.floored = raw_budget() < floor_;
  call.pool_before = per_run_ ? pool_left_ : Value{};
  if constexpr (Axis == BudgetAxis::WallTime) {
    r.termination.budget_ms = call.budget;
  } else {
    r.termination.max_evaluations = call.budget;
  }
  ++calls_;
  const Stopwatch watch;
  PlanResult result = inner_->solve(r);
  if constexpr (Axis == BudgetAxis::WallTime) {
    call.used = watch.elapsed_ms();
  } else {
    call.used = result.evaluations;
  }
  if (per_run_) {
    call.overdraft = std::max(Value{}, call.used - pool_left_);
    pool_left_ = std::max(Value{}, pool_left_ - call.used);
  }
  calls_log_.push_back(call);
  return result;
}

template <BudgetAxis Axis>
void Budgeted<Axis>::reset() {
  inner_->reset();
  calls_ = 0;
  pool_left_ = pool_;
  calls_log_.clear();
}

template class Budgeted<BudgetAxis::WallTime>;
template class Budgeted<BudgetAxis::Evaluations>;

}  // namespace dmiasim
