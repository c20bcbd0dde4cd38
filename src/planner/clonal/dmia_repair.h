// `dmia-repair`: a HYBRID of DMIA-PP's clonal selection with exact search, not the paper's
// algorithm. Steps 3-7 and the danger area are DMIA-PP's, but:
// - the first plan is one global exact search (counted in PlanResult::exact_searches);
// - the mutation joins the cut points by a least-affinity local A* (the repair operator);
// - each run starts from the best detour through the whole danger area (splice_area());
// - after the clonal loop at R, the areas of 2R, 4R, ... up to its ceiling (planner.dmia.
//   splice_radius; auto: the larger of max_radius and a quarter of the lattice) are each tried by one
//   such splice (quality widening to the end; the memory cell can be stale after the world moved,
//   so no early stop);
// - an event with no feasible antibody is answered by the global exact search (a counted
//   PlanResult::global_fallback).
// It draws from the stream the hybrid had when it was still called `dmia` ("planner.dmia").
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "planner/clonal/clonal_search.h"
#include "planner/clonal/params.h"
#include "planner/planner.h"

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
  /// Where the hybrid's widening stops on `lattice`: splice_radius, or with auto (0) the largest of
  /// max_radius, danger_radius and a quarter of the lattice's longer side (rounded up).
  static int widening_ceiling(const DmiaParams& params, const Lattice& lattice);

 private:
  DmiaParams params_;
  std::uint64_t seed_;
  Rng rng_;
  ClonalWorkspace ws_;
};

}  // namespace dmiasim
