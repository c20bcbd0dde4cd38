#include "planner/planner.h"

#include "core/interrupt.h"

namespace dmiasim {

std::string_view to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Exact: return "exact";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::Infeasible: return "infeasible";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
  }
  return "?";
}

bool Termination::interrupted() const { return interrupt_requested(); }

}  // namespace dmiasim
