// DMIA-PP, the Danger Model Immune Algorithm path planner (the paper's algorithm, `dmia`):
// clonal selection from the memory cell where mutation and crossover act only in the danger
// area. By default the stochastic danger mutation (no search in it), R fixed, no exact fallback.
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "planner/clonal/clonal_search.h"
#include "planner/clonal/params.h"
#include "planner/planner.h"

namespace dmiasim {

/// The ClonalMode of DMIA-PP for these parameters (operator, widening and fallback as given).
ClonalMode dmia_mode(const DmiaParams& params);

class DmiaPlanner final : public Planner {
 public:
  /// Random numbers from Rng(seed, "planner.dmia").
  DmiaPlanner(const DmiaParams& params, std::uint64_t seed);
  std::string_view name() const override { return "dmia"; }
  /// request.memory is P^M (empty or null at the first plan: the straight line of Fig. 2);
  /// request.danger.points are extra danger points (the memory cell's occupied cells always are);
  /// request.danger.radius > 0 overrides params.danger_radius.
  PlanResult solve(const PlanRequest& request) override;
  /// Restarts the random stream.
  void reset() override;

 private:
  DmiaParams params_;
  std::uint64_t seed_;
  Rng rng_;
  ClonalWorkspace ws_;
};

}  // namespace dmiasim
