// `dmia-repair`: a HYBRID of DMIA-PP's clonal selection with exact search, not the paper's
// algorithm. Steps 3-7 and the danger area are DMIA-PP's, but the mutation joins the cut points
// by a least-affinity local A* (the repair operator), R widens for feasibility and for quality,
// and an event with no feasible antibody is answered by the global exact search (counted in
// PlanResult::global_fallback). This was `dmia` before issue 10; it keeps that behaviour
// exactly (same random stream, "planner.dmia").
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "planner/clonal/clonal_search.h"
#include "planner/planner.h"
#include "scenario/spec.h"

namespace dmiasim {

class DmiaRepairPlanner final : public Planner {
 public:
  /// The parameters of planner.dmia with mutation = repair, widen = quality, fallback = exact
  /// (whatever `params` says for those three: they are what makes it the hybrid).
  DmiaRepairPlanner(const DmiaParams& params, std::uint64_t seed);
  std::string_view name() const override { return "dmia-repair"; }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;

  /// `params` with the hybrid's operator, widening and fallback.
  static DmiaParams hybrid(DmiaParams params);

 private:
  DmiaParams params_;
  std::uint64_t seed_;
  Rng rng_;
  ClonalWorkspace ws_;
};

}  // namespace dmiasim
