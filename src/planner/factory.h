// Makes a planner by the name the scenario and CLI use: dmia, dmia-repair (the hybrid), ais,
// astar, dstar-lite.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planner/planner.h"
#include "scenario/spec.h"

namespace dmiasim {

/// The planner names, in the order the CLI lists them.
const std::vector<std::string>& planner_names();

/// A planner configured from the scenario's planner section. Randomised planners draw from
/// their own stream Rng(seed, "planner.<name>"). Returns null for an unknown name.
std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerSpec& spec, std::uint64_t seed);

}  // namespace dmiasim
