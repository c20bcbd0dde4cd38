// The budget decorator of the compare study: a planner wrapped so that each solve() gets a cap
// taken from another planner's run on the same seed, on one of two axes: wall time
// (termination.budget_ms, compare --equal-time) or affinity evaluations
// (termination.max_evaluations, compare --equal-evaluations). One implementation for both; the
// axis only picks the request field and the unit.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>

#include "planner/planner.h"

namespace dmiasim {

enum class BudgetAxis {
  WallTime,     ///< termination.budget_ms, in ms
  Evaluations,  ///< termination.max_evaluations, affinity evaluations
};

/// What one solve() of a BudgetedPlanner was given and used (`Value`: ms or evaluations).
template <class Value>
struct BudgetCall {
  Value budget{};        ///< the cap it got (the floor included)
  bool floored = false;  ///< the floor raised it (the per-event budget or the pool left was lower)
  Value used{};          ///< what it used: PlanResult::evaluations, or its wall time in ms
  Value pool_before{};   ///< per-run pool: what was left before the call (0 per event)
  Value overdraft{};     ///< per-run pool: use beyond what was left (on floored calls)
};

/// Wraps a planner and sets the axis's field of request.termination per call, never below `floor`:
/// - per event: budgets[i] at the i-th solve() since construction or reset(), fallback beyond;
/// - per run (with_pool): each solve() may use all that is left of `pool`; what it used is then
///   taken off (the pool never goes below 0; use beyond it, on a floored call, is an overdraft).
template <BudgetAxis Axis>
class Budgeted final : public Planner {
 public:
  using Value = std::conditional_t<Axis == BudgetAxis::WallTime, double, long>;

  Budgeted(std::unique_ptr<Planner> inner, std::vector<Value> budgets, Value fallback, Value floor = Value{})
      : inner_(std::move(inner)), budgets_(std::move(budgets)), fallback_(fallback), floor_(floor) {}
  static std::unique_ptr<Budgeted> with_pool(std::unique_ptr<Planner> inner, Value pool, Value floor) {
    auto p = std::make_unique<Budgeted>(std::move(inner), std::vector<Value>{}, Value{}, floor);
    p->per_run_ = true;
    p->pool_ = p->pool_left_ = std::max(Value{}, pool);
    return p;
  }
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The cap the next solve() will get.
  Value next_budget() const;
  /// Per-run pool: what is left of it (0 per event).
  Value pool_left() const { return pool_left_; }
  /// Per solve() since construction or reset().
  const std::vector<BudgetCall<Value>>& calls() const { return calls_log_; }
  /// Per solve() since construction or reset(): whether the floor raised its budget.
  std::vector<bool> floored() const;

 private:
  /// The budget before the floor.
  Value raw_budget() const;
  std::unique_ptr<Planner> inner_;
  std::vector<Value> budgets_;
  Value fallback_;
  Value floor_;
  bool per_run_ = false;
  Value pool_{}, pool_left_{};
  std::size_t calls_ = 0;
  std::vector<BudgetCall<Value>> calls_log_;
};

extern template class Budgeted<BudgetAxis::WallTime>;
extern template class Budgeted<BudgetAxis::Evaluations>;

/// compare --equal-time: ms per event.
using BudgetedPlanner = Budgeted<BudgetAxis::WallTime>;
/// compare --equal-evaluations: affinity evaluations per event, or a pool per run.
using EvaluationBudgetedPlanner = Budgeted<BudgetAxis::Evaluations>;
using EvaluationCall = BudgetCall<long>;

}  // namespace dmiasim
