// `dmiasim scen FILE.scen [--map FILE.map] [--planner astar|dstar-lite|both]`: runs every query
// of a MovingAI scenario with the exact planners (octile metric, 8-connected, no corner cutting,
// distance weight only) and compares the costs with the stored optima.
//   version 1: one static map per query (the .map the line names).
//   version 2 (GPPC dynamic track): the map starts all passable; the patches are replayed in
//   file order and every query is answered on the map as it is then.
#pragma once

#include <iosfwd>
#include <string>

namespace dmiasim {

/// Prints each mismatch and a total line per planner to `out`, input errors to `err`.
/// map_override, when not empty, replaces the map named in a version-1 scenario (a version-2
/// file builds its own map). planner: the name of one of the registry's exact planners
/// (PlannerInfo::exact: A*, from scratch per query; D* Lite, incremental, one instance kept across
/// all patches and queries), "both" for all of them, or "" for the default (the first exact
/// planner on version 1, all of them on version 2). Returns kExitOk (0), kExitCheckFailed (1) on any cost off by
/// more than 1e-4 relative (or a path where the file says -1, or none where it gives a cost),
/// kExitBadInput (2) on a bad file or planner name.
int run_scen_command(const std::string& scen_path, const std::string& map_override, const std::string& planner,
                     std::ostream& out, std::ostream& err);

/// The same with the default planner.
int run_scen_command(const std::string& scen_path, const std::string& map_override, std::ostream& out,
                     std::ostream& err);

}  // namespace dmiasim
