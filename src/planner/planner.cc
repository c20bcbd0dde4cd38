#include "planner/planner.h"

#include "core/interrupt.h"
#include "lattice/lattice.h"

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

std::optional<PlanResult> answer_trivial_request(const PlanRequest& request) {
  const Lattice& lat = *request.lattice;
  const Cell start = request.start, goal = request.goal;
  PlanResult result;
  if (!lat.inside(start)) {
    result.status = PlanStatus::InvalidStart;
    return result;
  }
  if (!lat.inside(goal) || lat.occupied(goal)) {
    result.status = PlanStatus::InvalidGoal;
    return result;
  }
  if (start == goal) {
    result.status = PlanStatus::Exact;
    result.path = {start};
    result.cost = evaluate(*request.cost, lat, result.path);
    return result;
  }
  return std::nullopt;
}

}  // namespace dmiasim
