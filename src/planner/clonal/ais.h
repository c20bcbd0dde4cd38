// AIS-PP, the paper's baseline: conventional clonal selection with the same operators as
// DMIA-PP, but mutation and crossover anywhere along the whole path (no danger area).
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "planner/clonal/clonal_search.h"
#include "planner/planner.h"
#include "scenario/spec.h"

namespace dmiasim {

class AisPlanner final : public Planner {
 public:
  /// Random numbers from Rng(seed, "planner.ais").
  AisPlanner(const AisParams& params, std::uint64_t seed);
  std::string_view name() const override { return "ais"; }
  /// Starts from request.memory like DMIA-PP (the straight line when empty) and always
  /// optimises the whole path, danger or not.
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;

  /// Cells a mutation reaches from its anchor (index range and box half-size), the analogue of
  /// DMIA's R; widened like R (up to kMaxReach) only when no feasible path was found.
  static constexpr int kReach = 4;
  static constexpr int kMaxReach = 64;

 private:
  AisParams params_;
  std::uint64_t seed_;
  Rng rng_;
  ClonalWorkspace ws_;
};

}  // namespace dmiasim
