#include "planner/clonal/dmia.h"

namespace dmiasim {

ClonalMode dmia_mode(const DmiaParams& params) {
  ClonalMode mode;
  mode.scope = MutationScope::DangerArea;  // Definition 4
  mode.radius = params.danger_radius;
  mode.max_radius = params.max_radius;
  mode.widen = params.widen;
  mode.fallback = params.fallback;
  mode.stochastic.confine_to_area = params.confine == DangerConfinement::Area;
  mode.stochastic.walk = params.stretch == StretchRule::Walk;
  mode.stochastic.per_danger_point = params.confine == DangerConfinement::Cut;
  mode.idle_without_danger = true;  // Step 2: s = 0, nothing to do
  return mode;
}

DmiaPlanner::DmiaPlanner(const DmiaParams& params, std::uint64_t seed)
    : params_(params), seed_(seed), rng_(seed, "planner.dmia") {}

void DmiaPlanner::reset() { rng_ = Rng(seed_, "planner.dmia"); }

PlanResult DmiaPlanner::solve(const PlanRequest& request) {
  return solve_clonal(request, params_, dmia_mode(params_), rng_, ws_);
}

}  // namespace dmiasim
