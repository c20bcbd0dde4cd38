// `dmiasim scen FILE.scen [--map FILE.map]`: runs every query of a MovingAI version-1 scenario
// with the exact planner (octile metric, 8-connected, no corner cutting, distance weight only)
// and compares the lengths with the stored optima.
#pragma once

#include <iosfwd>
#include <string>

namespace dmiasim {

/// Prints each mismatch and a total line to `out`, input errors to `err`. map_override, when
/// not empty, replaces the map named in the scenario. Returns kExitOk (0), kExitCheckFailed (1)
/// on any length off by more than 1e-4 relative, kExitBadInput (2) on a bad file.
int run_scen_command(const std::string& scen_path, const std::string& map_override, std::ostream& out,
                     std::ostream& err);

}  // namespace dmiasim
