#include "planner/clonal/dmia_repair.h"

#include <algorithm>

#include "lattice/lattice.h"
#include "planner/clonal/dmia.h"

namespace dmiasim {

DmiaParams DmiaRepairPlanner::hybrid(DmiaParams params) {
  params.mutation = MutationOperator::Repair;
  params.widen = RadiusWidening::Quality;
  params.fallback = ClonalFallback::Exact;
  return params;
}

// The stream of the hybrid from when it was named `dmia`, so the hybrid reproduces its results draw for draw.
DmiaRepairPlanner::DmiaRepairPlanner(const DmiaParams& params, std::uint64_t seed)
    : params_(hybrid(params)), seed_(seed), rng_(seed, "planner.dmia") {}

int DmiaRepairPlanner::widening_ceiling(const DmiaParams& params, const Lattice& lattice) {
  if (params.splice_radius > 0) return std::max(params.splice_radius, params.danger_radius);
  const int quarter = (std::max(lattice.width(), lattice.height()) + 3) / 4;
  return std::max({params.max_radius, params.danger_radius, quarter});
}

void DmiaRepairPlanner::reset() { rng_ = Rng(seed_, "planner.dmia"); }

PlanResult DmiaRepairPlanner::solve(const PlanRequest& request) {
  ClonalMode mode = dmia_mode(params_);
  mode.exact_first_plan = true;
  mode.seed_area_splice = true;
  mode.widen_by_splices = true;
  // The hybrid's crossover keeps every cell outside the danger area, as its repair mutation does.
  mode.stochastic.confine_to_area = true;
  mode.max_radius = widening_ceiling(params_, *request.lattice);
  return solve_clonal(request, params_, mode, rng_, ws_);
}

}  // namespace dmiasim
