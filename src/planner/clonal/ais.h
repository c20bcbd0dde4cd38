// AIS-PP, the paper's baseline: conventional clonal selection with DMIA-PP's operators, but
// mutation and crossover anywhere along the whole path (no danger area). By default the same
// stochastic mutation as DMIA-PP with the same R for its cut range and via cell, R fixed, no
// exact fallback.
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "planner/clonal/clonal_search.h"
#include "planner/clonal/params.h"
#include "planner/planner.h"

namespace dmiasim {

class AisPlanner final : public Planner {
 public:
  /// Random numbers from Rng(seed, "planner.ais"). `radius` is R when the request gives none
  /// (the simulation gives planner.dmia.danger_radius: the same R as DMIA-PP); `max_radius`
  /// bounds widening, if params.widen asks for any.
  AisPlanner(const AisParams& params, std::uint64_t seed, int radius = DmiaParams{}.danger_radius,
             int max_radius = DmiaParams{}.max_radius);
  std::string_view name() const override { return "ais"; }
  /// Starts from request.memory like DMIA-PP (the straight line when empty) and always
  /// optimises the whole path, danger or not.
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;

 private:
  AisParams params_;
  std::uint64_t seed_;
  int radius_, max_radius_;
  Rng rng_;
  ClonalWorkspace ws_;
};

}  // namespace dmiasim
