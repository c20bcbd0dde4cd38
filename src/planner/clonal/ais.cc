#include "planner/clonal/ais.h"

#include <algorithm>

namespace dmiasim {

AisPlanner::AisPlanner(const AisParams& params, std::uint64_t seed, int radius, int max_radius)
    : params_(params),
      seed_(seed),
      radius_(std::max(1, radius)),
      max_radius_(std::max(radius_, max_radius)),
      rng_(seed, "planner.ais") {}

void AisPlanner::reset() { rng_ = Rng(seed_, "planner.ais"); }

PlanResult AisPlanner::solve(const PlanRequest& request) {
  ClonalMode mode;
  mode.scope = MutationScope::WholePath;  // "In AIS-PP, the area of the mutation operator was the whole path"
  mode.radius = radius_;
  mode.max_radius = max_radius_;
  mode.widen = params_.widen;
  mode.fallback = params_.fallback;
  mode.stochastic.walk = params_.stretch == StretchRule::Walk;  // the same operator, anchored anywhere
  mode.idle_without_danger = false;  // no danger signal: AIS always optimises
  // mode.infeasible_stall keeps ClonalMode's default, DMIA-PP's: with widening asked for, a run
  // that has found nothing feasible ends after as many stalled generations as DMIA-PP's does, so
  // both widen R by the same rule (and a budget from compare caps both alike).
  mode.whole_initial_line_in_danger = false;  // no danger area
  // request.danger.radius (the simulation's R) is AIS-PP's R too; its points play no part.
  return solve_clonal(request, params_, mode, rng_, ws_);
}

}  // namespace dmiasim
