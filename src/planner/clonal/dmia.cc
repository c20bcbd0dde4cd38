#include "planner/clonal/dmia.h"

namespace dmiasim {

DmiaPlanner::DmiaPlanner(const DmiaParams& params, std::uint64_t seed)
    : params_(params), seed_(seed), rng_(seed, "planner.dmia") {}

void DmiaPlanner::reset() { rng_ = Rng(seed_, "planner.dmia"); }

PlanResult DmiaPlanner::solve(const PlanRequest& request) {
  ClonalMode mode;
  mode.scope = MutationScope::DangerArea;  // Definition 4
  mode.radius = params_.danger_radius;
  mode.max_radius = params_.max_radius;
  mode.idle_without_danger = true;
  return solve_clonal(request, params_, mode, rng_, ws_);
}

}  // namespace dmiasim
