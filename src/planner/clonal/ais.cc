#include "planner/clonal/ais.h"

namespace dmiasim {

AisPlanner::AisPlanner(const AisParams& params, std::uint64_t seed)
    : params_(params), seed_(seed), rng_(seed, "planner.ais") {}

void AisPlanner::reset() { rng_ = Rng(seed_, "planner.ais"); }

PlanResult AisPlanner::solve(const PlanRequest& request) {
  ClonalMode mode;
  mode.scope = MutationScope::WholePath;
  mode.radius = kReach;
  mode.max_radius = kMaxReach;
  mode.idle_without_danger = false;
  mode.infeasible_stall = 0;  // the full g*
  mode.widen_while_improving = false;        // no danger area to widen: mutations reach everywhere
  mode.whole_initial_line_in_danger = false;  // no danger area
  PlanRequest req = request;
  req.danger.radius = 0;  // the danger radius is DMIA's; AIS mutates with its own reach
  return solve_clonal(req, params_, mode, rng_, ws_);
}

}  // namespace dmiasim
