#include "planner/factory.h"

#include "planner/astar/astar.h"
#if __has_include("planner/dstar_lite/dstar_lite.h")
#include "planner/dstar_lite/dstar_lite.h"
#define DMIASIM_HAVE_DSTAR 1
#endif
#if __has_include("planner/clonal/dmia.h") && __has_include("planner/clonal/ais.h")
#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"
#include "planner/clonal/dmia_repair.h"
#define DMIASIM_HAVE_CLONAL 1
#endif

namespace dmiasim {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"dmia", "dmia-repair", "ais", "astar", "dstar-lite"};
  return names;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed) {
  if (name == "astar") return std::make_unique<AStarPlanner>();
#ifdef DMIASIM_HAVE_DSTAR
  if (name == "dstar-lite") return std::make_unique<DStarLitePlanner>();
#endif
#ifdef DMIASIM_HAVE_CLONAL
  if (name == "dmia") return std::make_unique<DmiaPlanner>(spec.dmia, seed);
  // The hybrid reads planner.dmia (R, population, ...) with its own operator, widening, fallback.
  if (name == "dmia-repair") return std::make_unique<DmiaRepairPlanner>(spec.dmia, seed);
  // AIS-PP's R is DMIA-PP's (planner.dmia.danger_radius): the same operator, the same reach.
  if (name == "ais") {
    return std::make_unique<AisPlanner>(spec.ais, seed, spec.dmia.danger_radius, spec.dmia.max_radius);
  }
#endif
  (void)spec;
  (void)seed;
  return nullptr;
}

}  // namespace dmiasim
